"""Closed forms at scattered design points: shared polynomial factors, Horner, in place.

A derivation (``derivations/factored.py``) writes each response of a model as
gain × Π f_j(x, y)^e_j, with x, y the design variables (spring constant k and total
damping c_eq) and small polynomial factors f_j that the responses share (their common
poles). The generated module gives the factors' coefficient tables as one kernel of the
fixed parameters, evaluated once per call. :class:`FactoredForms` compiles, for the
responses asked for, a short straight-line program of in-place ufunc calls:

* every factor once, by Horner's rule in x over rows that are polynomials in y (a factor
  equal to y is y itself; a gain is folded into a factor's table when that factor serves
  one response only);
* one reciprocal per distinct denominator, a denominator that extends another by one
  factor being that reciprocal divided once more;
* each response as its numerator factors times the reciprocal, or as another response
  times the factors it has in addition (E_P = E[ż²] × c_h(c), say).

The program runs on blocks of points that fit in cache in
:class:`symsusp.core.program.BlockRunner` (the runner of the derived band-index program
too), into preallocated registers: no temporary array is allocated per block.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from symsusp.core.program import BlockRunner

#: Points per block: a dozen registers plus the inputs and outputs of 16384 float64 values
#: (2 MiB) stay in a 4 MiB L2 cache (bench/scattered.py; 8192 and 32768 measured slower).
BLOCK_POINTS = 16384

_MUL, _ADD, _DIV, _FILL, _COPY = "mul", "add", "div", "fill", "copy"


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
    def _compile(self, names: tuple[str, ...]):
        """(program, number of buffers) for the responses ``names``.

        Operands are ``("x",)``, ``("y",)``, ``("buf", i)``, ``("out", name)`` or floats.
        """
        numerators = {n: Counter({f: e for f, e in self.plans[n][1].items() if e > 0})
                      for n in names}
        denominators = {n: frozenset((f, -e) for f, e in self.plans[n][1].items() if e < 0)
                        for n in names}
        gains = {n: self.plans[n][0] for n in names}
        # responses that are another response times extra numerator factors
        base, bases = {}, set()                   # no chains: a base is computed directly
        for n in names:
            if n in bases:
                continue
            for other in names:
                if other == n or other in base or denominators[other] != denominators[n]:
                    continue
                extra = numerators[n] - numerators[other]    # empty: a multiple of other
                if numerators[other] and not (numerators[other] - numerators[n]):
                    base[n] = (other, extra)
                    bases.add(other)
                    break
        order = [n for n in names if n not in base] + [n for n in names if n in base]
        uses = Counter()                          # responses that read each factor
        for n in names:
            own = base[n][1] if n in base else numerators[n]
            uses.update({f: 1 for f in set(own) | {f for f, _ in denominators[n]}})
        tables = dict(self.tables)
        folded = {}
        for n in order:                           # fold the gain into a single-use factor
            own = base[n][1] if n in base else numerators[n]
            scale = (self.plans[n][0] / self.plans[base[n][0]][0] if n in base
                     else self.plans[n][0])
            single = [f for f in sorted(own) if uses[f] == 1 and own[f] == 1 and f not in folded]
            if single and scale != 1.0:
                f = single[0]
                tables[f] = [[v * scale for v in row] for row in tables[f]]
                folded[f] = n
                scale = 1.0
            gains[n] = scale
        program = []
        buffers = [0]

        def new_buffer():
            buffers[0] += 1
            return ("buf", buffers[0] - 1)

        y = ("y",)
        where = {}
        needed = sorted({f for n in names for f in (base[n][1] if n in base else numerators[n])}
                        | {f for n in names for f, _ in denominators[n]})
        spare = None
        for f in needed:
            rows = tables[f]
            if rows == [[0.0, 1.0]]:
                where[f] = y
                continue
            if spare is None and any(len(r) > 1 for r in rows[:-1]):
                spare = new_buffer()
            where[f] = new_buffer()
            program += _horner(rows, ("x",), y, where[f], spare)
        # reciprocals of the denominators, smallest first, extending one another
        recips = {}
        for den in sorted({denominators[n] for n in names if denominators[n]},
                          key=lambda d: (sum(p for _, p in d), sorted(d))):
            factors = [f for f, p in sorted(den) for _ in range(p)]
            parent = max((d for d in recips if d < den), key=len, default=None)
            target = new_buffer()
            if parent is not None:
                rest = Counter(dict(den)) - Counter(dict(parent))
                src = recips[parent]
                for f in sorted(rest.elements()):
                    program.append((_DIV, src, where[f], target))
                    src = target
            elif len(factors) == 1:
                program.append((_DIV, 1.0, where[factors[0]], target))
            else:
                program.append((_MUL, where[factors[0]], where[factors[1]], target))
                for f in factors[2:]:
                    program.append((_MUL, target, where[f], target))
                program.append((_DIV, 1.0, target, target))
            recips[den] = target
        for n in order:
            out = ("out", n)
            inv = recips.get(denominators[n])
            if n in base:
                terms = [("out", base[n][0])] + [where[f] for f in sorted(base[n][1].elements())]
            else:
                terms = [where[f] for f in sorted(numerators[n].elements())]
            if inv is not None and n not in base:     # a base response has it already
                terms.append(inv)
            if gains[n] != 1.0:
                terms.append(gains[n])
            if not terms:
                program.append((_FILL, 1.0, None, out))
            elif len(terms) == 1:
                program.append((_COPY, terms[0], None, out))
            else:
                program.append((_MUL, terms[0], terms[1], out))
                for t in terms[2:]:
                    program.append((_MUL, out, t, out))
        return _drop_unit_multiplies(program), buffers[0]

    def work(self, names: Sequence[str]) -> dict:
        """Ufunc calls per point of the program for ``names``, by kind (what bounds its
        speed: each call is one pass over a block in cache)."""
        program, buffers = self._compile(tuple(names))
        kinds = Counter({_MUL: "multiplications", _ADD: "additions", _DIV: "divisions",
                         _FILL: "fills", _COPY: "copies"}[op] for op, *_ in program)
        return {**kinds, "buffers": buffers}

    # -- running ----------------------------------------------------------------------------
    def program(self, names: Sequence[str]):
        """(steps, registers) of the responses ``names`` in the step format of
        :class:`symsusp.core.program.BlockRunner`: inputs ``x`` and ``y``, outputs
        ``out_<i>`` (the i-th of ``names``), registers ``r<i>``."""
        names = tuple(names)
        if names not in self._programs:
            program, n_buffers = self._compile(names)
            ufuncs = {_MUL: "multiply", _ADD: "add", _DIV: "divide"}

            def ref(a):
                if isinstance(a, float):
                    return a
                if a[0] == "buf":
                    return f"r{a[1]}"
                if a[0] == "out":
                    return f"out_{names.index(a[1])}"
                return a[0]                                # "x" or "y"

            steps = []
            for op, a, b, out in program:
                if op == _FILL:                            # c × 1.0 broadcast into out
                    steps.append(("multiply", ref(out), a, 1.0))
                elif op == _COPY:                          # a × 1.0 is a, exactly
                    steps.append(("multiply", ref(out), ref(a), 1.0))
                else:
                    steps.append((ufuncs[op], ref(out), ref(a), ref(b)))
            self._programs[names] = (tuple(steps), n_buffers)
        return self._programs[names]

    def evaluate(self, x, y, names: Sequence[str], outputs: Mapping[str, np.ndarray],
                 check: Callable[[np.ndarray, np.ndarray, slice], None] | None = None,
                 finish: Callable[[slice], None] | None = None,
                 block: int | None = None) -> None:
        """Write the responses ``names`` at the points (x, y) into ``outputs``.

        Parameters
        ----------
        x, y : numpy.ndarray, shape (n,)
            Contiguous float64 arrays of the design variables.
        names : sequence of str
            Responses to evaluate (keys of ``plans``).
        outputs : mapping of str -> numpy.ndarray, shape (n,)
            Where each response is written.
        check : callable, optional
            ``check(x_block, y_block, sl)`` called on every block before its arithmetic
            (the validation fused into the loop: it raises on a bad block).
        finish : callable, optional
            ``finish(sl)`` called on every block after its outputs are written (while
            they are in cache).
        block : int, optional
            Points per block (default :data:`BLOCK_POINTS`, read at the call).
        """
        names = tuple(names)
        steps, registers = self.program(names)
        n = x.shape[0]
        size = max(1, min(BLOCK_POINTS if block is None else block, n))
        aliases = [f"out_{i}" for i in range(len(names))]
        runner = BlockRunner(steps, registers, {}, ("x", "y"), aliases, size)
        for start in range(0, n, size):
            sl = slice(start, min(start + size, n))
            xb, yb = x[sl], y[sl]
            if check is not None:
                check(xb, yb, sl)
            runner.run({"x": xb, "y": yb,
                        **{alias: outputs[name][sl] for alias, name in zip(aliases, names)}})
            if finish is not None:
                finish(sl)


def _drop_unit_multiplies(program):
    """Remove t = a × 1.0 where the next instruction touching t is t = t ∘ b (∘ = + or ×)
    by rewriting it to t = a ∘ b: one pass fewer (a leading coefficient of 1)."""
    program = list(program)
    i = 0
    while i < len(program):
        op, a, b, out = program[i]
        if op == _MUL and b == 1.0 and not isinstance(a, float) and a != out:
            for j in range(i + 1, len(program)):
                op2, a2, b2, out2 = program[j]
                if out in (a2, b2) or out2 == out:
                    if op2 in (_ADD, _MUL) and a2 == out and out2 == out and b2 != out:
                        program[j] = (op2, a, b2, out)
                        del program[i]
                        i -= 1
                    break
        i += 1
    return program


def _horner(rows, x, y, out, spare):
    """Program for out = Σ_i x^i row_i(y) (Horner in x, each row Horner in y)."""
    program = []
    top = len(rows) - 1
    first = True
    for i in range(top, -1, -1):
        row = rows[i]
        if first:
            program += _row(row, y, out, x_factor=x if top > 0 else None)
            first = False
        elif len(_trim(row)) == 1:
            if row[0] != 0.0:
                program.append((_ADD, out, row[0], out))
        else:
            program += _row(row, y, spare)
            program.append((_ADD, out, spare, out))
        if i and not (i == top and len(_trim(row)) == 1 and top > 0):
            program.append((_MUL, out, x, out))
    return program


def _trim(row):
    top = len(row) - 1
    while top > 0 and row[top] == 0.0:
        top -= 1
    return row[:top + 1]


def _row(row, y, out, x_factor=None):
    """Program for out = Σ_j row[j] y^j; a constant row with ``x_factor`` gives
    out = row[0] x directly (the first Horner step in x)."""
    row = _trim(row)
    if len(row) == 1:
        if x_factor is not None:
            return [(_MUL, x_factor, row[0], out)]
        return [(_FILL, row[0], None, out)]
    program = []
    top = len(row) - 1
    if row[top] == 1.0 and top == 1:
        return [(_ADD, y, row[0], out)] if row[0] != 0.0 else [(_COPY, y, None, out)]
    program.append((_MUL, y, row[top], out))
    for j in range(top - 1, 0, -1):
        if row[j] != 0.0:
            program.append((_ADD, out, row[j], out))
        program.append((_MUL, out, y, out))
    if row[0] != 0.0:
        program.append((_ADD, out, row[0], out))
    return program


__all__ = ["BLOCK_POINTS", "FactoredForms"]
