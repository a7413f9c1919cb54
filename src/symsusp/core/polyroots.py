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




# -- all roots of a real quartic, and the real roots of a polynomial on an interval -------

def quartic_roots(coeffs):
    """All four roots of real quartics Σ coeffs[..., i] xⁱ, complex, with a flag of trust.

    The quartic is scaled to x = ρ y with ρ = |a₀/a₄|^¼ (coefficients of comparable size),
    factored into two real quadratics by Ferrari's method in real arithmetic (the largest
    real root μ ≥ 0 of the resolvent cubic), and each root is refined by one Newton step
    on the original quartic, in complex arithmetic (two where the first exceeds 10⁻¹¹ of
    the root: close roots).

    Parameters
    ----------
    coeffs : numpy.ndarray, shape (N, 5)
        Ascending real coefficients, a₄ ≠ 0 and a₀ ≠ 0.

    Returns
    -------
    roots : numpy.ndarray, complex, shape (N, 4)
        The roots (the two of each quadratic factor side by side).
    trusted : numpy.ndarray of bool, shape (N,)
        The Newton step of every root was below 10⁻⁸ of its modulus (the error left is
        then at rounding level for simple roots) and every root is finite. Where False the
        caller must solve otherwise (e.g. :func:`companion_roots`).
    """
    c = np.asarray(coeffs, dtype=float)
    roots, trusted = quartic_roots_rows(*(np.ascontiguousarray(c[:, k]) for k in range(5)))
    return roots.T, trusted


def _newton_quartic(z, a0, a1, a2, a3, a4):
    """One Newton step on Σ a_k z^k from complex z (rows broadcasting against the
    coefficients); returns the new points and |step|."""
    f = (((a4 * z + a3) * z + a2) * z + a1) * z + a0
    f /= ((4.0 * a4 * z + 3.0 * a3) * z + 2.0 * a2) * z + a1
    return z - f, np.abs(f)


def quartic_roots_rows(a0, a1, a2, a3, a4):
    """:func:`quartic_roots` on coefficient rows (1-D arrays, a_k the coefficient of
    x^k); returns the roots as rows (4, N) and the trust flag (N,)."""
    with np.errstate(all="ignore"):
        rho = np.sqrt(np.sqrt(np.abs(a0 / a4)))
        inv = 1.0 / (a4 * rho)
        e3 = a3 * inv                                  # monic in y = x / ρ
        inv /= rho
        e2 = a2 * inv
        inv /= rho
        e1 = a1 * inv
        e0 = a0 * (inv / rho)
        h = 0.25 * e3
        h2 = h * h
        p = e2 - 6.0 * h2
        q = e1 + h * (8.0 * h2 - 2.0 * e2)
        r = e0 + h * (-e1 + h * (e2 - 3.0 * h2))
        p2 = p * p
        mu = _largest_real_cubic_root(-p2 / 12.0 - r,
                                      p * (r / 3.0 - p2 / 108.0) - q * q / 8.0) - p / 3.0
        w = np.sqrt(np.maximum(2.0 * mu, 0.0))
        half_q_w = np.where(w > 0, 0.5 * q / w, 0.0)
        base = 0.5 * p + mu
        y = np.empty((4, a0.size), dtype=complex)
        real_pair = []
        # y² ∓ w y + (p/2 + μ ± q/(2w)): roots (±w ± √(w² − 4·const))/2
        for row, sign in ((0, 1.0), (2, -1.0)):
            disc = w * w - 4.0 * (base + sign * half_q_w)
            half = 0.5 * np.sqrt(np.abs(disc))
            real = disc >= 0
            centre = 0.5 * sign * w - h
            spread = np.where(real, half, 0.0)
            imag = np.where(real, 0.0, half)
            y[row].real = centre + spread
            y[row].imag = imag
            y[row + 1].real = centre - spread
            y[row + 1].imag = -imag
            real_pair.append(np.nonzero(real)[0])
        # Newton on the original coefficients (the scaled ones carry the rounding of the
        # scaling, which moves clustered roots); a complex pair's second root is the
        # conjugate of its first (real arithmetic is symmetric under conjugation), a real
        # pair's gets its own step
        y *= rho
        partners = [(row, idx, y[row, idx]) for row, idx in ((1, real_pair[0]),
                                                               (3, real_pair[1])) if idx.size]
        step = np.empty((4, a0.size))
        y[0::2], step[0::2] = _newton_quartic(y[0::2], a0, a1, a2, a3, a4)
        np.conjugate(y[0::2], out=y[1::2])
        step[1::2] = step[0::2]
        for row, idx, z in partners:
            y[row, idx], step[row, idx] = _newton_quartic(z, a0[idx], a1[idx], a2[idx],
                                                          a3[idx], a4[idx])
        trusted = np.all(np.isfinite(y) & (step <= 1e-8 * np.abs(y)), axis=0)
        # a second step where the first was large enough to leave more than rounding
        # (close roots: the error after a step is ~ step² / separation)
        again = np.nonzero(trusted & np.any(step > 1e-11 * np.abs(y), axis=0))[0]
        if again.size:
            y[:, again], _ = _newton_quartic(y[:, again], a0[again], a1[again], a2[again],
                                             a3[again], a4[again])
    return y, trusted


