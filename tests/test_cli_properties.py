"""Property tests (Hypothesis) over every CLI command's flags and over user rigs.

Each drawn command line either exits 0 with finite JSON outputs (no NaN, no inf, no
null where a number belongs) and leaves exactly the file it was asked to write, or exits
2 with one line on stderr that names a flag -- never status 1, never a traceback, never
a partial or temporary file. Flag values mix ordinary values, the edges of the allowed
ranges and values well outside them (0, negatives, 1e300, 1e-300, nan, text). Valid
values are kept cheap (short durations, few points) so that the whole file runs in
seconds.
"""

from __future__ import annotations

import json
import math
import re

import matplotlib
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from symsusp import cli
from symsusp.core.rig import ENVELOPE, ENVELOPE_CORNERS

matplotlib.use("Agg")
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")   # no overflow warnings

BAD = ["0", "-1", "1e300", "-1e300", "1e-300", "nan", "inf", "abc"]


def values(*good):
    """Flag values: the given ordinary ones, or one of the bad ones."""
    return st.one_of(st.sampled_from(list(good)), st.sampled_from(BAD))


R_LOAD = values("0", "10", "40", "490", "1e9")
DAMPING = values("50", "500", "3415", "3416")
SPRING = values("100", "10795", "25220", "1e7", "1.1e7")
FREQ = values("0.5", "2", "9", "20", "1000")
SPEED = values("1", "36", "50", "120", "360", "361")
CLASS = values("A", "c", "H", "Z", "")
FOOT = values("0.001", "0.1", "1")
OUT_FIG = st.sampled_from(["f.svg", "f.png", "f.pdf", "f.bmp", "f", "adir.svg",
                           "afile/f.svg"])

# command -> (fixed words, {flag: strategy}, required flags, [one-of groups], examples)
COMMANDS = {
    "damper": (["damper"], {"--R-load": R_LOAD}, {"--R-load"}, [], 12),
    "harmonic": (["harmonic"], {"--k": SPRING, "--f-low": FREQ, "--f-high": FREQ,
                                "--amplitude": values("0.001", "0.01", "0.5", "0.6")},
                 set(), [{"--R-load": R_LOAD, "--c": DAMPING}], 25),
    "optimize harmonic": (["optimize", "harmonic"], {
        "--bounce-limit": values("1.5", "2", "5"), "--k-count": values("2", "3", "501"),
        "--f-low": FREQ, "--f-high": FREQ}, set(),
        [{"--k-range": st.tuples(SPRING, SPRING), "--R-range": st.tuples(R_LOAD, R_LOAD)}],
        10),
    "stochastic": (["stochastic"], {"--class": CLASS, "--speed-kmh": SPEED, "--k": SPRING,
                                    "--footprint": FOOT, "--waviness": values("2", "2.5"),
                                    "--class-level": values("mean", "upper", "lower"),
                                    "--weighting": values("thesis", "iso2631")},
                   {"--class", "--speed-kmh"}, [{"--R-load": R_LOAD, "--c": DAMPING}], 25),
    "optimize stochastic": (["optimize", "stochastic"], {
        "--situation": values("city", "highway-1", "off-road"), "--footprint": FOOT,
        "--k-range": st.tuples(SPRING, SPRING), "--R-range": st.tuples(R_LOAD, R_LOAD)},
        {"--situation"}, [], 8),
    "road": (["road"], {"--class": CLASS, "--speed-kmh": SPEED,
                        "--duration": values("0.5", "2", "1e6"),
                        "--sample-rate": values("100", "1000", "2000"),
                        "--seed": values("0", "1", "4294967295", "4294967296", "-1"),
                        "--method": values("harmonic", "white-noise"),
                        "--waviness": values("2", "3"), "--out": st.just("r.csv")},
             {"--class", "--speed-kmh", "--out"}, [], 15),
    "control": (["control"], {
        "--excitation": values("bump", "road", "chirp", "harmonic"),
        "--strategy": values("passive", "skyhook-onoff", "self-powered"),
        "--R-load": R_LOAD, "--c-sky": DAMPING, "--c-min": values("0", "10"),
        "--c-max": DAMPING, "--battery-wh": values("1", "24000"),
        "--initial-energy-j": values("0", "10"), "--duration": values("0.05", "0.2", "1e5"),
        "--time-step": values("1e-3", "5e-3", "0.01", "0.011"),
        "--bump-width-mm": values("100", "350"), "--bump-height-mm": values("10", "50"),
        "--speed-kmh": SPEED, "--road-class": CLASS, "--seed": values("1", "-1")},
        {"--excitation", "--strategy", "--duration"}, [], 25),
    "duffing": (["duffing"], {"--epsilon": values("0.05", "0.1", "0.9", "1"),
                              "--mu": values("0.5", "1.51", "100"),
                              "--f": values("1", "19.1", "1000"),
                              "--kN": values("-1", "0", "1.1", "100"),
                              "--points": values("3", "5", "20002")},
                {"--epsilon", "--mu", "--f", "--kN"},
                [{"--sigma": values("-5", "0", "10", "1000"),
                  "--sigma-range": st.tuples(values("-5", "0"), values("5", "25"))}], 12),
    "piecewise": (["piecewise"], {"--amplitude": values("0.002", "0.007", "0.5"),
                                  "--gap": values("0.001", "0.004", "0.5"),
                                  "--R-load": R_LOAD, "--k1": SPRING,
                                  "--k2": values("0", "116109", "1e7"),
                                  "--f-low": values("1", "2"), "--f-high": values("5", "10")},
                  set(), [], 10),
    "road distance": (["road", "--distance-based"], {
        "--class": CLASS, "--length-m": values("10", "100", "1e9"),
        "--spacing-m": values("0.05", "0.25", "1e-9"), "--seed": values("1", "-1"),
        "--out": st.just("d.csv")}, {"--class", "--length-m", "--out"}, [], 6),
    "road iri": (["road", "iri"], {}, set(),
                 [{"--value": values("1", "4", "20"), "--profile": values("profile.csv")}], 6),
    "road analyze": (["road", "analyze", "--profile", "profile.csv"], {
        "--speed-kmh": SPEED, "--k": SPRING, "--R-load": R_LOAD, "--footprint": FOOT},
        {"--speed-kmh"}, [], 6),
    "trip": (["trip", "--speed-trace", "trace.csv", "--no-time-domain"], {
        "--k": SPRING, "--R-load": R_LOAD, "--footprint": FOOT}, set(),
        [{"--class": CLASS, "--iri": values("1", "4", "20")}], 6),
    "chart harmonic": (["chart", "harmonic"], {"--out": OUT_FIG,
                                               "--figure": values("3.2", "2.7", "9.9")},
                       {"--out"}, [], 5),
    "chart stochastic": (["chart", "stochastic"], {"--out": OUT_FIG,
                                                   "--situation": values("city", "x")},
                         {"--out", "--situation"}, [], 5),
    "chart control": (["chart", "control"], {
        "--out": OUT_FIG, "--excitation": values("bump", "road"),
        "--strategy": values("passive"), "--duration": values("0.1", "1e5")},
        {"--out", "--excitation", "--strategy", "--duration"}, [], 5),
    "chart duffing": (["chart", "duffing"], {"--out": OUT_FIG, "--epsilon": values("0.1"),
                                             "--mu": values("1.51")}, {"--out"}, [], 4),
    "chart piecewise": (["chart", "piecewise"], {"--out": OUT_FIG, "--gap": values("0.004")},
                        {"--out"}, [], 4),
}


