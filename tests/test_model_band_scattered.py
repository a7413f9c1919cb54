"""The quarter car's band indices at scattered points (symsusp.harmonic.model.band_indices,
symsusp.models.polynomials.band_mean_squares, symsusp.core.polyroots quartic and interval
roots).

Independent methods: adaptive quadrature (scipy quad) of |H|² with H from Newton's law
written out by hand (symsusp.reference.quarter_car), a dense frequency sweep of the same
direct solve refined by bounded Brent, companion-matrix eigenvalues (numpy.roots) and
polynomials built from known roots.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
from scipy import integrate

from symsusp.core import polyroots as PR
from symsusp.core.rig import Rig
from symsusp.harmonic import model as HM
from symsusp.models import get_model
from symsusp.models import polynomials as P
from symsusp.reference.quarter_car import (frequency_responses, newton_matrices,
                                           random_vehicles)

CAR = Rig.from_toml(Path(__file__).resolve().parent.parent / "examples" / "rigs"
                    / "passenger_car.toml")
QC = get_model("quarter-car")


def _stacked(vehicles):
    return {name: np.array([v[name] for v in vehicles]) for name in vehicles[0]}


def _point(params, i):
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    return {name: float(np.broadcast_to(v, shape)[i]) for name, v in params.items()}


def _quad_mean(p, response, w1, w2, velocity=False):
    """Band mean of |H|² (|ωH|² for ``velocity``) by adaptive quadrature of the direct
    solve of Newton's law."""
    def f(w):
        h = getattr(frequency_responses(p, w), response)
        return abs(w * h if velocity else h) ** 2
    value, _ = integrate.quad(f, w1, w2, epsabs=0.0, epsrel=1e-13, limit=400)
    return value / (w2 - w1)


def _dense_maximum(p, response, w1, w2, n=40001):
    """max |H| on a dense grid, H from Newton's law solved at every frequency at once."""
    M, C, K, Ky, Cy = newton_matrices(p)
    w = np.linspace(w1, w2, n)
    dyn = -(w[:, None, None] ** 2) * M + 1j * w[:, None, None] * C + K
    X = np.linalg.solve(dyn, (Ky + 1j * w[:, None] * Cy)[..., None])[..., 0]
    h = {"body_acceleration": -(w**2) * X[:, 0], "suspension_travel": X[:, 0] - X[:, 1],
         "tyre_deflection": X[:, 1] - 1,
         "dynamic_tyre_load": (p["tyre_stiffness"] + 1j * w * p["tyre_damping"])
         * (X[:, 1] - 1)}[response]
    return float(np.max(np.abs(h)))


def test_scattered_band_indices_match_quadrature(monkeypatch):
    """Three cars, 1500 scattered (k, c) each, over several blocks; 5 points of each
    against quadrature and the dense sweep."""
    monkeypatch.setattr(HM, "BLOCK_POINTS", 256)
    rng = np.random.default_rng(131)
    worst_mean, worst_max = 0.0, 0.0
    for _ in range(3):
        rig = CAR.replace(sprung_mass=rng.uniform(200, 600), unsprung_mass=rng.uniform(20, 70),
                          tyre_stiffness=rng.uniform(1.2e5, 3.5e5),
                          tyre_damping=rng.choice([0.0, rng.uniform(10, 300)]))
        k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, 1500)
        c = rng.uniform(0.0, 1.0, 1500) * rig.maximum_damping
        f1, f2 = rng.uniform(0.3, 3.0), rng.uniform(6.0, 25.0)
        w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
        ind = HM.band_indices(QC, rig, k, c, f1, f2)
        params = HM.design_parameters(QC, rig, k, c)
        for i in rng.choice(k.size, 5, replace=False):
            p = _point(params, i)
            c_h = float(rig.harvesting_coefficient(c[i]))
            pairs = [(ind.rms_a[i], math.sqrt(_quad_mean(p, "body_acceleration", w1, w2))),
                     (ind.avg_p[i],
                      0.5 * c_h * _quad_mean(p, "suspension_travel", w1, w2, velocity=True)),
                     (ind.rms_lambda[i], math.sqrt(_quad_mean(p, "suspension_travel", w1, w2))),
                     (ind.rms_tyre_deflection[i],
                      math.sqrt(_quad_mean(p, "tyre_deflection", w1, w2)))]
            worst_mean = max(worst_mean, *(abs(mine / ref - 1) for mine, ref in pairs
                                           if ref > 0))
            for mine, response in ((ind.max_lambda[i], "suspension_travel"),
                                   (ind.max_tyre_deflection[i], "tyre_deflection")):
                dense = _dense_maximum(p, response, w1, w2)
                assert dense <= mine * (1 + 1e-12)
                brent = HM.max_transmissibility(QC, response, w1, w2, **p)
                worst_max = max(worst_max, abs(mine / brent - 1))
    assert worst_mean < 1e-10, worst_mean
    assert worst_max < 1e-9, worst_max


