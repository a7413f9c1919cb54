"""``symsusp road`` (generate, classify, iri, analyze) and ``symsusp trip``: the CLI contract.

In-process through :func:`symsusp.cli.main` (fast); one subprocess run checks the real
entry point and the one-line error.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def profile_csv(tmp_path_factory):
    from symsusp.roads import profile as pr
    path = tmp_path_factory.mktemp("roads") / "profile.csv"
    pr.write_csv(path, pr.generate("D", 800.0, 0.05, 4))
    return path


class _Run:
    def __init__(self, code, out, err):
        self.returncode, self.stdout, self.stderr = code, out, err


@pytest.fixture
def cli(capsys):
    """Run ``symsusp ARGS`` in this process; returns an object like CompletedProcess."""
    from symsusp import cli as entry

    def run(*args, cwd=None):
        code = entry.main([str(a) for a in args])
        out, err = capsys.readouterr()
        return _Run(code, out, err)
    return run


def _json(proc):
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_entry_point_subprocess(tmp_path):
    from conftest import run_cli
    proc = run_cli("road", "iri", "--value", "3.5", "--json", fresh=True)  # a new interpreter
    assert proc.returncode == 0 and json.loads(proc.stdout)["class"] == "B"
    proc = run_cli("road", "iri", "--class", "Q", fresh=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


def test_time_road_unchanged(cli, tmp_path):
    out = _json(cli("road", "--class", "C", "--speed-kmh", "50", "--duration", "2", "--seed",
                    "1", "--out", tmp_path / "road.csv", "--json"))
    assert out["samples"] == 2000
    assert (tmp_path / "road.csv").read_text().splitlines()[0] == \
        "time_s,displacement_m,velocity_m_per_s"


def test_distance_based_profile(cli, tmp_path):
    out = _json(cli("road", "--class", "B", "--distance-based", "--length-m", "100",
                    "--out", tmp_path / "p.csv", "--json"))
    assert out["length_m"] == pytest.approx(100.0) and out["spacing_m"] == 0.05
    assert (tmp_path / "p.csv").read_text().splitlines()[0] == "distance_m,elevation_m"


def test_classify_contract(cli, profile_csv, tmp_path):
    out = _json(cli("road", "classify", "--profile", profile_csv, "--json", "--plot",
                    tmp_path / "psd.svg", "--quiet"))
    assert {"class", "roughness", "waviness", "band"} <= set(out)
    assert out["class"] == "D" and len(out["band"]) == 2
    assert (tmp_path / "psd.svg").stat().st_size > 0


def test_iri_contract(cli, profile_csv, tmp_path):
    out = _json(cli("road", "iri", "--profile", profile_csv, "--segment-m", "200", "--json",
                    "--plot", tmp_path / "iri.png", "--quiet"))
    assert {"iri", "segments"} <= set(out)
    assert (tmp_path / "iri.png").stat().st_size > 0
    assert [s["start_m"] for s in out["segments"]] == [0.0, 200.0, 400.0, 600.0]
    assert set(out["segments"][0]) == {"start_m", "end_m", "iri"}
    cls = _json(cli("road", "iri", "--class", "c", "--json"))
    assert {"iri", "iri_point"} <= set(cls) and cls["iri"] < cls["iri_point"]
    inv = _json(cli("road", "iri", "--value", str(cls["iri"]), "--json"))
    assert inv["roughness"] == pytest.approx(256e-6, rel=1e-9) and inv["class"] == "C"


def test_trip_contract(cli, tmp_path, profile_csv):
    trace = tmp_path / "trace.csv"
    trace.write_text("time_s,speed_kmh\n0,0\n10,40\n40,40\n50,0\n")
    for road in (["--class", "C"], ["--iri", "4", "--no-time-domain"],
                 ["--profile", str(profile_csv), "--no-time-domain"]):
        out = _json(cli("trip", "--speed-trace", trace, *road, "--R-load", "20", "--json"))
        assert {"energy_wh", "energy_wh_per_km", "distance_km", "rms_a"} <= set(out)
        assert out["distance_km"] == pytest.approx((5 * 40 + 30 * 40 + 5 * 40) / 3.6 / 1000)
        assert (out["time_domain"] is None) == ("--no-time-domain" in road)
    car = ROOT / "examples" / "rigs" / "passenger_car.toml"
    out = _json(cli("trip", "--speed-trace", trace, "--class", "C", "--model", "quarter-car",
                    "--rig", car, "--json"))
    assert out["model"] == "quarter-car"
    assert out["time_domain"]["energy_wh"] == pytest.approx(out["energy_wh"], rel=0.1)


def test_analyze_side_by_side(cli, profile_csv):
    out = _json(cli("road", "analyze", "--profile", profile_csv, "--speed-kmh", "40",
                    "--strategies", "passive", "--json"))
    for path in ("closed_form", "fitted_in_band", "measured_psd", "time_domain"):
        assert {"rms_a", "E_P"} <= set(out[path])
    assert out["control"]["passive"]["mean_power"] > 0


@pytest.mark.parametrize("args, flag", [
    (["road", "iri", "--class", "Q"], "--class"),
    (["road", "iri", "--value", "-1"], "--value"),
    (["road", "classify"], "--profile"),
    (["road", "analyze", "--profile", "{tmp}/p.csv", "--speed-kmh", "40", "--strategies",
      "lazy"], "--strategies"),
    (["road", "--class", "C", "--distance-based", "--out", "{tmp}/x.csv"], "--length-m"),
    (["trip", "--speed-trace", "{tmp}/missing.csv", "--class", "C"], "speed trace"),
    (["road", "--class", "C", "--distance-based", "--length-m", "1e-300", "--out",
      "{tmp}/x.csv"], "--length-m"),
    (["road", "iri", "--value", "1e-300"], "--value"),
])
def test_bad_input_one_line(cli, tmp_path, args, flag):
    proc = cli(*[a.format(tmp=tmp_path) for a in args])
    assert proc.returncode == 2
    assert flag in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr


def test_bad_profile_names_the_line(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("distance_m,elevation_m\n" + "".join(
        f"{0.25 * i},{'nan' if i == 7 else 0.001 * i}\n" for i in range(40)))
    proc = cli("road", "iri", "--profile", bad)
    assert proc.returncode == 2 and "line 9" in proc.stderr


def test_iri_per_wheel_path(cli, tmp_path):
    from symsusp.roads import iri
    from symsusp.roads import profile as pr
    left, right = pr.generate("B", 300.0, 0.05, 1), pr.generate("C", 300.0, 0.05, 2)
    path = pr.write_erd(tmp_path / "two.erd", [left, right], names=["LEFT", "RIGHT"])
    assert pr.channel_count(path) == 2
    out = _json(cli("road", "iri", "--profile", path, "--wheel-paths", "--json"))
    values = [iri.iri(pr.read_erd(path, ch)).iri for ch in (1, 2)]
    assert [p["iri"] for p in out["paths"]] == pytest.approx(values, rel=1e-12)
    assert out["iri"] == pytest.approx(sum(values) / 2, rel=1e-12)
    assert "RIGHT" in out["paths"][1]["notes"][0]


def test_tiny_iri_and_short_profile_name_their_flags(cli, tmp_path, profile_csv):
    trace = tmp_path / "trace.csv"
    trace.write_text("time_s,speed_kmh\n0,0\n10,40\n")
    proc = cli("trip", "--speed-trace", trace, "--iri", "1e-300")
    assert proc.returncode == 2 and "--iri" in proc.stderr
    short = tmp_path / "short.csv"
    short.write_text("distance_m,elevation_m\n" + "".join(f"{0.05 * i:.2f},0.0\n"
                                                         for i in range(400)))
    proc = cli("road", "analyze", "--profile", short, "--speed-kmh", "100")
    assert proc.returncode == 2 and "--profile" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
