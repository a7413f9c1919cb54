"""The models' factored closed forms at scattered designs (derivations/linear.py design
tables, symsusp.models.Model fast paths, symsusp.stochastic.quarter_car.design_metrics)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from symsusp.core.errors import InputError
from symsusp.models import get_model
from symsusp.reference.quarter_car import lyapunov_variances, random_vehicles
from symsusp.stochastic import quarter_car as qc
from symsusp.stochastic.analysis import Road

MODEL = get_model("quarter-car")
ROAD = Road.from_class("C", 50 / 3.6, footprint=0.0)
KEYS = ("suspension_travel", "stroke_velocity", "tyre_deflection", "body_acceleration")


def _general(fn):
    """Run ``fn`` with the design tables switched off (Åström's recursion)."""
    saved = MODEL.design
    MODEL.design = None
    try:
        return fn()
    finally:
        MODEL.design = saved


def test_variances_match_lyapunov_at_random_vehicles():
    rng = np.random.default_rng(2024)
    worst = 0.0
    for p in random_vehicles(rng, 120, tyre_damping=False):
        assert MODEL._design_applies(ROAD, p, KEYS)
        for name, value in lyapunov_variances(p, ROAD).finite():
            worst = max(worst, abs(float(MODEL.variance(name, ROAD, **p)) / value - 1))
    assert worst < 1e-9, worst


@pytest.mark.parametrize("weighting", ["none", "thesis"])
def test_design_metrics_match_the_general_path(weighting):
    rng = np.random.default_rng(7)
    car = qc.example_car()
    for p in random_vehicles(rng, 12, tyre_damping=False):
        rig = car.replace(sprung_mass=p["sprung_mass"], unsprung_mass=p["unsprung_mass"],
                          inherent_damping=p["inherent_damping"],
                          tyre_stiffness=p["tyre_stiffness"])
        k = rng.uniform(1e4, 8e4, 400)
        c = rng.uniform(0.0, 0.99, 400) * rig.maximum_damping
        fast = qc.design_metrics(rig, ROAD, k, c, weighting=weighting)
        slow = _general(lambda: qc.design_metrics(rig, ROAD, k, c, weighting=weighting))
        for name, value in fast.arrays().items():
            # E_P ∝ c (1 − c/c_max): relative accuracy that of 1 − c/c_max (≥ 0.01 here)
            np.testing.assert_allclose(value, getattr(slow, name), rtol=1e-11, err_msg=name)


def test_closed_form_power_optimum_is_the_maximum():
    rng = np.random.default_rng(11)
    car = qc.example_car()
    c_max = car.maximum_damping
    vehicles = random_vehicles(rng, 30, tyre_damping=False)
    arrays = {key: np.array([v[key] for v in vehicles]) for key in vehicles[0]}
    arrays.pop("electrical_damping")
    fast = MODEL.power_optimal_damping(ROAD, c_max, **arrays)
    saved = MODEL.design
    MODEL.design = dict(saved, closed_form_optimum=False)
    try:
        general = MODEL.power_optimal_damping(ROAD, c_max, **arrays)
    finally:
        MODEL.design = saved
    np.testing.assert_allclose(fast, general, rtol=1e-9)
    for i, p in enumerate(vehicles):
        q = {key: v for key, v in p.items() if key != "electrical_damping"}

        def negative(c, q=q):
            return -c * (1 - c / c_max) * float(MODEL.variance("stroke_velocity", ROAD,
                                                               electrical_damping=c, **q))

        res = minimize_scalar(negative, bounds=(1e-9 * c_max, c_max), method="bounded",
                              options={"xatol": 1e-10 * c_max})
        assert abs(res.x - fast[i]) < 1e-7 * c_max
        c_f = p["inherent_damping"]
        assert fast[i] == pytest.approx(math.sqrt(c_f * (c_f + c_max)) - c_f, rel=1e-12)


def test_tyre_damping_takes_the_general_path():
    p = random_vehicles(np.random.default_rng(1), 1)[0]
    assert p["tyre_damping"] > 0
    assert not MODEL._design_applies(ROAD, p, KEYS[:3])
    assert not MODEL._closed_form_optimum_applies(p)


def test_out_and_fused_checks():
    car = qc.example_car()
    rng = np.random.default_rng(3)
    k = rng.uniform(1e4, 8e4, 100_000)
    c = rng.uniform(0.0, 0.9, 100_000) * car.maximum_damping
    first = qc.design_metrics(car, ROAD, k, c)
    assert qc.design_metrics(car, ROAD, k[::-1], c[::-1], out=first) is first
    np.testing.assert_array_equal(first.E_P, qc.design_metrics(car, ROAD, k[::-1], c[::-1]).E_P)
    with pytest.raises(InputError, match="out.rms_body_acceleration"):
        qc.design_metrics(car, ROAD, k[:5], c[:5], out=first)
    for where in (0, 70_000):
        for bad in ((-1.0, None), (np.nan, None), (None, np.inf),
                    (None, -2 * car.inherent_damping - 1.0)):
            kk, cc = k.copy(), c.copy()
            if bad[0] is not None:
                kk[where] = bad[0]
            if bad[1] is not None:
                cc[where] = bad[1]
            with pytest.raises(InputError):
                qc.design_metrics(car, ROAD, kk, cc)
            qc.design_metrics(car, ROAD, kk, cc, check=False)     # unchecked: no error


def test_fields_compute_only_what_is_asked():
    car = qc.example_car()
    k = np.linspace(2e4, 6e4, 50)
    c = np.linspace(100.0, 3000.0, 50)
    both = qc.design_metrics(car, ROAD, k, c, fields=("rms_body_acceleration", "E_P"))
    full = qc.design_metrics(car, ROAD, k, c)
    assert both.rms_suspension_travel is None and set(both.arrays()) == {
        "rms_body_acceleration", "E_P"}
    np.testing.assert_array_equal(both.rms_body_acceleration, full.rms_body_acceleration)
    np.testing.assert_allclose(both.E_P, full.E_P, rtol=1e-15)
    again = qc.design_metrics(car, ROAD, k[::-1], c, fields=("rms_body_acceleration", "E_P"),
                              out=both)
    assert again is both
    with pytest.raises(InputError, match="fields"):
        qc.design_metrics(car, ROAD, k, c, fields=("comfort",))


def test_design_metrics_program_work():
    # what bounds the scattered path: one division (1/f1 = f3 / (f1 f3)), three square
    # roots (√E[x_t²] = √(E[x_t²]/E[F_t²]) · √E[F_t²]), P_damper a constant fill
    car = qc.example_car()
    p = qc.vehicle_parameters(car)
    forms = MODEL._design_forms(ROAD, p, car.maximum_damping, (("harvested_power", 1.0),))
    keys = ("body_acceleration_thesis", "suspension_travel", "tyre_deflection",
            "dynamic_tyre_load", "stroke_velocity", "harvested_power", "damper_power")
    work = forms.work(keys, roots=keys[:4])
    assert work["divisions"] == 1 and work["square_roots"] == 3 and work["fills"] == 1
    assert "copies" not in work