def _horner(rows, x):
    """Σ rows[i] x^i for coefficient rows (d + 1, M) and points x (M,)."""
    out = rows[-1].copy()
    for i in range(rows.shape[0] - 2, -1, -1):
        out *= x
        out += rows[i]
    return out


def _bracketed_roots(rows, lo, hi, f_lo, tol=1e-10, max_steps=120, burst=3, rising=None):
    """The root in [lo, hi] of each monotone polynomial (coefficient rows (d + 1, M),
    f(lo) and f(hi) of opposite sign, or one of them zero; ``rising``: where f increases,
    default f(lo) < 0): Newton's method safeguarded by bisection inside the shrinking
    bracket. A root is done when its Newton correction is below ``tol`` times
    its bracket's scale (the corrected point is then accurate to ~ tol², i.e. to
    rounding, by quadratic convergence) or its bracket is narrower than 10⁻¹⁵ of that
    scale; the finished ones are dropped every ``burst`` steps."""
    deriv = rows[1:] * np.arange(1, rows.shape[0])[:, None]
    lower_negative = f_lo < 0 if rising is None else rising    # orientation of each bracket
    scale = np.maximum(np.abs(lo), np.abs(hi))
    width = 1e-15 * scale
    scale *= tol
    lo, hi = lo.copy(), hi.copy()
    f_hi = _horner(rows, hi)
    x = lo - f_lo * (hi - lo) / (f_hi - f_lo)         # start: the regula falsi point
    x = np.where((x >= lo) & (x <= hi), x, 0.5 * (lo + hi))
    out = np.empty_like(x)
    active = np.arange(x.size)
    f, fp, mid = np.empty_like(x), np.empty_like(x), np.empty_like(x)
    below = np.empty(x.shape, dtype=bool)
    inside = np.empty(x.shape, dtype=bool)
    for _ in range(0, max_steps, burst):
        for _ in range(burst):
            f[:] = rows[-1]                           # Horner: f and f′ in place
            fp[:] = deriv[-1]
            for i in range(rows.shape[0] - 2, -1, -1):
                f *= x
                f += rows[i]
            for i in range(deriv.shape[0] - 2, -1, -1):
                fp *= x
                fp += deriv[i]
            np.less(f, 0.0, out=below)
            np.equal(below, lower_negative, out=below)   # the root is above x
            np.copyto(lo, x, where=below)
            np.logical_not(below, out=below)
            np.copyto(hi, x, where=below)
            f /= fp                                   # the Newton correction
            np.add(lo, hi, out=mid)
            mid *= 0.5
            x -= f
            np.greater_equal(x, lo, out=inside)
            np.logical_and(inside, x <= hi, out=inside)
            np.logical_not(inside, out=inside)
            np.copyto(x, mid, where=inside)           # bisect where Newton leaves
        done = (np.abs(f) <= scale) | (hi - lo <= width)
        out[active[done]] = x[done]
        keep = ~done
        if not np.any(keep):
            return out
        active, x, lo, hi = active[keep], x[keep], lo[keep], hi[keep]
        rows, deriv = rows[:, keep], deriv[:, keep]
        lower_negative, scale, width = lower_negative[keep], scale[keep], width[keep]
        f, fp, mid = f[keep], fp[keep], mid[keep]
        below, inside = below[keep], inside[keep]
    out[active] = x
    return out


