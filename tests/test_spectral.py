"""Spectral integrals: generated closed forms (n = 1…6) and Åström's recursion (any n)
against adaptive quadrature and a Lyapunov solve; Hurwitz detection; bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

from symsusp.stochastic import spectral
from symsusp.core.errors import InputError


def random_hurwitz(rng, n):
    """Real polynomial of degree n with random stable roots (some complex pairs)."""
    roots = []
    while len(roots) < n:
        if n - len(roots) >= 2 and rng.random() < 0.6:
            re, im = -rng.uniform(0.05, 3.0), rng.uniform(0.1, 10.0)
            roots += [complex(re, im), complex(re, -im)]
        else:
            roots.append(-rng.uniform(0.1, 10.0))
    a = np.real(np.poly(roots))[::-1] * rng.uniform(0.2, 5.0)
    return a


def by_quadrature(b, a):
    def integrand(w):
        s = 1j * w
        return abs(np.polyval(b[::-1], s) / np.polyval(a[::-1], s)) ** 2
    # split at the pole frequencies (peaks) so the adaptive rule sees every peak
    peaks = np.sort(np.abs(np.roots(a[::-1]).imag))
    edges = [0.0] + [p for p in peaks if p > 0] + [np.inf]
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi > lo:
            total += quad(integrand, lo, hi, epsabs=0, epsrel=1e-13, limit=500)[0]
    return 2 * total


def by_lyapunov(b, a):
    """2π C P Cᵀ for the controllable companion realisation (frequency-scaled)."""
    n = a.size - 1
    # s = σ s' with σ the geometric mean root modulus equalises the coefficients
    sigma = (abs(a[0] / a[-1])) ** (1.0 / n)
    a = a * sigma ** np.arange(n + 1)
    b = b * sigma ** np.arange(b.size)
    an = a[-1]
    F = np.zeros((n, n))
    F[:-1, 1:] = np.eye(n - 1)
    F[-1, :] = -a[:-1] / an
    e = np.zeros((n, 1))
    e[-1, 0] = 1.0 / an
    bb = np.zeros(n)
    bb[: b.size] = b
    P = solve_continuous_lyapunov(F, -e @ e.T)
    return 2 * np.pi * float(bb @ P @ bb) * sigma


@pytest.mark.parametrize("n", range(1, 7))
def test_closed_form_matches_quadrature_and_lyapunov(n, rng):
    points = 20
    a = np.array([random_hurwitz(rng, n) for _ in range(points)])
    b = rng.normal(size=(points, n))
    closed = spectral.spectral_integral_closed_form(b, a)
    astrom = spectral.spectral_integral(b, a)
    for i in range(points):
        q = by_quadrature(b[i], a[i])
        ly = by_lyapunov(b[i], a[i])
        assert closed[i] == pytest.approx(q, rel=1e-9)
        assert closed[i] == pytest.approx(ly, rel=1e-9)
        assert astrom[i] == pytest.approx(ly, rel=1e-9)


@pytest.mark.parametrize("n", [7, 8, 11])
def test_recursion_any_order_matches_lyapunov(n, rng):
    for _ in range(10):
        a = random_hurwitz(rng, n)
        b = rng.normal(size=n)
        assert spectral.spectral_integral(b, a) == pytest.approx(by_lyapunov(b, a), rel=1e-8)


def test_shorter_numerator_is_zero_padded(rng):
    a = random_hurwitz(rng, 5)
    b = np.array([0.0, 1.5])
    assert spectral.spectral_integral(b, a) == pytest.approx(
        spectral.spectral_integral_closed_form(np.r_[b, 0, 0, 0], a), rel=1e-12)


def test_hurwitz_detection_matches_roots(rng):
    n_bad = 0
    for _ in range(400):
        n = rng.integers(1, 9)
        a = rng.uniform(0.1, 3.0, n + 1) * np.where(rng.random(n + 1) < 0.1, -1, 1)
        stable = np.all(np.roots(a[::-1]).real < 0)
        assert bool(spectral.is_hurwitz(a)) == stable, a
        n_bad += not stable
    assert n_bad > 50   # the sample exercises both outcomes


def test_non_hurwitz_is_refused_by_both_methods():
    a = np.array([[1.0, 2.0, 1.0], [1.0, -0.1, 1.0]])   # second: roots with Re > 0
    with pytest.raises(InputError, match="not Hurwitz"):
        spectral.spectral_integral([1.0, 0.0], a)
    with pytest.raises(InputError, match="not Hurwitz"):
        spectral.spectral_integral_closed_form([1.0, 0.0], a)
    with pytest.raises(InputError, match="not Hurwitz"):
        spectral.spectral_integral([1.0], [0.0, 1.0])    # root at s = 0


def test_bad_shapes():
    with pytest.raises(InputError, match="at most 2"):
        spectral.spectral_integral([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(InputError, match="degree"):
        spectral.spectral_integral([1.0], [1.0])
    with pytest.raises(InputError, match="closed-form range"):
        spectral.spectral_integral_closed_form([1.0], np.poly(-np.arange(1.0, 9.0))[::-1])
