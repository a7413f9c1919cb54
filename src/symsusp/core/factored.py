"""Closed forms at scattered design points: shared polynomial factors, Horner, in place.

A derivation (``derivations/factored.py``) writes each response of a model as
gain × Π f_j(x, y)^e_j, with x, y the design variables (spring constant k and total
damping c_eq) and small polynomial factors f_j that the responses share (their common
poles). The generated module gives the factors' coefficient tables as one kernel of the
fixed parameters, evaluated once per call. :class:`FactoredForms` compiles, for the
responses asked for, a short straight-line program of ufunc calls:

* every factor once, by Horner's rule in x over rows that are polynomials in y (a factor
  equal to y is y itself; a gain is folded into a factor's table when that factor serves
  one response only);
* one division per chain of denominators that extend one another: the reciprocal of the
  largest, the smaller ones as that reciprocal times the factors they lack
  (1/f_1 = f_3 × 1/(f_1 f_3));
* each response as its numerator factors times the reciprocal, or as another response
  times the factors it has in addition (E_P = E[ż²] × c_h(c), say);
* square roots (RMS values) written from the variance where it is computed; an RMS value
  that is a constant multiple of another one as that RMS value times √(ratio);
* a response that is a constant (no factor) filled, not computed.

The program is written in single assignment and then given registers by liveness, so that
nearly every call is in place (``a = a ∘ b``: measured about half the time of a call that
writes a third array); the others start a value from an input or write an output.

The program runs on blocks of points that fit in cache in
:class:`symsusp.core.program.BlockRunner` (the runner of the derived band-index program
too), into preallocated registers: no temporary array is allocated per block. The
finiteness check sums the first response's values of each block while they are in cache
(computed last, in a register of their own where only their square root is written).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from symsusp.core.program import BlockRunner

#: Points per block: the registers plus the inputs and outputs of 16384 float64 values
#: stay in the 2 MiB L2 cache of a core (bench/scattered.py; 8192 measured slower, 24576
#: and 32768 no faster).
BLOCK_POINTS = 16384

_MUL, _ADD, _DIV, _SQRT, _COPY = "mul", "add", "div", "sqrt", "copy"
_X, _Y = ("x",), ("y",)
_SENTINEL = "sentinel"


class FactoredForms:
    """Responses gain × Π f_j(x, y)^e_j from coefficient tables.

    Parameters
    ----------
    tables : mapping of str -> sequence of sequence of float
        ``tables[f][i][j]``: the coefficient of x^i y^j of factor ``f``.
    plans : mapping of str -> (float, sequence of (str, int))
        Each response's gain and factors with exponents (positive: numerator, negative:
        denominator).
    """

    def __init__(self, tables: Mapping[str, Sequence[Sequence[float]]],
                 plans: Mapping[str, tuple[float, Sequence[tuple[str, int]]]]):
        self.tables = {name: [[float(v) for v in row] for row in rows]
                       for name, rows in tables.items()}
        self.plans = {}
        for name, (gain, factors) in plans.items():
            exponents = Counter()
            for f, e in factors:                # a factor listed twice: exponents add
                exponents[f] += int(e)
            self.plans[name] = (float(gain), Counter({f: e for f, e in exponents.items() if e}))
        self._programs: dict = {}

    # -- compiling --------------------------------------------------------------------------
    def _compile(self, names: tuple[str, ...], values: tuple[str, ...],
                 roots: tuple[str, ...], sentinel: str | None):
        """The program for the responses ``names``: ``values`` of them written as they are,
        ``roots`` as their square root, ``sentinel`` (a root-only response) kept in the
        sentinel array.

        Returns (program, number of registers, constants): the program's instructions
        ``(op, a, b, out)`` with operands ``("x",)``, ``("y",)``, ``("buf", i)``,
        ``("out", name)``, ``("root", name)``, ``("sentinel",)`` or floats; ``constants``
        the responses that are constants, {name: value}.
        """
        numerators = {n: Counter({f: e for f, e in self.plans[n][1].items() if e > 0})
                      for n in names}
        denominators = {n: frozenset((f, -e) for f, e in self.plans[n][1].items() if e < 0)
                        for n in names}
        constants = {n: self.plans[n][0] for n in names
                     if not numerators[n] and not denominators[n]}
        names = tuple(n for n in names if n not in constants)
        base, bases = self._bases(names, numerators, denominators)
        order = [n for n in names if n not in base] + [n for n in names if n in base]
        tables, gains = self._fold_gains(order, base, numerators, denominators)

        code = _Code()
        # each factor and reciprocal emitted where it is first needed (fewer registers
        # live at once): reciprocals planned largest denominator first, one contained in a
        # larger one being that one's reciprocal times the factors it lacks
        where, recips = {}, {}

        def factor(f):
            if f not in where:
                where[f] = code.polynomial(tables[f])
            return where[f]

        parents = {}
        for den in sorted({denominators[n] for n in names if denominators[n]},
                          key=lambda d: (-sum(p for _, p in d), sorted(d))):
            mine = Counter(dict(den))
            larger = [d for d in parents if not (mine - Counter(dict(d)))]
            parents[den] = (min(larger, key=lambda d: (sum(p for _, p in d), sorted(d)))
                            if larger else None)

        def reciprocal(den):
            if den not in recips:
                parent = parents[den]
                if parent is not None:
                    value = reciprocal(parent)
                    for f in sorted((Counter(dict(parent)) - Counter(dict(den))).elements()):
                        value = code.mul(value, factor(f))
                else:
                    product = None
                    for f in sorted(Counter(dict(den)).elements()):
                        product = (factor(f) if product is None
                                   else code.mul(product, factor(f)))
                    value = code.op(_DIV, 1.0, product)
                recips[den] = value
            return recips[den]

        if sentinel in order and sentinel not in bases:     # last: checked while in cache
            order = [n for n in order if n != sentinel] + [sentinel]
        result = {}
        for n in order:
            rooted_base = base.get(n, (None, None))[0] in roots
            if (n in base and not base[n][1] and n in roots and n not in values
                    and n != sentinel and rooted_base and gains[n] > 0):
                # √(ratio × v) as √ratio × √v: the base's RMS value times a constant
                code.op(_MUL, ("root", base[n][0]), math.sqrt(gains[n]), out=("root", n))
                continue
            if n in base:
                terms = [result[base[n][0]]] + [factor(f)
                                                for f in sorted(base[n][1].elements())]
            else:
                inverse = reciprocal(denominators[n]) if denominators[n] else None
                terms = [factor(f) for f in sorted(numerators[n].elements())]
                if inverse is not None:
                    terms.append(inverse)
            if gains[n] != 1.0:
                terms.append(gains[n])
            value = terms[0]
            for t in terms[1:]:
                value = code.mul(value, t)
            if n in values:
                value = code.place(value, ("out", n))
            result[n] = value
            if n in roots:
                code.op(_SQRT, value, None, out=("root", n))
        kept = None
        if sentinel is not None and sentinel not in values and sentinel in result:
            kept = code.alias.get(result[sentinel], result[sentinel])
            if kept[0] == "v":
                code.keep(kept)
            else:                                  # x or y itself: a copy to reduce
                kept = code.place(code.op(_COPY, kept), (_SENTINEL,))
        program, registers, register = code.allocate()
        if kept is not None and kept[0] == "v":
            # the sentinel's register is the sentinel array (kept to the end)
            own = register[kept]
            program = [tuple((_SENTINEL,) if v == own else v for v in op) for op in program]
        return program, registers, constants

    def _bases(self, names, numerators, denominators):
        """({response: (base, extra factors)}, the set of bases): the responses that are
        another response (of non-zero gain, same denominator) times extra numerator
        factors, or a constant multiple of it (no extra factors). No chains: a base is
        computed directly."""
        base, bases = {}, set()
        for n in names:
            if n in bases:
                continue
            for other in names:
                if (other == n or other in base or denominators[other] != denominators[n]
                        or self.plans[other][0] == 0.0):
                    continue
                if numerators[other] and not (numerators[other] - numerators[n]):
                    base[n] = (other, numerators[n] - numerators[other])
                    bases.add(other)
                    break
        return base, bases

    def _fold_gains(self, order, base, numerators, denominators):
        """(tables, {response: gain left to multiply}): each response's gain (relative
        to its base's) folded into the table of a factor only it reads, to the power one,
        where there is one."""
        uses = Counter()                          # responses that read each factor
        for n in order:
            own = base[n][1] if n in base else numerators[n]
            uses.update({f: 1 for f in set(own) | {f for f, _ in denominators[n]}})
        tables = dict(self.tables)
        folded = set()
        gains = {}
        for n in order:
            own = base[n][1] if n in base else numerators[n]
            scale = (self.plans[n][0] / self.plans[base[n][0]][0] if n in base
                     else self.plans[n][0])
            single = [f for f in sorted(own) if uses[f] == 1 and own[f] == 1 and f not in folded]
            if single and scale != 1.0:
                f = single[0]
                tables[f] = [[v * scale for v in row] for row in tables[f]]
                folded.add(f)
                scale = 1.0
            gains[n] = scale
        return tables, gains

    def work(self, names: Sequence[str], roots: Sequence[str] = ()) -> dict:
        """Ufunc calls per point of the program for ``names`` (``roots``: those written as
        square roots only), by kind (what bounds its speed: each call is one pass over a
        block in cache)."""
        names, roots = tuple(names), tuple(roots)
        steps, registers, constants = self.program(
            names, tuple(n for n in names if n not in roots), roots)
        kinds = Counter({"multiply": "multiplications", "add": "additions",
                         "divide": "divisions", "sqrt": "square_roots"}[step[0]]
                        for step in steps if not (step[0] == "multiply" and step[3] == 1.0))
        copies = sum(step[0] == "multiply" and step[3] == 1.0 for step in steps)
        if copies:
            kinds["copies"] = copies
        if constants:
            kinds["fills"] = len(constants)
        return {**kinds, "buffers": registers}

    # -- running ----------------------------------------------------------------------------
    def program(self, names: Sequence[str], values: Sequence[str] | None = None,
                roots: Sequence[str] = (), sentinel: bool = False):
        """(steps, registers, constants) of the responses ``names`` in the step format of
        :class:`symsusp.core.program.BlockRunner`.

        Inputs ``x`` and ``y``; outputs ``out_<i>`` (the value of the i-th of ``names``,
        if it is in ``values``: default all), ``root_<i>`` (its square root, if it is in
        ``roots``) and, with ``sentinel`` and the first response not in ``values``,
        ``sentinel`` (that response's values, for the finiteness check); registers
        ``r<i>``; ``constants``: {i: value} of the responses that are constants (filled by
        the caller, not computed).
        """
        names = tuple(names)
        values = names if values is None else tuple(values)
        roots = tuple(roots)
        key = (names, values, roots, sentinel)
        if key not in self._programs:
            first = names[0] if sentinel and names and names[0] not in values else None
            program, n_registers, constants = self._compile(names, values, roots, first)
            ufuncs = {_MUL: "multiply", _ADD: "add", _DIV: "divide", _SQRT: "sqrt"}

            def ref(a):
                if isinstance(a, float):
                    return a
                kind = a[0]
                if kind == "buf":
                    return f"r{a[1]}"
                if kind in ("out", "root"):
                    return f"{kind}_{names.index(a[1])}"
                return kind                                # "x", "y" or "sentinel"

            steps = []
            for op, a, b, out in program:
                if op == _COPY:                            # a × 1.0 is a, exactly
                    steps.append(("multiply", ref(out), ref(a), 1.0))
                elif op == _SQRT:
                    steps.append(("sqrt", ref(out), ref(a)))
                else:
                    steps.append((ufuncs[op], ref(out), ref(a), ref(b)))
            self._programs[key] = (tuple(steps), n_registers,
                                   {names.index(n): v for n, v in constants.items()})
        return self._programs[key]

    def evaluate(self, x, y, names: Sequence[str], outputs: Mapping[str, np.ndarray],
                 check: Callable[[np.ndarray, np.ndarray, slice], None] | None = None,
                 finish: Callable[[slice], None] | None = None,
                 block: int | None = None, roots: Mapping[str, np.ndarray] | None = None,
                 nonfinite: Callable[[slice], None] | None = None) -> None:
        """Write the responses ``names`` at the points (x, y) into ``outputs`` (and square
        roots into ``roots``).

        Parameters
        ----------
        x, y : numpy.ndarray, shape (n,)
            Contiguous float64 arrays of the design variables.
        names : sequence of str
            Responses to evaluate (keys of ``plans``).
        outputs : mapping of str -> numpy.ndarray, shape (n,)
            Where each response's value is written (each of ``names`` must be in
            ``outputs``, in ``roots`` or in both).
        check : callable, optional
            ``check(x_block, y_block, sl)`` called on every block before its arithmetic
            (the validation fused into the loop: it raises on a bad block).
        finish : callable, optional
            ``finish(sl)`` called on every block after its outputs are written (while
            they are in cache).
        block : int, optional
            Points per block (default :data:`BLOCK_POINTS`, read at the call).
        roots : mapping of str -> numpy.ndarray, shape (n,), optional
            Where the square root of a response is written (an RMS value from its
            variance), computed from the value where it is computed.
        nonfinite : callable, optional
            ``nonfinite(sl)`` called on a block where the values of the first response
            of ``names`` do not sum to a finite number (a NaN, an infinity or an overflow
            in the block; it should raise). The sum is taken in the block loop, on the
            values themselves (also where only their root is written).
        """
        names = tuple(names)
        roots = {} if roots is None else {n: roots[n] for n in names if n in roots}
        values = tuple(n for n in names if n in outputs)
        steps, registers, constants = self.program(names, values, tuple(roots),
                                                   sentinel=nonfinite is not None)
        n = x.shape[0]
        size = max(1, min(BLOCK_POINTS if block is None else block, n))
        slots = {}
        fills = []
        for i, name in enumerate(names):
            if name not in outputs and name not in roots:
                raise KeyError(f"response {name!r} has neither an output nor a root")
            if i in constants:
                value = constants[i]
                fills += [(outputs[name], value)] if name in outputs else []
                fills += [(roots[name], float(np.sqrt(value)))] if name in roots else []
                continue
            if name in outputs:
                slots[f"out_{i}"] = outputs[name]
            if name in roots:
                slots[f"root_{i}"] = roots[name]
        scratch = None
        if nonfinite is not None and names and names[0] not in outputs:
            scratch = np.empty(size)
            if 0 in constants:
                fills.append((None, constants[0]))          # the scratch, per block
        runner = BlockRunner(steps, registers, {}, ("x", "y"),
                             tuple(slots) + ((_SENTINEL,) if scratch is not None and
                                             0 not in constants else ()), size)
        arrays = {}
        for start in range(0, n, size):
            sl = slice(start, min(start + size, n))
            xb, yb = x[sl], y[sl]
            if check is not None:
                check(xb, yb, sl)
            arrays["x"], arrays["y"] = xb, yb
            for alias, array in slots.items():
                arrays[alias] = array[sl]
            if scratch is not None:
                arrays[_SENTINEL] = scratch[:sl.stop - start]
            runner.run(arrays)
            for array, value in fills:
                (arrays[_SENTINEL] if array is None else array[sl]).fill(value)
            if nonfinite is not None and names:
                first = arrays[_SENTINEL] if scratch is not None else outputs[names[0]][sl]
                if not np.isfinite(np.add.reduce(first)):
                    nonfinite(sl)
            if finish is not None:
                finish(sl)


class _Code:
    """A straight-line program in single assignment (values ``("v", i)``), then given
    registers by liveness."""

    def __init__(self):
        self.ops = []
        self.count = 0
        self.kept = set()
        self.alias = {}                  # a value placed in an array: that array

    def op(self, kind, a, b=None, out=None):
        a, b = self.alias.get(a, a), self.alias.get(b, b)
        if out is None:
            out = ("v", self.count)
            self.count += 1
        self.ops.append([kind, a, b, out])
        return out

    def mul(self, a, b):
        if isinstance(b, float) and b == 1.0:
            return a
        if isinstance(a, float) and a == 1.0:
            return b
        return self.op(_MUL, a, b)

    def add(self, a, b):
        if isinstance(b, float) and b == 0.0:
            return a
        return self.op(_ADD, a, b)

    def keep(self, value):
        """Keep ``value`` in its register to the end of the program."""
        self.kept.add(self.alias.get(value, value))

    def place(self, value, target):
        """``value`` written to the array ``target``: the instruction that computes it
        writes there, later ones read it there (a copy where it is an input or is in
        another array already)."""
        value = self.alias.get(value, value)
        if value[0] != "v":
            return self.op(_COPY, value, None, out=target)
        for op in self.ops:
            for j in (1, 2, 3):
                if op[j] == value:
                    op[j] = target
        self.alias[value] = target
        return target

    def polynomial(self, rows):
        """The value Σ_i x^i row_i(y) (Horner in x, each row Horner in y)."""
        rows = [_trim(r) for r in rows]
        top = len(rows) - 1
        while top > 0 and rows[top] == [0.0]:
            top -= 1
        acc = self.row(rows[top])
        for i in range(top - 1, -1, -1):
            acc = self.mul(_X, acc) if isinstance(acc, float) else self.mul(acc, _X)
            row = rows[i]
            acc = self.add(acc, self.row(row) if len(row) > 1 else row[0])
        if isinstance(acc, float):                         # a constant factor
            acc = self.op(_MUL, acc, 1.0)
        return acc

    def row(self, row):
        """The value Σ_j row[j] y^j (a float for a constant row)."""
        if len(row) == 1:
            return row[0]
        top = len(row) - 1
        acc = self.mul(_Y, row[top])
        for j in range(top - 1, -1, -1):
            acc = self.add(acc, row[j])
            if j:
                acc = self.mul(acc, _Y)
        return acc

    def allocate(self):
        """(program, number of registers, register of each value): every value
        ``("v", i)`` given a register ``("buf", r)``, the register of an operand read for
        the last time where there is one (the call is then in place)."""
        def virtual(v):
            return isinstance(v, tuple) and v[0] == "v"

        last = {}
        for i, (kind, a, b, out) in enumerate(self.ops):
            for v in (a, b):
                if virtual(v):
                    last[v] = i
        for v in self.kept:
            last[v] = len(self.ops)
        register, free, count, program = {}, [], 0, []
        for i, (kind, a, b, out) in enumerate(self.ops):
            dying = {v for v in (a, b) if virtual(v) and last[v] == i}
            if kind in (_MUL, _ADD) and b in dying and a not in dying:
                a, b = b, a                            # in place on the first operand
            ra = register[a] if virtual(a) else a
            rb = register[b] if virtual(b) else b
            if virtual(out):
                if a in dying:
                    target = register[a]
                elif b in dying:
                    target = register[b]
                elif free:
                    target = free.pop()
                else:
                    target = ("buf", count)
                    count += 1
                register[out] = target
            else:
                target = out
            for v in dying:
                if register[v] != target:
                    free.append(register[v])
            if virtual(out) and out not in last:       # never read
                free.append(target)
            program.append((kind, ra, rb, target))
        return program, count, register


def _trim(row):
    top = len(row) - 1
    while top > 0 and row[top] == 0.0:
        top -= 1
    return list(row[:top + 1])


__all__ = ["BLOCK_POINTS", "FactoredForms"]
