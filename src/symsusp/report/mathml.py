"""LaTeX to MathML at build time, so the HTML report (and the docs) show math as math.

MathML Core renders in every current browser without scripts or a network, so the report
stays one self-contained file. The conversion is done by ``latex2mathml`` (pure Python).

Two entry points:

* :func:`to_mathml` converts one LaTeX formula.
* :func:`render_text` converts a string that mixes prose and math, the way the errata of
  the report sections are written: ``$...$`` marks math where present; otherwise only
  what carries math markup (a backslash command, a sub- or superscript, braces) is math,
  together with the operators, numbers and single-letter symbols that join it to the next
  piece of math (``a = \\frac{1}{2} c_h``); everything else stays prose: words in capitals
  (ISO), numbers with their units (1e−6 m³, 0.1 m), hyphenated terms (degree−6). A
  Python name (``power_optimum_polynomial``), a dotted module path
  (``symsusp.roads.iso8608``) or a file path is set as code; a function written by name
  before its arguments (``atan2(y, x)``) is set upright.

Both return :class:`markupsafe.Markup`, so jinja2's autoescaping leaves the MathML alone;
every piece of prose is HTML-escaped.
"""

from __future__ import annotations

import re

from latex2mathml.converter import convert
from markupsafe import Markup, escape

# A multi-letter subscript is a name (R_load, m_eq): upright, and braced when written
# without braces (``R_load`` would otherwise be R_l·o·a·d).
_BARE_SUBSCRIPT = re.compile(r"_([A-Za-z]{2,})")
_NAME_SUBSCRIPT = re.compile(r"_\{([A-Za-z]{2,})\}")
_MARKUP = re.compile(r"\\[A-Za-z]+|[_^]")
_MATH_TOKEN = re.compile(r"\\|[_^{}]")
# What joins two pieces of math: an operator, a number, a single (Latin or Greek) letter,
# a short quotient or sum of symbols.
_OPERATOR = re.compile(r"^[=+\-−·×/<>≤≥≈∝∼|()\[\]]+$")
_LETTER = re.compile(r"^[(\[]*[A-Za-zΑ-Ωα-ω][)\]]*$")
_SYMBOLS = r"[A-Za-zΑ-Ωα-ω0-9]{1,2}"
_FORMULA = re.compile(rf"^[(\[]*{_SYMBOLS}(?:[/·×*+−-]{_SYMBOLS})+[)\]]*$")   # w/V, n/n0
# A dotted module path (symsusp.roads.iso8608): code; its first part has three letters or more.
_DOTTED = re.compile(r"^([(\[]*)([A-Za-z_][A-Za-z0-9_]{2,}(?:\.[A-Za-z_][A-Za-z0-9_]*)+)"
                     r"([.,;:)\]]*)$")
# A command at the end of a token, whose argument is the next token (``\dot z``).
_OPEN_COMMAND = re.compile(r"\\[A-Za-z]+$")
# A file path (examples/rigs/passenger_car.toml): code.
_PATH = re.compile(r"^([(\[]*)((?:[\w.-]+/)*[\w-]+\.(?:toml|csv|json|py|md|svg|png|html|"
                   r"parquet|txt|erd))([.,;:)\]]*)$")
# A function written by name before its argument list (atan2(y, x)): upright, one name.
_FUNCTION = re.compile(r"(?<![\\A-Za-z_{])(atan2|atan|arctan|asin|acos|sinh|cosh|tanh|erfc|"
                       r"erf|sign|sgn|max|min|Re|Im)(?=\()")
# A signed number as a sub- or superscript (x^−2, 10^-6): braced, so it stays one script.
_SIGNED_SCRIPT = re.compile(r"([_^])([−-]\d+(?:\.\d+)?)")
# Words that are prose even though short; math function names are never prose.
_SHORT_WORDS = {"as", "at", "of", "to", "in", "on", "or", "is", "it", "by", "if", "be", "no",
                "an", "so", "eq", "vs", "ch", "do", "up", "we"}
_MATH_WORDS = {"sin", "cos", "tan", "exp", "log", "atan", "asin", "det", "arg", "dt", "dz"}
_PROSE = re.compile(r"""^[(\["']*([A-Za-z][a-z]*(?:-[A-Za-z]+)*|[A-Z][a-z]+[A-Za-z]*)"""
                    r"""(?:'s)?[.,;:)\]"']*$""")
_NUMBER = re.compile(r"^[(\[]*[\d.,;:–-]+(e[-+]?\d+)?[.,;:)\]×]*$")
_SHORT = re.compile(r"^[(\[]*([A-Za-z][a-z]|a)[.,;:)\]]*$")
# A Python name (``power_optimum_polynomial``, ``spectral_integral_5``): code, not math.
_CODE = re.compile(r"^([(\[]*)([A-Za-z]{3,}(?:_(?:[A-Za-z]{2,}[A-Za-z0-9]*|\d+))+)([.,;:)\]]*)$")


def _prepare(tex: str) -> str:
    tex = _SIGNED_SCRIPT.sub(lambda m: m.group(1) + "{" + m.group(2) + "}", tex)
    if "\\" not in tex:  # prose-style math (``R_load``); in LaTeX ``k_ek_t`` is k_e k_t
        tex = _BARE_SUBSCRIPT.sub(lambda m: "_{" + m.group(1) + "}", tex)
    tex = _NAME_SUBSCRIPT.sub(lambda m: r"_{\mathrm{" + m.group(1) + "}}", tex)
    # latex2mathml sets \operatorname's letters as separate italic identifiers
    tex = tex.replace(r"\operatorname{", r"\mathrm{")
    return _FUNCTION.sub(lambda m: r"\mathrm{" + m.group(1) + "}", tex)


