"""Code generator: SymPy expressions in, NumPy kernels and LaTeX out.

Only the derivations (``python -m derivations``) import this subpackage; the run-time
package never does, so ``import symsusp`` does not import SymPy.
"""

from symsusp.codegen.spec import Arg, Equation, Kernel, Module, Output
from symsusp.codegen.writer import render_latex, render_python, write_module

__all__ = [
    "Arg",
    "Equation",
    "Kernel",
    "Module",
    "Output",
    "render_latex",
    "render_python",
    "write_module",
]
