"""Harmonic kernels and exact band indices vs independent numerics.

References: a state-space model built from Newton's law (numpy.linalg.solve),
scipy.integrate.quad for the band means, bounded scalar optimisation for max λ.
"""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.harmonic import analysis as H
from symsusp.generated import harmonic as gen
from symsusp.reference import harmonic as ref
from symsusp.core.rig import DEFAULT_RIG


def _random_plant(rng, near_critical=False):
    """Random (m, m', k, c_f, c, c_h, ω_low, ω_high); optionally within 1e-6 of critical."""
    m = rng.uniform(5, 60)
    mi = rng.uniform(1, 40)
    k = float(np.exp(rng.uniform(np.log(5e3), np.log(1e5))))
    cf = rng.uniform(10, 300)
    if near_critical:
        # |c_eq/c_crit − 1| from 1e-14 to 1e-6 (δ/|s̄| ~ its square root)
        eps = rng.choice([-1, 1]) * 10 ** rng.uniform(-14, -6)
        c_eq = np.sqrt(4 * k * (m + mi)) * (1 + eps)
        c = c_eq - cf
    else:
        c = float(np.exp(rng.uniform(np.log(10), np.log(4000))))
    ch = rng.uniform(0.2, 1.0) * c
    w_lo = rng.uniform(2, 30)
    w_hi = w_lo + rng.uniform(5, 90)
    return m, mi, k, cf, c, ch, w_lo, w_hi


def _exact_means(m, mi, k, cf, c, ch, w_lo, w_hi):
    roots = gen.characteristic_roots(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                     electrical_damping=c, inertance=mi)
    dd_F, dd_H = H.divided_differences(w_lo, w_hi, roots.root_mean,
                                       roots.root_half_difference_squared, roots.root_product)
    means = gen.band_means(omega_low=w_lo, omega_high=w_hi, sprung_mass=m, spring_constant=k,
                           total_damping=cf + c, inertance=mi, harvesting_coefficient=ch, dd_F=dd_F,
                           dd_H=dd_H)
    lam, _ = H.max_stroke_transmissibility(w_lo, w_hi, m, k, cf, c, mi)
    return means, float(lam)


def test_frequency_response_matches_state_space(rng):
    worst = 0.0
    for _ in range(60):
        m, mi, k, cf, c, ch, w_lo, w_hi = _random_plant(rng)
        w = rng.uniform(0.5, 150, 7)
        got = gen.frequency_response(omega=w, sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                     electrical_damping=c, inertance=mi)
        want = ref.frequency_response(m, mi, k, cf + c, w)
        tr = gen.transmissibilities(omega=w, sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                    electrical_damping=c, inertance=mi, harvesting_coefficient=ch)
        for name in ("displacement", "stroke", "acceleration", "stroke_velocity"):
            g, r = getattr(got, name), getattr(want, name)
            worst = max(worst, np.max(np.abs(g - r) / np.abs(r)))
        for name in ("acceleration", "stroke_velocity", "stroke"):
            g, r = getattr(tr, name), np.abs(getattr(want, name))
            worst = max(worst, np.max(np.abs(g / r - 1)))
        p_ref = 0.5 * ch * np.abs(want.stroke_velocity)**2
        worst = max(worst, np.max(np.abs(tr.power / p_ref - 1)))
    assert worst < 1e-10, worst


@pytest.mark.parametrize("near_critical", [False, True])
def test_band_means_match_quadrature(rng, near_critical):
    """≥ 50 random points per case, relative 1e-9; the second case within 1e-6 of ζ = 1."""
    worst = 0.0
    n = 0
    while n < 50:
        m, mi, k, cf, c, ch, w_lo, w_hi = _random_plant(rng, near_critical)
        if c <= 0:
            continue
        n += 1
        means, lam = _exact_means(m, mi, k, cf, c, ch, w_lo, w_hi)
        q = ref.band_indices_quad(m, mi, k, cf + c, ch, w_lo, w_hi)
        for got, want in ((means.mean_acceleration_squared, q.mean_a2),
                          (means.mean_power, q.avg_p),
                          (means.mean_stroke_squared, q.mean_lambda2)):
            worst = max(worst, abs(float(got) / want - 1))
        assert abs(lam / q.max_lambda - 1) < 1e-9, (lam, q.max_lambda)
    assert worst < 1e-9, worst


