"""Run-time support shared by every generated kernel (NumPy only, never SymPy).

The modules in ``symsusp.generated`` import this module instead of each carrying its own
copy of the helpers, so a reviewer reads them once, here.

Block evaluation
----------------
A generated kernel is a chain of CSE temporaries, each a full NumPy expression. Over a
large broadcast shape every temporary would be a full-size array streamed through main
memory; :func:`evaluate` instead runs the chain on blocks of about :data:`BLOCK_SIZE`
elements, so the temporaries of one block stay in cache (and NumPy's allocator hands the
same block-sized buffers back from block to block).

The results are **bit-identical** to evaluating the whole array at once: every element
goes through the same NumPy ufuncs, in the same order, on the same operand values, and
each argument keeps its own broadcasting pattern in every block (an axis of length 1 is
never sliced, so a broadcast argument still has stride 0 and a contiguous one stays
contiguous). NumPy's arithmetic loops (+, −, ×, ÷, sqrt) are correctly rounded whatever
the loop, and its transcendental loops are chosen by dtype and stride pattern, which the
blocks preserve. ``tests/test_kernel_support.py`` checks the identity on every kernel.

NaN arguments
-------------
A NaN argument is refused with an :class:`~symsusp.core.errors.InputError` naming the
argument, instead of coming back as a NaN result that looks like a number. The check runs
on each block while it is in cache, so it costs a small fraction of the chain it guards
(``bench/kernels.py``). Infinities pass: some limits are meaningful (an open circuit,
``load_resistance = inf``), and a kernel's own arithmetic decides what they give. Run-time
code that passes a NaN on purpose, as a poison for an output it will not read, says so
with :func:`nan_as_poison`.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
from collections.abc import Callable, Iterator, Sequence

import numpy
from numpy.typing import DTypeLike

from symsusp.core.errors import InputError

#: Elements per block: 8192 float64 values are 64 KiB per temporary, so the few dozen
#: temporaries a kernel keeps alive fit in a 1-4 MiB L2 cache (bench/kernels.py).
BLOCK_SIZE = 8192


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


def blocks(shape: tuple[int, ...], block_size: int | None = None) -> Iterator[tuple[slice, ...]]:
    """Index tuples that tile ``shape`` in C order, each of at most ``block_size`` elements.

    The last axes are kept whole as long as they fit in a block; the first axis that does
    not fit is cut into runs, and the axes before it are taken one index at a time (as a
    length-1 slice, so every block keeps the number of dimensions).
    """
    size = BLOCK_SIZE if block_size is None else block_size
    inner = 1
    axis = len(shape)
    while axis > 0 and inner * shape[axis - 1] <= size:
        axis -= 1
        inner *= shape[axis]
    if axis == 0:
        yield tuple(slice(None) for _ in shape)
        return
    axis -= 1                                         # the axis cut into runs
    run = max(1, size // inner)
    rest = (slice(None),) * (len(shape) - axis - 1)
    for lead in numpy.ndindex(*shape[:axis]):
        head = tuple(slice(i, i + 1) for i in lead)
        for start in range(0, shape[axis], run):
            yield head + (slice(start, start + run),) + rest


def _part(array: numpy.ndarray, index: tuple[slice, ...]) -> numpy.ndarray:
    """The block ``index`` (of the broadcast shape) of ``array``, broadcasting kept."""
    if array.ndim == 0:
        return array
    own = index[len(index) - array.ndim:]
    return array[tuple(s if n != 1 else slice(None) for s, n in zip(own, array.shape))]


def _checked_out(out, shape, dtype, n_outputs) -> tuple[numpy.ndarray, ...]:
    """``out`` (an array, or a tuple of ``n_outputs`` arrays) as a tuple, each checked to
    be a writeable array of ``shape`` and ``dtype``."""
    arrays = out if isinstance(out, (tuple, list)) else (out,)
    if len(arrays) != n_outputs:
        raise InputError(f"out = {len(arrays)} arrays is outside the allowed range: the "
                         f"kernel has {n_outputs} outputs")
    for a in arrays:
        if not (isinstance(a, numpy.ndarray) and a.shape == shape
                and a.dtype == numpy.dtype(dtype) and a.flags.writeable):
            raise InputError(f"out = {type(a).__name__} {getattr(a, 'shape', '')} is outside "
                             f"the allowed range: a writeable {numpy.dtype(dtype)} array of "
                             f"shape {shape}")
    return tuple(arrays)


_NAN_AS_POISON = contextvars.ContextVar("nan_as_poison", default=False)


@contextlib.contextmanager
def nan_as_poison():
    """Let NaN arguments through the kernels called inside the ``with`` block.

    For run-time code that fills an argument it has no value for with NaN, so that the
    outputs depending on it come back NaN and cannot be mistaken for numbers.
    """
    token = _NAN_AS_POISON.set(True)
    try:
        yield
    finally:
        _NAN_AS_POISON.reset(token)


def _argument_names(block: Callable[..., Sequence]) -> tuple[str, ...]:
    """The parameter names of a generated ``_<kernel>_block``: the kernel's arguments,
    in order (the generator writes the block with exactly those names)."""
    code = block.__code__
    return code.co_varnames[:code.co_argcount]


def _refuse_nan(names: Sequence[str], arrays: Sequence[numpy.ndarray]) -> None:
    """Raise :class:`InputError` naming the first of ``arrays`` that holds a NaN."""
    for name, array in zip(names, arrays):
        # one pass, no temporary: a NaN makes the sum NaN, real or complex (so may +inf and
        # -inf together, which the exact test then clears)
        total = array.sum()
        if total != total and numpy.isnan(array).any():
            raise InputError(parameter=name, value=math.nan, detail="must be a number "
                             "(a NaN argument is refused, not passed through)")


def evaluate(block: Callable[..., Sequence], args: Sequence, dtype: DTypeLike,
             n_outputs: int, out=None) -> tuple[numpy.ndarray, ...]:
    """Evaluate a generated kernel body over the broadcast shape of ``args``.

    Parameters
    ----------
    block : callable
        ``block(*arrays) -> tuple`` of the output expressions (the generated
        ``_<kernel>_block``; elementwise NumPy only).
    args : sequence of array_like
        The kernel's arguments, in ``kernel.arg_names`` order.
    dtype : data-type
        ``float`` or ``complex``: arguments are converted to it, outputs have it.
    n_outputs : int
        Number of outputs ``block`` returns.
    out : numpy.ndarray or tuple of numpy.ndarray, optional
        Preallocated outputs (one array, or one per output) of the broadcast shape and
        ``dtype``: written in place and returned (no full-size allocation: a fresh array
        costs its page faults on first write, about as much as a streaming pass).

    Returns
    -------
    tuple of numpy.ndarray
        The outputs, each of the broadcast shape (see the module docstring: identical to
        the whole-array evaluation to the last bit).

    Raises
    ------
    InputError
        An argument holds a NaN (named), or an array of ``out`` is not a writeable array
        of the broadcast shape and dtype.
    """
    arrays = [numpy.asarray(a, dtype=dtype) for a in args]
    shape = numpy.broadcast_shapes(*(a.shape for a in arrays))
    if out is not None:
        out = _checked_out(out, shape, dtype, n_outputs)
    # NaN check: small arguments (scalars, grid axes) once here, large ones block by block
    # while in cache (a call per argument and block would cost more than the chain)
    checked = not _NAN_AS_POISON.get()
    names = _argument_names(block)
    large = [a.size > BLOCK_SIZE for a in arrays]
    if checked:
        _refuse_nan([n for n, big in zip(names, large) if not big],
                    [a for a, big in zip(arrays, large) if not big])
    if math.prod(shape) <= BLOCK_SIZE:
        values = tuple(as_output(v, shape, dtype) for v in block(*arrays))
        if out is None:
            return values
        for target, value in zip(out, values, strict=True):
            numpy.copyto(target, value)
        return out
    outputs = out if out is not None else tuple(numpy.empty(shape, dtype=dtype)
                                                for _ in range(n_outputs))
    for index in blocks(shape):
        parts = [_part(a, index) for a in arrays]
        if checked and any(large):
            _refuse_nan([n for n, big in zip(names, large) if big],
                        [p for p, big in zip(parts, large) if big])
        for out, value in zip(outputs, block(*parts), strict=True):
            out[index] = value
    return outputs


__all__ = ["BLOCK_SIZE", "as_output", "blocks", "evaluate", "nan_as_poison"]
