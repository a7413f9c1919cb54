"""Checks of a built HTML report: what a reader would see as broken.

:func:`html_problems` lists, one line each,

* duplicate element ids (inlined figures must not share them);
* raw LaTeX in the text a reader sees (a backslash command or ``$…$`` outside math, code,
  figures, styles and scripts);
* prose set as math: three or more single letters in a row as separate identifiers
  (``<mi>I</mi><mi>S</mi><mi>O</mi>``: a word in math italic).
"""

from __future__ import annotations

import re
from collections import Counter

_ID = re.compile(r'\bid="([^"]+)"')
_HIDDEN = re.compile(r"<(math|code|svg|style|script)\b.*?</\1>", re.S)
_TAG = re.compile(r"<[^>]+>")
_LATEX = re.compile(r"\\[A-Za-z]+|\$[^$\s][^$]*\$")
_WORD_AS_MATH = re.compile(r"(?:<mi>[A-Za-z]</mi>){3,}")


def html_problems(html: str) -> list[str]:
    """The problems of a report page (see the module docstring); empty if none.

    Examples
    --------
    >>> html_problems('<p id="a">x</p><p id="a">\\\\frac12</p>')
    ['duplicate id "a" (2 times)', 'raw LaTeX in the text: \\\\frac']
    >>> html_problems('<math><mi>I</mi><mi>S</mi><mi>O</mi></math>')
    ['prose set as math: ISO']
    """
    out = [f'duplicate id "{name}" ({n} times)'
           for name, n in sorted(Counter(_ID.findall(html)).items()) if n > 1]
    text = _TAG.sub(" ", _HIDDEN.sub(" ", html))
    out += [f"raw LaTeX in the text: {m.group()}" for m in _LATEX.finditer(text)]
    for math in re.findall(r"<math\b.*?</math>", html, re.S):
        for m in _WORD_AS_MATH.finditer(math):
            out.append("prose set as math: " + "".join(re.findall(r"<mi>(.)</mi>", m.group())))
    return out


__all__ = ["html_problems"]
