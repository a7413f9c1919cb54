"""The model engine (symsusp.models) against independent numerics.

* the 1-DOF rig written as a model reproduces the hand-derived thesis closed forms;
* the quarter car's variances against a Lyapunov solve of a state-space model assembled
  here by hand from Newton's law (≥ 100 random vehicles, relative 1e-9), its frequency
  responses against a direct complex solve, its band indices against adaptive quadrature,
  its power optimum against numerical maximisation;
* the state-space kernels against the transfer functions.
"""

from __future__ import annotations

import math
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate, optimize

from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG as RIG
from symsusp.harmonic.analysis import band_indices
from symsusp.models import MODELS, get_model
from symsusp.reference.quarter_car import (frequency_responses, lyapunov_variances,
                                           random_vehicles)
from symsusp.roads.iso8608 import REFERENCE_SPATIAL_FREQUENCY as N0
from symsusp.stochastic import analysis as st

ROOT = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(20261216)
QC = MODELS["quarter-car"]


def random_vehicle(rng, tyre_damping=True):
    return random_vehicles(rng, 1, tyre_damping)[0]


@pytest.mark.parametrize("seed", range(4))
def test_quarter_car_variances_match_lyapunov(seed):
    rng = np.random.default_rng(seed)
    road = st.Road.from_class("ABCDEFGH"[seed], rng.uniform(5, 40), footprint=0.0)
    worst = 0.0
    for _ in range(30):
        p = random_vehicle(rng, tyre_damping=bool(seed % 2))
        ref = lyapunov_variances(p, road)
        for name, value in ref.finite():
            mine = QC.variance(name, road, **p)
            worst = max(worst, abs(mine / value - 1))
    assert worst < 1e-9, worst


def test_body_acceleration_with_tyre_damping_is_refused_at_point_contact():
    p = random_vehicle(RNG)
    road = st.Road.from_class("C", 15.0, footprint=0.0)
    with pytest.raises(InputError, match="infinite variance"):
        QC.variance("body_acceleration", road, **p)
    assert np.isfinite(QC.variance("body_acceleration", road, weighting="iso2631", **p))


def test_quarter_car_frequency_response_matches_direct_solve():
    for _ in range(20):
        p = random_vehicle(RNG)
        for w in RNG.uniform(0.5, 300, 5):
            ref = frequency_responses(p, w)
            for name, value in ((f.name, getattr(ref, f.name)) for f in fields(ref)):
                h = QC.frequency_response(name, w, **p)
                assert abs(h - value) <= 1e-11 * abs(value), (name, h, value)


def test_coefficient_rows_are_the_transfer_functions_rows():
    p = random_vehicle(RNG)
    p["spring_constant"] = RNG.uniform(1e4, 5e4, 7)
    for name in QC.responses:
        num, den = QC.transfer(name, **p)
        rows = [np.broadcast_to(r, (7,)) for r in QC.coefficient_rows(name, **p)]
        assert np.array_equal(np.stack(rows, axis=-1), num)
        rows = [np.broadcast_to(r, (7,)) for r in QC.coefficient_rows(None, **p)]
        assert np.array_equal(np.stack(rows, axis=-1), den)
    with pytest.raises(InputError, match="response"):
        QC.coefficient_rows("no_such_response", **p)


def test_state_space_reproduces_transfer_functions():
    for model in MODELS.values():
        names = list(model.responses)
        for _ in range(10):
            if model is QC:
                p = random_vehicle(RNG)
            elif model.name == "golden_car":
                p = dict(k1=RNG.uniform(300, 1000), k2=RNG.uniform(30, 100),
                         c=RNG.uniform(2, 12), mu=RNG.uniform(0.05, 0.3))
            else:
                p = model.parameters(RIG, electrical_damping=RNG.uniform(50, 3000))
            ss = model.state_space(**p)
            w = RNG.uniform(1, 200)
            x = np.linalg.solve(1j * w * np.eye(ss.A.shape[0]) - ss.A,
                                ss.B[:, :3] @ np.array([1, 1j * w, -(w**2)]))
            for name in names:
                h = ss.C[name] @ x + ss.D[name][:3] @ np.array([1, 1j * w, -(w**2)])
                ref = model.frequency_response(name, w, **p)
                assert abs(h - ref) <= 1e-10 * max(abs(ref), 1e-300), (model.name, name)


def test_band_mean_square_matches_quadrature():
    worst = 0.0
    for _ in range(40):
        p = random_vehicle(RNG)
        lo, hi = sorted(RNG.uniform(1, 150, 2))
        for name in ("body_acceleration", "suspension_travel", "dynamic_tyre_load"):
            mine = QC.band_mean_square(name, lo, hi, **p)
            f = lambda w: abs(QC.frequency_response(name, w, **p)) ** 2  # noqa: E731
            ref = integrate.quad(f, lo, hi, epsabs=0, epsrel=1e-13, limit=400)[0] / (hi - lo)
            worst = max(worst, abs(mine / ref - 1))
    assert worst < 1e-9, worst