def to_mathml(tex: str, display: bool = False) -> Markup:
    """One LaTeX formula as a MathML ``<math>`` element.

    Parameters
    ----------
    tex : str
        The formula, without ``$`` delimiters.
    display : bool
        Block (``display="block"``) instead of inline.

    Returns
    -------
    Markup
        The ``<math>`` element.

    Examples
    --------
    >>> print(to_mathml(r"\\frac12 c_h"))  # doctest: +ELLIPSIS
    <math ...><mrow><mfrac><mn>1</mn><mn>2</mn></mfrac><msub><mi>c</mi><mi>h</mi></msub>...</math>
    """
    try:
        return Markup(convert(_prepare(tex.strip()), display="block" if display else "inline"))
    except Exception:      # noqa: BLE001 - latex2mathml raises many types; text is shown as is
        return Markup("<code>%s</code>") % tex.strip()


def _top_level_tokens(text: str) -> list[str]:
    """``text`` split at whitespace outside braces, the whitespace kept as tokens."""
    tokens, depth, start = [], 0, 0
    for i, c in enumerate(text):
        depth += {"{": 1, "}": -1}.get(c, 0)
        if c.isspace() and depth == 0:
            if start < i:
                tokens.append(text[start:i])
            tokens.append(c)
            start = i + 1
    if start < len(text):
        tokens.append(text[start:])
    return tokens


def _kind(token: str) -> str:
    """``"space"``, ``"code"``, ``"math"`` (it carries math markup), ``"glue"`` (an
    operator, a number or a single letter: math only between or before math) or
    ``"prose"``."""
    if token.isspace():
        return "space"
    if _CODE.match(token) or _DOTTED.match(token) or _PATH.match(token):
        return "code"
    if _MATH_TOKEN.search(token):
        return "math"
    if (_OPERATOR.match(token) or _NUMBER.match(token) or _LETTER.match(token)
            or _FORMULA.match(token)):
        return "glue"
    return "prose"


def _segments(text: str) -> list[tuple[str, str]]:
    """``(kind, piece)`` of a string without ``$``: runs of prose, code and math.

    A run of math and glue tokens (ended by prose or by a token ending in a comma) is math
    from its first token that is not a number to its last math token; the glue outside
    that stays prose (``R_load 490-10 Ω``: only R_load is math).
    """
    tokens = _top_level_tokens(text)
    kinds = [_kind(t) for t in tokens]
    solid = [i for i, k in enumerate(kinds) if k != "space"]
    resolved = ["prose" if k == "glue" else k for k in kinds]

    def close(run):
        maths = [r for r in run if kinds[r] == "math"]
        if not maths:
            return
        first = next(r for r in run if kinds[r] == "math" or not _NUMBER.match(tokens[r]))
        last = maths[-1]
        # a command that takes the next token as its argument (\dot z) keeps it
        if _OPEN_COMMAND.search(tokens[last]) and run.index(last) + 1 < len(run):
            last = run[run.index(last) + 1]
        for r in range(first, last + 1):            # the tokens and spaces in between
            if kinds[r] in ("math", "glue", "space"):
                resolved[r] = "math"

    run: list[int] = []
    for i in solid:
        if kinds[i] not in ("math", "glue"):
            close(run)
            run = []
            continue
        run.append(i)
        depth = sum(tokens[r].count("(") - tokens[r].count(")") for r in run)
        if tokens[i].endswith((",", ";")) and depth <= 0:   # a comma outside () ends it
            close(run)
            run = []
    close(run)
    segments: list[tuple[str, str]] = []
    for token, kind in zip(tokens, resolved):
        if kind == "space":
            kind = "prose"
        if segments and segments[-1][0] == kind and kind != "code":
            segments[-1] = (kind, segments[-1][1] + token)
        else:
            segments.append((kind, token))
    return segments


def _render_prose(text: str) -> Markup:
    """Prose that may hold undelimited math and Python names (see the module docstring)."""
    if not _MARKUP.search(text):
        return escape(text)
    out = []
    for kind, piece in _segments(text):
        core = piece.rstrip(" ")
        tail = escape(piece[len(core):])
        if kind == "math":
            out.append(to_mathml(core) + tail)
        elif kind == "code":
            lead, name, trail = (_CODE.match(core) or _DOTTED.match(core)
                                 or _PATH.match(core)).groups()
            out.append(escape(lead) + Markup("<code>%s</code>") % name + escape(trail) + tail)
        else:
            out.append(escape(piece))
    return Markup("").join(out)


def render_text(text: str) -> Markup:
    """Prose with embedded LaTeX as HTML: the math as MathML, the prose escaped.

    Parameters
    ----------
    text : str
        ``"... $\\LaTeX$ ..."``, or prose and LaTeX without delimiters (see the module
        docstring), or plain text (returned escaped).

    Returns
    -------
    Markup
        HTML with no LaTeX source left in its text.

    Examples
    --------
    >>> html = render_text(r"the same with $c_h = P_{inst}/\\dot z^2$ as derived")
    >>> html.startswith("the same with <math") and html.endswith("</math> as derived")
    True
    >>> "\\\\" in render_text(r"P_{avg} = \\frac12 c_h|\\dot Z|^2 (time average)")
    False
    """
    if "$" in text:
        parts = re.split(r"(?<!\\)\$(.+?)(?<!\\)\$", text)
        return Markup("").join(to_mathml(p) if i % 2 else _render_prose(p.replace(r"\$", "$"))
                               for i, p in enumerate(parts))
    return _render_prose(text)


__all__ = ["render_text", "to_mathml"]
