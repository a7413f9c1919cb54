"""The README's benchmark table, rendered from ``bench/results.json``.

``python -m bench`` rewrites the table between the ``<!-- bench:start -->`` and
``<!-- bench:end -->`` markers of README.md after every run; ``tests/test_bench_table.py``
checks that the README shows what ``results.json`` holds.
"""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results.json"
README = ROOT / "README.md"
START, END = "<!-- bench:start -->", "<!-- bench:end -->"


def _number(x, digits=3):
    if x is None:
        return "–"
    return f"{x:.{digits}g}".replace("e+0", "e").replace("e+", "e")


def render(results: dict) -> str:
    """Markdown table: one row per entry, sorted by name."""
    lines = ["| benchmark | symsusp ns/point | × baseline | × streaming pass (target) | "
             "baseline |",
             "|---|---:|---:|---:|---|"]
    for name in sorted(results):
        e = results[name]
        stream = e.get("ratio_to_streaming_pass")
        target = e.get("target_ratio_to_streaming_pass")
        if stream is None:
            streaming = "–"
        else:
            verdict = "" if target is None else (" ✓" if stream <= target else " ✗")
            streaming = _number(stream) + (f" (≤ {target:g}){verdict}" if target else "")
        ratio = _number(e.get("ratio"))
        if e.get("target"):
            ratio += f" (≥ {_number(e['target'])}){' ✓' if e['ratio'] >= e['target'] else ' ✗'}"
        baseline = str(e.get("baseline", "")).split(";")[0].split(" (")[0]
        ns = _number(e.get("ns_per_point"))
        if e.get("ns_per_point_numpy") is not None:      # both back ends (bench/backends.py)
            ns += f" (NumPy {_number(e['ns_per_point_numpy'])})"
        if e.get("target_ns_per_point"):
            goal = e["target_ns_per_point"]
            ns += f" (≤ {goal:g}){' ✓' if e['ns_per_point'] <= goal else ' ✗'}"
        lines.append(f"| `{name}` | {ns} | {ratio} | {streaming} | {baseline} |")
    return "\n".join(lines)


def update_readme(results: dict | None = None, readme: Path = README) -> None:
    """Replace the table between the markers of ``readme`` (written atomically)."""
    results = json.loads(RESULTS.read_text()) if results is None else results
    text = readme.read_text()
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    new = f"{head}{START}\n{render(results)}\n{END}{tail}"
    tmp = readme.with_suffix(".md.tmp")
    tmp.write_text(new)
    tmp.replace(readme)


if __name__ == "__main__":
    print(render(json.loads(RESULTS.read_text())))
