"""The ``symsusp`` command line.

Each submodule of :mod:`symsusp.cli` (one per topic) adds its subcommands through
``register(commands, optimize, chart)``; this module only wires them up and turns user
errors into one line on stderr and exit status 2, never a traceback:

* :class:`~symsusp.core.errors.InputError` names the parameter; the message names the
  flag the user typed and the value as typed (``--speed-kmh = -36``, not ``speed = -10
  m/s``), from the error's ``parameter``/``value``/``bounds`` attributes and the
  subcommand's table of API parameters behind its flags (:func:`flag_aliases`);
* an operating-system error on a path (``OSError``) is one line naming the path;
* Ctrl-C (also during start-up) prints ``symsusp: interrupted`` and exits 130; a closed
  pipe (``symsusp ... | head``) ends quietly with status 141.

This module imports only the standard library at import time, so an interrupt while
NumPy loads is still handled.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import pkgutil
import sys

from symsusp import __version__


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of usage + error."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


number = _finite_float
"""argparse ``type=`` for a finite float (NaN and inf are refused)."""

DIMENSIONLESS = "(dimensionless)"
"""Unit column of a table row whose number has no unit (a ratio, an index, a scaled value)."""
COUNT = "(count)"
"""Unit column of a table row that counts things (samples, segments, points)."""
NO_VALUE = "none"
"""What a table prints for a missing value (``null`` in ``--json``)."""


def table_rows(data: dict, labels: dict, none: str = NO_VALUE) -> list:
    """Rows ``(label, value, unit)`` for :func:`symsusp.core.output.emit` from ``data``.

    Parameters
    ----------
    data : dict
        A command's result (the ``--json`` contract); entries that are lists or dicts
        are left out (print them as named rows yourself).
    labels : dict
        ``{key: (label, unit)}`` for every scalar key of ``data``: a readable name and
        the SI unit, :data:`DIMENSIONLESS`, :data:`COUNT` or ``""`` for a text value.
    none : str
        Text shown for a missing (None or non-finite) value.

    Raises
    ------
    KeyError
        A scalar key without a label (every printed value must be named).
    """
    rows = []
    for key, value in data.items():
        if isinstance(value, (dict, list, tuple)):
            continue
        label, unit = labels[key]
        rows.append(missing_as_text(label, value, unit, none))
    return rows


def missing_as_text(label: str, value, unit: str, none: str = NO_VALUE) -> tuple:
    """One row; a missing (None, NaN, inf) value becomes the text ``none`` without unit."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return (label, none, "")
    return (label, value, unit)


def common_options(parser: argparse.ArgumentParser, rig: bool = True) -> None:
    """Add ``--json``, ``--quiet`` and (optionally) ``--rig`` to a subcommand."""
    if rig:
        parser.add_argument("--rig", metavar="FILE",
                            help="TOML rig file (keys: Rig field names, SI units); "
                                 "default: thesis Table 2.1")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--quiet", action="store_true", help="no progress output on stderr")


def flag_aliases(parser: argparse.ArgumentParser, **aliases) -> None:
    """Declare the API parameters behind a subcommand's flags.

    ``flag_aliases(p, speed=("speed_kmh", 3.6, "km/h"))`` says that the numeric layer's
    ``speed`` (SI, m/s) is the flag with dest ``speed_kmh`` times 1/3.6: an
    :class:`~symsusp.core.errors.InputError` about ``speed`` is then reported as
    ``--speed-kmh = <as typed> ...`` with the allowed range in km/h. A value is a dest
    name (scale 1) or ``(dest, scale, unit)`` with SI value = typed value / scale.
    """
    table = dict(parser.get_default("_aliases") or {})
    for name, spec in aliases.items():
        table[name] = (spec, 1.0, None) if isinstance(spec, str) else tuple(spec)
    parser.set_defaults(_aliases=table)


def _scaled(bound: float, scale: float) -> float:
    """A bound converted to the flag's units, without binary noise (0.036, not
    0.036000000000000004)."""
    return float(f"{bound * scale:.12g}") if scale != 1.0 else bound


