"""The ``symsusp`` command line.

Each submodule of :mod:`symsusp.cli` (one per topic) adds its subcommands through
``register(commands, optimize, chart)``; this module only wires them up and turns
:class:`~symsusp.core.errors.InputError` into one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from symsusp import __version__
from symsusp.core.errors import InputError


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


def common_options(parser: argparse.ArgumentParser, rig: bool = True) -> None:
    """Add ``--json``, ``--quiet`` and (optionally) ``--rig`` to a subcommand."""
    if rig:
        parser.add_argument("--rig", metavar="FILE",
                            help="TOML rig file (keys: Rig field names, SI units); "
                                 "default: thesis Table 2.1")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--quiet", action="store_true", help="no progress output on stderr")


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


def _as_flag(message: str, parser, args) -> str:
    """Name the command-line flag where an error names the API parameter behind it.

    The numeric layers say ``f_high = 2 is outside ...``; at the CLI the user typed
    ``--f-high``.
    """
    name = message.split(" = ", 1)[0]
    if " " in name or name.startswith("-"):
        return message
    for action in _subcommand_parser(parser, args)._actions:
        if action.dest == name and action.option_strings:
            return action.option_strings[-1] + message[len(name):]
    return message


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.func(args)
    except InputError as exc:
        print(f"symsusp: error: {_as_flag(str(exc), parser, args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("symsusp: interrupted", file=sys.stderr)
        return 130
    return 0 if code is None else code


if __name__ == "__main__":
    sys.exit(main())