def test_coalesced_form_agrees_with_two_root_forms_where_both_are_accurate(rng):
    """Around |δ| = 1e-3|s̄| (the switch) the Taylor and two-root forms agree to 1e-11."""
    w_lo, w_hi = 10.0, 60.0
    s_bar = -rng.uniform(200, 3000, 40)
    delta = np.abs(s_bar) * rng.uniform(2e-4, 1e-3, 40)
    # real pair s̄ ± δ
    real = gen.band_divided_differences(omega_low=w_lo, omega_high=w_hi, root_one=s_bar + delta,
                                        root_two=s_bar - delta)
    tay = gen.band_divided_differences_coalesced(omega_low=w_lo, omega_high=w_hi, root_mean=s_bar,
                                                 root_half_difference=delta)
    for x, y in ((real.dd_F, tay.dd_F), (real.dd_H, tay.dd_H)):
        assert np.max(np.abs(x - y) / np.abs(y)) < 1e-11
    # conjugate pair s̄ ± iδ: r = √(−(s̄ − iδ))
    r = np.sqrt(-s_bar + 1j * delta)
    conj = gen.band_divided_differences_conjugate(omega_low=w_lo, omega_high=w_hi, root_p=r.real,
                                                  root_q=r.imag)
    tay = gen.band_divided_differences_coalesced(omega_low=w_lo, omega_high=w_hi, root_mean=s_bar,
                                                 root_half_difference=1j * delta)
    for x, y in ((conj.dd_F, tay.dd_F), (conj.dd_H, tay.dd_H)):
        assert np.max(np.abs(x - y) / np.abs(y)) < 1e-12
        assert np.max(np.abs(y.imag) / np.abs(y)) < 1e-14   # real in exact arithmetic


def test_band_means_over_a_wide_domain(rng):
    """Light to extreme damping, bands far below / across / above resonance: 1e-9."""
    import warnings
    worst = 0.0
    for _ in range(60):
        m, mi = rng.uniform(1, 500), rng.uniform(0.01, 100)
        k = 10 ** rng.uniform(2, 7)
        cf, c = 10 ** rng.uniform(-1, 3), 10 ** rng.uniform(0, 4.5)
        w_lo = 10 ** rng.uniform(-1.5, 2.5)
        w_hi = w_lo * 10 ** rng.uniform(0.01, 2.5)
        got = H.band_means(w_lo, w_hi, m, k, cf, c, mi, 0.5 * c)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # quad's own round-off notes on tiny integrands
            q = ref.band_indices_quad(m, mi, k, cf + c, 0.5 * c, w_lo, w_hi)
        for g, want in zip(got, (q.mean_a2, q.avg_p, q.mean_lambda2)):
            worst = max(worst, abs(float(g) / want - 1))
    assert worst < 1e-9, worst


def test_exactly_critical_damping_is_finite():
    rig = DEFAULT_RIG
    k = rig.spring_constant
    c = 2 * np.sqrt(k * rig.equivalent_mass) - rig.inherent_damping
    ind = H.band_indices(rig, k, c)
    q = ref.band_indices_quad(*ref.plant(rig, k, c), float(rig.harvesting_coefficient(c)),
                              4 * np.pi, 18 * np.pi)
    assert abs(ind.rms_a**2 / q.mean_a2 - 1) < 1e-9
    assert abs(ind.avg_p / q.avg_p - 1) < 1e-9


def test_bounce_stationary_point_is_the_maximum(rng):
    """ω*² = 2k²/(2k m_eq − c_eq²) maximises λ where positive (eq. 37)."""
    from scipy.optimize import minimize_scalar
    for _ in range(30):
        m, mi, k, cf, c, ch, _, _ = _random_plant(rng)
        w2 = float(gen.bounce_peak_frequency(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                             electrical_damping=c, inertance=mi).omega_squared)
        if w2 <= 0:
            continue
        res = minimize_scalar(lambda w: -abs(ref.frequency_response(m, mi, k, cf + c, w)
                                             .stroke[0]),
                              bounds=(1e-3, 50 * np.sqrt(w2)), method="bounded",
                              options={"xatol": 1e-12})
        lam_peak = np.sqrt(float(gen.bounce_peak_frequency(sprung_mass=m, spring_constant=k,
                                                           inherent_damping=cf,
                                                           electrical_damping=c,
                                                           inertance=mi).peak_stroke_squared))
        assert abs(lam_peak / -res.fun - 1) < 1e-9


