"""symsusp.campaign.spec, .grid and .tasks: validation, canonical hash, seeds, rows.

No Dask cluster here (see test_campaign.py for the execution tests).
"""

from __future__ import annotations

import itertools
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from symsusp.campaign import grid, spec as S, tasks
from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic.analysis import Road
from symsusp.stochastic.analysis import metrics as st_metrics

ISSUE_SPEC = """
[campaign]
name = "city-fleet"
seed = 1
analysis = "control"            # or "stochastic", "harmonic", any analysis with a batch form
duration = 20.0                 # s per time-domain run
[grid]
strategy = ["passive", "skyhook-onoff"]
road_class = ["B", "C"]
speed_kmh = [30, 50]
R_load = [20, 40]
[sample]
replicates = 4                  # independent road realisations per grid point
"""


def _spec(**changes):
    data = {"campaign": {"name": "t", "seed": 1, "analysis": "control", "duration": 1.0},
            "grid": {"strategy": ["passive", "skyhook-onoff"], "R_load": [20, 40]},
            "sample": {"replicates": 2}}
    for dotted, value in changes.items():
        table, key = dotted.split("__")
        data.setdefault(table, {})[key] = value
    return data


def test_issue_example_parses(tmp_path):
    path = tmp_path / "fleet.toml"
    path.write_text(ISSUE_SPEC)
    spec = S.load_spec(path)
    assert S.run_count(spec) == 2 * 2 * 2 * 2 * 4
    assert spec["grid"]["speed_kmh"] == [30.0, 50.0]
    assert spec["settings"] == {"duration": 20.0, "time_step": 1e-3}
    assert spec["rig"] == DEFAULT_RIG.as_dict()


def test_hash_ignores_order_and_follows_content():
    a = S.parse_spec(_spec(grid__R_load=[20, 40], grid__strategy=["passive", "skyhook-onoff"]))
    data = _spec(grid__R_load=[40, 20], grid__strategy=["skyhook-onoff", "passive"])
    data["grid"] = dict(reversed(list(data["grid"].items())))
    b = S.parse_spec(data)
    assert S.spec_hash(a) == S.spec_hash(b)
    assert grid.batch_runs(a, 0) == grid.batch_runs(b, 0)
    for change in ({"campaign__seed": 2}, {"campaign__duration": 1.5},
                   {"grid__R_load": [20, 41]}, {"sample__replicates": 3},
                   {"campaign__batch": 5}):
        assert S.spec_hash(S.parse_spec(_spec(**change))) != S.spec_hash(a), change


def test_rig_file_enters_the_hash(tmp_path):
    (tmp_path / "soft.toml").write_text("sprung_mass = 25.0\n")
    (tmp_path / "c.toml").write_text('[campaign]\nanalysis = "control"\nrig = "soft.toml"\n')
    spec = S.load_spec(tmp_path / "c.toml")
    assert spec["rig"]["sprung_mass"] == 25.0
    assert S.spec_hash(spec) != S.spec_hash(S.parse_spec({"campaign": {"analysis": "control"}}))


@pytest.mark.parametrize("change, key", [
    ({"campaign__analysis": "fem"}, "campaign.analysis"),
    ({"campaign__durration": 1.0}, "campaign.durration"),
    ({"campaign__duration": -1.0}, "campaign.duration"),
    ({"campaign__time_step": 0.5}, "campaign.time_step"),
    ({"campaign__seed": -3}, "campaign.seed"),
    ({"campaign__seed": 1.5}, "campaign.seed"),
    ({"campaign__batch": 0}, "campaign.batch"),
    ({"campaign__rig": "missing.toml"}, "campaign.rig"),
    ({"grid__strategy": ["passive", "sky"]}, "grid.strategy"),
    ({"grid__road_class": ["Z"]}, "grid.road_class"),
    ({"grid__speed_kmh": [30, -5]}, "grid.speed_kmh"),
    ({"grid__speed_kmh": ["fast"]}, "grid.speed_kmh"),
    ({"grid__R_load": []}, "grid.R_load"),
    ({"grid__R_load": [20, 20]}, "grid.R_load"),
    ({"grid__R_load": [-1.0]}, "grid.R_load"),
    ({"grid__f_low": [1.0]}, "grid.f_low"),           # not a control parameter
    ({"sample__replicates": 0}, "sample.replicates"),
    ({"sample__draws": 3}, "sample.draws"),
    ({"extra__x": 1}, "[extra]"),
])
def test_bad_spec_names_the_key(change, key):
    with pytest.raises(InputError) as err:
        S.parse_spec(_spec(**change))
    message = str(err.value)
    assert key in message and "\n" not in message


