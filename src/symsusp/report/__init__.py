"""``symsusp reproduce``: run every chapter on a rig and write a self-contained HTML report."""

from __future__ import annotations

import base64
import json
import time
import traceback
from pathlib import Path

import jinja2

from symsusp import __version__
from symsusp.core.output import atomic_path, progress
from symsusp.report.sections import Section, load, section_modules

_env = jinja2.Environment(loader=jinja2.PackageLoader("symsusp.report", "templates"),
                          autoescape=jinja2.select_autoescape(["html"]),
                          undefined=jinja2.StrictUndefined)


def _embed(path: Path) -> str:
    """An inline SVG, or a PNG as a data URI, so the report opens offline on its own."""
    if path.suffix == ".svg":
        text = path.read_text(encoding="utf-8")
        return text[text.find("<svg"):]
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


def reproduce(outdir, rig, quiet: bool = False, only=None) -> tuple[Path, list[str]]:
    """Build every report section and write ``outdir/index.html``.

    Parameters
    ----------
    outdir : path
        Output folder (created); figures are written beside ``index.html``.
    rig : Rig
        The rig to run every chapter on.
    quiet : bool
        No progress output.
    only : list of str, optional
        Section module names to run (default: all).

    Returns
    -------
    path : Path
        The HTML report.
    failures : list of str
        Sections that raised (the report shows their error instead of their content).
    """
    outdir = Path(outdir)
    (outdir / "figures").mkdir(parents=True, exist_ok=True)
    sections, failures = [], []
    t_start = time.perf_counter()
    names = only or section_modules()
    for i, name in enumerate(names, 1):
        t0 = time.perf_counter()
        progress(f"[{i}/{len(names)}] section {name} ...", quiet)
        try:
            section = load(name).build(outdir / "figures", rig, quiet)
            section.key = name  # anchors follow the module names: unique and stable
            sections.append((section, None, time.perf_counter() - t0))
        except Exception:  # a broken chapter must not hide the others
            failures.append(name)
            sections.append((Section(name, name, ""), traceback.format_exc(),
                             time.perf_counter() - t0))
        progress(f"[{i}/{len(names)}] section {name} done in "
                 f"{time.perf_counter() - t0:.1f} s (total {time.perf_counter() - t_start:.1f} s)",
                 quiet)
    bench_path = find_bench_results()
    bench = json.loads(bench_path.read_text()) if bench_path else {}
    html = _env.get_template("report.html.j2").render(
        version=__version__, rig=rig.as_dict(), sections=sections, bench=bench,
        embed=lambda fig: _embed(outdir / "figures" / fig.filename), fmt=_fmt,
        date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        elapsed=time.perf_counter() - t_start)
    path = outdir / "index.html"
    with atomic_path(path) as tmp:
        tmp.write_text(html, encoding="utf-8")
    return path, failures


__all__ = ["reproduce"]
