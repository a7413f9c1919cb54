"""ASTM E1926 IRI (symsusp.roads.iri) against independent solutions, and the expected IRI
of ISO 8608 roads against the generated closed form and sampled profiles."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.roads import iri, iso8608
from symsusp.roads import profile as pr


def _poles_and_residues():
    """Poles and residues of (Z_s − Z_u)/Y from the derived (generated) coefficients."""
    num, den = iri.transfer_coefficients()
    poles = np.roots(den[::-1])
    residues = np.polyval(num[::-1], poles) / np.polyval(np.polyder(den[::-1]), poles)
    return poles, residues


def _sine_steady_state(amplitude, wavelength, spacing, samples):
    """Steady rectified slope of the E1926 recursion on y = A sin(2πx/λ), in closed form.

    The 250 mm moving-average slope of a sine is a sine with complex amplitude
    S = −iA (e^{iθk} − 1)/(kΔx), θ = 2πΔx/λ. Held constant over each step (zero-order
    hold), the car's step-invariant transfer function is
    G(z) = Σ_p (r_p/p)(z − 1)/(z − e^{pΔt}) (poles p and residues r_p of the continuous
    transfer function); the state after step i is one step later than G's output:
    RS_i = |Re(z G(z) S z^i)| at z = e^{iθ}.
    """
    poles, residues = _poles_and_residues()
    k = max(1, round(iri.BASE_LENGTH / spacing))
    dt = spacing / iri.SPEED
    theta = 2 * np.pi * spacing / wavelength
    S = -1j * amplitude * (np.exp(1j * theta * k) - 1) / (k * spacing)
    z = np.exp(1j * theta)
    G = np.sum(residues / poles * (z - 1) / (z - np.exp(poles * dt)))
    i = np.arange(samples - k)
    return np.abs(np.real(z * G * S * z**i))


@pytest.mark.parametrize("wavelength", [1.0, 3.0, 10.0, 40.0])
@pytest.mark.parametrize("spacing", [0.025, 0.1, 0.25])
def test_sine_profile_matches_closed_form_steady_state(wavelength, spacing):
    x = np.arange(0.0, 400.0, spacing)
    amplitude = 0.01
    profile = pr.Profile(amplitude * np.sin(2 * np.pi * x / wavelength), spacing)
    position, rs = iri.rectified_slope(profile)
    reference = _sine_steady_state(amplitude, wavelength, spacing, x.size)
    after = position > 150.0     # lead-in: the slowest mode decays as e^{-2.59 t}
    error = np.max(np.abs(rs[after] - reference[after])) / np.max(reference)
    assert error < 1e-6
    assert abs(rs[after].mean() / reference[after].mean() - 1) < 1e-6


def test_recursion_matches_solve_ivp(rng):
    """A random profile, the ODE integrated step by step with the slope held (DOP853)."""
    from scipy.integrate import solve_ivp
    spacing = 0.25
    y = np.cumsum(rng.normal(0.0, 2e-3, 160))
    profile = pr.Profile(y, spacing)
    _, rs = iri.rectified_slope(profile)
    A, B = iri.state_space()
    slope, _ = iri.smoothed_slope(y, spacing)
    dt = spacing / iri.SPEED
    state = iri.initial_state(y, spacing)
    expected = []
    for s_i in slope:
        sol = solve_ivp(lambda t, x: A @ x + B * s_i, (0.0, dt), state, method="DOP853",
                        rtol=1e-12, atol=1e-16)
        state = sol.y[:, -1]
        expected.append(abs(state[0] - state[2]))
    np.testing.assert_allclose(rs, expected, rtol=1e-8, atol=1e-10 * max(expected))


def test_state_space_matches_derived_transfer_function(rng):
    """C (iωI − A)⁻¹ B of the hand-written state form equals the SymPy-derived H(iω)."""
    A, B = iri.state_space()
    num, den = iri.transfer_coefficients()
    for omega in rng.uniform(0.1, 200.0, 20):
        x = np.linalg.solve(1j * omega * np.eye(4) - A, B)
        np.testing.assert_allclose(x[0] - x[2], iso8608.frequency_response(num, den, omega),
                                   rtol=1e-12)


def test_segments_average_to_whole():
    profile = pr.generate("C", 1000.0, 0.05, seed=3)
    result = iri.iri(profile, segment_length=100.0)
    assert len(result.segments) == 10
    assert result.segments[0]["start_m"] == 0.0 and result.segments[-1]["end_m"] == \
        pytest.approx(profile.length)
    counts = [np.sum((result.position >= s["start_m"]) & (result.position < s["end_m"]))
              for s in result.segments]
    weighted = sum(c * s["iri"] for c, s in zip(counts, result.segments)) / sum(counts)
    assert weighted == pytest.approx(result.iri, rel=1e-12)


def test_point_closed_form_matches_quadrature(rng):
    """The generated point-contact IRI against the numerical spectral integral."""
    for roughness in np.exp(rng.uniform(np.log(1e-6), np.log(1e-2), 4)):
        closed = iri.expected_iri_point(roughness)
        numeric = iri.expected_iri(roughness, base=0.0)
        assert numeric == pytest.approx(closed, rel=1e-9)


def test_moving_average_lowers_expected_iri():
    point = iri.expected_iri_point(1e-4)
    filtered = iri.expected_iri(1e-4)
    assert 0.9 * point < filtered < point


def test_inverse_round_trip(rng):
    for value in rng.uniform(0.5, 15.0, 3):
        roughness = iri.roughness_from_iri(value)
        assert iri.expected_iri(roughness) == pytest.approx(value, rel=1e-10)
        roughness_point = iri.roughness_from_iri(value, base=0.0)
        assert iri.expected_iri_point(roughness_point) == pytest.approx(value, rel=1e-12)


def test_generated_class_profile_iri_within_sampling_error():
    """Long generated profiles (four seeds, 4 km each): their IRI scatter about the
    expected value (moving average, numerical spectral integral) within 3 standard
    errors of their mean."""
    roughness = iso8608.class_roughness("C")
    values = [iri.iri(pr.generate(roughness, 4000.0, 0.05, seed,
                                  spatial_band=(0.002, 10.0))).iri for seed in range(1, 5)]
    expected = iri.expected_iri(roughness)
    standard_error = np.std(values, ddof=1) / np.sqrt(len(values))
    assert abs(np.mean(values) - expected) < 3 * standard_error
    assert abs(np.mean(values) / expected - 1) < 0.02


@pytest.mark.parametrize("spacing, length", [(0.5, 100.0), (0.05, 5.0)])
def test_bad_profiles_refused(spacing, length):
    n = int(length / spacing) + 1
    profile = pr.Profile(np.zeros(n), spacing)
    with pytest.raises(InputError, match="profile"):
        iri.iri(profile)


def test_iri_result_is_a_frozen_result_with_the_cli_keys():
    import dataclasses
    import json

    import matplotlib
    matplotlib.use("Agg")
    result = iri.iri(pr.generate("B", 300.0, 0.05, seed=2), segment_length=100.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.iri = 0.0
    data = result.to_dict()
    assert list(data) == ["iri", "segments"] and data["iri"] == result.iri
    assert [list(s) for s in data["segments"]] == [["start_m", "end_m", "iri"]] * 3
    json.dumps(data, allow_nan=False)
    ax = result.plot()
    assert ax.get_ylabel() == "IRI, m/km" and len(ax.lines) == 3 + 3   # RS, 3 steps, mean, key


def _segments_by_mask(position, rs, start, end, length):
    """The segment rule written out with masks, point by point (the reference)."""
    out = []
    for a in np.arange(start, end, length):
        b = min(a + length, end)
        sel = (position >= a) & (position < b)
        if b == end:
            sel |= position == end
        if sel.any():
            out.append({"start_m": float(a), "end_m": float(b),
                        "iri": float(1000.0 * rs[sel].mean())})
    return out


@pytest.mark.parametrize("length", [0.05, 0.3, 7.0, 100.0, 250.0])
def test_segments_by_bisection_equal_the_mask_rule(length):
    rng = np.random.default_rng(5)
    position = np.sort(np.concatenate([rng.uniform(0, 200, 3000), np.arange(0, 200.01, 0.05)]))
    rs = rng.uniform(0, 0.01, position.size)
    got = iri.segments(position, rs, 0.0, 200.0, length)
    assert got == _segments_by_mask(position, rs, 0.0, 200.0, length)


def test_a_segment_length_giving_too_many_segments_is_refused():
    """--segment-m 1e-3 on a long profile hung (a mask per segment)."""
    position = np.linspace(0, 10_000, 200_001)
    with pytest.raises(InputError, match="segment_m = 0.001 gives 10000000 segments"):
        iri.segments(position, np.zeros_like(position), 0.0, 10_000.0, 1e-3)


@pytest.mark.parametrize("name", ["k1", "k2", "c", "mu"])
def test_golden_car_parameters_must_be_positive(name):
    """A negative parameter gave an IRI of 3e78 m/km."""
    profile = pr.from_samples(np.arange(4000) * 0.05, np.zeros(4000))
    with pytest.raises(InputError, match=f"{name} = -1 is outside the allowed range"):
        iri.iri(profile, **{name: -1.0})