def test_analysis_specific_checks():
    with pytest.raises(InputError, match="sample.replicates"):
        S.parse_spec({"campaign": {"analysis": "harmonic"}, "sample": {"replicates": 2}})
    with pytest.raises(InputError, match="campaign.duration"):
        S.parse_spec({"campaign": {"analysis": "harmonic", "duration": 2.0}})
    with pytest.raises(InputError, match="grid.f_high"):   # f_high below f_low
        S.parse_spec({"campaign": {"analysis": "harmonic"},
                      "grid": {"f_low": [2.0], "f_high": [1.0]}})
    with pytest.raises(InputError, match="campaign.sample_rate"):
        S.parse_spec({"campaign": {"analysis": "stochastic", "sample_rate": 0}})


def test_ranges_are_the_shared_limits():
    from symsusp.core import limits
    top = limits.SPEED.high * 3.6
    assert S.parse_spec(_spec(grid__speed_kmh=[top]))["grid"]["speed_kmh"] == [top]
    with pytest.raises(InputError, match="grid.speed_kmh"):
        S.parse_spec(_spec(grid__speed_kmh=[top * 1.001]))
    with pytest.raises(InputError, match="grid.amplitude"):
        S.parse_spec({"campaign": {"analysis": "harmonic"},
                      "grid": {"amplitude": [limits.AMPLITUDE.high * 2]}})
    with pytest.raises(InputError, match="grid.spring_constant"):
        S.parse_spec({"campaign": {"analysis": "harmonic"}, "grid": {"spring_constant": [1.0]}})


def test_rig_option_overrides_the_spec(tmp_path):
    (tmp_path / "a.toml").write_text("sprung_mass = 25.0\n")
    (tmp_path / "b.toml").write_text("sprung_mass = 30.0\n")
    (tmp_path / "c.toml").write_text('[campaign]\nanalysis = "control"\nrig = "a.toml"\n')
    assert S.load_spec(tmp_path / "c.toml", rig_path=tmp_path / "b.toml")["rig"][
        "sprung_mass"] == 30.0


def test_resource_limits():
    big = _spec(grid__R_load=list(range(1, 2001)), grid__speed_kmh=list(range(1, 301)),
                sample__replicates=20)
    with pytest.raises(InputError, match=r"runs = 24000000 .*\[1, 10000000\]"):
        S.parse_spec(big)
    with pytest.raises(InputError, match="campaign.duration / campaign.time_step"):
        S.parse_spec(_spec(campaign__duration=3000.0 + 1e-3))
    with pytest.raises(InputError, match="campaign.batch = 100 runs"):
        S.parse_spec(_spec(campaign__duration=100.0, campaign__batch=100))
    with pytest.raises(InputError, match="campaign.sample_rate"):
        S.parse_spec({"campaign": {"analysis": "stochastic", "duration": 1e4}})


def test_bad_spec_at_the_cli(tmp_path, cli):
    path = tmp_path / "bad.toml"
    path.write_text('[campaign]\nanalysis = "control"\n[grid]\nspeed_kmh = [30, -5]\n')
    out = cli("campaign", "run", path, "--out", tmp_path / "out")
    assert out.returncode == 2
    assert out.stderr.startswith("symsusp: error: grid.speed_kmh = -5")
    assert out.stderr.count("\n") == 1 and "Traceback" not in out.stderr
    path.write_text("[campaign\n")
    out = cli("campaign", "run", path, "--out", tmp_path / "out")
    assert out.returncode == 2 and "is not valid TOML" in out.stderr
    assert not (tmp_path / "out").exists()


# -- runs and seeds -----------------------------------------------------------------------
def test_run_order_is_the_canonical_product():
    spec = S.parse_spec(_spec(grid__speed_kmh=[30, 50, 70], sample__replicates=3,
                              campaign__batch=5))
    keys = list(spec["grid"])
    expected = [(dict(zip(keys, values)), r)
                for values in itertools.product(*spec["grid"].values())
                for r in range(spec["replicates"])]
    runs = [run for b in range(grid.batch_count(spec)) for run in grid.batch_runs(spec, b)]
    assert [r.index for r in runs] == list(range(S.run_count(spec)))
    assert [(r.coordinates, r.replicate) for r in runs] == expected
    assert grid.batch_count(spec) == 8 and len(grid.batch_runs(spec, 7)) == 36 - 35


