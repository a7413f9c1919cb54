"""``symsusp reproduce``: the HTML report has every section, figure and table, non-empty."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import pytest

from symsusp.report.sections import section_modules

# Thesis figures the report must regenerate and tables it must compare.
REQUIRED_FIGURES = set("""2.6 2.7 2.8 2.9 3.2 3.3 3.4 3.5 3.6 4.1 4.2 4.3 4.4 4.7 4.8 5.4 5.5
    5.6 5.7 5.13 5.14 5.15 5.21 5.22 5.23 5.24 5.25 5.26 6.3 6.4 6.5 6.6 6.9 6.10
    6.11""".split())
REQUIRED_TABLES = {"2.2", "3.1", "4.2", "5.2", "6.4"}  # 6.4: the Ch. 6 bump percentages


def _numbers(label: str) -> set[str]:
    """Figure/table numbers named in a label: 'Figs. 5.21-5.22' -> {'5.21', '5.22'}."""
    found = set(re.findall(r"\d+\.\d+", label))
    for chap, lo, hi in re.findall(r"(\d+)\.(\d+)\s*-\s*\d+\.(\d+)", label):
        found |= {f"{chap}.{n}" for n in range(int(lo), int(hi) + 1)}
    return found


class _Report(HTMLParser):
    """Collects sections, figures (with their content size) and tables (with row counts)."""

    def __init__(self):
        super().__init__()
        self.sections, self.figures, self.tables = [], [], []
        self._stack = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section":
            self.sections.append(attrs.get("data-section"))
        elif tag == "figure":
            self.figures.append({"thesis": attrs.get("data-thesis", ""), "size": 0})
            self._stack.append("figure")
        elif tag == "table" and "data-thesis" in attrs:
            self.tables.append({"thesis": attrs["data-thesis"], "rows": 0})
        elif tag == "tr" and self.tables and self._in_table:
            self.tables[-1]["rows"] += 1
        if self._stack and self._stack[-1] == "figure" and tag in ("path", "img", "use",
                                                                   "polyline", "line"):
            self.figures[-1]["size"] += 1
        if tag == "table":
            self._in_table = "data-thesis" in attrs

    def handle_endtag(self, tag):
        if tag == "figure" and self._stack:
            self._stack.pop()
        if tag == "table":
            self._in_table = False

    _in_table = False


@pytest.fixture(scope="module")
def report(thesis_report):
    """The report on the default rig (built once per session, see tests/conftest.py)."""
    parser = _Report()
    parser.feed(thesis_report.path.read_text(encoding="utf-8"))
    return thesis_report.path, thesis_report.failures, parser


def test_every_section_builds(report):
    path, failures, parsed = report
    assert failures == []
    assert parsed.sections == section_modules()


def test_figures_and_tables_present_and_non_empty(report):
    _, _, parsed = report
    assert parsed.figures and all(f["size"] > 0 for f in parsed.figures)
    assert all(t["rows"] > 1 for t in parsed.tables)
    figures = set().union(*(_numbers(f["thesis"]) for f in parsed.figures))
    tables = set().union(*(_numbers(t["thesis"]) for t in parsed.tables))
    assert REQUIRED_FIGURES - figures == set()
    assert REQUIRED_TABLES - tables == set()


def test_report_has_errata_validation_and_bench(report):
    path, _, _ = report
    html = path.read_text(encoding="utf-8")
    for anchor in ('id="errata-table"', 'id="validation-table"', 'id="bench"'):
        assert anchor in html
    assert "FAIL" not in html


def test_reproduce_cli_rejects_unknown_section(cli, tmp_path):
    proc = cli("reproduce", "--out", tmp_path, "--only", "nope")
    assert proc.returncode == 2 and "--only 'nope'" in proc.stderr
    assert not (tmp_path / "index.html").exists()


def test_latex_document_is_written(cli, tmp_path):
    proc = cli("latex", "--out", tmp_path, "--quiet")
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "symsusp-derivations.tex").read_text()
    assert text.startswith("\\documentclass") and text.rstrip().endswith("\\end{document}")
    assert "[thesis (14)]" in text


def test_the_built_page_has_unique_ids_no_raw_latex_and_prose_as_text(report):
    """issue 24, item 5: one check of the built HTML (symsusp.report.check)."""
    from symsusp.report.check import html_problems
    path, _, _ = report
    html = path.read_text(encoding="utf-8")
    assert html_problems(html) == []
    assert html.count("<svg") >= 20 and html.count("<math") >= 100
