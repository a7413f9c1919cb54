"""``symsusp model derive FILE``: derive a model file's kernels into the cache.

A model file (TOML; :mod:`symsusp.models.spec`) is derived once with SymPy, with the
templates of ``make derive``, and cached by content hash (:mod:`symsusp.models.user`);
``--model FILE`` of ``stochastic``, ``harmonic``, ``road analyze`` and ``trip`` then uses
the cached kernels.
"""

from __future__ import annotations

from symsusp.cli import COUNT, common_options
from symsusp.core.output import emit


def register(commands, optimize, chart):
    p = commands.add_parser("model", help="models users bring: derive a model file (TOML) "
                            "into the kernel cache")
    sub = p.add_subparsers(dest="action", metavar="ACTION", parser_class=type(p))
    sub.required = True
    d = sub.add_parser("derive", help="derive FILE's kernels (SymPy) and say where they are")
    d.add_argument("file", metavar="FILE", help="model file (TOML), e.g. "
                   "examples/models/seat_car.toml")
    d.add_argument("--cache", metavar="DIR", default=None,
                   help="cache folder (default: $SYMSUSP_CACHE, else ~/.cache/symsusp)")
    d.add_argument("--force", action="store_true", help="derive again even if cached")
    common_options(d, rig=False)
    d.set_defaults(func=run_derive)


def run_derive(args):
    from symsusp.core.output import progress
    from symsusp.models import user
    from symsusp.models.spec import read
    spec = read(args.file)
    cached = (user.cache_root(args.cache) / user.cache_key(spec)
              / f"model_{spec.name}.py").is_file()
    if args.force or not cached:
        progress(f"deriving {spec.name} from {args.file} (SymPy) ...", args.quiet)
    derived = user.derive(args.file, args.cache, force=args.force)
    model = user.load(args.file, args.cache)
    result = {"model": spec.name, "title": spec.title, "kernels": str(derived.kernels),
              "derived": derived.seconds is not None, "seconds": derived.seconds,
              "order": model.order, "parameters": list(model.parameter_names),
              "responses": [r.name for r in spec.responses]}
    rows = [("model", f"{spec.name} ({spec.title})", ""),
            ("kernels", result["kernels"], ""),
            ("derived now", "yes" if result["derived"] else "no (from the cache)", ""),
            ("order of A(s)", model.order, COUNT),
            ("parameters", ", ".join(result["parameters"]), ""),
            ("responses", ", ".join(result["responses"]), "")]
    if derived.seconds is not None:
        rows.insert(3, ("derivation time", derived.seconds, "s"))
    emit(result, args.json, rows)
