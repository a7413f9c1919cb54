"""symsusp: a symbolic-numeric derivation engine for energy-regenerative suspensions.

The run-time package uses only the kernels that ``make derive`` writes into
``symsusp.generated``; it never imports SymPy.
"""

__version__ = "0.1.0"