def test_seeds_depend_only_on_seed_coordinates_and_replicate():
    spec = S.parse_spec(_spec(sample__replicates=3))
    seeds = {r.seed for b in range(grid.batch_count(spec)) for r in grid.batch_runs(spec, b)}
    assert len(seeds) == S.run_count(spec)                         # all distinct
    from symsusp.core.limits import SEED
    assert all(SEED.low <= s <= SEED.high for s in seeds)       # what the roads accept
    # a grid with one more value keeps the seeds of the runs it shares
    wider = S.parse_spec(_spec(sample__replicates=3, grid__R_load=[10, 20, 40]))
    wider_seeds = {(json.dumps(r.coordinates, sort_keys=True), r.replicate): r.seed
                   for b in range(grid.batch_count(wider)) for r in grid.batch_runs(wider, b)}
    for b in range(grid.batch_count(spec)):
        for r in grid.batch_runs(spec, b):
            assert wider_seeds[(json.dumps(r.coordinates, sort_keys=True), r.replicate)] \
                == r.seed
    other = S.parse_spec(_spec(sample__replicates=3, campaign__seed=2))
    assert not seeds & {r.seed for r in grid.batch_runs(other, 0)}
    x = {"b": 1.0, "a": "C"}
    assert grid.run_seed(1, x, 0) == grid.run_seed(1, dict(reversed(list(x.items()))), 0)


