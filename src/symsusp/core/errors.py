"""The one exception type for errors a user can cause, and the checks that raise it.

Every message names the parameter, its value and the allowed range, in one line. The CLI
prints it on stderr and exits with status 2. An :class:`InputError` raised by the checks
below also carries that information as attributes (``parameter``, ``value``, ``detail``,
``bounds``, ``unit``), so the CLI can name the flag the user typed and the value as typed
without parsing the message.

Numbers are printed with enough digits to round-trip (``0.99999999`` stays
``0.99999999``, never ``1``), so a message cannot contradict itself.
"""

from __future__ import annotations

import math

import numpy as np


def format_number(value) -> str:
    """A number as text that round-trips: ``12``, ``0.95``, ``1e+300``, ``inf``.

    Integral floats below 1e15 print without a decimal point; others use ``repr`` (the
    shortest text that reads back as the same float).
    """
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    try:
        x = float(value)
    except (TypeError, ValueError):
        return repr(value)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x.is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(x)


def _fmt(value) -> str:
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, (int, float, np.integer, np.floating)):
        return format_number(value)
    return str(value)


def format_bounds(low, high, low_open=True, high_open=False) -> str:
    """The interval as text: ``(0, 1]``, ``[0, inf)``."""
    lb = "(" if low_open else "["
    hb = ")" if high_open else "]"
    return f"{lb}{format_number(low)}, {format_number(high)}{hb}"


class InputError(ValueError):
    """Bad user input: a parameter outside its allowed range, a malformed file, ...

    Parameters
    ----------
    message : str, optional
        The whole one-line message. When omitted it is composed as
        ``f"{parameter} = {value} {detail}"``.
    parameter : str, optional
        Name of the offending parameter as the raising layer knows it (an API argument
        such as ``speed``, a rig key, or a CLI flag such as ``--k-range LOW``).
    value : optional
        The offending value, in the raising layer's units (SI below the CLI).
    detail : str, optional
        What is wrong, after ``parameter = value``: ``is outside the allowed range
        (0, 1]``.
    bounds : (low, high, low_open, high_open), optional
        The allowed interval, when there is one (in the units of ``value``).
    unit : str
        Unit of ``value`` and ``bounds``.

    Attributes
    ----------
    parameter, value, detail, bounds, unit
        As given (None where not known).
    allowed : str or None
        ``bounds`` as text with the unit.
    """

    def __init__(self, message: str | None = None, *, parameter: str | None = None,
                 value=None, detail: str | None = None, bounds=None, unit: str = ""):
        if message is None:
            if parameter is None or detail is None:
                raise TypeError("InputError needs a message, or parameter and detail")
            message = f"{parameter} = {_fmt(value)} {detail}"
        super().__init__(message)
        self.parameter = parameter
        self.value = value
        self.detail = detail
        self.bounds = bounds
        self.unit = unit

    @property
    def allowed(self) -> str | None:
        """The allowed range as text (``"(0, 1]"``, with the unit), or None."""
        if self.bounds is None:
            return None
        text = format_bounds(*self.bounds)
        return f"{text} {self.unit}" if self.unit else text



class InfiniteVarianceError(InputError):
    """A response whose variance on the road at hand is infinite (it does not vanish at
    zero frequency, or does not fall off fast enough at high frequency): an analysis that
    reports several responses reports this one as missing instead of failing."""


def did_you_mean(name: str, known) -> str:
    """`` (did you mean 'gear_ratio'?)`` for a misspelt ``name`` among ``known``, else ``""``."""
    import difflib
    close = difflib.get_close_matches(str(name), [str(k) for k in known], n=1, cutoff=0.75)
    return f" (did you mean {close[0]!r}?)" if close else ""


def require_real(name: str, value) -> None:
    """Raise :class:`InputError` for a complex ``value`` (NumPy would drop its imaginary
    part with a warning, or fail with a TypeError)."""
    if np.iscomplexobj(value):
        raise InputError(parameter=name, value=value, detail="is not a real number (complex "
                         "values are refused, not truncated to their real part)")


def require_finite(name: str, value) -> None:
    """Raise :class:`InputError` unless every element of ``value`` is a finite real number."""
    require_real(name, value)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(parameter=name, value=value, detail="is not a number") from None
    if not np.all(np.isfinite(arr)):
        bad = float(arr[~np.isfinite(arr)].flat[0]) if arr.ndim else float(arr)
        raise InputError(parameter=name, value=bad, detail="must be a finite number")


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
        rng = format_bounds(float(low), float(high), low_open, high_open)
        suffix = f" {unit}" if unit else ""
        raise InputError(parameter=name, value=bad,
                         detail=f"is outside the allowed range {rng}{suffix}",
                         bounds=(float(low), float(high), low_open, high_open), unit=unit)


def require_positive(name: str, value, unit: str = "") -> None:
    """Raise :class:`InputError` unless every element of ``value`` is finite and > 0."""
    require_range(name, value, 0.0, math.inf, unit=unit, high_open=True)


def require_choice(name: str, value, choices) -> None:
    """Raise :class:`InputError` unless ``value`` is one of ``choices``."""
    if value not in choices:
        raise InputError(parameter=name, value=value,
                         detail=f"is not one of {', '.join(map(str, choices))}")


def require_integer(name: str, value, low=-math.inf, high=math.inf, unit: str = "") -> int:
    """Raise :class:`InputError` unless ``value`` is an integer in ``[low, high]``.

    Returns the value as a Python ``int``.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise InputError(parameter=name, value=value, detail="must be an integer")
    require_range(name, value, low, high, low_open=False, unit=unit)
    return int(value)
