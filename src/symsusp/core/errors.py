"""The one exception type for errors a user can cause, and the checks that raise it.

Every message names the parameter, its value and the allowed range, in one line. The CLI
prints it on stderr and exits with status 2.
"""

from __future__ import annotations

import math

import numpy as np


class InputError(ValueError):
    """Bad user input: a parameter outside its allowed range, a malformed file, ..."""


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return repr(value) if isinstance(value, str) else str(value)


def require_finite(name: str, value) -> None:
    """Raise :class:`InputError` unless every element of ``value`` is a finite number."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {_fmt(value)} is not a number") from None
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].flat[0] if arr.ndim else arr
        raise InputError(f"{name} = {_fmt(float(bad))} must be a finite number")


def require_range(name: str, value, low=-math.inf, high=math.inf, *,
                  low_open: bool = True, high_open: bool = False, unit: str = "") -> None:
    """Raise :class:`InputError` unless ``low < value <= high`` (openness configurable).

    Parameters
    ----------
    name : str
        Parameter name as the user sees it (CLI flag or rig key).
    value : float or array_like
        Value(s) to check; every element must satisfy the bounds.
    low, high : float
        Bounds.
    low_open, high_open : bool
        Whether the bound itself is excluded.
    unit : str
        Unit to print after the range.
    """
    require_finite(name, value)
    arr = np.asarray(value, dtype=float)
    lo_ok = arr > low if low_open else arr >= low
    hi_ok = arr < high if high_open else arr <= high
    ok = lo_ok & hi_ok
    if not np.all(ok):
        bad = float(arr[~ok].flat[0]) if arr.ndim else float(arr)
        lb = "(" if low_open else "["
        hb = ")" if high_open else "]"
        rng = f"{lb}{_fmt(float(low))}, {_fmt(float(high))}{hb}"
        unit = f" {unit}" if unit else ""
        raise InputError(f"{name} = {_fmt(bad)} is outside the allowed range {rng}{unit}")


def require_positive(name: str, value, unit: str = "") -> None:
    """Raise :class:`InputError` unless every element of ``value`` is finite and > 0."""
    require_range(name, value, 0.0, math.inf, unit=unit, high_open=True)


def require_choice(name: str, value, choices) -> None:
    """Raise :class:`InputError` unless ``value`` is one of ``choices``."""
    if value not in choices:
        raise InputError(f"{name} = {_fmt(value)} is not one of {', '.join(map(str, choices))}")