def test_seed_is_independent_of_the_python_hash_seed():
    code = ("from symsusp.campaign.grid import run_seed; "
            "print(run_seed(7, {'strategy': 'passive', 'R_load': 20.0}, 3))")
    values = set()
    for hash_seed in ("0", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        values.add(subprocess.run([sys.executable, "-c", code], capture_output=True,
                                  text=True, env=env, check=True).stdout)
    assert len(values) == 1
    assert int(values.pop()) == grid.run_seed(7, {"strategy": "passive", "R_load": 20.0}, 3)


# -- rows ---------------------------------------------------------------------------------
def test_control_rows_match_a_direct_run():
    from symsusp.control import runs as control
    from symsusp.control.excitations import RandomRoad
    spec = S.parse_spec(_spec(campaign__batch=3))
    table = tasks.compute_batch(spec, 1)          # runs 3, 4, 5: mixed strategies
    assert table.column("run").to_pylist() == [3, 4, 5]
    assert table.schema == tasks.schema(spec)
    for row, run in zip(table.to_pylist(), grid.batch_runs(spec, 1)):
        x = run.coordinates
        assert row["seed"] == run.seed and row["replicate"] == run.replicate
        params = control.control_parameters(DEFAULT_RIG, load_resistance=x["R_load"])
        road = RandomRoad(road_class=x["road_class"], speed=x["speed_kmh"] / 3.6,
                          duration=1.0, seed=run.seed)
        (member,) = control.simulate_strategies(DEFAULT_RIG, [x["strategy"]], [road], params)
        assert row["rms_acceleration"] == pytest.approx(
            math.sqrt(np.mean(member.period_energy["square_acceleration"]) / 1e-3), rel=1e-9)
        assert row["peak_acceleration"] == pytest.approx(
            max(np.abs(member.acceleration).max(), np.abs(member.acceleration_left).max()),
            rel=1e-12)
        assert row["harvested_energy"] == pytest.approx(
            member.period_energy["harvested"].sum(), rel=1e-12)
        assert row["peak_stroke"] == pytest.approx(np.abs(member.stroke).max(), rel=1e-12)
        assert row["energy_balance_error"] < 1e-9


def test_harmonic_rows_match_the_summary():
    from symsusp.harmonic.analysis import harmonic_summary
    spec = S.parse_spec({"campaign": {"analysis": "harmonic", "batch": 4},
                         "grid": {"R_load": [10, 40], "f_high": [9, 12]}})
    table = tasks.compute_batch(spec, 0)
    assert table.num_rows == 4
    for row in table.to_pylist():
        c = DEFAULT_RIG.electrical_damping(row["R_load"])
        ref = harmonic_summary(DEFAULT_RIG, c, f_high=row["f_high"])
        assert row["electrical_damping"] == pytest.approx(c, rel=1e-15)
        for name in ("rms_acceleration", "avg_power", "max_lambda"):
            assert row[name] == pytest.approx(tasks.field(ref, name), rel=1e-12)


def _mean_and_error(values):
    values = np.asarray(values, dtype=float)
    return values.mean(), values.std(ddof=1) / math.sqrt(values.size)


def test_one_road_one_answer_in_campaigns():
    """Issue 21, item 4: a campaign's sample means equal the closed forms on the spectrum
    its road has, within four standard errors of eight replicates: the stochastic
    analysis' white-noise road (all frequencies) against E_P and E[a_w²]; passive control
    runs on the control road (0.5-20 Hz) against ``expected_passive_power``, which lies
    far from the all-frequency E_P of the same design."""
    spec = S.parse_spec({"campaign": {"analysis": "stochastic", "duration": 30.0, "batch": 8},
                         "grid": {"road_class": ["C"], "R_load": [20]},
                         "sample": {"replicates": 8}})
    rows = tasks.compute_batch(spec, 0).to_pylist()
    mean, error = _mean_and_error([r["mean_power"] for r in rows])
    assert abs(mean - rows[0]["expected_power"]) < 4 * error
    mean, error = _mean_and_error([r["rms_weighted_acceleration"] ** 2 for r in rows])
    assert abs(mean - rows[0]["expected_rms_weighted_acceleration"] ** 2) < 4 * error

    spec = S.parse_spec({"campaign": {"analysis": "control", "duration": 30.0, "batch": 8},
                         "grid": {"strategy": ["passive"], "road_class": ["C"],
                                  "speed_kmh": [36.0], "R_load": [40.0]},
                         "sample": {"replicates": 8}})
    rows = tasks.compute_batch(spec, 0).to_pylist()
    mean, error = _mean_and_error([r["harvested_energy"] / 30.0 for r in rows])
    expected = rows[0]["expected_passive_power"]
    assert abs(mean - expected) < 4 * error
    c = DEFAULT_RIG.electrical_damping(40.0)
    all_frequencies = float(st_metrics(DEFAULT_RIG, Road.from_class("C", 10.0), DEFAULT_RIG
                                       .spring_constant, c).E_P)
    assert all_frequencies - expected > 100 * error


def test_stochastic_rows_sample_the_closed_form():
    """20 s of road: sample RMS and mean power within 15 % of the expectations."""
    spec = S.parse_spec({"campaign": {"analysis": "stochastic", "duration": 20.0, "batch": 2},
                         "grid": {"road_class": ["C"], "R_load": [20]},
                         "sample": {"replicates": 2}})
    for row in tasks.compute_batch(spec, 0).to_pylist():
        assert row["rms_weighted_acceleration"] == pytest.approx(
            row["expected_rms_weighted_acceleration"], rel=0.15)
        assert row["mean_power"] == pytest.approx(row["expected_power"], rel=0.15)
        assert row["harvested_energy"] == pytest.approx(20.0 * row["mean_power"], rel=1e-12)


@pytest.mark.parametrize("name", ["city-fleet", "throughput", "stochastic", "harmonic",
                                  "quarter-car"])
def test_example_specs_are_valid(name):
    from pathlib import Path
    path = Path(__file__).resolve().parent.parent / "examples" / "campaigns" / f"{name}.toml"
    spec = S.load_spec(path)
    assert S.run_count(spec) >= 16 and spec["name"]


def test_quarter_car_rows_match_the_model():
    from pathlib import Path

    from symsusp.core.rig import load_rig
    from symsusp.stochastic import quarter_car
    from symsusp.stochastic.analysis import Road
    car = Path(__file__).resolve().parent.parent / "examples" / "rigs" / "passenger_car.toml"
    spec = S.parse_spec({"campaign": {"analysis": "quarter-car", "rig": str(car)},
                         "grid": {"road_class": ["B", "D"], "R_load": [20, 80]}})
    rig = load_rig(car)
    rows = tasks.compute_batch(spec, 0).to_pylist()
    assert len(rows) == 4 and all(r["spring_constant"] == rig.spring_constant for r in rows)
    for row in rows:
        c = rig.electrical_damping(row["R_load"])
        road = Road.from_class(row["road_class"], row["speed_kmh"] / 3.6, 0.0)
        ref = quarter_car.metrics(rig, road, electrical_damping=c)
        for name in ("rms_body_acceleration", "rms_suspension_travel", "tyre_load_ratio",
                     "E_P", "c_opt"):
            assert row[name] == pytest.approx(tasks.field(ref, name), rel=1e-13), name
    with pytest.raises(InputError, match="campaign.rig has no wheel"):
        S.parse_spec({"campaign": {"analysis": "quarter-car"}})


@pytest.mark.parametrize("analysis", ["stochastic", "control"])
def test_the_documented_speed_range_is_accepted_at_its_ends(analysis):
    # 0.01 m/s is 0.036 km/h; the bound used to be 0.036000000000000004 km/h
    from symsusp.campaign import tasks
    spec = S.parse_spec({"campaign": {"analysis": analysis},
                         "grid": {"speed_kmh": [0.036, 360]}})
    tasks.check(spec)
    with pytest.raises(InputError, match=r"is outside the allowed range \[0.036, 360\] km/h"):
        S.parse_spec({"campaign": {"analysis": analysis}, "grid": {"speed_kmh": 0.0359}})
