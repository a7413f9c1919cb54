"""Every generated kernel against an arbitrary-precision evaluation of its SymPy source.

The source expressions are rebuilt from ``generated/<module>.json`` (written by
``make derive`` beside the kernels; ``make check-generated`` keeps it in step with a
fresh derivation), evaluated with mpmath at 40 digits, and compared with the NumPy
kernel at 50 random points drawn from each argument's sample range.
"""

from __future__ import annotations

import importlib
import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy
from numpy.typing import ArrayLike

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"
MODULES = sorted(p.stem for p in GENERATED.glob("*.json"))
N_POINTS = 50
RTOL = 1e-12


def _kernels():
    for name in MODULES:
        data = json.loads((GENERATED / f"{name}.json").read_text())
        for kname, spec in data["kernels"].items():
            yield pytest.param(name, kname, spec, id=f"{name}.{kname}")


def _sample(lo, hi, n, rng):
    if lo > 0 and hi / lo > 20:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))
    return rng.uniform(lo, hi, n)


@pytest.mark.parametrize("module, kernel, spec", list(_kernels()))
def test_kernel_matches_source(module, kernel, spec):
    rng = np.random.default_rng(12345)
    func = getattr(importlib.import_module(f"symsusp.generated.{module}"), kernel)
    symbols = [sympy.sympify(a[1]) for a in spec["args"]]
    samples = [_sample(a[2], a[3], N_POINTS, rng) for a in spec["args"]]
    result = func(**{a[0]: s for a, s in zip(spec["args"], samples)})
    outputs = result if len(spec["outputs"]) > 1 else (result,)
    mpmath.mp.dps = 40
    for (oname, srepr), got in zip(spec["outputs"], outputs):
        expr = sympy.sympify(srepr)
        ref_fn = sympy.lambdify(symbols, expr, modules="mpmath")
        ref = []
        for i in range(N_POINTS):
            val = ref_fn(*[mpmath.mpf(float(s[i])) for s in samples])
            ref.append(complex(val) if spec["complex"] else float(mpmath.re(val)))
        ref = np.array(ref)
        assert got.shape == (N_POINTS,), f"{oname}: shape {got.shape}"
        # Relative 1e-12 per element; an element near a zero crossing of an oscillating
        # output (|ref| far below the output's scale) is held to 1e-12 of that scale.
        np.testing.assert_allclose(got, ref, rtol=RTOL, atol=RTOL * np.max(np.abs(ref)),
                                   err_msg=f"{module}.{kernel} output {oname}")


@pytest.mark.parametrize("module", MODULES)
def test_outputs_broadcast(module):
    """Scalars in, shape-() arrays out; one array argument sets the shape of every output."""
    data = json.loads((GENERATED / f"{module}.json").read_text())
    mod = importlib.import_module(f"symsusp.generated.{module}")
    for kname, spec in data["kernels"].items():
        func = getattr(mod, kname)
        mids = [0.5 * (a[2] + a[3]) for a in spec["args"]]
        args = list(mids)
        args[0] = np.full((3, 1), mids[0])
        args[-1] = np.full((4,), mids[-1])
        result = func(**{a[0]: v for a, v in zip(spec["args"], args)})
        outputs = result if len(spec["outputs"]) > 1 else (result,)
        for out in outputs:
            assert out.shape == (3, 4), f"{module}.{kname}: {out.shape}"


@pytest.mark.parametrize("module", MODULES)
def test_kernels_are_keyword_only_and_typed(module):
    """Issue 9: ``def kernel(*, a: ArrayLike, ...) -> numpy.ndarray | <Name>Result``, the
    run-time helpers imported from symsusp.core.kernel_support, not copied."""
    data = json.loads((GENERATED / f"{module}.json").read_text())
    mod = importlib.import_module(f"symsusp.generated.{module}")
    assert not hasattr(mod, "_out")
    for kname, spec in data["kernels"].items():
        func = getattr(mod, kname)
        hints = func.__annotations__
        params = dict(inspect.signature(func).parameters)
        out = params.pop("out")                     # preallocated outputs, last, optional
        assert out.default is None and out.kind is inspect.Parameter.KEYWORD_ONLY, kname
        assert [p.name for p in params.values()] == [a[0] for a in spec["args"]]
        assert list(func.arg_names) == [a[0] for a in spec["args"]]
        assert all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in params.values()), kname
        assert all(hints[name] is ArrayLike for name in params), kname
        if len(spec["outputs"]) > 1:
            assert hints["return"]._fields == tuple(o[0] for o in spec["outputs"]), kname
        else:
            assert hints["return"] is np.ndarray, kname
        with pytest.raises(TypeError):
            func(*[0.5 * (a[2] + a[3]) for a in spec["args"]])


@pytest.mark.parametrize("module", MODULES + ["__init__"])
def test_no_generated_line_is_longer_than_100_characters(module):
    """Issue 9: generated code a reviewer can read, wrapped deterministically at 100."""
    lines = (GENERATED / f"{module}.py").read_text(encoding="utf-8").splitlines()
    long = [(i, len(line)) for i, line in enumerate(lines, 1) if len(line) > 100]
    assert long == [], f"generated/{module}.py: (line, length) over 100: {long[:5]}"


@pytest.mark.derivation
def test_generation_is_deterministic_under_another_hash_seed(tmp_path):
    """Every module derived under a fixed PYTHONHASHSEED writes byte-identical files.

    ``make check-generated`` (in CI) does the same under a random seed, so ``make test``
    leaves this re-derivation out; ``make test-derivation`` runs it.
    """
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run([sys.executable, "-m", "derivations", "--quiet", "--out", str(tmp_path)],
                   cwd=ROOT, env=env, check=True)
    for name in MODULES:
        for suffix in (".py", ".tex", ".json"):
            assert (tmp_path / f"{name}{suffix}").read_bytes() == \
                (GENERATED / f"{name}{suffix}").read_bytes(), f"{name}{suffix}"
