"""Sphinx configuration of the symsusp documentation (``make docs``)."""

from __future__ import annotations

import pkgutil
import sys
from pathlib import Path

import symsusp

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "symsusp"
author = "the symsusp authors"
copyright = "2026, the symsusp authors"
release = version = symsusp.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "symsusp_docs",
]

# Math: MathML converted at build time (the report's converter); no MathJax, no CDN.
html_math_renderer = "mathml"
math_number_all = False
math_eqref_format = "({number})"

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
# sg_execution_times pages load a table script from a CDN: the site must work offline
exclude_patterns = ["_build", "sg_execution_times.rst", "gallery/sg_execution_times.rst",
                    "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip"]
myst_heading_anchors = 3
# docs/*.md link to files of the repository (README, sources) that are not pages here
suppress_warnings = ["myst.xref_missing"]

# each object on the page of the module that defines it (re-exports would be duplicates)
autodoc_default_options = {"members": True, "undoc-members": True, "ignore-module-all": True}
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples" / "gallery"),
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    # the timing page loads a table script from a CDN: the site must work offline
    "write_computation_times": False,
}

html_theme = "alabaster"
html_title = f"symsusp {release}"
html_static_path = ["_static"]


def public_modules() -> list[str]:
    """Every importable public module of symsusp (no ``_private`` part), sorted."""
    names = ["symsusp"]
    for info in pkgutil.walk_packages(symsusp.__path__, "symsusp."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return sorted(names)


def _write_api_pages() -> None:
    """docs/api/<module>.rst for every public module and the index docs/api/index.rst."""
    api = HERE / "api"
    api.mkdir(exist_ok=True)
    modules = public_modules()
    for name in modules:
        text = (f"{name}\n{'=' * len(name)}\n\n.. automodule:: {name}\n"
                "   :members:\n")
        path = api / f"{name}.rst"
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
    index = ("API reference\n=============\n\nEvery public module, from its numpydoc "
             "docstrings (SI units).\n\n.. toctree::\n   :maxdepth: 1\n\n"
             + "".join(f"   {name}\n" for name in modules))
    path = api / "index.rst"
    if not path.exists() or path.read_text() != index:
        path.write_text(index)
    for stale in api.glob("*.rst"):
        if stale.stem not in modules and stale.name != "index.rst":
            stale.unlink()


def _write_generated_pages() -> None:
    """docs/derivations/<module>.rst from generated/*.tex, and docs/notes.rst listing the
    design notes docs/*.md present."""
    import symsusp_docs
    from symsusp.report import latex

    out = HERE / "derivations"
    out.mkdir(exist_ok=True)
    names = [name for name, _ in latex.fragments()]
    for name in names:
        _write(out / f"{name}.rst", "\n".join(symsusp_docs.derivation_rst(name)) + "\n")
    _write(out / "index.rst",
           "Derived equations\n=================\n\n"
           "Every equation here was derived by SymPy from the component laws and the equations\n"
           "of motion (``make derive`` writes them to ``generated/*.tex``); the tag names the\n"
           "equation of the thesis it corresponds to. They are rendered as MathML when the\n"
           "documentation is built (no script, no network).\n\n"
           ".. toctree::\n   :maxdepth: 1\n\n" + "".join(f"   {n}\n" for n in names))
    notes = sorted(p.stem for p in HERE.glob("*.md"))
    _write(HERE / "notes.rst",
           "Design notes\n============\n\nHow the parts fit, for contributors and for "
           "readers who want the details.\n\n.. toctree::\n   :maxdepth: 1\n\n"
           + "".join(f"   {n}\n" for n in notes))


def _write(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


_write_api_pages()
_write_generated_pages()
