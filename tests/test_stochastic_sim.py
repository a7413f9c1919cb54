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
    assert mc.E_P == pytest.approx(float(m["E_P"]), rel=0.03)
    assert np.sqrt(mc.E_a2) == pytest.approx(float(m["rms_a"]), rel=0.03)
    assert np.sqrt(mc.E_z2) == pytest.approx(float(m["rms_relative_displacement"]), rel=0.05)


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
        powers.append(np.mean(out["power"][20000:]))
    assert np.mean(powers) == pytest.approx(float(m["E_P"]), rel=0.04)
