"""What a derivation hands to the code generator.

A derivation module builds a :class:`Module`: kernels (functions to generate as NumPy
code) and equations (results to typeset as LaTeX). The generator never looks at how an
expression was obtained, only at the expression itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy


@dataclass(frozen=True)
class Arg:
    """One argument of a generated kernel.

    Parameters
    ----------
    symbol : sympy.Symbol
        The symbol used in the expressions.
    doc : str
        Meaning and SI unit, e.g. ``"load resistance R_load, Ω"``.
    sample : tuple of float
        Range ``(low, high)`` from which the tests draw random points.
    name : str, optional
        Python argument name; defaults to ``symbol.name``.
    """

    symbol: sympy.Symbol
    doc: str
    sample: tuple[float, float] = (0.5, 2.0)
    name: str = ""

    @property
    def pyname(self) -> str:
        return self.name or self.symbol.name


@dataclass(frozen=True)
class Output:
    """One output of a generated kernel: a name, its expression and its meaning/unit."""

    name: str
    expr: sympy.Expr
    doc: str


@dataclass(frozen=True)
class Kernel:
    """A vectorised function to generate.

    Parameters
    ----------
    name : str
        Python function name.
    summary : str
        One-line docstring summary.
    args : tuple of Arg
        Arguments, in call order.
    outputs : tuple of Output
        Outputs; one output is returned as an array, several as a named tuple.
    thesis : str
        Where the thesis prints this result (e.g. ``"eq. 14"``), or ``""``.
    complex : bool
        Evaluate in complex arithmetic (inputs cast to complex, outputs complex).
    notes : str
        Extra docstring paragraph.
    """

    name: str
    summary: str
    args: tuple[Arg, ...]
    outputs: tuple[Output, ...]
    thesis: str = ""
    complex: bool = False
    notes: str = ""

    def __post_init__(self):
        names = [a.pyname for a in self.args]
        if len(set(names)) != len(names):
            raise ValueError(f"kernel {self.name}: duplicate argument names {names}")
        allowed = {a.symbol for a in self.args}
        for out in self.outputs:
            extra = sympy.sympify(out.expr).free_symbols - allowed
            if extra:
                raise ValueError(
                    f"kernel {self.name}: output {out.name} uses symbols "
                    f"{sorted(map(str, extra))} that are not arguments"
                )


@dataclass(frozen=True)
class Equation:
    """A result to typeset: ``lhs = rhs``, with the thesis equation it corresponds to.

    Parameters
    ----------
    label : str
        LaTeX label (unique across all modules), e.g. ``"damper:c"``.
    lhs : sympy.Expr or str
        Left-hand side (a str is taken as raw LaTeX).
    rhs : sympy.Expr or str
        Right-hand side (a str is taken as raw LaTeX).
    thesis : str
        Thesis equation number(s), e.g. ``"14"``, or ``""`` for results it does not print.
    note : str
        One short sentence shown under the equation (e.g. how it differs from the print).
    """

    label: str
    lhs: object
    rhs: object
    thesis: str = ""
    note: str = ""


@dataclass
class Module:
    """Everything one derivation module yields: ``generated/<name>.py`` and ``.tex``."""

    name: str
    title: str
    doc: str
    kernels: list[Kernel] = field(default_factory=list)
    equations: list[Equation] = field(default_factory=list)
    # Extra module-level constants to emit (name -> (value, doc)); plain Python literals.
    constants: dict[str, tuple[object, str]] = field(default_factory=dict)

    def kernel(self, name: str) -> Kernel:
        for k in self.kernels:
            if k.name == name:
                return k
        raise KeyError(name)