@st.composite
def command_lines(draw, name):
    words, flags, required, groups, _ = COMMANDS[name]
    argv = list(words)

    def add(flag, strategy):
        value = draw(strategy)
        argv.extend([flag, *value] if isinstance(value, tuple) else [flag, value])

    for flag, strategy in flags.items():
        if flag in required or draw(st.booleans()):
            add(flag, strategy)
    for group in groups:
        flag = draw(st.sampled_from(sorted(group)))
        add(flag, group[flag])
    return argv + ["--json", "--quiet"]


OPTIONAL = re.compile(r"jump[^.]*$|\.time_domain$|\.local\[\d+\]\.(rms_a|avg_p)$")
"""Outputs documented as null when absent: no jump in the sweep, --no-time-domain, the
other goal's index of a local harmonic optimum."""


def assert_finite(obj, where="output"):
    if isinstance(obj, dict):
        for key, value in obj.items():
            if value is None and OPTIONAL.search(f"{where}.{key}"):
                continue
            assert_finite(value, f"{where}.{key}")
    elif isinstance(obj, list):
        for i, value in enumerate(obj):
            assert_finite(value, f"{where}[{i}]")
    elif obj is None:
        raise AssertionError(f"{where} is null (a non-finite number)")
    elif isinstance(obj, float):
        assert math.isfinite(obj), where


def files_under(path):
    return sorted(str(p.relative_to(path)) for p in path.rglob("*"))


