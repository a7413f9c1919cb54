"""The LaTeX export (symsusp.report.latex): long equations broken into lines that fit."""

import re
import shutil
import subprocess
from collections import Counter

import pytest

from symsusp.report import latex

_LAYOUT = re.compile(r"\\begin\{split\}|\\end\{split\}|\\\\|&|\\quad|\\times|\{\}|\\Bigm/"
                     r"|\\Big[lr](\(|\)|\[|\]|\\\{|\\\}|\||\.)|\\left.|\\right.|[()\[\]|]")


def _atoms(tex: str) -> Counter:
    """Symbols, numbers and operators of ``tex`` without layout, delimiters and ``1/``."""
    tex = re.sub(r"\\frac\{1\}", "", _LAYOUT.sub(" ", tex))
    tex = re.sub(r"\\frac", "", tex)
    return Counter(re.findall(r"\\[A-Za-z]+|[A-Za-z0-9']|[-+=^_*]", tex))


def _displays():
    for _, text in latex.fragments():
        for m in latex._DISPLAY.finditer(text):
            yield m.group(1), m.group(2).strip()


def test_open_fraction_and_parentheses_are_identities():
    assert latex._open(r"\frac{a + b}{c}") == [r"\frac{1}{c}", r"\Bigl[", "a", "+", "b",
                                                r"\Bigr]"]
    assert latex._open(r"\left(x - y\right)^{2}") == [r"\Bigl(", "x", "-", "y", r"\Bigr)^{2}"]
    assert latex._open(r"\left(x\right) \left(y\right)") is None  # two factors
    assert latex._items(r"a \left(b + c\right) - \frac{d}{e + f}") == [
        "a", r"\left(b + c\right)", "-", r"\frac{d}{e + f}"]


def test_short_equations_are_unchanged_and_long_ones_split():
    broken = 0
    for label, body in _displays():
        out = latex.break_equation(body)
        if latex._width(body) <= latex.DISPLAY_WIDTH:
            assert out == body, label
        broken += out != body
        for line in out.split("\\\\\n"):
            line = re.sub(r"\\(begin|end)\{split\}|\\qquad \\text\{\[thesis [^}]*\]\}", "", line)
            assert latex._width(line) <= latex.DISPLAY_WIDTH, (label, line)
    assert broken >= 5  # I5, I6, the sign of dE_P/dc, P_inst, Q_{a^2}, ...


def test_breaking_keeps_every_symbol_and_the_thesis_tag():
    for label, body in _displays():
        out = latex.break_equation(body)
        assert _atoms(out) == _atoms(body), label
        tag = re.search(r"\\text\{\[thesis [^}]*\]\}", body)
        if tag:
            assert out.count(tag.group()) == 1, label


def test_document_keeps_every_label():
    doc = latex.document()
    labels = re.findall(r"\\label\{(eq:[^}]*)\}", "".join(t for _, t in latex.fragments()))
    assert labels and all(doc.count(rf"\label{{{x}}}") == 1 for x in labels)


def test_overfull_boxes_are_read_from_the_log():
    log = ("Overfull \\hbox (17.72998pt too wide) detected at line 260\n[]\n"
           "Overfull \\hbox (4.4866pt too wide) in paragraph at lines 130--132\n"
           "Underfull \\hbox (badness 10000) in paragraph\n")
    assert latex.overfull_boxes(log) == ["Overfull \\hbox (17.72998pt too wide) detected at "
                                         "line 260"]
    assert len(latex.overfull_boxes(log, limit=1.0)) == 2


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
def test_pdf_has_no_overfull_box_wider_than_5pt(tmp_path):
    path = latex.write(tmp_path)
    for _ in range(2):
        proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error",
                               path.name], cwd=tmp_path, capture_output=True, text=True,
                              timeout=120)
        assert proc.returncode == 0, proc.stdout[-2000:]
    log = (tmp_path / "symsusp-derivations.log").read_text(errors="replace")
    assert latex.overfull_boxes(log, limit=5.0) == []
