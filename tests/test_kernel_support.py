"""symsusp.core.kernel_support: the run-time helpers every generated module imports."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from symsusp.core.kernel_support import as_output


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