@pytest.mark.parametrize("response", ["suspension_travel", "tyre_deflection",
                                      "body_acceleration", "dynamic_tyre_load"])
def test_vectorised_band_maxima_over_random_vehicles(response):
    """band_maximum over 400 random vehicles in one call (masses, springs, tyre damping,
    inertance all varying) against the dense sweep and Brent, and the band means of the
    same call against quadrature."""
    rng = np.random.default_rng(sum(map(ord, response)))
    params = _stacked(random_vehicles(rng, 400))
    w1, w2 = 2 * math.pi * 0.7, 2 * math.pi * 18.0
    exact = HM.band_maximum(QC, response, w1, w2, **params)
    peaks = HM.band_peaks(QC, response, w1, w2, **params)
    assert np.nanmax(peaks, axis=-1) == pytest.approx(exact, rel=1e-12)
    num, den = QC.transfer(response, **params)
    (mean,) = P.band_mean_squares([num], den, w1, w2)
    for i in rng.choice(400, 8, replace=False):
        p = _point(params, i)
        dense = _dense_maximum(p, response, w1, w2)
        assert dense <= exact[i] * (1 + 1e-12)
        assert exact[i] == pytest.approx(HM.max_transmissibility(QC, response, w1, w2, **p),
                                         rel=1e-9)
        assert mean[i] == pytest.approx(_quad_mean(p, response, w1, w2), rel=1e-10)


def test_blocks_do_not_change_the_result(monkeypatch):
    rng = np.random.default_rng(5)
    k = rng.uniform(CAR.spring_constant_low, CAR.spring_constant_high, 3000)
    c = rng.uniform(0.0, 1.0, 3000) * CAR.maximum_damping
    whole = HM.band_indices(QC, CAR, k, c)
    for block in (97, 2999):                   # 2999: a last block of one point
        monkeypatch.setattr(HM, "BLOCK_POINTS", block)
        blocks = HM.band_indices(QC, CAR, k, c)
        for name in ("rms_a", "avg_p", "rms_lambda", "max_lambda", "rms_tyre_deflection",
                     "max_tyre_deflection"):
            assert np.array_equal(getattr(whole, name), getattr(blocks, name)), (block, name)
    grid = HM.band_indices(QC, CAR, k[:40, None], c[None, :30])
    assert grid.rms_a.shape == (40, 30)
    assert np.array_equal(grid.max_tyre_deflection[7, 3],
                          HM.band_indices(QC, CAR, k[7], c[3]).max_tyre_deflection)


def test_overdamped_car_with_real_poles():
    """Damping so heavy that some poles are real: the real-pair branch of the quartic
    solver and the real-argument arctangent."""
    p = dict(sprung_mass=300.0, unsprung_mass=40.0, spring_constant=2e4,
             inherent_damping=100.0, electrical_damping=np.array([6e3, 2e4, 8e4]),
             inertance=10.0, tyre_stiffness=2e5, tyre_damping=0.0)
    den = QC.denominator(**p)
    poles = P.poles(den)
    for i in range(3):
        ref = np.roots(den[i][::-1])
        assert np.sort_complex(poles[i]) == pytest.approx(np.sort_complex(ref), rel=1e-12)
    assert np.any(np.abs(poles.imag) < 1e-9 * np.abs(poles))
    w1, w2 = 2 * math.pi * 1.0, 2 * math.pi * 15.0
    for response in ("body_acceleration", "suspension_travel", "tyre_deflection"):
        mine = QC.band_mean_square(response, w1, w2, **p)
        for i in range(3):
            ref = _quad_mean(_point(p, i), response, w1, w2)
            assert mine[i] == pytest.approx(ref, rel=1e-10), (response, i)


