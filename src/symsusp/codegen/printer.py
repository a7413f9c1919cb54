"""NumPy printing of right-hand sides, with deterministic common-subexpression elimination.

SymPy 1.14's ``NumPyPrinter.doprint(expr, assign_to=...)`` can drop a division, so only
right-hand sides are printed here and the template assembles the assignments.
"""

from __future__ import annotations

import io
import tokenize

import sympy
from sympy.printing.numpy import NumPyPrinter


class KernelPrinter(NumPyPrinter):
    """NumPy printer that refuses constructs a kernel must not contain."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "inline": True,
                          "allow_unknown_functions": False})

    def _print_erfc(self, expr):  # NumPy has none; SciPy's is a vectorised ufunc
        return f"scipy.special.erfc({self._print(expr.args[0])})"

    def _print_erf(self, expr):
        return f"scipy.special.erf({self._print(expr.args[0])})"

    def _print_Piecewise(self, expr):  # numpy.select evaluates every branch
        raise TypeError("Piecewise is not allowed in a generated kernel; "
                        "split it into separate kernels and select at run time")


def cse_lines(exprs, prefix: str = "_x"):
    """Return ``(assignments, outputs)`` as printed source strings.

    Parameters
    ----------
    exprs : list of sympy.Expr
        The outputs.
    prefix : str
        Name prefix of the temporaries (fixed, so the output is deterministic).

    Returns
    -------
    assignments : list of (str, str)
        ``(name, rhs)`` pairs in evaluation order.
    outputs : list of str
        Printed output expressions, in terms of the temporaries.
    """
    printer = KernelPrinter()
    replacements, reduced = sympy.cse(
        [sympy.sympify(e) for e in exprs],
        symbols=sympy.numbered_symbols(prefix),
        order="canonical",
    )
    assignments = [(str(sym), printer.doprint(rhs)) for sym, rhs in replacements]
    outputs = [printer.doprint(e) for e in reduced]
    return assignments, outputs


# -- deterministic line wrapping ------------------------------------------------------------
LINE_WIDTH = 100
"""No generated line is longer than this (issue 9: code a reviewer can read)."""

_OPERAND_END = {tokenize.NAME, tokenize.NUMBER}


def _tokens(text: str) -> list[tuple[str, int, int, int]]:
    """``(string, type, start, end)`` of every token of one line of Python source."""
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type in (tokenize.NEWLINE, tokenize.NL, tokenize.ENDMARKER):
            continue
        if tok.start[0] != 1 or tok.end[0] != 1:
            raise ValueError(f"expected one line of source, got {text[:60]!r}...")
        out.append((tok.string, tok.exact_type, tok.start[1], tok.end[1]))
    return out


def _break_rank(tokens, i: int) -> int:
    """How good a line break before token ``i`` is: 0 best, 3 never."""
    prev_str, prev_type = tokens[i - 1][0], tokens[i - 1][1]
    string, kind = tokens[i][0], tokens[i][1]
    if "." in (prev_str, string) or (string in "([" and prev_type == tokenize.NAME):
        return 3                                     # never inside numpy.sqrt or f(
    if string in (",", ")", "]", ":"):
        return 3                                     # nor before a comma or a closing bracket
    operand_before = prev_type in _OPERAND_END or prev_str in (")", "]")
    if (kind in (tokenize.PLUS, tokenize.MINUS) and operand_before) or prev_str == ",":
        return 0                                     # before a binary + or -, after a comma
    if kind in (tokenize.STAR, tokenize.SLASH, tokenize.DOUBLESTAR) or prev_str in "([":
        return 1                                     # before * / **, after an opening bracket
    return 2


def _bracketed(tokens) -> bool:
    """True if the tokens are a dotted name (or nothing) then one bracket pair around the rest."""
    first = next((i for i, t in enumerate(tokens) if t[0] in "(["), None)
    if first is None or any(t[1] not in (tokenize.NAME, tokenize.DOT) for t in tokens[:first]):
        return False
    depth = 0
    for i in range(first, len(tokens)):
        depth += tokens[i][0] in "([{"
        depth -= tokens[i][0] in ")]}"
        if depth == 0:
            return i == len(tokens) - 1
    return False


def _open_brackets(code: str) -> bool:
    """True if a line of code (no strings) ends inside an open bracket."""
    return sum(code.count(o) - code.count(c) for o, c in ("()", "[]", "{}")) > 0


def wrap_expression(prefix: str, expr: str, suffix: str = "",
                    width: int = LINE_WIDTH) -> list[str]:
    """Lines of ``prefix + expr + suffix``, wrapped inside brackets at ≤ ``width`` characters.

    ``expr`` is one line of Python source. If the statement does not fit, ``expr`` is put in
    parentheses (which make every line break legal; not when it already is bracketed, or
    when ``prefix`` ends inside an open bracket, e.g. a call's argument list, where extra
    parentheses would make a tuple) and broken greedily: each line takes as
    many tokens as fit and breaks at the best-ranked boundary (before a binary ``+``/``-``
    or after a comma; else before ``*``, ``/``, ``**`` or after an opening bracket; never
    inside a dotted name or between a function and its call parenthesis). Continuation
    lines are indented to the column after the opening parenthesis. The result depends
    only on the text, so the generated source stays deterministic.
    """
    if len(prefix) + len(expr) + len(suffix) <= width:
        return [prefix + expr + suffix]
    tokens = _tokens(expr)
    if _bracketed(tokens):                           # f(...), (...), [...]: break inside
        text = expr
        indent = " " * (len(prefix) + next(t[3] for t in tokens if t[0] in "([") - 1)
    elif _open_brackets(prefix):                     # f(<expr>...: inside f's brackets
        text = expr
        indent = " " * len(prefix)
        first = next((i for i in range(1, len(tokens)) if _break_rank(tokens, i) == 0),
                     len(tokens))
        head = expr if first == len(tokens) else expr[:tokens[first][2]].rstrip()
        if prefix.endswith("(") and len(prefix) + len(head) > width:
            # hanging indent: the arguments start on the next line, 4 columns in
            margin = " " * (len(prefix) - len(prefix.lstrip()) + 4)
            return [prefix] + wrap_expression(margin, expr, suffix, width)
    else:
        text = "(" + expr + ")"
        tokens = _tokens(text)
        indent = " " * len(prefix)
    lines = []
    start = 0                                        # index of the first token of the line
    lead = prefix
    while True:
        begin = tokens[start][2]
        rest = text[begin:]
        if len(lead) + len(rest) + len(suffix) <= width:
            lines.append(lead + rest + suffix)
            return lines
        best = None
        for rank in (0, 1, 2):
            for i in range(len(tokens) - 1, start, -1):
                if _break_rank(tokens, i) != rank:
                    continue
                if len(lead) + len(text[begin:tokens[i][2]].rstrip()) <= width:
                    best = i
                    break
            if best is not None:
                break
        if best is None:                             # one token wider than the line
            best = next((i for i in range(start + 1, len(tokens))
                         if _break_rank(tokens, i) < 3), None)
            if best is None:
                lines.append(lead + rest + suffix)
                return lines
        lines.append(lead + text[begin:tokens[best][2]].rstrip())
        start, lead = best, indent + " "
