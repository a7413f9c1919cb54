"""``symsusp reproduce`` (the HTML report) and ``symsusp latex`` (the derivations)."""

from __future__ import annotations

import sys

from symsusp.core.errors import InputError
from symsusp.core.output import check_output_path, progress
from symsusp.core.rig import load_rig


def register(commands, optimize, chart):
    p = commands.add_parser("reproduce", help="run every chapter on the rig and write an "
                            "HTML report (figures, thesis tables, errata, validation)")
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder (default: report/); index.html is written last")
    p.add_argument("--only", nargs="+", metavar="SECTION",
                   help="build only these sections (e.g. ch2_damper)")
    p.add_argument("--rig", metavar="FILE", help="TOML rig file; default: thesis Table 2.1")
    p.add_argument("--quiet", action="store_true", help="no progress output on stderr")
    p.set_defaults(func=run_reproduce)

    q = commands.add_parser("latex", help="write all derivations as one standalone LaTeX "
                            "document")
    q.add_argument("--out", default="report/latex", metavar="DIR", help="output folder")
    q.add_argument("--quiet", action="store_true", help="no progress output on stderr")
    q.set_defaults(func=run_latex)


def run_reproduce(args):
    from symsusp.report import reproduce
    from symsusp.report.sections import section_modules
    if args.only:
        known = section_modules()
        for name in args.only:
            if name not in known:
                raise InputError(f"--only {name!r} is not a section; known: {', '.join(known)}")
    check_output_path(args.out, "--out", directory=True)
    rig = load_rig(args.rig)
    path, failures = reproduce(args.out, rig, quiet=args.quiet, only=args.only)
    progress(f"wrote {path}", args.quiet)
    if failures:
        for line in failures:   # one line per failed section: "name: error (where)"
            print(f"symsusp: error: section {line}", file=sys.stderr)
        return 1
    return 0


def run_latex(args):
    from symsusp.report.latex import write
    check_output_path(args.out, "--out", directory=True)
    path = write(args.out)
    progress(f"wrote {path}", args.quiet)
    return 0
