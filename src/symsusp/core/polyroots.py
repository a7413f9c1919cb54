"""Vectorised closed-form roots of real quartics (Ferrari + Cardano).

Used for the power-optimal damping: millions of quartics at once, no Python loop over
points. Work is done in blocks that fit in cache; :func:`upper_root_two_real` (the fast
path of ``symsusp.stochastic.analysis.power_optimal_damping``) works in place in preallocated
arrays, without branches or temporaries.
"""

from __future__ import annotations

import numpy as np

_BLOCK = 1 << 15


def _monic_quartic_block(e0, e1, e2, e3):
    p = e2 - 0.375 * e3 * e3
    q = e1 - 0.5 * e2 * e3 + 0.125 * e3**3
    r = e0 - 0.25 * e1 * e3 + 0.0625 * e2 * e3 * e3 - (3.0 / 256.0) * e3**4
    # resolvent 8μ³ + 8pμ² + (2p² - 8r)μ - q² = 0, depressed with μ = t - p/3
    P = -p * p / 12.0 - r
    Q = -p**3 / 108.0 + p * r / 3.0 - q * q / 8.0
    D = (Q * Q / 4.0 + P**3 / 27.0).astype(complex)
    sign = np.where(Q >= 0, 1.0, -1.0)                 # avoid cancellation in -Q/2 ∓ √D
    u = -Q / 2.0 - sign * np.sqrt(D)
    C = u ** (1.0 / 3.0)
    C = np.where(C == 0, 1e-300, C)
    mu = C - P / (3.0 * C) - p / 3.0
    w = np.sqrt(2.0 * mu)
    w = np.where(w == 0, 1e-300, w)
    shift = e3 / 4.0
    d_plus = np.sqrt(-2.0 * p - 2.0 * mu - 2.0 * q / w)
    d_minus = np.sqrt(-2.0 * p - 2.0 * mu + 2.0 * q / w)
    return np.stack([(w + d_plus) / 2 - shift, (w - d_plus) / 2 - shift,
                     (-w + d_minus) / 2 - shift, (-w - d_minus) / 2 - shift], axis=-1)


def monic_quartic_roots(e0, e1, e2, e3):
    """The four roots of x⁴ + e3 x³ + e2 x² + e1 x + e0 (real coefficient arrays).

    Returns
    -------
    numpy.ndarray, complex, shape (..., 4)
        Unordered roots; accuracy is that of Ferrari's formulas (polish the root you keep
        with :func:`newton_polish`).
    """
    arrays = np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in (e0, e1, e2, e3)])
    shape = arrays[0].shape
    flat = [a.ravel() for a in arrays]
    out = np.empty((flat[0].size, 4), dtype=complex)
    with np.errstate(all="ignore"):
        for start in range(0, flat[0].size, _BLOCK):
            sl = slice(start, start + _BLOCK)
            out[sl] = _monic_quartic_block(*(f[sl] for f in flat))
    return out.reshape(shape + (4,))


def _largest_real_cubic_root(P, Q):
    """Largest real root of t³ + P t + Q = 0 (real arrays; Cardano / trigonometric)."""
    D = Q * Q / 4.0 + P * P * P / 27.0
    sign = np.where(Q >= 0, 1.0, -1.0)
    u = np.cbrt(-Q / 2.0 - sign * np.sqrt(np.maximum(D, 0.0)))
    u = np.where(u == 0, 1e-300, u)
    root = u - P / (3.0 * u)
    three = np.nonzero(D <= 0)[0] if root.ndim == 1 else None
    if three is None:                       # not a 1-D block: evaluate both branches
        three, P_s, Q_s = slice(None), P, Q
    else:                                   # three real roots: usually a small subset
        P_s, Q_s = P[three], Q[three]
    m = np.sqrt(np.maximum(-P_s / 3.0, 0.0))
    m_safe = np.where(m == 0, 1e-300, m)
    cos_arg = np.clip(-Q_s / (2.0 * m_safe * m_safe * m_safe), -1.0, 1.0)
    trig = 2.0 * m * np.cos(np.arccos(cos_arg) / 3.0)
    if isinstance(three, slice):
        return np.where(D > 0, root, trig)
    root[three] = trig
    return root


