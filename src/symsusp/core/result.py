"""The common behaviour of analysis results: frozen dataclasses with ``to_dict()``.

Every public analysis returns a frozen dataclass whose fields are named in its numpydoc
docstring with their units (the pattern of python-control's ``TimeResponseData``).
``to_dict()`` gives plain JSON-ready data (NumPy arrays and scalars become lists and
floats, NaN and ±inf become None, nested results become dicts) with the field names as
keys: the keys the CLI prints. A field declared with ``metadata=NOT_IN_DICT``, such as a
solver object kept for further solves, is left out. Results that have a natural figure
add ``plot(ax=None)``, delegating to :mod:`symsusp.plotting`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from symsusp.core.errors import InputError
from symsusp.core.output import to_jsonable


def plain(value):
    """``value`` with every nested result turned into a dict (arrays kept)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.metadata.get("to_dict", True)}
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value


class Result:
    """Mixin for analysis results (frozen dataclasses)."""

    def to_dict(self) -> dict:
        """Plain JSON-ready data: field names as keys, SI units as documented; a dict
        field declared with ``metadata=keys_with_prefix("rms_")`` becomes one key per
        entry (``rms_<name>``) in its place."""
        data = to_jsonable(plain(self))
        prefixes = {f.name: f.metadata["prefix"] for f in dataclasses.fields(self)
                    if "prefix" in f.metadata}
        if not prefixes:
            return data
        out = {}
        for key, value in data.items():
            if key in prefixes:
                out.update({f"{prefixes[key]}{name}": v for name, v in value.items()})
            else:
                out[key] = value
        return out

    def to_pandas(self):
        """The result as a ``pandas.DataFrame`` (the convention of python-control's
        ``TimeResponseData.to_pandas``): one row per design point where the result holds
        arrays of designs (every array field flattened to a column; scalar fields repeated
        on every row), one row otherwise; columns are the keys of :meth:`to_dict`. Nested
        results and lists of another length are left out.

        Raises
        ------
        InputError
            pandas is not installed (``pip install 'symsusp[tables]'``).
        """
        try:
            import pandas as pd
        except ImportError:
            raise InputError("to_pandas needs pandas: pip install 'symsusp[tables]'") from None
        data = self.to_dict()
        arrays = {key: column for key, value in data.items()
                  if (column := _numeric_column(value)) is not None}
        rows = max((a.size for a in arrays.values()), default=1)
        columns = {}
        for key, value in data.items():
            if key in arrays:
                if arrays[key].size == rows:
                    columns[key] = arrays[key]
            elif not isinstance(value, (dict, list)):
                columns[key] = [np.nan if value is None else value] * rows
        return pd.DataFrame(columns)

    def arrays(self) -> dict:
        """{field: array} of the fields that hold NumPy arrays (the arrays themselves, not
        copied: what ``out=`` of the analysis that made this result overwrites)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if isinstance(getattr(self, f.name), np.ndarray)}


def output_arrays(fields, shape, out=None) -> dict:
    """{field: array of ``shape``} to write results into.

    Parameters
    ----------
    fields : sequence of str
        The outputs.
    shape : tuple of int
        Shape of the points.
    out : mapping of str -> numpy.ndarray, optional
        Arrays from an earlier call (e.g. ``result.arrays()``) to overwrite; each must be a
        writeable C-contiguous float64 array of ``shape``. Without it the arrays are views
        of one fresh allocation.

    Raises
    ------
    InputError
        An array of ``out`` is missing or of the wrong kind.
    """
    shape = tuple(shape)
    if out is None:
        block = np.empty((len(fields),) + shape)
        return {f: block[i:i + 1].reshape(shape) for i, f in enumerate(fields)}
    return {name: _checked_output(out.get(name), shape, f"out.{name}") for name in fields}


def output_array(shape, out=None, name: str = "out") -> np.ndarray:
    """The array of ``shape`` to write one result into: ``out`` (checked to be a writeable
    C-contiguous float64 array of ``shape``; ``name`` is what the error calls it), or a
    fresh one.

    Raises
    ------
    InputError
        ``out`` is of the wrong kind.
    """
    shape = tuple(shape)
    return np.empty(shape) if out is None else _checked_output(out, shape, name)


def _checked_output(a, shape, name):
    if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape
            and a.flags.c_contiguous and a.flags.writeable):
        raise InputError(f"{name} = {type(a).__name__} {getattr(a, 'shape', '')} is outside "
                         "the allowed range: a writeable C-contiguous float64 array of shape "
                         f"{shape}")
    return a


def _numeric_column(value):
    """A (nested) list of numbers and None as a flat float array (None → NaN), else None."""
    if not isinstance(value, list):
        return None
    try:
        flat = np.array(value, dtype=object).reshape(-1)
    except ValueError:                                   # ragged
        return None
    if not all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
               for v in flat):
        return None
    return np.array([np.nan if v is None else v for v in flat], dtype=float)


def keys_with_prefix(prefix: str) -> dict:
    """``dataclasses.field`` metadata of a dict field that ``to_dict()`` spreads into one
    key per entry, ``prefix + name`` (``rms_seat_acceleration``)."""
    return {"prefix": prefix}


#: ``dataclasses.field`` metadata of a field that ``to_dict()`` leaves out.
NOT_IN_DICT = {"to_dict": False}

__all__ = ["NOT_IN_DICT", "Result", "keys_with_prefix", "output_array", "output_arrays",
           "plain"]