def test_grid_in_one_call_and_broadcast():
    rig = DEFAULT_RIG
    k = np.linspace(rig.spring_constant_low, rig.spring_constant_high, 200)[:, None]
    c = np.linspace(70, 1700, 200)[None, :]
    ind = H.band_indices(rig, k, c)
    for arr in (ind.rms_a, ind.avg_p, ind.rms_lambda, ind.max_lambda):
        assert arr.shape == (200, 200) and np.all(np.isfinite(arr)) and np.all(arr > 0)
    # one grid point equals a scalar call
    one = H.band_indices(rig, float(k[17, 0]), float(c[0, 123]))
    assert float(one.rms_a) == pytest.approx(ind.rms_a[17, 123], rel=1e-14)


def test_summary_scales_with_amplitude():
    rig = DEFAULT_RIG
    c = float(rig.electrical_damping(40.0))
    s1 = H.harmonic_summary(rig, c, amplitude=0.01)
    s2 = H.harmonic_summary(rig, c, amplitude=0.02)
    assert s2.rms_acceleration == pytest.approx(2 * s1.rms_acceleration, rel=1e-14)
    assert s2.avg_power == pytest.approx(4 * s1.avg_power, rel=1e-14)
    assert s1.rms_acceleration == pytest.approx(s1.rms_a * 0.01, rel=1e-14)
    assert s1.R_load == pytest.approx(40.0, rel=1e-12)
    assert list(s1.to_dict()) == ["k", "c", "R_load", "f_low", "f_high", "amplitude", "rms_a",
                                  "avg_p", "rms_acceleration", "avg_power",
                                  "rms_relative_displacement", "max_lambda"]


def test_normalise_spans_zero_to_one(rng):
    v = rng.uniform(3, 7, (5, 6))
    n = H.normalise(v)
    assert n.min() == 0.0 and n.max() == 1.0
    np.testing.assert_allclose(n, (v - v.min()) / (v.max() - v.min()), rtol=1e-15)


def test_printed_eq_24_differs_and_derived_agrees():
    """Erratum evidence: the printed numerator (m/m_eq)ω²√(k²+c_eq²ω²) is not |Ẍ/Y|."""
    rig = DEFAULT_RIG
    c = float(rig.electrical_damping(40.0))
    m, mi, k, c_eq = ref.plant(rig, rig.spring_constant, c)
    w = np.linspace(4 * np.pi, 18 * np.pi, 50)
    true = np.abs(ref.frequency_response(m, mi, k, c_eq, w).acceleration)
    m_eq = m + mi
    den = np.sqrt((k - m_eq * w**2)**2 + c_eq**2 * w**2)
    printed = (m / m_eq) * w**2 * np.sqrt(k**2 + c_eq**2 * w**2) / den
    derived = H.transmissibilities(rig, w, c).acceleration
    assert np.max(np.abs(derived / true - 1)) < 1e-12
    assert np.max(np.abs(printed / true - 1)) > 0.1


@pytest.mark.parametrize("kwargs, word", [
    ({"f_low": 9.0, "f_high": 2.0}, "f_high"),
    ({"f_low": 5.0, "f_high": 5.0}, "f_high"),
    ({"f_low": 0.0, "f_high": 9.0}, "f_low"),
    ({"f_low": -1.0, "f_high": 9.0}, "f_low"),
    ({"f_low": float("nan"), "f_high": 9.0}, "f_low"),
    ({"f_low": 2.0, "f_high": float("inf")}, "f_high"),
])
def test_bad_band_is_input_error(kwargs, word):
    from symsusp.core.errors import InputError
    with pytest.raises(InputError, match=word):
        H.band_indices(DEFAULT_RIG, None, 500.0, **kwargs)


@pytest.mark.parametrize("k, c, word", [
    (-1.0, 500.0, "spring_constant"), (np.nan, 500.0, "spring_constant"),
    (25220.0, -5.0, "electrical_damping"), (25220.0, np.nan, "electrical_damping"),
    (25220.0, 1e5, "electrical_damping"),
])
def test_bad_plant_is_input_error(k, c, word):
    from symsusp.core.errors import InputError
    with pytest.raises(InputError, match=word):
        H.band_indices(DEFAULT_RIG, k, c)