def test_band_mean_square_near_repeated_poles():
    """A critically damped rig: the poles coincide and the quadrature path takes over."""
    rig = get_model("rig")
    m_eq = RIG.sprung_mass + RIG.inertance
    c_crit = 2 * math.sqrt(RIG.spring_constant * m_eq) - RIG.inherent_damping
    for rel in (0.0, 1e-9, 1e-6, 1e-3):
        p = rig.parameters(RIG, electrical_damping=c_crit * (1 + rel))
        mine = rig.band_mean_square("body_acceleration", 4.0, 60.0, **p)
        f = lambda w: abs(rig.frequency_response("body_acceleration", w, **p)) ** 2  # noqa: E731
        ref = integrate.quad(f, 4.0, 60.0, epsabs=0, epsrel=1e-13)[0] / 56.0
        assert abs(mine / ref - 1) < 1e-9, (rel, mine, ref)


def test_rig_model_reproduces_thesis_closed_forms():
    """The generic engine on the 1-DOF model gives the hand-derived Ch. 3/4 numbers."""
    rig = get_model("rig")
    road = st.Road.from_class("C", 50 / 3.6)
    for _ in range(25):
        k = RNG.uniform(RIG.spring_constant_low, RIG.spring_constant_high)
        c = RNG.uniform(50, RIG.maximum_damping)
        p = rig.parameters(RIG, spring_constant=k, electrical_damping=c)
        ind = band_indices(RIG, spring_constant=k, electrical_damping=c)
        w1, w2 = 2 * math.pi * 2.0, 2 * math.pi * 9.0
        rms_a = math.sqrt(rig.band_mean_square("body_acceleration", w1, w2, **p))
        assert abs(rms_a / float(ind.rms_a) - 1) < 1e-11
        legacy = st.metrics(RIG, road, k, c)
        get = legacy.arrays().__getitem__
        assert abs(rig.variance("stroke_velocity", road, **p) / get("E_zdot2") - 1) < 1e-12
        e_a2 = rig.variance("body_acceleration", road, weighting="thesis", **p)
        assert abs(e_a2 / get("E_a2") - 1) < 1e-12
        assert abs(rig.harvested_power(road, RIG, **p) / get("E_P") - 1) < 1e-12
        c_opt = rig.power_optimal_damping(road, RIG.maximum_damping, **p)
        assert abs(c_opt / st.power_optimal_damping(RIG, road, k) - 1) < 1e-10


def _numerical_optimum(model, road, c_max, p):
    def negative(c):
        q = dict(p, electrical_damping=c)
        return -c * (1 - c / c_max) * model.variance(model.stroke_velocity, road, **q)
    res = optimize.minimize_scalar(negative, bounds=(1e-9 * c_max, c_max), method="bounded",
                                   options={"xatol": 1e-10 * c_max})
    return res.x, -res.fun


def test_quarter_car_power_optimum_matches_numerical_maximisation():
    road = st.Road.from_class("B", 25.0, footprint=0.0)
    for _ in range(40):
        p = random_vehicle(RNG)
        c_max = RNG.uniform(1e3, 2e4)
        c_opt = QC.power_optimal_damping(road, c_max, **p)
        c_num, best = _numerical_optimum(QC, road, c_max, p)
        q = dict(p, electrical_damping=c_opt)
        value = c_opt * (1 - c_opt / c_max) * QC.variance("stroke_velocity", road, **q)
        assert value >= best * (1 - 1e-12)
        assert abs(c_opt - c_num) <= 1e-5 * c_max, (c_opt, c_num)


def test_power_optimum_broadcasts():
    road = st.Road.from_class("C", 15.0, footprint=0.0)
    ks = np.linspace(1.5e4, 6e4, 7)[:, None]
    ms = np.linspace(200, 500, 3)
    p = random_vehicle(RNG)
    p.update(spring_constant=ks, sprung_mass=ms)
    c = QC.power_optimal_damping(road, 5000.0, **p)
    assert c.shape == (7, 3)
    q = {key: (v[3, 0] if np.ndim(v) == 2 else v) for key, v in p.items()}
    q["sprung_mass"] = ms[1]
    assert c[3, 1] == pytest.approx(float(QC.power_optimal_damping(road, 5000.0, **q)),
                                    rel=1e-13)


@pytest.mark.parametrize("tyre_damping", [0.0, 150.0])      # closed form, general path
def test_power_optimum_into_a_preallocated_array(tyre_damping):
    road = st.Road.from_class("C", 15.0, footprint=0.0)
    p = random_vehicle(RNG)
    p.update(tyre_damping=tyre_damping, spring_constant=np.linspace(1.5e4, 6e4, 5),
             inherent_damping=np.linspace(30.0, 400.0, 5))
    want = QC.power_optimal_damping(road, 5000.0, **p)
    out = np.full(5, np.nan)
    assert QC.power_optimal_damping(road, 5000.0, out=out, **p) is out
    assert np.array_equal(out, want)
    scalar_cf = dict(p, inherent_damping=120.0)              # c_opt(c_f) broadcast into out
    got = QC.power_optimal_damping(road, 5000.0, out=out, **scalar_cf)
    assert got is out and np.array_equal(out, np.broadcast_to(
        QC.power_optimal_damping(road, 5000.0, **scalar_cf), (5,)))
    for bad in (np.empty(4), np.empty(5, dtype=np.float32), [0.0] * 5):
        with pytest.raises(InputError, match="out"):
            QC.power_optimal_damping(road, 5000.0, out=bad, **p)


