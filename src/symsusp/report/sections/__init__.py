"""Report sections: one module per chapter topic, discovered by name.

Each module defines ``build(outdir: pathlib.Path, rig: Rig, quiet: bool) -> Section``.
It writes its figure files into ``outdir`` and returns what the report shows: figures,
tables (thesis value vs symsusp value), errata (printed vs derived equations) and
validation checks (closed form vs an independent numerical method, worst error seen).
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field


@dataclass
class Figure:
    """A figure file written into the report folder."""

    filename: str          # relative to the report folder, e.g. "fig_3_2.svg"
    caption: str
    thesis: str = ""       # e.g. "Fig. 3.2"


@dataclass
class Table:
    """A table; for thesis comparisons the columns are typically
    ``[quantity, thesis, symsusp, difference]`` and ``note`` says why they differ."""

    title: str
    columns: list[str]
    rows: list[list]
    thesis: str = ""       # e.g. "Table 2.2"
    note: str = ""


@dataclass
class Erratum:
    """A printed thesis equation compared with the derived one."""

    equation: str          # thesis equation number(s), e.g. "24"
    status: str            # "agrees" or "differs"
    printed: str           # the printed form (LaTeX or words)
    derived: str           # the derived form (LaTeX or words)
    evidence: str          # the numerical evidence (what was compared, the error seen)


@dataclass
class Check:
    """A closed form checked against an independent numerical method."""

    closed_form: str
    method: str
    points: int
    worst_error: float     # worst relative error seen
    tolerance: float

    @property
    def passed(self) -> bool:
        return self.worst_error <= self.tolerance


@dataclass
class Section:
    key: str
    title: str
    chapter: str
    text: str = ""
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    errata: list[Erratum] = field(default_factory=list)
    checks: list[Check] = field(default_factory=list)


def section_modules() -> list[str]:
    """Names of the section modules, sorted (chapter order by their name prefix)."""
    import symsusp.report.sections as pkg
    return sorted(i.name for i in pkgutil.iter_modules(pkg.__path__) if not i.name.startswith("_"))


def load(name: str):
    return importlib.import_module(f"symsusp.report.sections.{name}")
