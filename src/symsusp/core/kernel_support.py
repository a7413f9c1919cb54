"""Run-time support shared by every generated kernel (NumPy only, never SymPy).

The modules in ``symsusp.generated`` import this module instead of each carrying its own
copy of the helpers, so a reviewer reads them once, here.
"""

from __future__ import annotations

import numpy
from numpy.typing import DTypeLike


def as_output(value, shape: tuple[int, ...], dtype: DTypeLike) -> numpy.ndarray:
    """``value`` as an array of ``dtype`` and the kernel's broadcast ``shape``.

    An output that does not depend on every argument (a constant, or a function of some
    arguments only) is broadcast to the full shape and copied, so every output of a kernel
    is a writeable array of the same shape.

    Parameters
    ----------
    value : array_like
        The evaluated output expression.
    shape : tuple of int
        Broadcast shape of the kernel's arguments.
    dtype : data-type
        ``float`` or ``complex``.

    Returns
    -------
    numpy.ndarray
    """
    value = numpy.asarray(value, dtype=dtype)
    if value.shape != shape:
        value = numpy.broadcast_to(value, shape).copy()
    return value


__all__ = ["as_output"]
