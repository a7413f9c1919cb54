"""The catalogue of issue 10: every family of bad input ends in one line, exit 2, no file.

Families: silently wrong physics (damping no load resistance realises, overflowing
values), resource limits (durations × rates, point and grid counts), operating-system
errors on output paths (missing folder under a file, onto a directory, a too-long name,
figure extensions), and the smaller ones (negative seeds, flags named with the value as
typed, ``%g`` rounding, lower-case road classes, Ctrl-C, a closed pipe). The commands run
in-process (``symsusp.cli.main``) except where a real process is the point (signals,
pipes).
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time

import matplotlib
import pytest

from symsusp import cli

matplotlib.use("Agg")

C_MAX = "3415.280458651237"          # Table 2.1 rig, N·s/m


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def files_under(path):
    return sorted(str(p.relative_to(path)) for p in path.rglob("*"))


# (id, arguments, text the one-line message must contain); {tmp} is the test's folder
CASES = [
    # -- issue 21: documented ranges on every command that drives a model over a road ----
    ("analyze-footprint-tiny", "road analyze --profile {tmp}/p.csv --speed-kmh 50 "
     "--footprint 1e-9", "--footprint = 1e-9 is outside the allowed range [0.001, 1] m"),
    ("analyze-k-overflow", "road analyze --profile {tmp}/p.csv --speed-kmh 50 --k 1e300",
     "--k = 1e300 is outside the allowed range [100, 10000000] N/m"),
    ("control-period-too-long", "control --excitation bump --strategy passive --R-load 0 "
     "--rig {tmp}/light.toml", "--time-step = 0.001 (the default) s does not resolve the "
     "rig's fastest mode"),
    ("harmonic-speed-one-road", "harmonic --R-load 40 --speed-kmh 60",
     "--speed-kmh = 60 is for a model file on several road inputs"),
    # -- silently wrong physics ------------------------------------------------------------
    ("stochastic-c-above-cmax", "stochastic --class C --speed-kmh 50 --c 1e6",
     f"--c = 1e6 is outside the allowed range (0, {C_MAX}] N·s/m"),
    ("stochastic-c-negative", "stochastic --class C --speed-kmh 50 --c -100",
     "--c = -100 is outside the allowed range (0,"),
    ("harmonic-k-overflow", "harmonic --R-load 40 --k 1e300",
     "--k = 1e300 is outside the allowed range [100, 10000000] N/m"),
    ("stochastic-speed-overflow", "stochastic --class C --speed-kmh 1e300 --R-load 40",
     "--speed-kmh = 1e300 is outside the allowed range [0.036, 360] km/h"),
    ("harmonic-band-overflow", "harmonic --R-load 40 --f-high 1e300",
     "--f-high = 1e300 is outside the allowed range [0.01, 1000] Hz"),
    ("harmonic-amplitude", "harmonic --R-load 40 --amplitude 1e200", "--amplitude = 1e200"),
    ("damper-R-overflow", "damper --R-load 1e300", "--R-load = 1e300"),
    ("control-c-sky-overflow", "control --excitation bump --c-sky 1e300", "--c-sky = 1e300"),
    ("control-c-max-above", "control --excitation bump --c-max 5000",
     f"--c-max = 5000 is outside the allowed range [0, {C_MAX}]"),
    ("piecewise-k2-overflow", "piecewise --k2 1e300", "--k2 = 1e300"),
    ("duffing-forcing-overflow", "duffing --epsilon 0.1 --mu 1.5 --f 1e300 --kN 1 --sigma 1",
     "--f = 1e300"),
    ("optimize-R-range", "optimize stochastic --situation city --R-range 5 1e300",
     "--R-range HIGH = 1e300"),
    ("optimize-k-range", "optimize harmonic --k-range 1e4 1e300", "--k-range B = 1e300"),
    ("bounce-infeasible", "optimize harmonic --bounce-limit 0.01",
     "--bounce-limit = 0.01: no (k, c)"),
    ("chart-bounce-infeasible", "chart harmonic --out {tmp}/c.png --bounce-limit 0.01",
     "--bounce-limit = 0.01: no (k, c)"),
    # -- resource limits -------------------------------------------------------------------
    ("control-duration", "control --excitation bump --duration 1e5",
     "--duration = 1e5 s asks for 9e+08 member-steps"),
    ("control-time-step", "control --excitation harmonic --time-step 1e-6",
     "asks for 8.1e+08 member-steps"),
    ("duffing-points", "duffing --epsilon 0.1 --mu 1.51 --f 19.1 --kN 1.1 "
     "--sigma-range -5 25 --points 2000000", "--points = 2000000 is outside the allowed "
     "range [3, 20001]"),
    ("harmonic-k-count", "optimize harmonic --k-count 10000000",
     "--k-count = 10000000 is outside the allowed range [2, 500]"),
    ("road-samples", "road --class C --speed-kmh 50 --duration 1e5 --out {tmp}/r.csv",
     "--duration = 1e5 s asks for 1e+08 samples"),
    ("road-rate", "road --class C --speed-kmh 50 --duration 100 --sample-rate 1e6 "
     "--out {tmp}/r.csv", "above the limit 10000000"),
    # -- files -----------------------------------------------------------------------------
    ("under-a-file", "chart harmonic --out {tmp}/afile/x.svg", "is a file, not a directory"),
    ("onto-a-directory", "chart harmonic --out {tmp}/adir.svg", "it is an existing directory"),
    ("name-too-long", "chart harmonic --out {tmp}/" + "x" * 300 + ".svg", "bytes long"),
    ("bmp-stochastic", "chart stochastic --situation city --out {tmp}/x.bmp",
     "extension .bmp, which is not one of .png, .svg, .pdf"),
    ("no-ext-duffing", "chart duffing --out {tmp}/x", "extension (none)"),
    ("jpeg-piecewise", "chart piecewise --out {tmp}/x.jpeg", "extension .jpeg"),
    ("bmp-control", "chart control --excitation bump --out {tmp}/x.bmp", "extension .bmp"),
    ("bmp-harmonic", "chart harmonic --out {tmp}/x.bmp", "extension .bmp"),
    ("road-onto-directory", "road --class C --speed-kmh 50 --duration 1 --out {tmp}/adir.svg",
     "cannot be written"),
    ("road-under-file", "road --class C --speed-kmh 50 --duration 1 --out {tmp}/afile/r.csv",
     "cannot be written"),
    ("reproduce-onto-file", "reproduce --out {tmp}/afile", "an existing file, not a directory"),
    ("latex-under-file", "latex --out {tmp}/afile/tex", "is a file, not a directory"),
    ("rig-is-directory", "damper --R-load 40 --rig {tmp}/adir.svg", "cannot be read"),
    ("rig-missing", "damper --R-load 40 --rig {tmp}/none.toml", "does not exist"),
    # -- smaller ---------------------------------------------------------------------------
    ("road-seed", "road --class C --speed-kmh 50 --seed -1 --out {tmp}/r.csv",
     "--seed = -1 is outside the allowed range [0, 4294967295]"),
    ("control-seed", "control --excitation road --seed -1", "--seed = -1"),
    ("control-speed-as-typed", "control --excitation road --speed-kmh -36",
     "--speed-kmh = -36 is outside the allowed range [0.036, 360] km/h"),
    ("control-bump-mm-as-typed", "control --excitation bump --bump-height-mm 600",
     "--bump-height-mm = 600 is outside the allowed range [0.001, 500] mm"),
    ("control-battery-wh", "control --excitation bump --battery-wh 0",
     "--battery-wh = 0 is outside the allowed range (0, 1000000] W·h"),
    ("control-road-class", "control --excitation road --road-class x",
     "--road-class = x is not one of A, B"),
    ("stochastic-class", "stochastic --class Z --speed-kmh 50 --R-load 40", "--class = Z"),
    ("speed-abbreviated", "stochastic --class C --speed 1e300 --R-load 40",
     "--speed-kmh = 1e300"),
    ("speed-equals", "stochastic --class C --speed-kmh=-0.5 --R-load 40",
     "--speed-kmh = -0.5"),
    ("rig-efficiency-digits", "damper --R-load 40 --rig {tmp}/eff.toml",
     "screw_efficiency = 1.0000001 is outside the allowed range [0.1, 1]"),
    ("rig-unknown-key", "damper --R-load 40 --rig {tmp}/unknown.toml", "unknown key 'mass'"),
    ("duffing-sigma", "duffing --epsilon 0.1 --mu 1.51 --f 19.1 --kN 1.1 --sigma -20",
     "--sigma = -20 is outside the allowed range (-10, 100]"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    (tmp_path / "afile").write_text("a regular file\n")
    (tmp_path / "adir.svg").mkdir()
    (tmp_path / "eff.toml").write_text("screw_efficiency = 1.0000001\n")
    (tmp_path / "unknown.toml").write_text("mass = 20\n")
    (tmp_path / "light.toml").write_text("sprung_mass = 1.0\nmotor_inertia = 0.0\n"
                                         "gearhead_inertia = 0.0\nscrew_inertia = 0.0\n")
    (tmp_path / "p.csv").write_text("distance_m,elevation_m\n" + "".join(
        f"{0.05 * i:.2f},{0.002 * ((i * 7919) % 13 - 6) / 6:.5f}\n" for i in range(8000)))
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("args, needle", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_catalogue_case(capsys, workdir, args, needle):
    before = files_under(workdir)
    code, out, err = run(capsys, *args.format(tmp=workdir).split())
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("symsusp: error: "), err
    assert "Traceback" not in err and ".tmp" not in err and "/." not in err, err
    assert needle.format(tmp=workdir) in err, err
    assert out == ""
    assert files_under(workdir) == before          # nothing written, no temporary left


def test_catalogue_is_broad():
    assert len(CASES) >= 40


# -- behaviour that used to be wrong and now succeeds ------------------------------------------
def test_lowercase_road_class_in_every_command(capsys, workdir):
    code, out, _ = run(capsys, "stochastic", "--class", "c", "--speed-kmh", "50", "--R-load",
                       "40", "--json")
    assert code == 0 and json.loads(out)["road_class"] == "C"
    code, out, _ = run(capsys, "control", "--excitation", "road", "--road-class", "c",
                       "--strategy", "passive", "--duration", "0.5", "--json", "--quiet")
    assert code == 0 and json.loads(out)["excitation_parameters"]["road_class"] == "C"


def test_chart_duffing_says_what_it_wrote(capsys, workdir):
    code, out, err = run(capsys, "chart", "duffing", "--out", "d.svg", "--json")
    assert code == 0, err
    assert json.loads(out)["out"] == "d.svg"
    assert (workdir / "d.svg").read_text().lstrip().startswith("<?xml")
    assert files_under(workdir) == sorted(["adir.svg", "afile", "d.svg", "eff.toml",
                                           "light.toml", "p.csv", "unknown.toml"])


def test_interrupt_during_start_up_is_one_line(capsys, monkeypatch):
    def interrupted():
        raise KeyboardInterrupt
    monkeypatch.setattr(cli, "build_parser", interrupted)
    assert cli.main(["damper", "--R-load", "40"]) == 130
    assert capsys.readouterr().err == "symsusp: interrupted\n"


def test_closed_pipe_is_quiet(monkeypatch, capsys):
    class ClosedPipe(io.StringIO):
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")
    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    assert cli.main(["damper", "--R-load", "40", "--json"]) == 141
    assert capsys.readouterr().err == ""


def _env():
    return dict(os.environ, MPLBACKEND="Agg")


def test_closed_pipe_in_a_real_process():
    """``symsusp ... --json | head -c 100``: no traceback, no 'Exception ignored'."""
    p = subprocess.Popen([sys.executable, "-m", "symsusp", "optimize", "stochastic",
                          "--situation", "city", "--json"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=_env())
    p.stdout.read(100)
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=120) == 141 and err == "", err


def test_an_interrupt_inside_an_extensions_initialisation_is_an_interrupt(capsys,
                                                                          monkeypatch):
    """Ctrl-C while a compiled module initialises arrives as an ImportError raised from
    the KeyboardInterrupt (seen once: SciPy's HiGHS wrapper under load): still one line,
    status 130; any other ImportError stays an error."""
    def interrupted():
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc
    monkeypatch.setattr(cli, "build_parser", interrupted)
    assert cli.main(["damper", "--R-load", "40"]) == 130
    assert capsys.readouterr().err == "symsusp: interrupted\n"

    def broken():
        raise ImportError("no module named x")
    monkeypatch.setattr(cli, "build_parser", broken)
    with pytest.raises(ImportError):
        cli.main(["damper", "--R-load", "40"])


@pytest.mark.parametrize("delay", [0.15, 0.4])
def test_sigint_during_start_up_in_a_real_process(delay):
    p = subprocess.Popen([sys.executable, "-m", "symsusp", "optimize", "harmonic", "--json"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env())
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    if p.returncode == 0:          # a fast machine: the run had already finished
        return
    assert p.returncode in (130, -signal.SIGINT), err
    assert "Traceback" not in err.decode() and err.decode().count("\n") <= 1, err


def test_cli_imports_no_numpy_before_main():
    """An interrupt while NumPy loads is handled: ``symsusp.cli`` itself is stdlib only."""
    code = "import sys, symsusp.cli; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=_env(), timeout=60)
    assert out.stdout.strip() == "False", out.stderr
