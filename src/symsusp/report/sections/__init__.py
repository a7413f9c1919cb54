"""Report sections: one module per chapter topic, discovered by name.

Each module defines ``build(outdir: pathlib.Path, rig: Rig, quiet: bool) -> Section``.
It writes its figure files into ``outdir`` and returns what the report shows: figures,
tables (thesis value vs symsusp value), errata (printed vs derived equations) and
validation checks (closed form vs an independent numerical method, worst error seen).
"""

from __future__ import annotations

import dataclasses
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
    #: columns holding thesis values (and their differences): shown for the thesis rig only
    thesis_columns: tuple[int, ...] = ()
    #: the note for a rig other than the thesis' (None: ``note`` does not compare with the
    #: thesis and is kept)
    user_note: str | None = None

    def for_user_rig(self) -> "Table":
        """This table without its thesis columns and thesis comparison note."""
        keep = [i for i in range(len(self.columns)) if i not in self.thesis_columns]
        return dataclasses.replace(
            self, columns=[self.columns[i] for i in keep],
            rows=[[row[i] for i in keep] for row in self.rows], thesis_columns=(),
            note=self.note if self.user_note is None else self.user_note, user_note=None)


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
    #: one-line notes: a thesis construction that does not apply to this rig, and why
    notices: list[str] = field(default_factory=list)

    def for_rig(self, thesis_rig: bool) -> "Section":
        """The section as shown for the thesis rig (unchanged) or for a user's rig (thesis
        columns and thesis comparison notes removed)."""
        if thesis_rig:
            return self
        return dataclasses.replace(self, tables=[t.for_user_rig() for t in self.tables])


def is_thesis_rig(rig) -> bool:
    """True for the rig of thesis Table 2.1, the only rig thesis values describe."""
    from symsusp.core.rig import DEFAULT_RIG
    return rig == DEFAULT_RIG


def not_applicable(what: str, why: str) -> str:
    """The one-line notice of a thesis construction skipped for this rig."""
    return f"{what}: not shown for this rig — {why}."


def section_modules() -> list[str]:
    """Names of the section modules, sorted (chapter order by their name prefix)."""
    import symsusp.report.sections as pkg
    return sorted(i.name for i in pkgutil.iter_modules(pkg.__path__) if not i.name.startswith("_"))


def load(name: str):
    return importlib.import_module(f"symsusp.report.sections.{name}")
