"""Sphinx glue for the symsusp documentation.

* ``mathml``: an HTML math renderer that converts every ``:math:`` role and ``math``
  directive to MathML at build time (:mod:`symsusp.report.mathml`, the converter the HTML
  report uses). The pages need no script and no network: MathML Core renders in every
  current browser.
* ``autodoc-process-docstring``: ``|x|`` (an absolute value) in a docstring stays text;
  a generated kernel's wrapped output description is joined to its line.
* :func:`derivation_rst`: the equations of ``generated/NAME.tex`` (written by
  ``make derive``) as a page of numbered displays with their notes and thesis tags
  (``conf.py`` writes ``docs/derivations/NAME.rst`` with it).
"""

from __future__ import annotations

import re

from docutils import nodes
from sphinx.locale import _
from sphinx.util.math import get_node_equation_number

from symsusp.report import latex
from symsusp.report.mathml import to_mathml


def _visit_math(self, node):
    self.body.append(str(to_mathml(node.astext())))
    raise nodes.SkipNode


def _visit_displaymath(self, node):
    self.body.append(self.starttag(node, "div", CLASS="math notranslate"))
    if node["number"]:
        number = get_node_equation_number(self, node)
        self.body.append('<span class="eqno">(%s)' % number)
        self.add_permalink_ref(node, _("Link to this equation"))
        self.body.append("</span>")
    parts = [p for p in node.astext().split("\n\n") if p.strip()]
    for part in parts:
        if "\\\\" in part and "\\begin" not in part:
            part = "\\begin{aligned}" + part + "\\end{aligned}"
        self.body.append(str(to_mathml(part, display=True)))
    self.body.append("</div>\n")
    raise nodes.SkipNode


_SECTION = re.compile(r"\\section\{(.*?)\}\\label\{sec:[^}]*\}")
_NOTE = re.compile(r"\\noindent\\emph\{Note\.\}\s*(.*)")


def _rst_inline(text: str) -> str:
    """LaTeX prose (``$...$`` math) as reStructuredText."""
    text = re.sub(r"(?<!\\)\$(.+?)(?<!\\)\$", lambda m: f":math:`{m.group(1)}`", text)
    return text.replace("--", "–")


def derivation_rst(name: str) -> list[str]:
    """reStructuredText lines for the derivation ``name`` (``generated/NAME.tex``)."""
    text = dict(latex.fragments())[name]
    lines = []
    title = _SECTION.search(text)
    if title:
        heading = re.sub(r"\\[a-z]+\{(.*?)\}", r"\1", title.group(1))
        lines += [heading, "=" * len(heading), ""]
    for m in latex._DISPLAY.finditer(text):
        label = m.group(1)[len("\\label{eq:"):-1]
        lines += [".. math::", f"   :label: {label}", ""]
        body = latex.break_equation(m.group(2).strip())  # the PDF's line breaks
        lines += ["   " + line for line in body.splitlines()] + [""]
        after = text[m.end():]
        nxt = latex._DISPLAY.search(after)
        note = _NOTE.search(after[: nxt.start() if nxt else len(after)])
        if note:
            lines += ["*Note.* " + _rst_inline(note.group(1).strip()), ""]
    return lines


_LITERAL = re.compile(r"(``.*?``)")


def escape_bars(app, what, name, obj, options, lines):
    """Docstrings write absolute values as ``|x|``; reStructuredText would read a
    substitution. Escape every ``|`` outside ``literals`` and grid tables."""
    for i, line in enumerate(lines):
        if "|" in line and not line.lstrip().startswith(("+-", "+=")):
            parts = _LITERAL.split(line)
            lines[i] = "".join(p if p.startswith("``") else re.sub(r"(?<!\\)\|", r"\\|", p)
                               for p in parts)


def join_wrapped_lines(app, what, name, obj, options, lines):
    """Generated kernels wrap a long output description onto a deeper-indented line,
    which reStructuredText reads as an unexpected block quote: join it to its line."""
    if not name.startswith("symsusp.generated."):
        return
    indent = [len(line) - len(line.lstrip()) for line in lines]
    literal = None
    i = 1
    while i < len(lines):
        prev, line = lines[i - 1], lines[i]
        if literal is not None and line.strip() and indent[i] <= literal:
            literal = None
        if prev.rstrip().endswith("::"):
            literal = indent[i - 1]
        if (literal is None and prev.strip() and line.strip() and indent[i - 1] > 0
                and indent[i] > indent[i - 1]):
            lines[i - 1] = prev.rstrip() + " " + line.strip()
            del lines[i], indent[i]
            continue
        i += 1


def setup(app):
    app.add_css_file("mathml.css")
    app.connect("autodoc-process-docstring", escape_bars, priority=100)
    app.connect("autodoc-process-docstring", join_wrapped_lines, priority=100)
    app.add_html_math_renderer("mathml", inline_renderers=(_visit_math, None),
                               block_renderers=(_visit_displaymath, None))
    return {"parallel_read_safe": True, "parallel_write_safe": True}
