"""Run a generated straight-line program of in-place ufunc calls over blocks of points.

A program (e.g. :data:`symsusp.generated.harmonic.BAND_INDEX_PROGRAM`, recorded and
proved by the derivation) is a tuple of steps ``(ufunc, out, operand, ...)``: ``out`` is a
work register ``"r<i>"`` or an output name; an operand is a register, an input name, a
coefficient name or a float literal. :class:`BlockRunner` preallocates the registers once
for a block size and binds every step to its arrays, so a block costs one ufunc call per
step and no allocation; only the steps that touch the inputs or the outputs are rebound
from block to block.
"""

from __future__ import annotations

import functools
import re

import numpy as np

_REGISTER = re.compile(r"r(\d+)\Z")
_OUT_BY_KEYWORD = (np.maximum, np.minimum)     # NumPy ≥ 2.4 deprecates their positional out


@functools.lru_cache(maxsize=16)
def _parse(steps):
    """Each step as (ufunc, operands, out) with every name classified once:
    ``("r", i)`` a register, ``("v", x)`` a literal, ``("n", name)`` any other name."""
    def spec(name):
        if isinstance(name, float):
            return ("v", name)
        reg = _REGISTER.match(name)
        return ("r", int(reg.group(1))) if reg else ("n", name)

    return tuple((getattr(np, ufunc), tuple(spec(x) for x in operands), spec(out))
                 for ufunc, out, *operands in steps)


class BlockRunner:
    """A program bound to preallocated work registers of ``block_size`` elements.

    Parameters
    ----------
    steps : tuple of tuple
        The program.
    n_registers : int
        Work registers it uses.
    coefficients : dict of str to float
        Values of the coefficients it names.
    inputs, outputs : tuple of str
        Names of its array inputs and outputs.
    block_size : int
        Largest block, elements.
    """

    def __init__(self, steps, n_registers, coefficients, inputs, outputs, block_size):
        self.block_size = int(block_size)
        self.inputs, self.outputs = tuple(inputs), tuple(outputs)
        self._registers = [np.empty(self.block_size) for _ in range(n_registers)]
        self._steps = steps
        self._coefficients = {name: float(v) for name, v in coefficients.items()}
        self._bound = self._bind(self.block_size)
        self._bound_size = self.block_size

    def _bind(self, size):
        """(calls, slots): calls[i] = (ufunc, [*operands, out], keyword) (the output
        passed positionally, as a keyword costs more per call, except where NumPy wants
        the keyword); slots: (call, position, name) of every operand that is an input or
        output block."""
        registers = [r[:size] for r in self._registers]
        calls, slots = [], []

        def value(i, j, spec):
            kind, x = spec
            if kind == "r":
                return registers[x]
            if kind == "v":
                return x
            if x in self._coefficients:
                return self._coefficients[x]
            if x in self.inputs or x in self.outputs:
                slots.append((i, j, x))                   # bound per block
                return None
            raise KeyError(f"program operand {x!r} is not a register, input or coefficient")

        for i, (ufunc, operands, out) in enumerate(_parse(self._steps)):
            values = [value(i, j, spec) for j, spec in enumerate(operands)]
            values.append(value(i, len(operands), out))
            calls.append((ufunc, values, ufunc in _OUT_BY_KEYWORD))
        return calls, slots

    def run(self, arrays: dict) -> None:
        """Run the program once on blocks: ``arrays`` maps every input and output name to
        a 1-D float64 array of the same length ≤ ``block_size`` (outputs are written)."""
        size = len(arrays[self.inputs[0]])
        if size != self._bound_size:
            self._bound = self._bind(size)
            self._bound_size = size
        calls, slots = self._bound
        for i, j, name in slots:
            calls[i][1][j] = arrays[name]
        for ufunc, values, keyword in calls:
            if keyword:
                ufunc(*values[:-1], out=values[-1])
            else:
                ufunc(*values)
