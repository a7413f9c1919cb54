"""The README's Python example and its derivation walkthrough run as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


def test_readme_has_example_and_walkthrough():
    assert len(BLOCKS) >= 2
    text = README.read_text(encoding="utf-8")
    assert "make report" in text and "make test" in text


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_block_runs(index, capsys):
    exec(compile(BLOCKS[index], f"README block {index}", "exec"), {})