def check(flag: str, value, interval, scale: float = 1.0, unit: str | None = None) -> None:
    """Check a flag's value (in the flag's units) against a SI ``Interval`` of
    :mod:`symsusp.core.limits` or :data:`symsusp.core.rig.ENVELOPE`.

    ``scale`` converts SI to the flag's units (3.6 for km/h, 1000 for mm).
    """
    from symsusp.core.errors import require_range
    u = interval.unit if unit is None else unit
    require_range(flag, value, _scaled(interval.low, scale), _scaled(interval.high, scale),
                  low_open=interval.low_open, high_open=interval.high_open,
                  unit="" if u == "1" else u)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="symsusp", description="Energy-regenerative suspension analysis "
                     "(derived closed forms, design charts, validation).")
    parser.add_argument("--version", action="version", version=f"symsusp {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True
    opt = commands.add_parser("optimize", help="global and local optima of a design problem")
    optimize = opt.add_subparsers(dest="problem", metavar="PROBLEM", parser_class=_Parser)
    optimize.required = True
    ch = commands.add_parser("chart", help="draw a design chart or figure to a file")
    chart = ch.add_subparsers(dest="chart", metavar="CHART", parser_class=_Parser)
    chart.required = True
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        module.register(commands, optimize, chart)
    return parser


def _subcommand_parser(parser, args):
    """The (innermost) subparser that parsed ``args``."""
    for action in parser._subparsers._group_actions if parser._subparsers else ():
        chosen = getattr(args, action.dest, None)
        if chosen in getattr(action, "choices", {}):
            return _subcommand_parser(action.choices[chosen], args)
    return parser


def _as_flag(message: str, sub) -> str:
    """Legacy errors without a ``parameter``: name the flag where the message starts
    with the dest of one (``f_high = 2 is outside ...`` -> ``--f-high = 2 ...``)."""
    name = message.split(" = ", 1)[0]
    if " " in name or name.startswith("-"):
        return message
    for action in sub._actions:
        if action.dest in (name, name.replace("-", "_")) and action.option_strings:
            return action.option_strings[-1] + message[len(name):]
    return message


def _find_action(sub, token: str):
    """The optional action a command-line token (``--k``, ``--speed-k``) refers to."""
    actions = sub._option_string_actions
    if token in actions:
        return actions[token]
    matches = {a for opt, a in actions.items() if opt.startswith(token) and token.startswith("--")}
    return matches.pop() if len(matches) == 1 else None


def _typed_values(sub, tokens) -> dict:
    """``{dest: [text, ...]}``: the values exactly as typed after each flag."""
    typed = {}
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        if tok == "--":
            break
        if tok.startswith("--"):
            name, eq, rest = tok.partition("=")
            action = _find_action(sub, name)
            if action is not None and action.nargs != 0:
                if eq:
                    typed[action.dest] = [rest]
                else:
                    n = action.nargs if isinstance(action.nargs, int) else 1
                    if action.nargs in ("+", "*"):
                        n = 0
                        while i + 1 + n < len(tokens) and not tokens[i + 1 + n].startswith("--"):
                            n += 1
                    typed[action.dest] = list(tokens[i + 1:i + 1 + n])
                    i += n
        i += 1
    return typed


def _same(value, parsed, scale: float) -> bool:
    """Whether an error's (SI) ``value`` is the flag's parsed value (in flag units)."""
    if isinstance(parsed, str) or isinstance(value, str):
        return str(value) == str(parsed)
    try:
        v, p = float(value), float(parsed) / scale
    except (TypeError, ValueError):
        return False
    return v == p or (math.isfinite(v) and abs(v - p) <= 1e-12 * max(1.0, abs(v)))


def cli_message(exc, sub, args, tokens) -> str:
    """The one-line message for an :class:`InputError`, in the user's terms."""
    from symsusp.core.errors import format_bounds, format_number
    parameter, detail = getattr(exc, "parameter", None), getattr(exc, "detail", None)
    if parameter is None or detail is None:
        return _as_flag(str(exc), sub)
    aliases = getattr(args, "_aliases", None) or {}
    base, _, part = parameter.partition(" ")
    scale, unit = 1.0, None
    by_dest = {a.dest: a for a in sub._actions if a.option_strings}
    if base.startswith("-"):
        action = sub._option_string_actions.get(base)
    elif parameter in aliases:
        dest, scale, unit = aliases[parameter]
        action, part = by_dest.get(dest), ""
    else:
        action, part = by_dest.get(parameter), ""
    if action is None:
        return str(exc)
    flag = next((o for o in action.option_strings if o.startswith("--")),
                action.option_strings[-1])
    label = f"{flag} {part}" if part else flag
    index = 0
    if part and isinstance(action.metavar, tuple) and part in action.metavar:
        index = action.metavar.index(part)
    parsed = getattr(args, action.dest, None)
    if isinstance(parsed, (list, tuple)):
        parsed = parsed[index] if index < len(parsed) else None
    typed = _typed_values(sub, tokens).get(action.dest)
    if parsed is None or not _same(exc.value, parsed, scale):
        return str(exc)   # about a value derived from, not typed as, this flag
    shown = typed[index] if typed and index < len(typed) else f"{format_number(parsed)} " \
        "(the default)"
    if scale != 1.0:
        if exc.bounds is not None:
            lo, hi, lo_open, hi_open = exc.bounds
            detail = (f"is outside the allowed range "
                      f"{format_bounds(_scaled(lo, scale), _scaled(hi, scale), lo_open, hi_open)}"
                      f" {unit}")
        else:
            detail = f"({parameter} = {format_number(exc.value)} {exc.unit}) {detail}"
    return f"{label} = {shown} {detail}".rstrip()


def _quiet_stdout() -> None:
    """After a closed pipe: point stdout at /dev/null so the exit flush is silent."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _run(argv, parser=None) -> int:
    tokens = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser() if parser is None else parser
    try:
        args = parser.parse_args(tokens)
    except SystemExit as exc:      # argparse: --help (0) or a usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    from symsusp.core.errors import InputError
    try:
        code = args.func(args)
    except InputError as exc:
        sub = _subcommand_parser(parser, args)
        message = " ".join(cli_message(exc, sub, args, tokens).split())
        print(f"symsusp: error: {message}", file=sys.stderr)
        return 2
    except MemoryError:
        print("symsusp: error: out of memory (make the job smaller)", file=sys.stderr)
        return 2
    except BrokenPipeError:
        raise
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"symsusp: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0 if code is None else code


def main(argv=None, parser=None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit status.

    0 success, 2 bad input (one line on stderr), 130 interrupted, 141 closed pipe.
    ``parser``: one from :func:`build_parser` to reuse, for a program that runs many
    commands in-process (building it takes about 9 ms).
    """
    try:
        code = _run(argv, parser)
        sys.stdout.flush()
        return code
    except KeyboardInterrupt:
        print("symsusp: interrupted", file=sys.stderr)
        return 130
    except ImportError as exc:
        # Ctrl-C while a compiled extension initialises (SciPy's HiGHS, at start-up)
        # surfaces as "ImportError: initialization failed" raised from the interrupt
        if isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):
            print("symsusp: interrupted", file=sys.stderr)
            return 130
        raise
    except BrokenPipeError:
        _quiet_stdout()
        return 141


if __name__ == "__main__":
    sys.exit(main())
