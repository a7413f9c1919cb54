"""``python -m bench`` (``make bench``): run every benchmark, merge into bench/results.json.

Each ``bench/<topic>.py`` defines ``run(quiet: bool) -> dict[str, dict]``; every entry has
at least ``ratio`` (baseline time / symsusp time, both measured in this run),
``baseline`` (what the baseline is) and, where it applies, ``ns_per_point``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import platform
import pkgutil
import sys
import time
from pathlib import Path

import bench

RESULTS = Path(__file__).resolve().parent / "results.json"


def machine() -> dict:
    import numpy
    return {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    parser.add_argument("topics", nargs="*", help="benchmark modules (default: all)")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    names = sorted(i.name for i in pkgutil.iter_modules(bench.__path__)
                   if not i.name.startswith("_"))
    for t in args.topics:
        if t not in names:
            parser.error(f"unknown benchmark {t!r}; known: {names}")
    results = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    info = machine()
    for name in args.topics or names:
        if not args.quiet:
            print(f"bench {name} ...", file=sys.stderr, flush=True)
        entries = importlib.import_module(f"bench.{name}").run(args.quiet)
        for key, entry in entries.items():
            entry["machine"] = info
            results[key] = entry
            if not args.quiet:
                print(f"  {key}: ratio {entry['ratio']:.4g}", file=sys.stderr)
    tmp = RESULTS.with_suffix(".tmp")
    tmp.write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    tmp.replace(RESULTS)
    print(f"wrote {RESULTS}", file=sys.stderr)
    from bench import table
    table.update_readme(results)
    print(f"updated the benchmark table of {table.README}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
