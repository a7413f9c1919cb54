"""City-road simulation of Figs. 5.23-5.26: road input and fixed-step integration."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from symsusp.nonlinear import piecewise as P
from symsusp.roads import iso8608 as road
from symsusp.core.errors import InputError
from symsusp.core.rig import Rig


@pytest.fixture(scope="module")
def rig():
    return P.PiecewiseRig(Rig())


def _trigonometric_interpolant(samples, spacing):
    """Exact band-limited interpolant of a periodic record (evaluates the Fourier sum)."""
    n = samples.size
    coefficients = np.fft.rfft(samples) / n
    omega = 2 * np.pi * np.fft.rfftfreq(n, spacing)
    weights = np.full(coefficients.size, 2.0)
    weights[0] = 1.0
    if n % 2 == 0:
        weights[-1] = 1.0

    def value(t):
        return float(np.real(np.sum(weights * coefficients * np.exp(1j * omega * t))))
    return value


def test_city_road_is_the_road_module_profile_and_deterministic():
    t, y, _ = P.city_road(duration=2.0, sample_interval=1e-3, seed=3)
    t_ref, y_ref, _ = road.harmonic_profile(P.CITY_SPEED, road.class_roughness("C"), 2.0,
                                            sample_rate=1000.0, seed=3)
    np.testing.assert_array_equal(t, t_ref)
    np.testing.assert_array_equal(y, y_ref)
    np.testing.assert_array_equal(P.city_road(2.0, seed=3)[2], P.city_road(2.0, seed=3)[2])


def test_road_acceleration_is_the_derivative_of_the_road_velocity():
    t, _, ydd = P.city_road(duration=1.0, sample_interval=1e-4, seed=2)
    _, _, velocity = road.harmonic_profile(P.CITY_SPEED, road.class_roughness("C"), 1.0,
                                           sample_rate=1e4, seed=2)
    h = t[1] - t[0]
    v = np.r_[velocity[-2:], velocity, velocity[:2]]          # periodic record
    fourth_order = (v[:-4] - 8 * v[1:-3] + 8 * v[3:-1] - v[4:]) / (12 * h)
    assert np.max(np.abs(fourth_order - ydd)) < 1e-6 * np.max(np.abs(ydd))


def test_linear_rig_matches_the_periodic_frequency_domain_solution(rig):
    t, _, ydd = P.city_road(duration=4.0, sample_interval=5e-4, seed=4)
    n = t.size
    omega = 2 * np.pi * np.fft.rfftfreq(n, t[1] - t[0])
    m_eq, c_eq, m = rig.equivalent_mass, rig.total_damping, rig.rig.sprung_mass
    H = -m / (-m_eq * omega**2 + 1j * c_eq * omega + rig.first_stiffness)
    spectrum = np.fft.rfft(ydd) * H
    z, zd = np.fft.irfft(spectrum, n), np.fft.irfft(spectrum * 1j * omega, n)
    out = P.road_response(rig, t, ydd, initial=(z[0], zd[0]))
    assert np.max(np.abs(out.linear.stroke - z)) < 5e-6 * np.max(np.abs(z))


def test_piecewise_rig_matches_adaptive_integration_with_exact_input(rig):
    # 0.5 ms samples: the spline error of the input is ~(ωh)⁴/384 ≈ 6e-7 at 39 Hz
    t, _, ydd = P.city_road(duration=2.0, sample_interval=5e-4, seed=5)
    out = P.road_response(rig, t, ydd)
    acceleration = _trigonometric_interpolant(ydd, t[1] - t[0])
    m_eq, c_eq, m = rig.equivalent_mass, rig.total_damping, rig.rig.sprung_mass
    k1, k2, gap = rig.first_stiffness, rig.second_stiffness, rig.gap

    def rhs(time, state):
        z, zd = state
        spring = k1 * z + k2 * (z - min(max(z, -gap), gap))
        return [zd, (-m * acceleration(time) - c_eq * zd - spring) / m_eq]
    sol = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], method="DOP853", rtol=1e-11,
                    atol=1e-14, t_eval=t, max_step=2e-3)
    stroke = out.piecewise.stroke
    assert np.max(np.abs(sol.y[0])) > 2 * gap          # the second spring is engaged
    assert np.max(np.abs(stroke - sol.y[0])) < 5e-6 * np.max(np.abs(sol.y[0]))


def test_road_bad_input():
    with pytest.raises(InputError, match="sample_interval"):
        P.city_road(sample_interval=0.0)
    with pytest.raises(InputError, match="road class"):
        P.city_road(road_class="Z")
