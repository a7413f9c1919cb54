"""``symsusp reproduce``: run every chapter on a rig and write a self-contained HTML report."""

from __future__ import annotations

import base64
import fcntl
import json
import os
import re
import shutil
import tempfile
import time
import traceback
from contextlib import contextmanager
from pathlib import Path

import jinja2

from symsusp import __version__
from symsusp.core.errors import InputError
from symsusp.core.output import progress
from symsusp.report import mathml
from symsusp.report.sections import Section, is_thesis_rig, load, section_modules

#: The lock file that keeps two runs out of one output folder.
LOCK_NAME = ".symsusp-reproduce.lock"

_env = jinja2.Environment(loader=jinja2.PackageLoader("symsusp.report", "templates"),
                          autoescape=jinja2.select_autoescape(["html"]),
                          undefined=jinja2.StrictUndefined)
_env.filters["math"] = mathml.render_text  # LaTeX in errata → MathML (no raw LaTeX in text)


_SVG_ID = re.compile(r'\bid="([^"]+)"')
_SVG_REF = re.compile(r'(href="#|url\(#)([^")]+)')


def unique_ids(svg: str, prefix: str) -> str:
    """``svg`` with every id, and every reference to one (``href="#…"``, ``url(#…)``),
    prefixed: matplotlib numbers its ids per figure (``patch_1``, glyph hashes), so two
    inlined figures would share them.

    Examples
    --------
    >>> unique_ids('<g id="a"/><use xlink:href="#a"/><path clip-path="url(#a)"/>', "f1-")
    '<g id="f1-a"/><use xlink:href="#f1-a"/><path clip-path="url(#f1-a)"/>'
    """
    svg = _SVG_ID.sub(lambda m: f'id="{prefix}{m.group(1)}"', svg)
    return _SVG_REF.sub(lambda m: f"{m.group(1)}{prefix}{m.group(2)}", svg)


def _embed(path: Path) -> str:
    """An inline SVG (its ids made unique to its file), or a PNG as a data URI, so the
    report opens offline on its own."""
    if path.suffix == ".svg":
        text = path.read_text(encoding="utf-8")
        return unique_ids(text[text.find("<svg"):], re.sub(r"\W", "-", path.stem) + "-")
    data = base64.b64encode(path.read_bytes()).decode()
    return f'<img alt="" src="data:image/png;base64,{data}">'


def _fmt(value) -> str:
    if isinstance(value, float):
        if value == 0 or 1e-3 <= abs(value) < 1e5:
            return f"{value:.4g}"
        return f"{value:.3e}"
    return "—" if value is None else str(value)


def find_bench_results() -> Path | None:
    for base in (Path.cwd(), Path(__file__).resolve().parents[3]):
        path = base / "bench" / "results.json"
        if path.exists():
            return path
    return None


def failure_line(exc: BaseException) -> str:
    """One line for a section that raised: the error and where in symsusp it happened."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if "symsusp" in f.filename]
    where = ""
    if frames:
        f = frames[-1]
        where = f" (in {Path(f.filename).name}:{f.lineno}, {f.name})"
    message = " ".join(str(exc).split()) or "no message"
    return f"{type(exc).__name__}: {message}{where}"


@contextmanager
def run_lock(outdir: Path):
    """Hold ``outdir/.symsusp-reproduce.lock`` for one run (released when the process ends).

    Raises
    ------
    InputError
        Another ``symsusp reproduce`` is writing into the same folder.
    """
    try:
        outdir.mkdir(parents=True, exist_ok=True)
        fd = os.open(outdir / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise InputError(f"--out {str(outdir)!r}: cannot write there "
                         f"({exc.strerror or exc})") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise InputError(f"--out {str(outdir)!r}: another symsusp reproduce is writing "
                             f"into this folder (lock {LOCK_NAME}); wait for it to finish or "
                             "choose another --out") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        os.close(fd)   # releases the lock


def _publish(staging: Path, outdir: Path) -> Path:
    """Move the staged figures, then index.html, into ``outdir`` (each an atomic rename)."""
    figures = outdir / "figures"
    figures.mkdir(exist_ok=True)
    for item in sorted((staging / "figures").iterdir()):
        os.replace(item, figures / item.name)
    path = outdir / "index.html"
    os.replace(staging / "index.html", path)
    return path


def reproduce(outdir, rig, quiet: bool = False, only=None) -> tuple[Path, list[str]]:
    """Build every report section and write ``outdir/index.html``.

    The run holds a lock on ``outdir`` (a second run into the same folder is refused) and
    builds in a private staging folder inside ``outdir``: figures and the page appear in
    ``outdir`` only by renames once everything is written, so an interrupted run leaves
    the previous report intact and no partial file.

    Parameters
    ----------
    outdir : path
        Output folder (created); figures are written to ``outdir/figures``.
    rig : Rig
        The rig to run every chapter on. Thesis comparison columns are shown for the
        thesis rig (Table 2.1) only.
    quiet : bool
        No progress output.
    only : list of str, optional
        Section module names to run (default: all).

    Returns
    -------
    path : Path
        The HTML report.
    failures : list of str
        One line per section that raised: ``"name: error (where)"`` (the report shows
        the same line instead of the section's content).

    Raises
    ------
    InputError
        ``outdir`` cannot be created or written, or another run holds its lock.
    """
    outdir = Path(outdir)
    with run_lock(outdir):
        staging = Path(tempfile.mkdtemp(prefix=".reproduce-", dir=outdir))
        try:
            (staging / "figures").mkdir()
            return _build(staging, outdir, rig, quiet, only)
        finally:
            shutil.rmtree(staging, ignore_errors=True)


def _build(staging: Path, outdir: Path, rig, quiet: bool, only):
    thesis_rig = is_thesis_rig(rig)
    sections, failures = [], []
    t_start = time.perf_counter()
    names = only or section_modules()
    for i, name in enumerate(names, 1):
        t0 = time.perf_counter()
        progress(f"[{i}/{len(names)}] section {name} ...", quiet)
        try:
            section = load(name).build(staging / "figures", rig, quiet).for_rig(thesis_rig)
            section.key = name  # anchors follow the module names: unique and stable
            sections.append((section, None, time.perf_counter() - t0))
        except Exception as exc:  # a broken chapter must not hide the others
            line = failure_line(exc)
            failures.append(f"{name}: {line}")
            # the module's name as words: a title is prose (and may go through MathML)
            title = name.split("_", 1)[-1].replace("_", " ")
            sections.append((Section(name, title, ""), line, time.perf_counter() - t0))
        progress(f"[{i}/{len(names)}] section {name} done in "
                 f"{time.perf_counter() - t0:.1f} s (total {time.perf_counter() - t_start:.1f} s)",
                 quiet)
    bench_path = find_bench_results()
    bench = json.loads(bench_path.read_text()) if bench_path else {}
    html = _env.get_template("report.html.j2").render(
        version=__version__, rig=rig.as_dict(), thesis_rig=thesis_rig, sections=sections,
        bench=bench, embed=lambda fig: _embed(staging / "figures" / fig.filename), fmt=_fmt,
        date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        elapsed=time.perf_counter() - t_start)
    (staging / "index.html").write_text(html, encoding="utf-8")
    try:
        return _publish(staging, outdir), failures
    except OSError as exc:
        raise InputError(f"--out {str(outdir)!r}: cannot place the report there "
                         f"({exc.strerror or exc}: {exc.filename})") from None


__all__ = ["LOCK_NAME", "failure_line", "reproduce", "run_lock"]
