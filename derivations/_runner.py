"""Derive one module in a worker process (importable, so ``spawn`` workers can run it)."""

from __future__ import annotations

import importlib
import time
from pathlib import Path

from sympy.core import random as sympy_random

from symsusp.codegen import write_module


def derive_one(name: str, outdir: Path) -> tuple[str, float, list[Path]]:
    """Derive ``derivations.<name>`` and write its files into ``outdir``.

    Returns
    -------
    name : str
        The module name.
    seconds : float
        Wall time of the derivation and writing.
    paths : list of Path
        Files written.
    """
    t0 = time.perf_counter()
    # SymPy's multivariate factorisation (Wang's algorithm) draws random evaluation
    # points; the result is unique, but an unlucky draw can cost minutes. A fixed seed
    # makes the run time as reproducible as the output.
    sympy_random.seed(20261214)
    if name.startswith("model_"):
        from derivations import linear
        module = linear.derive_model(linear.load_model(name.removeprefix("model_")))
    else:
        module = importlib.import_module(f"derivations.{name}").derive()
    if module.name != name:
        raise SystemExit(f"derivations/{name}.py: derive() returned module {module.name!r}")
    return name, time.perf_counter() - t0, write_module(module, outdir)
