"""Batched polynomial arithmetic for the model engine (coefficients in ascending powers).

Every function takes coefficient arrays whose last axis is the power and whose leading
axes broadcast, so one call serves millions of parameter points.
"""

from __future__ import annotations

import numpy as np

from symsusp.core.errors import InputError

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(24)
_GL_PANELS = 32
_CLOSE_POLES = 1e-3
"""Relative pole separation below which the partial fractions give way to quadrature."""


def polyval(coeffs, x):
    """Σ_k coeffs[..., k] x^k (Horner), broadcasting ``x`` against the leading axes."""
    coeffs = np.asarray(coeffs)
    out = np.zeros(np.broadcast_shapes(coeffs.shape[:-1], np.shape(x)),
                   dtype=np.result_type(coeffs, x))
    for k in range(coeffs.shape[-1] - 1, -1, -1):
        out = out * x + coeffs[..., k]
    return out


def polymul(a, b):
    """Product of two batched polynomials (either may be a plain coefficient vector)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
    out = np.zeros(shape + (a.shape[-1] + b.shape[-1] - 1,))
    for j in range(b.shape[-1]):
        out[..., j:j + a.shape[-1]] += a * b[..., j:j + 1]
    return out


def trim_to_proper(num, den, what="the transfer function"):
    """Drop numerator powers ≥ deg A that are zero everywhere; refuse a non-proper rest.

    Raises
    ------
    InputError
        The numerator has a non-zero coefficient at a power ≥ the denominator's degree:
        the spectral integral diverges.
    """
    n = den.shape[-1] - 1
    if num.shape[-1] > n:
        if np.any(num[..., n:] != 0):
            raise InputError(f"{what} has an infinite variance: it does not fall off with "
                             "frequency (add the tire-footprint filter, --footprint > 0, or "
                             "a comfort weighting)")
        num = num[..., :n]
    return num


def _even_odd_square(coeffs):
    """|C(iω)|² as a polynomial in σ = ω²: E(σ)² + σ O(σ)² with C(iω) = E + iω O."""
    k = coeffs.shape[-1]
    signs = np.array([(-1.0) ** (j // 2) for j in range(k)])
    signed = coeffs * signs
    even, odd = signed[..., 0::2], signed[..., 1::2]
    square = polymul(even, even)
    if odd.shape[-1]:
        odd_sq = polymul(odd, odd)
        shifted = np.concatenate([np.zeros(odd_sq.shape[:-1] + (1,)), odd_sq], axis=-1)
        size = max(square.shape[-1], shifted.shape[-1])
        square = _pad(square, size) + _pad(shifted, size)
    return square


def _pad(c, size):
    return np.concatenate([c, np.zeros(c.shape[:-1] + (size - c.shape[-1],))], axis=-1)


def roots(coeffs):
    """All roots of batched polynomials (companion-matrix eigenvalues), complex (..., n)."""
    coeffs = np.asarray(coeffs, dtype=float)
    n = coeffs.shape[-1] - 1
    comp = np.zeros(coeffs.shape[:-1] + (n, n))
    comp[..., 1:, :-1] = np.eye(n - 1)
    comp[..., :, -1] = -coeffs[..., :-1] / coeffs[..., -1:]
    return np.linalg.eigvals(comp)


def roots_any_degree(coeffs, tol=1e-13):
    """Like :func:`roots`, where leading coefficients may vanish at some points.

    The degree of each polynomial is the highest power whose coefficient exceeds ``tol``
    times the largest; points are grouped by degree and the missing roots are NaN.
    """
    coeffs = np.asarray(coeffs, dtype=float)
    n = coeffs.shape[-1] - 1
    scale = np.max(np.abs(coeffs), axis=-1, keepdims=True)
    significant = np.abs(coeffs) > tol * scale
    degree = np.where(significant.any(axis=-1),
                      n - np.argmax(significant[..., ::-1], axis=-1), 0)
    out = np.full(coeffs.shape[:-1] + (n,), np.nan, dtype=complex)
    for d in np.unique(degree):
        if d == 0:
            continue
        mask = degree == d
        out[mask, :d] = roots(coeffs[mask][:, :d + 1])
    return out


def real_roots(coeffs, tol=1e-8):
    """Real roots of batched polynomials, NaN where a root is complex; shape (..., n).

    Leading coefficients may vanish (see :func:`roots_any_degree`). Each real root gets
    one Newton step on the original polynomial.
    """
    coeffs = np.asarray(coeffs, dtype=float)
    r = roots_any_degree(coeffs)
    real = np.isfinite(r) & (np.abs(r.imag) <= tol * np.maximum(np.abs(r), 1.0))
    x = np.where(real, r.real, np.nan)
    deriv = coeffs[..., 1:] * np.arange(1, coeffs.shape[-1])
    with np.errstate(invalid="ignore", divide="ignore"):
        step = polyval(coeffs[..., None, :], x) / polyval(deriv[..., None, :], x)
    return np.where(np.isfinite(step), x - step, x)


_BRACKET_GRID = 24
"""Sample points of the sign scan in :func:`descending_roots`."""


def orient_increasing(coeffs):
    """``coeffs`` times ±1 so that the polynomial is positive just above 0 (the sign of its
    lowest non-zero coefficient)."""
    coeffs = np.asarray(coeffs, dtype=float)
    nonzero = coeffs != 0
    first = np.argmax(nonzero, axis=-1)
    lowest = np.take_along_axis(coeffs, first[..., None], axis=-1)
    return coeffs * np.where(lowest < 0, -1.0, 1.0)


def descending_root(coeffs, upper, iterations=40):
    """Where a batched polynomial P first falls through zero on (0, upper]: the maximum
    of a function whose derivative has the sign of P, where it has only one.

    P is sampled on a fixed grid of (0, upper]; the first + → − sign change is refined by
    Newton's method safeguarded by bisection inside the shrinking bracket. Two sign changes
    within one grid cell (a local minimum and maximum closer than upper/24) are not seen;
    ``count`` tells the caller how many falls the grid shows, so that it can settle the
    rest exactly.

    Returns
    -------
    root : numpy.ndarray, shape (...)
        The first + → − root (NaN where there is none).
    count : numpy.ndarray of int, shape (...)
        How many + → − sign changes the grid shows.
    """
    coeffs = np.asarray(coeffs, dtype=float)
    upper = np.asarray(upper, dtype=float)
    shape = np.broadcast_shapes(coeffs.shape[:-1], upper.shape)
    coeffs = np.broadcast_to(coeffs, shape + coeffs.shape[-1:])
    upper = np.broadcast_to(upper, shape)
    fractions = np.linspace(0.0, 1.0, _BRACKET_GRID + 1)
    count = np.zeros(shape, dtype=int)
    lo = np.full(shape, np.nan)
    hi = np.full(shape, np.nan)
    previous = polyval(coeffs, np.zeros(shape))
    for j in range(1, fractions.size):
        x = fractions[j] * upper
        value = polyval(coeffs, x)
        falls = (previous > 0) & (value <= 0)
        first = falls & (count == 0)
        lo = np.where(first, fractions[j - 1] * upper, lo)
        hi = np.where(first, x, hi)
        count += falls
        previous = value
    deriv = coeffs[..., 1:] * np.arange(1, coeffs.shape[-1])
    x = 0.5 * (lo + hi)
    with np.errstate(invalid="ignore", divide="ignore"):
        for _ in range(iterations):
            value = polyval(coeffs, x)
            positive = value > 0
            lo, hi = np.where(positive, x, lo), np.where(positive, hi, x)
            newton = x - value / polyval(deriv, x)
            inside = (newton > lo) & (newton < hi)
            x = np.where(inside, newton, 0.5 * (lo + hi))
    root = x
    return root, count


def band_mean_square(num, den, omega_low, omega_high):
    """Mean of |N(iω)/A(iω)|² over [ω_low, ω_high], rad/s (exact; see Model.band_mean_square).

    Parameters
    ----------
    num, den : numpy.ndarray, shapes (..., m + 1), (..., n + 1)
        Ascending coefficients; A must be Hurwitz.
    omega_low, omega_high : array_like
        Band edges, rad/s, 0 < ω_low < ω_high.
    """
    a = np.asarray(omega_low, dtype=float)
    b = np.asarray(omega_high, dtype=float)
    num = np.asarray(num, dtype=float)
    den = np.asarray(den, dtype=float)
    shape = np.broadcast_shapes(num.shape[:-1], den.shape[:-1], a.shape, b.shape)
    num = np.broadcast_to(num, shape + num.shape[-1:])
    den = np.broadcast_to(den, shape + den.shape[-1:])
    a, b = np.broadcast_to(a, shape), np.broadcast_to(b, shape)
    P = _even_odd_square(num)                      # |N|² in σ
    Q = _even_odd_square(den)                      # |A|² in σ, degree n
    n = den.shape[-1] - 1
    # polynomial part of P/Q, integrated term by term
    total = np.zeros(shape)
    R = P.copy()
    for k in range(R.shape[-1] - 1, n - 1, -1):    # long division from the top
        q = R[..., k] / Q[..., n]
        R[..., k - n:k + 1] -= q[..., None] * Q
        power = 2 * (k - n) + 1                    # ∫ σ^(k-n) dω = ω^(2(k-n)+1)/(2(k-n)+1)
        total += q * (b**power - a**power) / power
    R = R[..., :n]
    poles = roots(den)                             # p_j, Re < 0
    sig = -(poles**2)                              # σ_j = −p_j², roots of Q
    dQ = Q[..., 1:] * np.arange(1, Q.shape[-1])
    with np.errstate(invalid="ignore", divide="ignore"):
        resid = polyval(R[..., None, :], sig) / polyval(dQ[..., None, :], sig)
        r = -poles                                 # √(−σ_j) with Re r > 0
        F = np.arctan((b - a)[..., None] * r / (r**2 + (a * b)[..., None])) / r
    total = total + np.real(np.sum(resid * F, axis=-1))
    close = _poles_close(sig)
    if np.any(close):
        total = np.where(close, _quadrature(num, den, a, b), total)
    return total / (b - a)


def _poles_close(sig):
    n = sig.shape[-1]
    if n < 2:
        return np.zeros(sig.shape[:-1], dtype=bool)
    diff = np.where(np.eye(n, dtype=bool), np.inf, np.abs(sig[..., :, None] - sig[..., None, :]))
    scale = np.max(np.abs(sig), axis=-1)
    return np.min(diff, axis=(-1, -2)) < _CLOSE_POLES * scale


def _quadrature(num, den, a, b):
    """Composite Gauss–Legendre ∫_a^b |N/A|² dω (used only where poles nearly coincide)."""
    edges = np.linspace(0.0, 1.0, _GL_PANELS + 1)
    t = ((edges[:-1, None] + edges[1:, None]) / 2
         + (edges[1:, None] - edges[:-1, None]) / 2 * _GL_NODES).ravel()
    w = (np.repeat((edges[1:] - edges[:-1]) / 2, _GL_NODES.size)
         * np.tile(_GL_WEIGHTS, _GL_PANELS))
    omega = a[..., None] + (b - a)[..., None] * t
    s = 1j * omega
    h = polyval(num[..., None, :], s) / polyval(den[..., None, :], s)
    return (b - a) * np.sum(w * np.abs(h) ** 2, axis=-1)


__all__ = ["band_mean_square", "descending_root", "orient_increasing", "polymul", "polyval",
           "real_roots", "roots", "roots_any_degree", "trim_to_proper"]
