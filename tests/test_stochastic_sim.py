"""Time-domain validation: the rig simulated on generated roads reproduces the closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.stochastic import analysis as st
from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic.simulate import monte_carlo, simulate


@pytest.mark.parametrize("key, k, c", [("highway-1", 73320.0, 1500.0), ("city", 25220.0, 300.0),
                                       ("off-road", 10795.0, 80.0)])
def test_monte_carlo_reproduces_closed_forms(key, k, c):
    """4 seeds × 150 s of white-noise road at 4 kHz: E_P and RMS_a within 3 %."""
    road = st.situation(key).road()
    m = st.metrics(DEFAULT_RIG, road, k, c)
    mc = monte_carlo(DEFAULT_RIG, road, k, c, duration=150.0, seeds=4, sample_rate=4000.0)
    assert mc.E_P == pytest.approx(float(m.E_P), rel=0.03)
    assert np.sqrt(mc.E_a2) == pytest.approx(float(m.rms_a), rel=0.03)
    assert np.sqrt(mc.E_z2) == pytest.approx(float(m.rms_relative_displacement), rel=0.05)


def test_simulation_on_harmonic_road_matches():
    """The spectral-method road (smooth velocity, fine sampling) gives the same E_P."""
    from symsusp.roads.iso8608 import harmonic_profile
    road = st.situation("city").road()
    k, c = 25220.0, 600.0
    m = st.metrics(DEFAULT_RIG, road, k, c)
    powers = []
    for seed in (1, 2, 3):
        t, y, v = harmonic_profile(road.speed, road.roughness, 200.0, 4000.0, seed=seed,
                                   spatial_band=(1e-3, 1e3))
        out = simulate(DEFAULT_RIG, k, c, road.speed, road.footprint, v, t[1] - t[0])
        powers.append(np.mean(out.power[20000:]))
    assert np.mean(powers) == pytest.approx(float(m.E_P), rel=0.04)


def test_simulation_is_a_result():
    """simulate returns a frozen Simulation: named series, time axis, to_dict, plot."""
    import dataclasses
    dt = 1e-4
    v = 0.05 * np.sin(2 * np.pi * 2.0 * np.arange(5000) * dt)     # smooth road, 2 Hz
    out = simulate(DEFAULT_RIG, 25220.0, 500.0, 15.0, 0.1, v, dt)
    with pytest.raises(dataclasses.FrozenInstanceError):
        out.power = None
    assert out.time.shape == (5000,) and out.time[-1] == pytest.approx(0.4999, rel=1e-12)
    data = out.to_dict()
    assert list(data) == ["time_step", "weighted_acceleration", "stroke_velocity", "stroke",
                          "acceleration", "power"]
    c_h = float(DEFAULT_RIG.harvesting_coefficient(500.0))
    np.testing.assert_allclose(out.power, c_h * out.stroke_velocity**2, rtol=1e-15)
    # the stroke is the integral of the stroke velocity (trapezoid error O((ω dt)²))
    dz = np.diff(out.stroke)
    trap = 0.5 * (out.stroke_velocity[1:] + out.stroke_velocity[:-1]) * dt
    assert np.max(np.abs(dz - trap)) < 1e-3 * np.max(np.abs(dz))
    assert out.plot(quantity="power") is not None
    with pytest.raises(ValueError, match="quantity"):
        out.plot(quantity="speed")


@pytest.mark.parametrize("dt, velocity, name", [(-1e-3, np.zeros(10), "dt"),
                                                (0.0, np.zeros(10), "dt"),
                                                (1e-3, np.array([0.0, np.nan]), "velocity")])
def test_simulate_refuses_a_step_that_is_not_positive_and_nan_input(dt, velocity, name):
    from symsusp.core.errors import InputError
    with pytest.raises(InputError, match=f"^{name} = "):
        simulate(DEFAULT_RIG, 25220.0, 300.0, 10.0, 0.1, velocity, dt)