_NETWORKS = {1: (), 2: ((0, 1),), 3: ((0, 1), (1, 2), (0, 1)),
             4: ((0, 1), (2, 3), (0, 2), (1, 3), (1, 2)),
             5: ((0, 1), (3, 4), (2, 4), (2, 3), (0, 3), (0, 2), (1, 4), (1, 3), (1, 2))}


def _all_columns(x):
    """np.all(x, axis=1) for a short second axis, by folding columns (faster)."""
    out = x[:, 0].copy()
    for j in range(1, x.shape[1]):
        out &= x[:, j]
    return out


def _sort_rows(x):
    """Each row of x (N, m) ascending with NaN last; small m by a sorting network of
    column minima and maxima (much faster than np.sort along a short axis)."""
    m = x.shape[1]
    if m not in _NETWORKS:
        return np.sort(x, axis=1)
    cols = [np.where(np.isnan(x[:, j]), np.inf, x[:, j]) for j in range(m)]
    for i, j in _NETWORKS[m]:
        cols[i], cols[j] = np.minimum(cols[i], cols[j]), np.maximum(cols[i], cols[j])
    out = np.stack(cols, axis=1)
    out[out == np.inf] = np.nan
    return out


def _quadratic_real_roots(c0, c1, c2, lo, hi):
    """Real roots in [lo, hi] of c₀ + c₁x + c₂x² (rows), sorted, NaN elsewhere, shape
    (N, 2) (the stable form of the quadratic formula; the linear root where c₂ = 0)."""
    disc = c1 * c1 - 4.0 * c0 * c2
    q = -0.5 * (c1 + np.copysign(np.sqrt(disc), c1))
    x1 = np.where(c2 != 0, q / c2, -c0 / c1)
    x2 = np.where(c2 != 0, c0 / q, np.nan)
    both = np.stack([x1, x2], axis=1)
    both = np.where(((both >= lo) & (both <= hi) & (disc >= 0)[:, None]), both, np.nan)
    return _sort_rows(both)


