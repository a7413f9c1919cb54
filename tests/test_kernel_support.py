"""symsusp.core.kernel_support: the run-time helpers every generated module imports."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from symsusp.core import kernel_support
from symsusp.core.errors import InputError
from symsusp.core.kernel_support import as_output

GENERATED = Path(__file__).resolve().parent.parent / "generated"


def test_as_output_broadcasts_and_copies_partial_outputs():
    out = as_output(2.0, (3, 4), float)
    assert out.shape == (3, 4) and out.dtype == float and out.flags.writeable
    col = np.arange(3.0)[:, None]
    out = as_output(col, (3, 4), complex)
    assert out.dtype == complex and np.array_equal(out, np.broadcast_to(col, (3, 4)))
    full = np.ones((3, 4))
    assert as_output(full, (3, 4), float) is full            # already right: no copy


def test_kernel_support_does_not_import_sympy():
    code = ("import sys, symsusp.core.kernel_support, symsusp.generated.damper; "
            "sys.exit('sympy' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


@pytest.mark.parametrize("shape", [(), (7,), (20000,), (3, 5000), (100, 100), (2, 3, 1000),
                                   (10000, 1), (0,), (1, 20000)])
def test_blocks_tile_the_shape_once(shape):
    count = np.zeros(shape, dtype=int)
    for index in kernel_support.blocks(shape, 4096):
        assert len(index) == len(shape)                  # every block keeps the dimensions
        assert count[index].size <= 4096
        count[index] += 1
    assert np.all(count == 1)


def _kernels():
    for path in sorted(GENERATED.glob("*.json")):
        data = json.loads(path.read_text())
        for kname, spec in data["kernels"].items():
            yield pytest.param(path.stem, kname, spec, id=f"{path.stem}.{kname}")


@pytest.mark.parametrize("module, kernel, spec", list(_kernels()))
def test_block_evaluation_is_bit_identical_to_the_whole_array(module, kernel, spec, monkeypatch):
    """Every kernel, blocks of 257 elements vs one block: the same bits, NaN where NaN."""
    func = getattr(importlib.import_module(f"symsusp.generated.{module}"), kernel)
    rng = np.random.default_rng(99)
    n = len(spec["args"])
    # scattered points for the first argument, a broadcast column for the second and
    # scalars for the rest: every block then mixes contiguous, stride-0 and 0-d operands
    args = {}
    for i, (name, _, lo, hi) in enumerate(spec["args"]):
        shape = (1000,) if i == 0 else (3, 1) if i == 1 and n > 1 else ()
        args[name] = rng.uniform(lo, hi, shape)
    whole = func(**args)
    monkeypatch.setattr(kernel_support, "BLOCK_SIZE", 257)
    blocked = func(**args)
    whole = whole if len(spec["outputs"]) > 1 else (whole,)
    blocked = blocked if len(spec["outputs"]) > 1 else (blocked,)
    for (oname, _), a, b in zip(spec["outputs"], whole, blocked):
        assert a.shape == b.shape and a.dtype == b.dtype
        assert np.array_equal(a, b, equal_nan=True), f"{module}.{kernel}.{oname}"
        assert a.tobytes() == b.tobytes(), f"{module}.{kernel}.{oname}: not bit-identical"
    # preallocated outputs (out=): written in place, the same bits, returned as given
    out = tuple(np.full(a.shape, -1.0, dtype=a.dtype) for a in whole)
    into = func(**args, out=out if len(out) > 1 else out[0])
    into = into if len(spec["outputs"]) > 1 else (into,)
    for (oname, _), a, b, target in zip(spec["outputs"], whole, into, out):
        assert b is target and a.tobytes() == b.tobytes(), f"{module}.{kernel}.{oname}: out="


@pytest.mark.parametrize("size", [5, 40_000])          # the one-block and the blocked path
def test_out_must_be_writeable_arrays_of_the_shape(size):
    from symsusp.generated import damper
    kernel = damper.load_resistance
    data = json.loads((GENERATED / "damper.json").read_text())["kernels"]["load_resistance"]
    rng = np.random.default_rng(5)
    args = {name: rng.uniform(lo, hi, size) for name, _, lo, hi in data["args"]}
    want = kernel(**args)
    frozen = np.empty(size)
    frozen.flags.writeable = False
    for bad in (np.empty(size + 1), np.empty(size, dtype=np.float32), frozen,
                (np.empty(size), np.empty(size)), [1.0] * size):
        with pytest.raises(InputError, match="out"):
            kernel(**args, out=bad)
    out = np.empty(size)
    assert kernel(**args, out=out) is out and np.array_equal(out, want)
