"""Time responses, frequency sweeps and the energy bookkeeping vs time integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from symsusp.harmonic import analysis as H
from symsusp.reference import harmonic as ref
from symsusp.core.rig import DEFAULT_RIG


def _random_rig(rng):
    return DEFAULT_RIG.replace(sprung_mass=rng.uniform(10, 40),
                               spring_constant=rng.uniform(1e4, 7e4),
                               inherent_damping=rng.uniform(50, 400))


def test_cycle_energies_match_time_integration(rng):
    worst = {"electrical": 0.0, "viscous": 0.0, "input_work": 0.0, "oscillation": 0.0}
    for _ in range(12):
        rig = _random_rig(rng)
        R = float(np.exp(rng.uniform(np.log(10), np.log(490))))
        f = rng.uniform(2, 9)
        Y = rng.uniform(0.002, 0.02)
        e = H.energy_balance(rig, f, R, Y)
        c = float(rig.electrical_damping(R))
        m, mi, k, _ = ref.plant(rig, rig.spring_constant, c)
        r = ref.cycle_energies_ivp(m, mi, k, c, rig.inherent_damping, 2 * math.pi * f, Y)
        assert r.closure < 1e-9 * Y        # started on the steady orbit: it closes
        got = {"electrical": e.electrical, "viscous": e.viscous,
               "input_work": e.electrical + e.viscous, "oscillation": e.oscillation}
        for key in worst:
            worst[key] = max(worst[key], abs(float(got[key]) / getattr(r, key) - 1))
    assert worst["electrical"] < 1e-9 and worst["viscous"] < 1e-9, worst
    assert worst["input_work"] < 1e-9, worst          # energy balance E_c + E_f = W_in
    assert worst["oscillation"] < 1e-7, worst         # peaks sampled at 20001 points


def test_efficiencies_compose():
    e = H.energy_balance(DEFAULT_RIG, np.linspace(5, 9, 9), 30.0, 0.01, converter_efficiency=0.8)
    assert e.generator_efficiency == pytest.approx(30.0 / (30.0 + 10.2), rel=1e-14)
    assert e.electrical_efficiency == pytest.approx(0.8 * e.generator_efficiency, rel=1e-14)
    np.testing.assert_allclose(e.efficiency, e.mechanical_efficiency * e.electrical_efficiency,
                               rtol=1e-14)
    np.testing.assert_allclose(e.total, e.electrical + e.viscous + e.oscillation, rtol=1e-14)
    assert np.all((e.mechanical_efficiency > 0) & (e.mechanical_efficiency < 1))


def test_time_response_steady_state_and_transient():
    rig = DEFAULT_RIG
    for f in (5.0, 8.0):
        r = H.time_response(rig, f, 0.01, 490.0, periods=40)
        # the steady state solves the EOM: integrate from its initial point
        c = float(rig.electrical_damping(490.0))
        rhs = H.stroke_ode(rig, c, f, 0.01)
        w = 2 * math.pi * f
        fr = H.frequency_response(rig, w, c)
        zd0 = float((fr.stroke_velocity * 0.01).imag)
        sol = solve_ivp(rhs, (0, r.time[-1]), [r.stroke_steady[0], zd0], t_eval=r.time,
                        method="DOP853", rtol=1e-12, atol=1e-15)
        amp = np.max(np.abs(r.stroke_steady))
        assert np.max(np.abs(sol.y[0] - r.stroke_steady)) < 1e-8 * amp
        # the transient from rest decays onto the steady state
        tail = r.time > 0.8 * r.time[-1]
        assert np.max(np.abs(r.stroke_transient[tail] - r.stroke_steady[tail])) < 1e-4 * amp
        acc_amp = np.max(np.abs(r.acceleration_steady))
        assert np.max(np.abs(r.acceleration_transient[tail] - r.acceleration_steady[tail])) \
            < 1e-4 * acc_amp
        assert r.stroke_transient[0] == 0.0


def test_frequency_sweep_shapes_and_values():
    rig = DEFAULT_RIG
    s = H.frequency_sweep(rig, (490.0, 10.0), np.array([2.0, 5.0, 9.0]), 0.01)
    assert s.relative_displacement.shape == (2, 3)
    c = float(rig.electrical_damping(10.0))
    m, mi, k, c_eq = ref.plant(rig, rig.spring_constant, c)
    want = np.abs(ref.frequency_response(m, mi, k, c_eq, 2 * np.pi * 5.0).stroke[0]) * 0.01
    assert s.relative_displacement[1, 1] == pytest.approx(want, rel=1e-12)


@pytest.mark.parametrize("call, word", [
    (lambda: H.energy_balance(DEFAULT_RIG, 5.0, -1.0), "load_resistance"),
    (lambda: H.energy_balance(DEFAULT_RIG, 5.0, 30.0, converter_efficiency=1.5),
     "converter_efficiency"),
    (lambda: H.energy_balance(DEFAULT_RIG, 5.0, 30.0, converter_efficiency=0.0),
     "converter_efficiency"),
    (lambda: H.time_response(DEFAULT_RIG, -5.0), "frequency"),
    (lambda: H.frequency_sweep(DEFAULT_RIG, amplitude=float("nan")), "amplitude"),
])
def test_bad_response_input(call, word):
    from symsusp.core.errors import InputError
    with pytest.raises(InputError, match=word):
        call()