def _cubic_real_roots(c0, c1, c2, c3, lo, hi):
    """Real roots in [lo, hi] of c₀ + c₁x + c₂x² + c₃x³ (rows of N), sorted, NaN elsewhere,
    shape (N, 3), by the trigonometric / Cardano formulas and one Newton step, and which
    rows to trust: c₃ not small against the other coefficients, every root finite and its
    Newton step below 10⁻⁸ of max(|x|, 1) (x ∈ [lo, hi] has size ~1, the caller's
    scaling), and as many roots in [lo, hi] as the signs at lo and hi allow
    (:func:`_count_agrees_with_edges`)."""
    size = np.maximum(np.maximum(np.abs(c0), np.abs(c1)), np.abs(c2))
    trusted = np.abs(c3) > 1e-6 * size
    inv = 1.0 / c3
    e2, e1, e0 = c2 * inv, c1 * inv, c0 * inv
    shift = e2 / 3.0
    P = e1 - e2 * shift                               # y³ + P y + Q, x = y − e₂/3
    Q = e0 - shift * (e1 - 2.0 * shift * shift)
    D = 0.25 * Q * Q + P * P * P / 27.0
    out = np.full((c0.size, 3), np.nan)
    # one real root (D > 0): Cardano without cancellation
    u = np.cbrt(-0.5 * Q - np.copysign(np.sqrt(np.maximum(D, 0.0)), Q))
    out[:, 0] = np.where(u != 0, u - P / (3.0 * u), 0.0) - shift
    three = np.nonzero(D <= 0)[0]
    if three.size:                                    # three real roots: trigonometric
        m = np.sqrt(np.maximum(-P[three] / 3.0, 0.0))
        m_safe = np.where(m == 0, 1.0, m)
        angle = np.arccos(np.clip(-0.5 * Q[three] / (m_safe * m_safe * m_safe), -1.0, 1.0))
        for k in range(3):
            out[three, k] = 2.0 * m * np.cos((angle - 2.0 * np.pi * k) / 3.0) - shift[three]
    # one Newton step on the original cubic
    x = out
    f = ((c3[:, None] * x + c2[:, None]) * x + c1[:, None]) * x + c0[:, None]
    fp = (3.0 * c3[:, None] * x + 2.0 * c2[:, None]) * x + c1[:, None]
    step = f / fp
    x = x - step
    found = ~np.isnan(out)
    trusted &= _all_columns(~found | (np.isfinite(x)
                                      & (np.abs(step) <= 1e-8 * np.maximum(np.abs(x), 1.0))))
    inside = (x >= lo) & (x <= hi)
    trusted &= _count_agrees_with_edges((c0, c1, c2, c3), np.logical_xor.reduce(inside, axis=1),
                                        lo, hi)
    return _sort_rows(np.where(inside, x, np.nan)), trusted


def _count_agrees_with_edges(coeffs, count_odd, lo, hi):
    """Where the number of roots found in [lo, hi] has the parity the signs of the
    polynomial (coefficient rows ``coeffs``) at lo and hi require (odd where they differ)
    and neither is zero (a root at the edge itself, which rounding may have put just
    outside the band)."""
    def at(t):
        value = coeffs[-1] * t
        for c in coeffs[-2:0:-1]:
            value += c
            value *= t
        return value + coeffs[0]
    p_lo, p_hi = at(lo), at(hi)
    return (count_odd == ((p_lo > 0) != (p_hi > 0))) & (p_lo != 0) & (p_hi != 0)


def _quartic_real_roots(c0, c1, c2, c3, c4, lo, hi, falling_only=False):
    """Real roots in [lo, hi] of Σ c_k x^k, k ≤ 4 (rows of N), sorted, NaN elsewhere,
    shape (N, 4), by Ferrari's method in real arithmetic and one Newton step, and which
    rows to trust: c₄ not small against the other coefficients, every root found finite
    with a Newton step below 10⁻⁸ of max(|x|, 1), and as many roots in [lo, hi] as the
    signs at lo and hi allow (:func:`_count_agrees_with_edges`).
    ``falling_only``: only the roots where the slope is negative."""
    size = np.maximum(np.maximum(np.abs(c0), np.abs(c1)),
                      np.maximum(np.abs(c2), np.abs(c3)))
    trusted = np.abs(c4) > 1e-6 * size
    inv = 1.0 / c4
    d4, d3, d2 = 4.0 * c4, 3.0 * c3, 2.0 * c2
    count_odd = np.zeros(c0.shape[0], dtype=bool)
    columns = []
    for x in _real_quartic_block(c0 * inv, c1 * inv, c2 * inv, c3 * inv):
        f = (((c4 * x + c3) * x + c2) * x + c1) * x + c0
        fp = ((d4 * x + d3) * x + d2) * x + c1
        f /= fp                                       # the Newton step
        x = x - f
        # a root not found (NaN) is fine; one found must have converged
        trusted &= ~(np.abs(f) > 1e-8 * np.maximum(np.abs(x), 1.0))
        inside = (x >= lo) & (x <= hi)
        count_odd ^= inside
        if falling_only:
            inside &= fp < 0
        columns.append(np.where(inside, x, np.nan))
    trusted &= _count_agrees_with_edges((c0, c1, c2, c3, c4), count_odd, lo, hi)
    return _sort_rows(np.stack(columns, axis=1)), trusted


