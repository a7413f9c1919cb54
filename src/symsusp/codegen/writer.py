"""Render a :class:`~symsusp.codegen.spec.Module` to Python and LaTeX with jinja2."""

from __future__ import annotations

import hashlib
import json
import textwrap
from pathlib import Path

import jinja2
import sympy

from symsusp import __version__
from symsusp.codegen.printer import LINE_WIDTH, cse_lines, wrap_expression
from symsusp.codegen.spec import Module

GENERATOR = f"symsusp.codegen {__version__}"

_env = jinja2.Environment(
    loader=jinja2.PackageLoader("symsusp.codegen", "templates"),
    keep_trailing_newline=True,
    trim_blocks=True,
    lstrip_blocks=True,
    undefined=jinja2.StrictUndefined,
)


def _wrap(prefix: str, expr: str, suffix: str = "") -> str:
    """``prefix + expr + suffix`` as Python source lines of at most LINE_WIDTH characters."""
    return "\n".join(wrap_expression(prefix, expr, suffix))


def _text(text: str, indent: int, hanging: int | None = None) -> str:
    """Docstring prose wrapped at LINE_WIDTH, indented (continuation lines by ``hanging``)."""
    hanging = indent if hanging is None else hanging
    return "\n".join(textwrap.wrap(text, LINE_WIDTH, initial_indent=" " * indent,
                                    subsequent_indent=" " * hanging,
                                    break_long_words=False, break_on_hyphens=False))


def _fit(text: str) -> str:
    """Prose with every line longer than LINE_WIDTH re-wrapped (keeping its indentation);
    lines that fit are kept as written."""
    out = []
    for line in text.splitlines():
        if len(line) <= LINE_WIDTH:
            out.append(line)
            continue
        lead = " " * (len(line) - len(line.lstrip()))
        out += textwrap.wrap(line.strip(), LINE_WIDTH, initial_indent=lead,
                             subsequent_indent=lead, break_long_words=False,
                             break_on_hyphens=False)
    return "\n".join(out)


def _comment(text: str, lead: str = "# ", hanging: str = "#     ") -> str:
    """A ``#`` comment wrapped at LINE_WIDTH (continuation lines start with ``hanging``)."""
    return "\n".join(textwrap.wrap(text, LINE_WIDTH, initial_indent=lead,
                                    subsequent_indent=hanging, break_long_words=False,
                                    break_on_hyphens=False))


_env.globals.update(wrap=_wrap, text=_text, comment=_comment, fit=_fit)


def source_hash(module: Module) -> str:
    """SHA-256 of the kernels' argument lists and ``srepr`` of every output expression."""
    h = hashlib.sha256()
    for kernel in module.kernels:
        h.update(kernel.name.encode())
        for arg in kernel.args:
            h.update(f"|{arg.pyname}:{sympy.srepr(arg.symbol)}".encode())
        for out in kernel.outputs:
            h.update(f"|{out.name}={sympy.srepr(sympy.sympify(out.expr))}".encode())
    for eq in module.equations:
        h.update(f"|{eq.label}={_latex(eq.lhs)}={_latex(eq.rhs)}".encode())
    return h.hexdigest()


def _kernel_context(kernel):
    # Symbols carry thesis names (m, c_f, R_load) for LaTeX; the code uses the spelled-out
    # argument names (sprung_mass, inherent_damping, load_resistance).
    rename = {a.symbol: sympy.Symbol(a.pyname) for a in kernel.args}
    exprs = [sympy.sympify(o.expr).xreplace(rename) for o in kernel.outputs]
    assignments, outputs = cse_lines(exprs)
    return {
        "k": kernel,
        "assignments": assignments,
        "returns": list(zip(kernel.outputs, outputs)),
        "dtype": "complex" if kernel.complex else "float",
        "result_type": "".join(p.capitalize() for p in kernel.name.split("_")) + "Result",
        "arg_shapes": ", ".join(f"{a.pyname}.shape" for a in kernel.args),
        "arg_names": ", ".join(a.pyname for a in kernel.args),
        "arg_list": ", ".join(json.dumps(a.pyname) for a in kernel.args),
        "output_list": ", ".join(json.dumps(o.name) for o in kernel.outputs),
    }


def render_python(module: Module) -> str:
    """Return the source of ``generated/<module.name>.py``."""
    template = _env.get_template("kernels.py.j2")
    kernels = [_kernel_context(k) for k in module.kernels]
    printed = " ".join(rhs for kc in kernels
                       for rhs in [r for _, r in kc["assignments"]]
                       + [r for _, r in kc["returns"]])
    return template.render(
        module=module,
        generator=GENERATOR,
        sympy_version=sympy.__version__,
        source_hash=source_hash(module),
        kernels=kernels,
        scipy_special="scipy.special." in printed,
        named_tuples=any(len(k.outputs) > 1 for k in module.kernels),
        constants=sorted(module.constants.items()),
    )


def _latex(obj) -> str:
    if isinstance(obj, str):
        return obj
    return sympy.latex(obj)


_TEXT_ESCAPES = {"_": r"\_", "%": r"\%", "&": r"\&", "#": r"\#"}


def latex_text(text: str) -> str:
    """Escape LaTeX specials in prose, leaving ``$...$`` math untouched."""
    parts = text.split("$")
    for i in range(0, len(parts), 2):  # even parts are outside math
        parts[i] = "".join(_TEXT_ESCAPES.get(ch, ch) for ch in parts[i])
    return "$".join(parts)


def render_latex(module: Module) -> str:
    """Return the source of ``generated/<module.name>.tex`` (a fragment, not a document)."""
    template = _env.get_template("equations.tex.j2")
    eqs = [
        {"eq": eq, "lhs": _latex(eq.lhs), "rhs": _latex(eq.rhs), "note": latex_text(eq.note)}
        for eq in module.equations
    ]
    return template.render(
        module=module,
        generator=GENERATOR,
        sympy_version=sympy.__version__,
        source_hash=source_hash(module),
        equations=eqs,
        title=latex_text(module.title),
    )


def render_sources(module: Module) -> str:
    """Return ``generated/<module.name>.json``: every kernel's expressions as ``srepr``.

    The tests rebuild the SymPy expressions from this file (``sympy.sympify`` of the
    ``srepr`` text) and compare each generated function with an arbitrary-precision
    evaluation of its source, without re-running the derivation.
    """
    data = {}
    for kernel in module.kernels:
        data[kernel.name] = {
            "complex": kernel.complex,
            "args": [[a.pyname, sympy.srepr(a.symbol), float(a.sample[0]), float(a.sample[1])]
                     for a in kernel.args],
            "outputs": [[o.name, sympy.srepr(sympy.sympify(o.expr))] for o in kernel.outputs],
        }
    return json.dumps({"module": module.name, "source_hash": source_hash(module),
                       "kernels": data}, indent=1) + "\n"


def write_module(module: Module, outdir: Path) -> list[Path]:
    """Write ``<name>.py``, ``<name>.tex`` and ``<name>.json`` into ``outdir``.

    Returns the paths written.

    Each file is written to a temporary name and renamed, so a failure leaves the old
    file in place.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    outputs = ((".py", render_python(module)), (".tex", render_latex(module)),
               (".json", render_sources(module)))
    for suffix, text in outputs:
        path = outdir / f"{module.name}{suffix}"
        tmp = path.with_suffix(suffix + ".tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
        written.append(path)
    return written


__all__ = ["render_latex", "render_python", "render_sources", "source_hash", "write_module"]