def _real_quartic_block(e0, e1, e2, e3):
    e3_2 = e3 * e3
    p = e2 - 0.375 * e3_2
    q = e1 - 0.5 * e2 * e3 + 0.125 * e3_2 * e3
    r = e0 - 0.25 * e1 * e3 + 0.0625 * e2 * e3_2 - (3.0 / 256.0) * e3_2 * e3_2
    # The resolvent 8μ³ + 8pμ² + (2p² - 8r)μ - q² is -q² ≤ 0 at μ = 0: its largest real
    # root is ≥ 0, so both Ferrari quadratics have real coefficients.
    p2 = p * p
    mu = _largest_real_cubic_root(-p2 / 12.0 - r, p * (r / 3.0 - p2 / 108.0) - q * q / 8.0)
    mu = mu - p / 3.0
    w = np.sqrt(np.maximum(2.0 * mu, 0.0))
    w_safe = np.where(w == 0, 1e-300, w)
    shift = e3 / 4.0
    disc_plus = -2.0 * p - 2.0 * mu - 2.0 * q / w_safe
    disc_minus = -2.0 * p - 2.0 * mu + 2.0 * q / w_safe
    root_plus = np.sqrt(np.where(disc_plus >= 0, disc_plus, np.nan))
    root_minus = np.sqrt(np.where(disc_minus >= 0, disc_minus, np.nan))
    half_w = 0.5 * w
    return (half_w + 0.5 * root_plus - shift, half_w - 0.5 * root_plus - shift,
            -half_w + 0.5 * root_minus - shift, -half_w - 0.5 * root_minus - shift)


def real_quartic_roots_block(e0, e1, e2, e3):
    """Tuple of the four real roots (NaN where complex) of one block of monic quartics.

    The in-cache building block of :func:`monic_quartic_real_roots` (1-D arrays of equal
    length, caller handles blocking and floating-point warnings).
    """
    return _real_quartic_block(e0, e1, e2, e3)


def monic_quartic_real_roots(e0, e1, e2, e3):
    """The real roots of x⁴ + e3 x³ + e2 x² + e1 x + e0, NaN where a root is complex.

    Ferrari's method in real arithmetic (the resolvent cubic always has a real root
    μ ≥ 0). A double root may come out as NaN or with reduced accuracy; polish with
    :func:`newton_polish`.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Real roots (unordered) and NaN for each complex root.
    """
    arrays = np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in (e0, e1, e2, e3)])
    shape = arrays[0].shape
    flat = [a.ravel() for a in arrays]
    out = np.empty((flat[0].size, 4))
    with np.errstate(all="ignore"):
        for start in range(0, flat[0].size, _BLOCK):
            sl = slice(start, start + _BLOCK)
            out[sl] = np.stack(_real_quartic_block(*(f[sl] for f in flat)), axis=-1)
    return out.reshape(shape + (4,))


def polyval_ascending(coeffs, x):
    """Σ coeffs[..., i] x^i by Horner's rule (coefficients on the last axis)."""
    coeffs = np.asarray(coeffs)
    result = coeffs[..., -1] * np.ones_like(x)
    for i in range(coeffs.shape[-1] - 2, -1, -1):
        result = result * x + coeffs[..., i]
    return result


def newton_polish(coeffs, x, steps: int = 2):
    """Newton steps on the real polynomial Σ coeffs[..., i] x^i from real starts ``x``."""
    coeffs = np.asarray(coeffs, dtype=float)
    deriv = coeffs[..., 1:] * np.arange(1, coeffs.shape[-1])
    with np.errstate(all="ignore"):
        for _ in range(steps):
            f = polyval_ascending(coeffs, x)
            fp = polyval_ascending(deriv, x)
            step = np.where(fp != 0, f / fp, 0.0)
            x = x - step
    return x


def companion_roots(coeffs):
    """All roots of Σ coeffs[..., i] x^i (any degree) by batched companion eigenvalues."""
    c = np.asarray(coeffs, dtype=float)
    n = c.shape[-1] - 1
    lead = c[..., -1:]
    monic = c[..., :-1] / lead
    M = np.zeros(c.shape[:-1] + (n, n))
    M[..., 1:, :-1] = np.eye(n - 1)
    M[..., :, -1] = -monic
    return np.linalg.eigvals(M)



class QuarticWorkspace:
    """Preallocated work arrays for :func:`upper_root_two_real` on blocks of ``size``."""

    def __init__(self, size: int):
        self.size = size
        self._buffers = np.empty((10, size))

    def views(self, n: int):
        return tuple(self._buffers[i, :n] for i in range(self._buffers.shape[0]))