def check_run(capsys, workdir, argv):
    before = set(files_under(workdir))
    code = cli.main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 2), (argv, code, err)
    assert "Traceback" not in err, (argv, err)
    new = set(files_under(workdir)) - before
    if code == 2:
        assert err.count("\n") == 1 and re.match(r"symsusp[\w ]*: error: ", err), (argv, err)
        assert re.search(r"--[A-Za-z]|rig file", err), (argv, err)   # names the flag
        assert out == "" and not new, (argv, new)
        return
    assert_finite(json.loads(out))
    written = {argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--out"}
    assert new == written, (argv, new)       # only the file asked for, no temporaries
    for name in new:
        (workdir / name).unlink()


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    (tmp_path / "afile").write_text("a regular file\n")
    (tmp_path / "adir.svg").mkdir()
    rng = np.random.default_rng(8608)           # a 500 m profile and a 1 min speed trace
    x = np.arange(2000) * 0.25
    np.savetxt(tmp_path / "profile.csv", np.column_stack([x, np.cumsum(
        rng.standard_normal(x.size)) * 1e-3]), delimiter=",", fmt="%.9g",
        header="distance_m,elevation_m", comments="")
    t = np.arange(0.0, 60.0)
    np.savetxt(tmp_path / "trace.csv", np.column_stack([t, 40 + 20 * np.sin(t / 10)]),
               delimiter=",", fmt="%.6g", header="time_s,speed_kmh", comments="")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _settings(name):
    return settings(max_examples=COMMANDS[name][4], deadline=None, derandomize=True,
                    database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_exits_0_with_finite_json_or_2_naming_the_flag(capsys, workdir, name):
    @_settings(name)
    @given(command_lines(name))
    def prop(argv):
        check_run(capsys, workdir, argv)
    prop()


GOOD = {   # one ordinary command line per command: the success path is always exercised
    "damper": "damper --R-load 40",
    "harmonic": "harmonic --R-load 40",
    "optimize harmonic": "optimize harmonic --k-count 2",
    "stochastic": "stochastic --class c --speed-kmh 50 --R-load 40",
    "optimize stochastic": "optimize stochastic --situation city",
    "road": "road --class C --speed-kmh 50 --duration 1 --out r.csv",
    "road distance": "road --distance-based --class C --length-m 50 --out d.csv",
    "road iri": "road iri --value 4",
    "road analyze": "road analyze --profile profile.csv --speed-kmh 36",
    "trip": "trip --speed-trace trace.csv --no-time-domain --class C",
    "control": "control --excitation bump --strategy self-powered",
    "duffing": "duffing --epsilon 0.1 --mu 1.51 --f 19.1 --kN 1.1 --sigma-range -5 25 "
               "--points 5",
    "piecewise": "piecewise",
    "chart harmonic": "chart harmonic --out f.svg",
    "chart stochastic": "chart stochastic --situation city --out f.png",
    "chart control": "chart control --excitation bump --strategy passive --out f.pdf",
    "chart duffing": "chart duffing --out f.svg",
    "chart piecewise": "chart piecewise --out f.svg",
}


def test_good_lines_cover_every_command():
    assert set(GOOD) == set(COMMANDS)


@pytest.mark.parametrize("name", sorted(GOOD))
def test_ordinary_command_line_succeeds_with_finite_json(capsys, workdir, name):
    argv = GOOD[name].split() + ["--json", "--quiet"]
    code = cli.main(argv)
    out, err = capsys.readouterr()
    assert code == 0, err
    assert_finite(json.loads(out))
    for path in {argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--out"}:
        assert (workdir / path).stat().st_size > 0


# -- user rigs over the envelope ----------------------------------------------------------------
@st.composite
def rig_files(draw):
    """A rig TOML: a corner of the envelope, then a few fields drawn inside the envelope."""
    fields = dict(ENVELOPE_CORNERS[draw(st.sampled_from(sorted(ENVELOPE_CORNERS)))])
    for name in draw(st.lists(st.sampled_from(sorted(ENVELOPE)), max_size=3, unique=True)):
        iv = ENVELOPE[name]
        lo = iv.low if iv.low > 0 else iv.high * 1e-6
        fields[name] = draw(st.floats(math.log10(lo), math.log10(iv.high)).map(
            lambda e: min(max(10.0 ** e, lo), iv.high)))
    return "".join(f"{k} = {float(v)!r}\n" for k, v in fields.items())


RIG_COMMANDS = [
    ["damper", "--R-load", "40"],
    ["harmonic", "--R-load", "40"],
    ["stochastic", "--class", "C", "--speed-kmh", "50", "--R-load", "40"],
    ["control", "--excitation", "bump", "--strategy", "passive"],
    ["piecewise"],
]


@settings(max_examples=30, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(rig_files(), st.sampled_from(RIG_COMMANDS))
def test_commands_on_rigs_across_the_envelope(capsys, workdir, text, words):
    (workdir / "user.toml").write_text(text)
    check_run(capsys, workdir, [*words, "--rig", "user.toml", "--json", "--quiet"])
