"""Which back end runs the loops that NumPy cannot vectorise: NumPy (the reference) or numba.

The closed forms are vectorised NumPy kernels; a few loops are sequential by nature (a
sampled-data controller's next mode depends on the state it just reached). With the
optional ``jit`` extra (``pip install symsusp[jit]``, numba) those loops run compiled;
without it, or with ``SYMSUSP_BACKEND=numpy``, they run in plain Python over the same
precomputed NumPy arrays. Both give the same numbers (tested to 1e-10 relative over a
whole run, ``tests/test_jit.py``); compiled functions are cached on disk, so only the first
run on a machine pays the compilation.

``SYMSUSP_BACKEND``: ``auto`` (default: numba if installed), ``numpy`` or ``numba`` (an
error if numba is not installed).
"""

from __future__ import annotations

import importlib.util
import os

from symsusp.core.errors import InputError

BACKENDS = ("auto", "numpy", "numba")
"""Values of the ``SYMSUSP_BACKEND`` environment variable."""


def numba_installed() -> bool:
    """numba can be imported (the ``jit`` extra is installed)."""
    return importlib.util.find_spec("numba") is not None


def backend() -> str:
    """The back end in use now: ``"numba"`` or ``"numpy"`` (read on every call, so a test or
    a notebook may switch it by setting ``SYMSUSP_BACKEND``).

    Raises
    ------
    InputError
        ``SYMSUSP_BACKEND`` is not one of :data:`BACKENDS`, or is ``numba`` without numba.
    """
    choice = os.environ.get("SYMSUSP_BACKEND", "auto").strip().lower() or "auto"
    if choice not in BACKENDS:
        raise InputError(parameter="SYMSUSP_BACKEND", value=choice,
                         detail=f"is not one of {', '.join(BACKENDS)}")
    if choice == "numpy":
        return "numpy"
    if numba_installed():
        return "numba"
    if choice == "numba":
        raise InputError("SYMSUSP_BACKEND = numba, but numba is not installed: "
                         "pip install 'symsusp[jit]', or unset SYMSUSP_BACKEND")
    return "numpy"


__all__ = ["BACKENDS", "backend", "numba_installed"]
