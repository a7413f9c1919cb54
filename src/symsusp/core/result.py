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
        """Plain JSON-ready data: field names as keys, SI units as documented."""
        return to_jsonable(plain(self))


#: ``dataclasses.field`` metadata of a field that ``to_dict()`` leaves out.
NOT_IN_DICT = {"to_dict": False}

__all__ = ["NOT_IN_DICT", "Result", "plain"]
