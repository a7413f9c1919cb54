"""Straight-line programs of in-place NumPy ufunc calls, recorded in a derivation.

A closed form that must run at a few nanoseconds per point cannot afford a NumPy
temporary per operation: every temporary is a fresh array streamed through the cache.
A :class:`Program` is the closed form written as a sequence of single ufunc calls
(``numpy.multiply(x, y, out=r3)``) on a small set of work registers that the numeric
layer preallocates once per block size and reuses from block to block. Operands are
registers, the program's array inputs, scalar coefficients (the parts of the closed form
that depend on scalar parameters only, evaluated once per call by a generated kernel),
or float literals.

The derivation records the program step by step (:meth:`Program.op`), proves it equals
the closed form by evaluating it in 50-digit arithmetic (:meth:`Program.evaluate`, with
mpmath's functions in place of the ufuncs) and emits it as a module constant
(:meth:`Program.emit`); registers are assigned by a deterministic linear scan over the
live ranges, so the emitted text depends on the recorded steps only.
"""

from __future__ import annotations

import mpmath

from derivations.common import require

#: Ufuncs a program may call, with their meaning in mpmath (the proof's arithmetic).
UFUNCS = {
    "add": lambda x, y: x + y,
    "subtract": lambda x, y: x - y,
    "multiply": lambda x, y: x * y,
    "divide": lambda x, y: x / y,
    "sqrt": mpmath.sqrt,
    "absolute": abs,
    "copysign": lambda x, y: abs(x) if y >= 0 else -abs(x),
    "maximum": max,
    "minimum": min,
    "clip": lambda x, low, high: min(max(x, low), high),
    "arctan": mpmath.atan,
    "arctanh": mpmath.atanh,
    "arctan2": mpmath.atan2,
}


class Value:
    """A value of a program: a virtual register (``index``) or a named operand."""

    def __init__(self, index: int | None = None, name: str | None = None):
        self.index, self.name = index, name


class Program:
    """A straight-line program being recorded.

    Parameters
    ----------
    inputs : sequence of str
        Names of the array inputs (flat float64 blocks at run time).
    """

    def __init__(self, inputs):
        self.inputs = tuple(inputs)
        self.steps: list[tuple[str, int, tuple]] = []     # (ufunc, out register, operands)
        self.outputs: dict[str, int] = {}
        self.coefficients: dict[str, tuple] = {}       # name -> (sympy expression, doc)
        self._registers = 0

    def input(self, name: str) -> Value:
        require(name in self.inputs, detail=name)
        return Value(name=name)

    def coefficient(self, name: str, expr, doc: str) -> Value:
        """A scalar coefficient: a SymPy expression of the scalar parameters, with its
        meaning and unit (``doc``)."""
        require(name not in self.coefficients and name not in self.inputs, detail=name)
        self.coefficients[name] = (expr, doc)
        return Value(name=name)

    def op(self, ufunc: str, *operands) -> Value:
        """Record ``out = ufunc(*operands)`` into a new virtual register."""
        require(ufunc in UFUNCS, detail=ufunc)
        out = Value(index=self._registers)
        self._registers += 1
        self.steps.append((ufunc, out.index, tuple(operands)))
        return out

    def output(self, name: str, value: Value) -> None:
        """Name the final value ``value`` (its last step writes the output array)."""
        require(value.index is not None and value.index not in self.outputs.values())
        self.outputs[name] = value.index

    # -- proof --------------------------------------------------------------------------
    def evaluate(self, inputs: dict, coefficients: dict) -> dict:
        """The outputs at one point in mpmath arithmetic (values as mpmath numbers)."""
        regs = {}

        def val(x):
            if isinstance(x, Value):
                if x.index is not None:
                    return regs[x.index]
                return inputs[x.name] if x.name in inputs else coefficients[x.name]
            return mpmath.mpf(x)

        for ufunc, out, operands in self.steps:
            regs[out] = UFUNCS[ufunc](*(val(x) for x in operands))
        return {name: regs[i] for name, i in self.outputs.items()}

    # -- emission -----------------------------------------------------------------------
    def emit(self) -> tuple[tuple, int]:
        """The program as plain data, and the number of work registers it needs.

        Every output is written by the last step that produces it, straight into the
        output block (named by the output); every other value lives in a work register
        ``r<i>``. A register is reused once its value is dead; a step may write the
        register of one of its own operands (elementwise ufuncs allow ``out`` to alias
        an input exactly).

        Returns
        -------
        steps : tuple of tuple
            ``(ufunc, out, operand, ...)``; out and register operands as ``"r<i>"`` or an
            output name, inputs and coefficients by name, literals as floats.
        n_registers : int
        """
        last_use = {}
        for i, (_, _, operands) in enumerate(self.steps):
            for x in operands:
                if isinstance(x, Value) and x.index is not None:
                    last_use[x.index] = i
        out_names = {i: name for name, i in self.outputs.items()}
        for i in out_names:
            require(i not in last_use, detail=f"output {out_names[i]} is read by a later step")
        free: list[int] = []
        physical: dict[int, int] = {}
        n_registers = 0
        emitted = []
        for i, (ufunc, out, operands) in enumerate(self.steps):
            def name(x):
                if isinstance(x, Value):
                    return f"r{physical[x.index]}" if x.index is not None else x.name
                return float(x)
            args = tuple(name(x) for x in operands)
            # registers whose value dies at this step are free for its output; the first
            # of them is taken (the call runs in place, ``a = a ∘ b``: it reads the cache
            # lines it writes, measured about half the time of writing a third array)
            dying = []
            for x in operands:
                if (isinstance(x, Value) and x.index is not None and last_use[x.index] == i
                        and physical[x.index] not in free):
                    free.append(physical[x.index])
                    dying.append(physical[x.index])
            if out in out_names:
                target = out_names[out]
            else:
                require(out in last_use, detail=f"step {i} ({ufunc}) is never used")
                if dying:
                    physical[out] = dying[0]
                    free.remove(dying[0])
                elif free:
                    free.sort()
                    physical[out] = free.pop(0)
                else:
                    physical[out] = n_registers
                    n_registers += 1
                target = f"r{physical[out]}"
            emitted.append((ufunc, target) + args)
        return tuple(emitted), n_registers
