"""Spectral integrals I = ∫_{-∞}^{∞} |B(iω)/A(iω)|² dω of rational spectra, vectorised.

Coefficient arrays are in ascending powers of s: ``a[..., i]`` multiplies ``s^i``
(``a`` has n+1 entries, ``b`` at most n). Leading axes broadcast, so one call evaluates
the integral for millions of parameter points.

Two methods:

* :func:`spectral_integral_closed_form` — the generated closed forms of
  :mod:`symsusp.generated.spectral` (degree 1 to 6, derived in ``derivations/spectral.py``).
* :func:`spectral_integral` — Åström's recursion (a Routh-table reduction, any degree),
  which also yields the Hurwitz test at no extra cost: A is Hurwitz iff every reduction
  ratio ``α_k`` is positive.

Both refuse a non-Hurwitz denominator with :class:`~symsusp.core.errors.InputError` (the
integral then diverges or the formula returns a meaningless number).
"""

from __future__ import annotations

import numpy as np

from symsusp.core.errors import InputError
from symsusp.generated import spectral as _generated

MAX_CLOSED_FORM_ORDER = _generated.MAX_ORDER


def _prepare(numerator, denominator):
    a = np.asarray(denominator, dtype=float)
    b = np.asarray(numerator, dtype=float)
    if a.ndim == 0 or a.shape[-1] < 2:
        raise InputError(f"denominator has {a.shape[-1] if a.ndim else 0} coefficient(s); "
                         "at least 2 (degree ≥ 1) are needed")
    n = a.shape[-1] - 1
    if b.ndim == 0:
        b = b[None]
    if b.shape[-1] > n:
        raise InputError(f"numerator has {b.shape[-1]} coefficients; at most {n} "
                         f"(degree ≤ {n - 1}) for a denominator of degree {n}")
    if b.shape[-1] < n:
        pad = np.zeros(b.shape[:-1] + (n - b.shape[-1],))
        b = np.concatenate([b, pad], axis=-1)
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
    a = np.broadcast_to(a, shape + (n + 1,))
    b = np.broadcast_to(b, shape + (n,))
    return b, a, n


def _reduce(b, a):
    """Åström's reduction on descending-order coefficients.

    Returns ``(integral, alpha)`` with ``alpha`` of shape (..., n): the Routh ratios.
    Each coefficient is held as its own contiguous array (the recursion then streams
    through memory instead of striding over the last axis).
    """
    n = a.shape[-1] - 1
    sign = np.sign(a[..., n])
    sign = np.where(sign == 0, 1.0, sign)
    A = [a[..., n - i] * sign for i in range(n + 1)]      # A[0] multiplies s^n
    B = [np.array(b[..., n - 1 - i], dtype=float) for i in range(n)]
    total = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]))
    alphas = []
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(n, 0, -1):
            alpha = A[0] / A[1]
            beta = B[0] / A[1]
            alphas.append(alpha)
            total = total + beta * beta / alpha
            if k == 1:
                break
            # A_next[j] = A[j+1] − α A[j+2] and B_next[j] = B[j+1] − β A[j+2] for odd j
            A_next, B_next = A[1:], B[1:]
            for j in range(1, len(A_next), 2):
                if j + 2 < len(A):
                    A_next[j] = A_next[j] - alpha * A[j + 2]
            for j in range(1, len(B_next), 2):
                if j + 2 < len(A):
                    B_next[j] = B_next[j] - beta * A[j + 2]
            A, B = A_next, B_next
    return np.pi * total, np.stack(np.broadcast_arrays(*alphas), axis=-1)


def hurwitz_margin(denominator):
    """Smallest Routh ratio α_k of each polynomial (> 0 exactly when it is Hurwitz).

    Parameters
    ----------
    denominator : array_like, shape (..., n+1)
        Coefficients in ascending powers of s (any unit).

    Returns
    -------
    numpy.ndarray, shape (...)
        ``min_k α_k`` (1/s up to the coefficient units); ≤ 0 or NaN: not Hurwitz.
    """
    a = np.asarray(denominator, dtype=float)
    _, alpha = _reduce(np.zeros(a.shape[:-1] + (a.shape[-1] - 1,)), a)
    margin = alpha.min(axis=-1)
    return np.where(np.isfinite(alpha).all(axis=-1), margin, np.nan)


def is_hurwitz(denominator):
    """True where every root of the polynomial has a negative real part."""
    margin = hurwitz_margin(denominator)
    return np.nan_to_num(margin, nan=-1.0) > 0


def _require_hurwitz(a, name):
    ok = is_hurwitz(a)
    if not np.all(ok):
        bad = np.asarray(a)[~ok][0] if np.ndim(ok) else np.asarray(a)
        coeffs = ", ".join(f"{x:.6g}" for x in bad)
        raise InputError(f"{name} = [{coeffs}] (ascending powers of s) is not Hurwitz: "
                         "the spectral integral diverges; every root must have Re < 0")


def spectral_integral(numerator, denominator, name: str = "denominator"):
    """∫_{-∞}^{∞} |B(iω)/A(iω)|² dω for any degree (Åström's recursion, vectorised).

    Parameters
    ----------
    numerator : array_like, shape (..., ≤ n)
        Coefficients of B in ascending powers of s.
    denominator : array_like, shape (..., n+1)
        Coefficients of A in ascending powers of s; A must be Hurwitz.
    name : str
        What to call the denominator in an error message.

    Returns
    -------
    numpy.ndarray, shape (...)
        The integral, in (unit of B/A)² · rad/s.

    Raises
    ------
    InputError
        If any denominator is not Hurwitz.
    """
    b, a, _ = _prepare(numerator, denominator)
    total, alpha = _reduce(b, a)
    ok = np.isfinite(alpha).all(axis=-1) & (alpha > 0).all(axis=-1)
    if not np.all(ok):
        _require_hurwitz(a, name)
    return total


def spectral_integral_closed_form(numerator, denominator, name: str = "denominator",
                                  check: bool = True):
    """The same integral from the generated closed forms (degree 1 to 6).

    Parameters
    ----------
    numerator, denominator : array_like
        As for :func:`spectral_integral`.
    name : str
        What to call the denominator in an error message.
    check : bool
        Check the Hurwitz condition (default); pass False only when it is known to hold.

    Returns
    -------
    numpy.ndarray
        The integral, in (unit of B/A)² · rad/s.
    """
    b, a, n = _prepare(numerator, denominator)
    if n > MAX_CLOSED_FORM_ORDER:
        raise InputError(f"denominator degree = {n} is outside the closed-form range "
                         f"[1, {MAX_CLOSED_FORM_ORDER}]; use spectral_integral")
    if check:
        _require_hurwitz(a, name)
    kernel = getattr(_generated, f"spectral_integral_{n}")
    return kernel(**{f"a{i}": a[..., i] for i in range(n + 1)},
                  **{f"b{i}": b[..., i] for i in range(n)})


__all__ = ["MAX_CLOSED_FORM_ORDER", "hurwitz_margin", "is_hurwitz", "spectral_integral",
           "spectral_integral_closed_form"]