def test_quartic_roots_match_companion_eigenvalues():
    rng = np.random.default_rng(11)
    n = 3000
    kinds = rng.integers(0, 3, n)                  # 0: two pairs, 1: pair + two real, 2: real
    roots = np.empty((n, 4), dtype=complex)
    for i, kind in enumerate(kinds):
        re = -rng.uniform(0.1, 100, 4)
        im = rng.uniform(0.1, 100, 2)
        if kind == 0:
            roots[i] = [re[0] + 1j * im[0], re[0] - 1j * im[0], re[1] + 1j * im[1],
                        re[1] - 1j * im[1]]
        elif kind == 1:
            roots[i] = [re[0] + 1j * im[0], re[0] - 1j * im[0], re[1], re[2]]
        else:
            roots[i] = re
    coeffs = np.array([np.real(np.poly(r))[::-1] for r in roots]) * rng.uniform(1e-3, 1e6,
                                                                                (n, 1))
    got, trusted = PR.quartic_roots(coeffs)
    companion = [np.roots(c[::-1]) for c in coeffs]
    assert np.mean(trusted) > 0.99

    def error(found, true):
        """Largest relative distance of each true root to its nearest found root."""
        return max(min(abs(x - y) for y in found) / abs(x) for x in true)

    def condition(c, true):
        """Largest relative condition number of the roots under relative perturbations
        of the coefficients, Σ|c_k||x|^k / |x p′(x)| (rounding moves a root by ~ κ ε)."""
        return max(sum(abs(a) * abs(x) ** k for k, a in enumerate(c))
                   / abs(x * sum(k * a * x ** (k - 1) for k, a in enumerate(c) if k))
                   for x in true)

    eps = np.finfo(float).eps
    for i in np.nonzero(trusted)[0]:
        # at rounding level: as accurate as the companion eigenvalues or within a few
        # rounding errors of the conditioning (clustered roots are ill-conditioned)
        limit = max(10 * error(companion[i], roots[i]), 8 * eps * condition(coeffs[i], roots[i]))
        assert error(got[i], roots[i]) <= limit, i
    # poles() solves every row, trusted or not (companion eigenvalues for the rest),
    # e.g. the biquadratic (s² + 1)(s² + 4) where the resolvent root is 0
    hard = np.vstack([coeffs[:5], [4.0, 0.0, 5.0, 0.0, 1.0]])
    assert np.sort_complex(P.poles(hard)[-1]) == pytest.approx([-2j, -1j, 1j, 2j], abs=1e-12)


