"""derivations.common.require: proof steps that survive ``python -O``."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from derivations.common import DerivationError, require

DERIVATIONS = Path(__file__).resolve().parent.parent / "derivations"
CHECKED = ("common", "control", "damper", "duffing", "harmonic", "piecewise", "spectral",
           "stochastic")


def test_require_passes_silently_and_fails_with_where_and_what():
    require(True)
    require(1 == 1, "one is one")
    with pytest.raises(DerivationError, match=r"test_derivations_common\.py:\d+ "
                       r"\(test_require_passes.*\): proof step failed: the identity; "
                       r"detail: \(1, 2\)"):
        require(1 == 2, "the identity", detail=(1, 2))
    with pytest.raises(DerivationError, match=r"proof step failed: require\(2 < 1\)"):
        require(2 < 1)                  # without a description: the source line


@pytest.mark.parametrize("name", CHECKED)
def test_no_assert_statement_in_a_derivation(name):
    tree = ast.parse((DERIVATIONS / f"{name}.py").read_text(encoding="utf-8"))
    lines = [node.lineno for node in ast.walk(tree) if isinstance(node, ast.Assert)]
    assert lines == [], f"derivations/{name}.py: assert on lines {lines} (use require)"
