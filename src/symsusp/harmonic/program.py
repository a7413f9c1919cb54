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

import re

import numpy as np

_REGISTER = re.compile(r"r(\d+)\Z")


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

    def _operand(self, name, size):
        if isinstance(name, float):
            return name
        reg = _REGISTER.match(name)
        if reg:
            return self._registers[int(reg.group(1))][:size]
        if name in self._coefficients:
            return self._coefficients[name]
        if name in self.inputs or name in self.outputs:
            return None                                   # bound per block
        raise KeyError(f"program operand {name!r} is not a register, input or coefficient")

    def _bind(self, size):
        """(calls, slots): calls[i] = (ufunc, [*operands], {"out": out}); slots: (call,
        position or "out", name) of every operand that is an input or output block."""
        calls, slots = [], []
        for i, (ufunc, out, *operands) in enumerate(self._steps):
            values = []
            for j, name in enumerate(operands):
                value = self._operand(name, size)
                if value is None:
                    slots.append((i, j, name))
                values.append(value)
            target = self._operand(out, size)
            if target is None:
                slots.append((i, "out", out))
            calls.append((getattr(np, ufunc), values, {"out": target}))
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
            if j == "out":
                calls[i][2]["out"] = arrays[name]
            else:
                calls[i][1][j] = arrays[name]
        for ufunc, values, out in calls:
            ufunc(*values, **out)