def test_damper_power_is_independent_of_the_suspension_without_tyre_damping():
    """Derived: with c_t = 0 the damper dissipates π² G_d n0² V k_t (one-sided ISO 8608
    convention), whatever c, k, m_s, m_u and m' (and the numerical variance agrees)."""
    road = st.Road.from_class("D", 20.0, footprint=0.0)
    for _ in range(20):
        p = random_vehicle(RNG, tyre_damping=False)
        closed = QC.damper_power(road, **p)
        expected = math.pi**2 * road.roughness * N0**2 * road.speed * p["tyre_stiffness"]
        numeric = (p["inherent_damping"] + p["electrical_damping"]) * QC.variance(
            "stroke_velocity", road, **p)
        assert closed == pytest.approx(expected, rel=1e-12)
        assert numeric == pytest.approx(expected, rel=1e-10)
    # with tyre damping the closed form involves every parameter; the invariance above is
    # the c_t = 0 case
    assert set(QC.damper_power_depends_on) == set(QC.parameter_names)


def test_bad_inputs_are_input_errors():
    with pytest.raises(InputError, match="model"):
        get_model("bus")
    with pytest.raises(InputError, match="unsprung_mass is missing"):
        QC.parameters(None, sprung_mass=300.0)
    with pytest.raises(InputError, match="electrical_damping is missing"):
        QC.parameters(RIG)
    with pytest.raises(InputError, match="not a parameter"):
        QC.parameters(None, **random_vehicle(RNG), wheel_count=4)
    road = st.Road.from_class("C", 15.0, footprint=0.0)
    with pytest.raises(InputError, match="zero frequency"):
        get_model("rig").variance("body_displacement", st.Road.from_class("C", 15.0),
                                  **get_model("rig").parameters(RIG, electrical_damping=500.0))
    with pytest.raises(InputError, match="Hurwitz"):
        QC.variance("suspension_travel", road, **dict(random_vehicle(RNG), spring_constant=-1e4))


def test_golden_car_model_agrees_with_the_iri_derivation():
    """Two derivations of the ASTM Golden Car: the engine's (derivations/models/golden_car)
    and the IRI module's own Laplace transform (derivations/golden_car): the expected
    point-contact IRI 1000 √(2/π) σ_v / V (m/km) agrees."""
    from symsusp.roads import iri
    car = get_model("golden-car")
    assert car.damping_name is None
    for road_class in "ABCDE":
        for speed in (iri.SPEED, 10.0, 30.0):
            road = st.Road.from_class(road_class, speed, footprint=0.0)
            sigma = math.sqrt(car.variance("relative_velocity", road, **iri.GOLDEN_CAR))
            engine = 1000 * math.sqrt(2 / math.pi) * sigma / speed
            assert engine == pytest.approx(iri.expected_iri_point(road.roughness, speed),
                                           rel=1e-12)


def test_models_are_discovered_from_what_was_generated():
    """Every generated ``model_<name>`` module is a model under its CLI name, and the
    models package lists none by hand."""
    import symsusp.models as models
    generated = sorted(p.stem for p in (ROOT / "generated").glob("model_*.py"))
    assert sorted(f"model_{name.replace('-', '_')}" for name in MODELS) == generated
    assert all(MODELS[models.cli_name(g)].name == g.removeprefix("model_") for g in generated)
    source = Path(models.__file__).read_text(encoding="utf-8")
    assert "generated import model_" not in source


def test_variance_over_arrays_of_roads_with_the_footprint_low_pass():
    """One cut-off per road along the leading axes: equal to one road at a time, and to
    the rig's generated kernels for arrays of roads."""
    model = get_model("rig")
    p = model.parameters(RIG, spring_constant=25220.0, electrical_damping=300.0)
    speed = np.array([3.0, 11.0, 27.0])
    many = model.variance("body_acceleration", st.Road(1e-5, speed, 0.1), "thesis", **p)
    one = [model.variance("body_acceleration", st.Road(1e-5, v, 0.1), "thesis", **p)
           for v in speed]
    np.testing.assert_allclose(many, one, rtol=1e-13, atol=0)
    kernels = st.metrics(RIG, st.Road(1e-5, speed, 0.1), 25220.0, 300.0).E_a2
    np.testing.assert_allclose(many, kernels, rtol=1e-12, atol=0)
    with pytest.raises(InputError, match="one kind of contact"):
        model.variance("stroke", st.Road(1e-5, speed, np.array([0.0, 0.1, 0.1])), **p)
