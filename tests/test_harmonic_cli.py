"""CLI contract of ``symsusp harmonic``, ``optimize harmonic``, ``chart harmonic``."""

from __future__ import annotations

import json

import pytest

from symsusp.harmonic import analysis as H
from symsusp.core.rig import DEFAULT_RIG

KEYS = {"rms_a", "avg_p", "rms_acceleration", "avg_power", "rms_relative_displacement",
        "max_lambda"}


def test_harmonic_json_contract(cli):
    r = cli("harmonic", "--R-load", "40", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert KEYS <= set(out)
    c = float(DEFAULT_RIG.electrical_damping(40.0))
    ind = H.band_indices(DEFAULT_RIG, None, c)
    assert out["rms_a"] == pytest.approx(float(ind.rms_a), rel=1e-14)
    assert out["avg_power"] == pytest.approx(float(ind.avg_p) * 1e-4, rel=1e-14)
    assert out["rms_relative_displacement"] == pytest.approx(float(ind.rms_lambda) * 0.01)


def test_harmonic_by_damping_reports_load(cli):
    r = cli("harmonic", "--c", "500", "--k", "30000", "--f-low", "1", "--f-high", "10",
            "--amplitude", "0.005", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["R_load"] == pytest.approx(float(DEFAULT_RIG.load_resistance(500.0)))
    assert out["k"] == 30000.0 and out["f_high"] == 10.0


def test_harmonic_table_output(cli):
    r = cli("harmonic", "--R-load", "490")
    assert r.returncode == 0
    assert "RMS acceleration transmissibility (per m of road)" in r.stdout
    assert "largest stroke transmissibility λ = |Z/Y|" in r.stdout


@pytest.mark.parametrize("args, word", [
    (["--R-load", "40", "--f-low", "9", "--f-high", "2"], "--f-high"),
    (["--R-load", "40", "--f-low", "3", "--f-high", "3"], "--f-high"),
    (["--R-load", "40", "--f-low", "0"], "--f-low"),
    (["--R-load", "-5"], "R-load"),
    (["--R-load", "nan"], "nan"),
    (["--c", "5000"], "--c"),
    (["--c", "-1"], "--c"),
    (["--c", "inf"], "inf"),
    (["--R-load", "40", "--k", "-3"], "--k"),
    (["--R-load", "40", "--amplitude", "0"], "amplitude"),
])
def test_harmonic_bad_input(cli, args, word):
    r = cli("harmonic", *args, "--json")
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in r.stderr


def test_optimize_harmonic_json(cli):
    r = cli("optimize", "harmonic", "--k-count", "3", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    for goal in ("comfort", "power"):
        assert {"k", "c", "rms_a", "avg_p", "local"} <= set(out[goal])
        assert len(out[goal]["local"]) == 3


@pytest.mark.parametrize("args, word", [
    (["--bounce-limit", "0.01"], "bounce-limit"),
    (["--bounce-limit", "-2"], "bounce-limit"),
    (["--c-range", "100", "99999"], "c-range"),
    (["--R-range", "490", "10"], "R-range"),
    (["--k-range", "0", "5e4"], "k-range"),
    (["--f-low", "9", "--f-high", "2"], "--f-high"),
])
def test_optimize_bad_input(cli, args, word):
    r = cli("optimize", "harmonic", *args, "--json")
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0]


@pytest.mark.parametrize("ext", ["png", "svg", "pdf"])
def test_chart_formats(cli, tmp_path, ext):
    out = tmp_path / f"chart.{ext}"
    r = cli("chart", "harmonic", "--out", out, "--quiet")
    assert r.returncode == 0, r.stderr
    head = out.read_bytes()[:8]
    assert {"png": head.startswith(b"\x89PNG"), "pdf": head.startswith(b"%PDF"),
            "svg": b"<svg" in out.read_bytes()[:2000] or head.startswith(b"<?xml")}[ext]
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


@pytest.mark.parametrize("args", [
    ["--out", "{d}/chart.jpg"], ["--out", "{d}/chart"],
    ["--out", "{d}/chart.png", "--bounce-limit", "0.01"],
    ["--out", "{d}/chart.png", "--figure", "9.9"],
])
def test_chart_errors_leave_no_file(cli, tmp_path, args):
    args = [a.format(d=tmp_path) for a in args]
    r = cli("chart", "harmonic", *args, "--quiet")
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_runtime_modules_import_neither_sympy_nor_matplotlib():
    import subprocess
    import sys
    code = ("import sys, symsusp.harmonic.analysis, symsusp.harmonic.optimize, "
            "symsusp.plotting.harmonic, symsusp.cli.harmonic, "
            "symsusp.report.sections.ch3_harmonic; "
            "print('sympy' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "False"]