def _with_roots(rng, real, pairs):
    roots = list(real) + [complex(a, b) for a, b in pairs] + [complex(a, -b) for a, b in pairs]
    return np.real(np.poly(roots))[::-1] * rng.uniform(-3, 3)


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5, 6])
def test_interval_real_roots_of_polynomials_with_known_roots(degree):
    rng = np.random.default_rng(degree)
    rows, want = [], []
    while len(rows) < 1500:
        n_pairs = rng.integers(0, degree // 2 + 1)
        real = rng.uniform(-0.5, 1.5, degree - 2 * n_pairs)
        pairs = [(rng.uniform(-0.5, 1.5), rng.uniform(1e-2, 1.0)) for _ in range(n_pairs)]
        if real.size > 1 and np.min(np.diff(np.sort(real))) < 1e-2:
            continue                           # keep the roots apart (conditioning)
        rows.append(_with_roots(rng, real, pairs))
        inside = np.sort(real[(real >= 0.1) & (real <= 1.0)])
        want.append(np.concatenate([inside, np.full(degree - inside.size, np.nan)]))
    coeffs, want = np.array(rows), np.array(want)
    got = PR.interval_real_roots(coeffs, 0.1, 1.0)
    assert got.shape == want.shape
    assert np.array_equal(np.isnan(got), np.isnan(want))
    assert np.nanmax(np.abs(got - want), initial=0.0) < 1e-10
    falling = PR.interval_real_roots(coeffs, 0.1, 1.0, falling_only=True)
    slope = sum(k * coeffs[:, k:k + 1] * np.nan_to_num(want) ** (k - 1)
                for k in range(1, degree + 1))
    expected = np.sort(np.where(slope < 0, want, np.nan), axis=1)
    assert np.array_equal(np.isnan(falling), np.isnan(expected))
    assert np.nanmax(np.abs(falling - expected), initial=0.0) < 1e-10


def _mp_band_mean(num, den, a, b, breaks=()):
    """Band mean of |N(iω)/A(iω)|² by mpmath quadrature at 30 digits, split at ``breaks``."""
    mpmath.mp.dps = 30
    n, d = [mpmath.mpf(float(v)) for v in num[::-1]], [mpmath.mpf(float(v)) for v in den[::-1]]
    points = sorted({a, b, *(x for x in breaks if a < x < b)})
    value = mpmath.quad(lambda w: abs(mpmath.polyval(n, 1j * w) / mpmath.polyval(d, 1j * w))
                        ** 2, points)
    return float(value) / (b - a)


@pytest.mark.parametrize("zeta", [1e-3, 1e-4, 1e-6, 1e-12])
def test_band_mean_of_a_lightly_damped_mode(zeta):
    """A mode of damping ratio ζ (its two roots of Q within 4ζ of each other), against
    mpmath quadrature split at the peak. At either band edge or inside the band: partial
    fractions, losing ~ε/ζ (the panel quadrature misses the peak of width ζω₀: 10 % off
    at ζ = 10⁻⁴). Away from the band: the panel quadrature (the partial fractions lose
    ~ε/ζ, 10⁻⁴ at ζ = 10⁻¹²)."""
    w0 = 10.0
    den = np.convolve([w0**2, 2 * zeta * w0, 1.0], [4.0, 1.2, 1.0])
    num = np.array([1.0, 0.5])
    peak = [w0 + m * zeta * w0 for m in (-30, -3, 0, 3, 30)]
    for a, b in ((w0, 30.0), (2.0, w0), (3.0, 20.0), (12.0, 30.0), (1.0, 8.0)):
        near = a <= w0 <= b
        if near and zeta < 1e-6:
            continue                                   # ε/ζ: no accuracy to test
        ref = _mp_band_mean(num, den, a, b, peak)
        rel = max(1e-12, 1e-15 / zeta) if near else 1e-13
        assert P.band_mean_square(num, den, a, b) == pytest.approx(ref, rel=rel), (a, b)


def test_band_mean_near_critical_damping_falls_back_to_quadrature():
    """Two nearly equal real poles or a mode 10⁻⁹ from critical damping: the panel
    quadrature that replaces the partial fractions there, against mpmath."""
    num = np.array([1.0, 0.5])
    for zeta in (1 - 1e-9, 1 + 1e-9):
        den = np.convolve([100.0, 20.0 * zeta, 1.0], [4.0, 1.2, 1.0])
        r = -P.poles(den)
        assert P._poles_close(r[:, None], np.array([1.0]), np.array([2.0]))[0]
        for a, b in ((10.0, 30.0), (2.0, 10.0)):
            assert P.band_mean_square(num, den, a, b) == pytest.approx(
                _mp_band_mean(num, den, a, b), rel=1e-13)


def test_complex_arctan_near_the_branch_points():
    """The real-arithmetic arctangent of the band means against mpmath.atan near ±i (an
    undamped pole at a band edge), on the real and imaginary axes and elsewhere."""
    mpmath.mp.dps = 30
    rng = np.random.default_rng(3)
    centres = [1j, -1j, 0.0, 3 + 2j, -1.5j, 0.5j, -2 - 0.3j]
    z = np.concatenate([c + d * (rng.normal(size=40) + 1j * rng.normal(size=40))
                        for c in centres for d in (1e-2, 1e-6, 1e-11)])
    mine = P._complex_arctan(z)
    for zi, m in zip(z, mine):
        ref = complex(mpmath.atan(mpmath.mpc(zi.real, zi.imag)))
        assert abs(m - ref) <= 1e-15 * abs(ref), zi


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5, 6])
def test_interval_real_roots_at_the_band_edges(degree):
    """Simple roots exactly at lo and hi (dyadic roots: the coefficients, and p(lo) = 0,
    are exact), rising and falling, every closed form and the bracketing: each root is
    reported, against the roots the polynomial was built from."""
    lo, hi = 0.25, 1.0
    pool = [0.25, 0.5, 0.625, 1.0, 2.0, -3.0, 1.5, -0.5]
    rows, want, want_falling = [], [], []
    for roots in itertools.combinations(pool, degree):
        if lo not in roots and hi not in roots:
            continue
        for sign in (1.0, -1.0):
            rows.append(sign * np.real(np.poly(roots))[::-1])
            inside = sorted(r for r in roots if lo <= r <= hi)
            falling = [r for r in inside
                       if sign * np.prod([r - q for q in roots if q != r]) < 0]
            want.append(inside + [np.nan] * (degree - len(inside)))
            want_falling.append(falling + [np.nan] * (degree - len(falling)))
    coeffs = np.array(rows)
    for falling_only, expected in ((False, want), (True, want_falling)):
        got = PR.interval_real_roots(coeffs, lo, hi, falling_only=falling_only)
        np.testing.assert_allclose(got, np.array(expected), rtol=0, atol=1e-12)


