"""The CLI's table output: every row named, every number with a unit (or marked
dimensionless / a count), no bare placeholder for a missing value; one flag placeholder
style; ``--version``.

Each command runs once in-process (``reproduce``, ``latex`` and ``campaign`` are left out:
they write files, not tables, and take long).
"""

from __future__ import annotations

import argparse
import re
import shlex
import shutil
from pathlib import Path

import numpy as np
import pytest

import symsusp
from symsusp import cli
from symsusp.cli import control, damper, harmonic, nonlinear, road, stochastic
from symsusp.cli import _vehicle
from symsusp.core import output

ROOT = Path(__file__).resolve().parent.parent
QC = "--model quarter-car --rig examples/rigs/passenger_car.toml"
COMMANDS = [
    "damper --R-load 40",
    "harmonic --R-load 40",
    f"harmonic {QC} --R-load 40 --f-low 0.5 --f-high 20",
    "optimize harmonic --k-count 3",
    "chart harmonic --figure 2.7 --out fig.svg",
    "stochastic --class C --speed-kmh 50 --R-load 40",
    f"stochastic {QC} --class C --speed-kmh 50 --R-load 40",
    "optimize stochastic --situation city",
    f"optimize stochastic {QC} --class C --speed-kmh 50 --travel-limit 0.02",
    "control --excitation bump --strategy all",
    "control --excitation harmonic --strategy passive --duration 1",
    "control --excitation road --strategy skyhook-active --duration 0.5",
    f"control {QC} --excitation bump --strategy passive",
    "duffing --epsilon 0.1 --mu 1.51 --f 19.1 --kN 1.1 --sigma 10",
    "duffing --epsilon 0.1 --mu 1.51 --f 19.1 --kN 1.1 --sigma-range -5 25 --points 31",
    "piecewise --method averaging",
    "road --class C --speed-kmh 50 --duration 2 --out road.csv",
    "road --class C --distance-based --length-m 400 --out p.csv",
    "road classify --profile profile.csv",
    "road iri --class C",
    "road iri --value 3.5",
    "road iri --profile profile.csv",
    "road analyze --profile profile.csv --speed-kmh 50 --R-load 40 --strategies passive",
    "trip --speed-trace trace.csv --class C --R-load 40 --no-time-domain",
]
UNITLESS_TEXT = re.compile(r"^[^0-9]*$|^Fig\. ")
"""Text values that need no unit: words, file names without digits, a figure number."""


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli_output")
    shutil.copytree(ROOT / "examples" / "rigs", path / "examples" / "rigs")
    (path / "trace.csv").write_text("time_s,speed_kmh\n0,30\n30,50\n60,50\n90,20\n")
    return path


@pytest.fixture
def recorded(monkeypatch, workdir):
    """The rows each command hands to ``emit`` (and still prints them)."""
    monkeypatch.chdir(workdir)
    if not (workdir / "profile.csv").exists():
        assert cli.main(shlex.split("road --class C --distance-based --length-m 1000 "
                                    "--out profile.csv --json")) == 0
    tables = []

    def emit(result, as_json, table=None, stream=None):
        tables.append(table)
        output.emit(result, as_json, table, stream)

    for module in (control, damper, harmonic, nonlinear, road, stochastic, _vehicle):
        monkeypatch.setattr(module, "emit", emit)
    return tables


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


