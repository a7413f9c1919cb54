"""symsusp.report.mathml: LaTeX as MathML in the HTML report (no raw LaTeX left in text)."""

import ast
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from symsusp.report import latex
from symsusp.report.mathml import render_text, to_mathml

SECTIONS = Path(__file__).resolve().parents[1] / "src" / "symsusp" / "report" / "sections"
NS = "{http://www.w3.org/1998/Math/MathML}"


def _text_outside_math(html: str) -> str:
    return re.sub(r"<math\b.*?</math>|<code>.*?</code>", " ", html, flags=re.S)


def _errata_strings():
    """The printed / derived / evidence texts of every Erratum in the report sections (the
    literal parts of f-strings; their numbers are formatted values, never LaTeX)."""
    for path in sorted(SECTIONS.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "Erratum":
                for arg in node.args[2:]:
                    text = "".join(
                        v.value if isinstance(v, ast.Constant) else "1.5e-12"
                        for n in ast.walk(arg) if isinstance(n, (ast.Constant, ast.JoinedStr))
                        for v in ([n] if isinstance(n, ast.Constant) else n.values)
                        if isinstance(v, (ast.Constant, ast.FormattedValue))
                        and not (isinstance(v, ast.Constant) and not isinstance(v.value, str)))
                    yield path.stem, text


def test_fraction_and_named_subscript():
    root = ET.fromstring(to_mathml(r"P_{avg} = \frac12 c_h"))
    assert root.tag == NS + "math" and root.get("display") == "inline"
    sub = root.find(f".//{NS}msub")
    assert sub[0].text == "P"
    assert [mi.get("mathvariant") for mi in sub.iter(NS + "mi")][1:] == ["normal"] * 3
    frac = root.find(f".//{NS}mfrac")
    assert [n.text for n in frac] == ["1", "2"]
    assert ET.fromstring(to_mathml("x", display=True)).get("display") == "block"


def test_dollar_delimited_math_and_escaped_prose():
    html = render_text(r"$\tau$ < 1 & $c^2$ (it would depend on itself)")
    assert html.count("<math") == 2
    assert "&lt; 1 &amp;" in html and "(it would depend on itself)" in html


def test_undelimited_math_beside_prose():
    html = render_text(r"a = \frac{\omega^2}{\Delta} (from X/Y of eq. 42)")
    pieces = re.split(r"<math\b.*?</math>", html, flags=re.S)
    # X/Y without markup, away from math, is text
    assert html.count("<math") == 1 and pieces == ["", " (from X/Y of eq. 42)"]
    # a Python name is code; a prose-style subscript is braced and upright
    html = render_text("off by I² R_load (generated power_optimum_polynomial)")
    assert "<code>power_optimum_polynomial</code>" in html
    assert 'mathvariant="normal">l<' in html
    assert render_text("no math here: 5 Ω, 12.6 km/h") == "no math here: 5 Ω, 12.6 km/h"


def test_prose_stays_prose_beside_math():
    """What only looks unusual is text: capitals, numbers with units, hyphenated terms,
    module paths; a signed exponent stays one superscript."""
    html = str(render_text("ISO 8608 class C road, E_P at 1e−6 m³ and 0.1m, a degree−6 "
                           "polynomial in symsusp.roads.iso8608, (n/n0)^−2, R_load 490-10 Ω"))
    outside = re.sub(r"<[^>]+>", "", _text_outside_math(html))
    for words in ("ISO 8608 class C road,", "at 1e−6 m³ and 0.1m, a degree−6 polynomial in",
                  "490-10 Ω"):
        assert words in outside, words
    assert "<code>symsusp.roads.iso8608</code>" in html
    maths = [ET.fromstring(m) for m in re.findall(r"<math\b.*?</math>", html, flags=re.S)]
    assert len(maths) == 3                                   # E_P, (n/n0)^−2, R_load
    sup = maths[1].find(f".//{NS}msup")
    assert "".join(sup[1].itertext()) == "−2"
    # a command keeps its argument: \dot z is one formula
    assert render_text(r"F_b = c\,\dot z + m'\ddot z with c").count("<math") == 1


def test_no_raw_latex_in_any_erratum():
    texts = list(_errata_strings())
    assert len(texts) > 60
    for module, text in texts:
        html = str(render_text(text))
        assert "\\" not in html, (module, text)
        outside = _text_outside_math(html)
        assert not re.search(r"[$^_{}]", outside), (module, text, outside)
        for m in re.finditer(r"<math\b.*?</math>", html, flags=re.S):
            ET.fromstring(m.group())  # well-formed


@pytest.mark.parametrize("name,fragment", latex.fragments())
def test_every_derived_equation_converts(name, fragment):
    for m in latex._DISPLAY.finditer(fragment):
        mathml = to_mathml(m.group(2), display=True)
        assert "\\" not in mathml, (name, m.group(1))
        ET.fromstring(mathml)


def test_report_page_shows_no_raw_latex_in_any_text_field():
    """Every text field of a section (text, notices, table titles, columns, cells, notes,
    captions, errata, checks) goes through the MathML filter in the report template."""
    from symsusp.core.rig import DEFAULT_RIG
    from symsusp.report import _env, _fmt
    from symsusp.report.sections import Check, Erratum, Figure, Section, Table

    tex = r"$P_{avg} = \frac12 c_h$ and R_load"
    section = Section("ch0", tex, "Ch. 0", text=tex, notices=[tex],
                      figures=[Figure("f.svg", tex, "Fig. 0")],
                      tables=[Table(tex, [tex, "x"], [[tex, 1.5]], "Table 0", note=tex)],
                      errata=[Erratum("1", "differs", tex, tex, tex)],
                      checks=[Check(tex, tex, 3, 1e-12, 1e-9)])
    section.key = "ch0"
    html = _env.get_template("report.html.j2").render(
        version="0", rig=DEFAULT_RIG.as_dict(), thesis_rig=True,
        sections=[(section, None, 0.1)], bench={}, embed=lambda fig: "", fmt=_fmt,
        date="today", elapsed=1.0)
    body = html[html.find("<body>"):html.find('<h2 id="rig"')]
    outside = re.sub(r"<[^>]+>", " ", _text_outside_math(body))
    assert "\\" not in outside and "$" not in outside and "R_load" not in outside
    assert body.count("<math") >= 15
