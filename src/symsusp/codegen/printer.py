"""NumPy printing of right-hand sides, with deterministic common-subexpression elimination.

SymPy 1.14's ``NumPyPrinter.doprint(expr, assign_to=...)`` can drop a division, so only
right-hand sides are printed here and the template assembles the assignments.
"""

from __future__ import annotations

import sympy
from sympy.printing.numpy import NumPyPrinter


class KernelPrinter(NumPyPrinter):
    """NumPy printer that refuses constructs a kernel must not contain."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "inline": True,
                          "allow_unknown_functions": False})

    def _print_Piecewise(self, expr):  # numpy.select evaluates every branch
        raise TypeError("Piecewise is not allowed in a generated kernel; "
                        "split it into separate kernels and select at run time")


def cse_lines(exprs, prefix: str = "_x"):
    """Return ``(assignments, outputs)`` as printed source strings.

    Parameters
    ----------
    exprs : list of sympy.Expr
        The outputs.
    prefix : str
        Name prefix of the temporaries (fixed, so the output is deterministic).

    Returns
    -------
    assignments : list of (str, str)
        ``(name, rhs)`` pairs in evaluation order.
    outputs : list of str
        Printed output expressions, in terms of the temporaries.
    """
    printer = KernelPrinter()
    replacements, reduced = sympy.cse(
        [sympy.sympify(e) for e in exprs],
        symbols=sympy.numbered_symbols(prefix),
        order="canonical",
    )
    assignments = [(str(sym), printer.doprint(rhs)) for sym, rhs in replacements]
    outputs = [printer.doprint(e) for e in reduced]
    return assignments, outputs