@pytest.mark.parametrize("inherent_damping", [0.0, 1e-6])
def test_undamped_car_with_its_modes_outside_the_band(inherent_damping):
    """The envelope's undamped corner (no tyre or electrical damping, c = 0, inherent
    damping 0 or ζ ~ 10⁻¹⁰): both modes, at 1.1-1.7 and 10-10.7 Hz, lie outside the
    2-9 Hz band, so the band means are finite; against quadrature of Newton's law."""
    rig = CAR.replace(inherent_damping=inherent_damping, tyre_damping=0.0)
    k = np.array([2e4, 3e4, 5e4])
    ind = HM.band_indices(QC, rig, k, np.zeros(3))
    params = HM.design_parameters(QC, rig, k, np.zeros(3))
    w1, w2 = HM.band_rad(2.0, 9.0)
    for i in range(3):
        p = _point(params, i)
        for mine, response in ((ind.rms_a[i], "body_acceleration"),
                               (ind.rms_lambda[i], "suspension_travel"),
                               (ind.rms_tyre_deflection[i], "tyre_deflection")):
            assert mine == pytest.approx(math.sqrt(_quad_mean(p, response, w1, w2)),
                                         rel=1e-12), (i, response)


def test_undamped_mode_inside_the_band_is_infinite():
    """No damping at all (c_f = c_t = c = 0) and a natural frequency inside 2-9 Hz: the
    band means and maxima of the responses that see the mode are infinite, AVG_p is 0
    (c_h(0) = 0). The finite limit is approached as 1/√c: the RMS values of the lightly
    damped plant grow by √10 when c falls tenfold (partial fractions, checked against
    quadrature here at c = 1 N·s/m, ζ ≈ 7·10⁻⁵, beside a sharp wheel mode above the
    band that once sent the point to the panel quadrature: 80 % low)."""
    rig = CAR.replace(inherent_damping=0.0, tyre_damping=0.0)
    k = np.array([1.5e5, 2e4])                    # body mode at ~3.3 Hz, ~1.2 Hz
    ind = HM.band_indices(QC, rig, k, np.zeros(2))
    for field in ("rms_a", "rms_lambda", "max_lambda", "rms_tyre_deflection",
                  "max_tyre_deflection"):
        values = getattr(ind, field)
        assert values[0] == np.inf and np.isfinite(values[1]), field
    assert ind.avg_p[0] == 0.0
    w1, w2 = HM.band_rad(2.0, 9.0)
    light = [HM.band_indices(QC, rig, k[0], c) for c in (1.0, 0.1)]
    p = _point(HM.design_parameters(QC, rig, k[:1], 1.0), 0)
    assert light[0].rms_a == pytest.approx(
        math.sqrt(_quad_mean(p, "body_acceleration", w1, w2)), rel=1e-9)
    for field in ("rms_a", "rms_lambda", "rms_tyre_deflection"):
        ratio = getattr(light[1], field) / getattr(light[0], field)
        assert ratio == pytest.approx(math.sqrt(10.0), rel=1e-3), field


def test_undamped_rig_model_with_its_resonance_in_the_band():
    """The 1-DOF rig model on the envelope's undamped corner at c = 0: its one mode at
    √(k/m_eq)/2π inside the band makes the indices infinite; outside it they stay finite
    and equal quadrature of |H|² from the transfer function."""
    rig_model = get_model("rig")
    rig = Rig(inherent_damping=0.0)
    k = np.array([2e4, 1e3])                      # 3.75 Hz, 0.84 Hz
    ind = HM.band_indices(rig_model, rig, k, np.zeros(2))
    assert ind.rms_a[0] == ind.max_lambda[0] == ind.rms_lambda[0] == np.inf
    assert ind.avg_p[0] == 0.0
    one = HM.band_indices(rig_model, rig, float(k[0]), 0.0)      # a single design
    assert one.rms_a == np.inf and one.avg_p == 0.0
    w1, w2 = HM.band_rad(2.0, 9.0)
    params = HM.design_parameters(rig_model, rig, k[1], 0.0)
    num, den = rig_model.transfer("body_acceleration", **params)
    h2 = lambda w: abs(np.polyval(num[::-1], 1j * w) / np.polyval(den[::-1], 1j * w))**2  # noqa: E731
    mean, _ = integrate.quad(h2, w1, w2, epsabs=0.0, epsrel=1e-13, limit=200)
    assert ind.rms_a[1] == pytest.approx(math.sqrt(mean / (w2 - w1)), rel=1e-11)