def interval_real_roots(coeffs, lo, hi, falling_only=False):
    """Every real root in [lo, hi] of real polynomials, sorted, NaN-padded; shape (N, d).

    Exact up to rounding, for any degree d. From degree 5, Budan–Fourier's count (sign
    changes of the derivatives at lo and at hi) settles the rows with no root or exactly
    one root in the band (then [lo, hi] is its bracket). Elsewhere, between consecutive
    real roots of the derivative (found the same way, recursively; degrees ≤ 4 in closed
    form, the cubic and quartic ones polished by one Newton step, the bracketing below
    where that is not trusted) the polynomial is monotone, so each such piece of
    [lo, hi] whose ends differ in sign holds exactly one root, found by safeguarded Newton
    iteration (:func:`_bracketed_roots`) on the flat list of those pieces only. A simple
    root exactly at lo or hi is reported. A root of even multiplicity (a touch without
    sign change) may or may not be reported (the closed forms may find it, the bracketing
    does not); a pair of roots closer than the rounding of p allows to resolve (~√(ε/|p″|)
    relative) is reported to that accuracy, or not at all, or, for a complex pair that
    close to the axis, as two real roots where the computed p changes sign.

    Parameters
    ----------
    coeffs : numpy.ndarray, shape (N, d + 1)
        Ascending real coefficients (the leading ones may vanish).
    lo, hi : float
        The interval, lo < hi.
    falling_only : bool
        Only the roots where the polynomial falls through zero (from > 0 to ≤ 0); for the
        maxima of a function whose derivative has the sign of the polynomial.

    Returns
    -------
    numpy.ndarray, shape (N, d)
        Each row's real roots in [lo, hi] in increasing order, then NaN.
    """
    return interval_real_roots_rows(np.asarray(coeffs, dtype=float).T, lo, hi, falling_only)


def interval_real_roots_rows(rows, lo, hi, falling_only=False):
    """:func:`interval_real_roots` with the coefficients as rows (d + 1, N) (``rows[k]``
    the coefficient of x^k); returns (N, d)."""
    rows = np.ascontiguousarray(rows, dtype=float)
    with np.errstate(all="ignore"):
        return _interval_roots(rows, float(lo), float(hi), falling_only)


def _interval_roots(rows, lo, hi, falling_only):
    d, n = rows.shape[0] - 1, rows.shape[1]
    if d < 1:
        return np.full((n, 0), np.nan)
    if d <= 2 and not falling_only:
        c2 = rows[2] if d == 2 else np.zeros(n)
        return _quadratic_real_roots(rows[0], rows[1], c2, lo, hi)[:, :d]
    if d < 5:                         # closed forms: cheaper than counting first
        return _solved_interval_roots(rows, lo, hi, falling_only)
    # Budan–Fourier: at most V(lo) − V(hi) roots in (lo, hi], of that parity; rows with
    # none or exactly one (a sign change of p over the band) need no partition
    v_lo, f_lo, sure_lo = _sign_variations(rows, lo)
    v_hi, _, sure_hi = _sign_variations(rows, hi)
    count = v_lo - v_hi
    sure = sure_lo & sure_hi & (count <= 1)
    out = np.full((n, d), np.nan)
    one = sure & (count == 1)
    if falling_only:
        one &= f_lo > 0
    one = np.nonzero(one)[0]
    if one.size:
        out[one, 0] = _bracketed_roots(rows[:, one], np.full(one.size, lo),
                                       np.full(one.size, hi), f_lo[one])
    rest = np.nonzero(~sure)[0]
    if rest.size:
        out[rest] = _solved_interval_roots(rows[:, rest], lo, hi, falling_only)
    return out