def upper_root_two_real(e0, e1, e2, e3, workspace: QuarticWorkspace, out, g=None):
    """Largest real root of x⁴ + e3 x³ + e2 x² + e1 x + e0 where it has exactly two real
    roots (Ferrari + Cardano in real arithmetic, in place, one Newton step).

    With h = e3/4 and x = y - h the quartic is y⁴ + p y² + q y + r. Two real roots ⟺
    the resolvent cubic (8μ³ + 8pμ² + (2p² - 8r)μ - q² = 0, depressed by μ = τ - p/3 to
    τ³ - 3Pτ - 2Q with P = (p/6)² + r/3, Q = (q/4)² + (p/6)((p/6)² - r)) has a positive
    discriminant D = Q² - P³: then its one real root is τ = v + P/v with
    v = cbrt(Q + sign(Q)√D), μ > 0 (no trigonometric branch), and the real pair belongs to
    the Ferrari quadratic with the larger discriminant, whose larger root is
    y = √(-(p + μ)/2 + |q|/(4ω)) - sign(q) ω with ω = √(μ/2). One Newton step on the
    original quartic takes x from ≈ 1e-11 (relative) to rounding level.

    Parameters
    ----------
    e0, e1, e2, e3 : numpy.ndarray
        1-D coefficient arrays of one block (not modified).
    workspace : QuarticWorkspace
        Work arrays at least as long as the block.
    out : numpy.ndarray
        Receives the root; NaN where D < 0 (four real roots: the caller's general path).
    g : numpy.ndarray, optional
        ±√P when the caller has it in closed form (then P = g² exactly and r is not
        needed: Q = (p/6)(4(p/6)² - 3P) + (q/4)²).
    """
    n = e0.shape[0]
    h, h2, p, q, r, a, P, Q, t, y = workspace.views(n)
    np.multiply(e3, 0.25, out=h)
    np.multiply(h, h, out=h2)
    np.multiply(h2, -6.0, out=p)              # p = e2 - 6h²
    p += e2
    np.multiply(h2, 8.0, out=q)               # q = e1 + h (8h² - 2e2)
    np.multiply(e2, 2.0, out=t)
    q -= t
    q *= h
    q += e1
    np.multiply(p, 1.0 / 6.0, out=a)          # a = p/6
    np.multiply(a, a, out=t)                  # t = (p/6)²
    if g is None:
        np.multiply(h2, -3.0, out=r)          # r = e0 + h (-e1 + h (e2 - 3h²))
        r += e2
        r *= h
        r -= e1
        r *= h
        r += e0
        np.multiply(r, 1.0 / 3.0, out=P)
        P += t
        np.subtract(t, r, out=Q)              # Q = (p/6)((p/6)² - r) + (q/4)²
    else:
        np.multiply(g, g, out=P)
        np.multiply(t, 4.0, out=Q)            # Q = (p/6)(4(p/6)² - 3P) + (q/4)²
        np.multiply(P, 3.0, out=r)
        Q -= r
    Q *= a
    q *= 0.25                                 # q ← q/4 from here on
    np.multiply(q, q, out=t)
    Q += t
    np.multiply(P, P, out=t)                  # D = Q² - P³
    t *= P
    np.multiply(Q, Q, out=y)
    np.subtract(y, t, out=t)
    np.sqrt(t, out=t)                         # NaN where D < 0
    np.copysign(t, Q, out=t)
    t += Q
    np.cbrt(t, out=t)                         # v
    np.divide(P, t, out=y)
    t += y                                    # τ = v + P/v
    t *= 0.5
    t -= a                                    # μ/2 = τ/2 - p/6
    np.multiply(a, -3.0, out=p)
    p -= t                                    # -(p + μ)/2
    np.sqrt(t, out=t)                         # ω = √(μ/2)
    np.abs(q, out=y)
    y /= t
    y += p
    np.sqrt(y, out=y)
    np.copysign(t, q, out=t)
    y -= t                                    # y = √(-(p + μ)/2 + |q|/(4ω)) - sign(q) ω
    np.subtract(y, h, out=out)
    # One Newton step on the original quartic (the shift to y costs accuracy when h ≫ x):
    # Horner with synthetic division, f = (((x + e3) x + e2) x + e1) x + e0.
    np.add(out, e3, out=P)
    np.add(out, P, out=Q)
    P *= out
    P += e2
    Q *= out
    Q += P
    P *= out
    P += e1
    Q *= out
    Q += P                                    # f'
    P *= out
    P += e0                                   # f
    P /= Q
    out -= P


__all__ = ["QuarticWorkspace", "companion_roots", "monic_quartic_real_roots",
           "monic_quartic_roots", "newton_polish", "polyval_ascending",
           "real_quartic_roots_block", "upper_root_two_real"]
