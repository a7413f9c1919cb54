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


def _cli_lines():
    text = README.read_text(encoding="utf-8")
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            line = line.split("#")[0].strip()
            # `symsusp reproduce` is exercised by tests/test_report.py, `symsusp explore`
            # (a server until Ctrl-C) by tests/test_explore.py
            if line.startswith("symsusp ") and " reproduce" not in line \
                    and not line.startswith("symsusp explore"):
                yield line


@pytest.mark.parametrize("line", list(_cli_lines()))
def test_readme_cli_line_runs(cli, tmp_path, line):
    import shlex
    import shutil
    for folder in ("rigs", "models"):
        shutil.copytree(README.parent / "examples" / folder, tmp_path / "examples" / folder)
    proc = cli(*shlex.split(line)[1:], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