def _sign_variations(rows, x):
    """Sign changes in p(x), p′(x), …, p⁽ᵈ⁾(x) (the Taylor coefficients of p at x, by
    repeated synthetic division), p(x), and where every one of them is clearly non-zero
    (above 10⁻⁹ of the largest, far above their rounding, ≲ d² ε (1 + |x|)^d of it for
    coefficients of comparable size; else the count is not trusted)."""
    coeffs = list(rows)
    taylor = []
    while coeffs:
        value = coeffs[-1].copy()
        quotient = [None] * (len(coeffs) - 1)
        for i in range(len(coeffs) - 2, -1, -1):
            quotient[i] = value
            value = value * x + coeffs[i]
        taylor.append(value)
        coeffs = quotient
    size = np.abs(taylor[0])
    for t in taylor[1:]:
        size = np.maximum(size, np.abs(t))
    limit = 1e-9 * size
    sure = np.abs(taylor[0]) > limit
    count = np.zeros(rows.shape[1], dtype=np.int64)
    for previous, t in zip(taylor[:-1], taylor[1:]):
        sure &= np.abs(t) > limit
        count += (previous > 0) != (t > 0)
    return count, taylor[0], sure


def _solved_interval_roots(rows, lo, hi, falling_only):
    d = rows.shape[0] - 1
    if d == 3 and not falling_only:
        roots, trusted = _cubic_real_roots(*rows, lo, hi)
        if not np.all(trusted):
            rest = ~trusted
            roots[rest] = _bracketed_interval_roots(rows[:, rest], lo, hi, False)
        return roots
    if d == 4:
        roots, trusted = _quartic_real_roots(*rows, lo, hi, falling_only)
        if not np.all(trusted):
            rest = ~trusted
            roots[rest] = _bracketed_interval_roots(rows[:, rest], lo, hi, falling_only)
        return roots
    return _bracketed_interval_roots(rows, lo, hi, falling_only)


def _bracketed_interval_roots(rows, lo, hi, falling_only):
    d, n = rows.shape[0] - 1, rows.shape[1]
    out = np.full((n, d), np.nan)
    crit = _interval_roots(rows[1:] * np.arange(1, d + 1)[:, None], lo, hi, False)
    edges = np.empty((n, d + 1))
    edges[:, 0] = lo
    edges[:, 1:-1] = np.where(np.isnan(crit), hi, crit)
    edges[:, -1] = hi
    values = np.empty_like(edges)
    values[:] = rows[-1][:, None]
    for i in range(d - 1, -1, -1):
        values *= edges
        values += rows[i][:, None]
    positive = values > 0
    # a simple root exactly at lo or hi is the sign change it is: p = 0 there counts with
    # the sign p has just outside the band (positive at lo where p falls, at hi where it
    # rises); inside, p = 0 at an edge is a multiple root (the edges are roots of p′)
    for column, outside in ((0, -1.0), (-1, 1.0)):
        zero = np.nonzero(values[:, column] == 0)[0]
        if zero.size:
            slope = _horner(rows[1:, zero] * np.arange(1, d + 1)[:, None], edges[zero, column])
            positive[zero, column] = outside * slope > 0
    change = positive[:, :-1] & ~positive[:, 1:]
    if not falling_only:
        change |= ~positive[:, :-1] & positive[:, 1:]
    point, piece = np.nonzero(change)
    if point.size:
        out[point, piece] = _bracketed_roots(rows[:, point], edges[point, piece],
                                             edges[point, piece + 1], values[point, piece],
                                             rising=~positive[point, piece])
    # pieces are in increasing order: keep the roots sorted, NaN last
    return _sort_rows(out)


__all__ = ["QuarticWorkspace", "companion_roots", "interval_real_roots",
           "interval_real_roots_rows",
           "monic_quartic_real_roots", "monic_quartic_roots", "newton_polish",
           "polyval_ascending", "quartic_roots", "quartic_roots_rows",
           "real_quartic_roots_block", "upper_root_two_real"]