@pytest.mark.parametrize("line", COMMANDS)
def test_every_row_is_labelled_with_a_unit(recorded, capsys, line):
    capsys.readouterr()
    assert cli.main(shlex.split(line) + ["--quiet"]) == 0
    out = capsys.readouterr().out
    assert len(recorded) == 1 and recorded[0] is not None, "emit without labelled rows"
    rows = recorded[0]
    assert rows
    labels = [label for label, _, _ in rows]
    assert len(set(labels)) == len(labels), "a row printed twice"
    for label, value, unit in rows:
        assert isinstance(label, str) and label.strip() and not label.startswith(" ")
        assert value is not None, f"{label}: a missing value must be said in words"
        if _is_number(value):
            assert np.isfinite(value), label
            assert unit.strip(), f"{label} = {value} has no unit (or dimensionless marker)"
        else:
            assert isinstance(value, str), (label, value)
            try:
                float(value)
            except ValueError:
                pass
            else:
                pytest.fail(f"{label} = {value!r}: a number printed as text without unit")
            assert unit.strip() or UNITLESS_TEXT.search(value), (label, value)
    lines = out.splitlines()
    assert len(lines) == len(rows)
    for text, (label, _, _) in zip(lines, rows):
        assert text.startswith(label)
        shown = text[len(label):].strip()
        assert shown and shown[0] not in "—[(", text    # no bare dash, no list


def test_missing_values_are_said_in_words(recorded, capsys):
    assert cli.main(["piecewise", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "jump frequency f_jump  none (no jump)" in out.replace("    ", "  ") or \
        re.search(r"f_jump\s+none \(no jump\)", out)


def test_harmonic_says_how_its_two_accelerations_differ(recorded, capsys):
    assert cli.main(["harmonic", "--R-load", "40"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"RMS acceleration transmissibility \(per m of road\)\s+\S+ 1/s²", out)
    assert re.search(r"RMS acceleration at amplitude Y\s+\S+ m/s²", out)


def test_bump_peaks_are_named_rows(recorded, capsys):
    assert cli.main(["control", "--excitation", "bump", "--strategy", "passive"]) == 0
    out = capsys.readouterr().out
    for point in (1, 2, 3):
        assert re.search(rf"passive: peak acceleration at point {point}\s+[0-9.]+ m/s²", out)


def _options(parser, prefix="symsusp"):
    """(command, option, metavar part) of every option that takes a value."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _options(sub, f"{prefix} {name}")
        elif action.option_strings and action.nargs != 0:
            parts = action.metavar if isinstance(action.metavar, tuple) else (action.metavar,)
            for part in parts:
                yield prefix, action.option_strings[0], part


def test_one_placeholder_style_for_every_flag():
    """Every value flag has an explicit upper-case placeholder: a unit (N_PER_M, HZ, OHM),
    NUMBER for a dimensionless value, N for a count, NAME for a choice, FILE / DIR,
    NAME=VALUE for an assignment (``--param``)."""
    options = list(_options(cli.build_parser()))
    assert len(options) > 100
    style = re.compile(r"^[A-Z][A-Z0-9_]*$|^A-H$|^NAME=VALUE$")
    bad = [o for o in options if o[2] is None or not style.match(o[2])]
    assert bad == []
    assert not [o for o in options if "/" in str(o[2])]


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.build_parser().parse_args(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"symsusp {symsusp.__version__}"
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"symsusp {symsusp.__version__}"


def _readme_examples():
    """(command, shown lines) of the README's ``$ symsusp ...`` output examples."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    for block in re.findall(r"```text\n(\$ symsusp .*?)```", text, re.S):
        first, *shown = block.rstrip("\n").splitlines()
        yield first[len("$ symsusp "):], shown


README_EXAMPLES = list(_readme_examples())


def test_readme_has_output_examples():
    assert len(README_EXAMPLES) >= 4


@pytest.mark.parametrize("line, shown", README_EXAMPLES, ids=[e[0] for e in README_EXAMPLES])
def test_readme_output_is_what_the_command_prints(recorded, capsys, line, shown):
    """The README's example output appears, in order, in what the command prints now
    (``...`` stands for rows left out)."""
    capsys.readouterr()
    assert cli.main(shlex.split(line) + ["--quiet"]) == 0
    printed = capsys.readouterr().out.splitlines()
    position = 0
    for expected in shown:
        if expected == "...":
            continue
        assert expected in printed[position:], f"README line not printed: {expected!r}"
        position = printed.index(expected, position) + 1
    if shown[-1] != "...":
        assert position == len(printed), "README leaves out the last rows without '...'"
    if shown[0] != "...":
        assert printed[0] == shown[0]
