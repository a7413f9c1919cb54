"""``symsusp control`` / ``symsusp chart control``: contract and bad input."""

from __future__ import annotations

import json

import pytest

from symsusp.control import runs as C
from symsusp.control.laws import STRATEGIES, ControlParameters
from symsusp.core.errors import InputError
from symsusp.control.excitations import Chirp, Harmonic, RandomRoad, SpeedHump
from symsusp.core.rig import DEFAULT_RIG

CONTRACT = ("peak_acceleration", "rms_acceleration", "energy_generated", "energy_consumed",
            "energy_stored_min", "energy_balance_error")


def test_json_contract_bump(cli):
    out = cli("control", "--excitation", "bump", "--json", "--quiet")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert list(data["strategies"]) == list(STRATEGIES)
    for name, v in data["strategies"].items():
        assert all(key in v for key in CONTRACT), name
        assert len(v["peak_acceleration"]) == 3
        assert v["energy_balance_error"] < 1e-6
    assert data["strategies"]["self-powered"]["energy_stored_min"] >= 0
    # passive: nothing consumed, and the harvested energy is positive
    p = data["strategies"]["passive"]
    assert p["energy_consumed"] == 0 and p["energy_generated"] > 0


def test_single_strategy_options(cli):
    out = cli("control", "--excitation", "chirp", "--strategy", "self-powered", "--duration",
              "5", "--battery-wh", "0.001", "--initial-energy-j", "1", "--json", "--quiet")
    assert out.returncode == 0, out.stderr
    v = json.loads(out.stdout)["strategies"]["self-powered"]
    assert v["energy_stored_min"] >= 0
    assert v["ledger"]["stored_change"] <= 3.6 - 1 + 1e-9      # capacity 3.6 J, start 1 J


def test_chart_writes_file(cli, tmp_path):
    path = tmp_path / "bump.png"
    out = cli("chart", "control", "--excitation", "bump", "--out", path, "--quiet")
    assert out.returncode == 0, out.stderr
    assert path.stat().st_size > 1000


@pytest.mark.parametrize("args, word", [
    (("--c-sky", "-5"), "--c-sky"),
    (("--c-min", "900", "--c-max", "600"), "c_min"),
    (("--battery-wh", "0"), "--battery-wh"),
    (("--battery-wh", "-2"), "--battery-wh"),
    (("--strategy", "groundhook"), "--strategy"),
    (("--duration", "0"), "zero length"),
    (("--bump-width-mm", "0"), "zero length"),
    (("--speed-kmh", "0"), "zero length"),
])
def test_bad_input_cli(cli, tmp_path, args, word):
    out = cli("control", "--excitation", "bump", *args, "--json")
    assert out.returncode == 2
    assert word in out.stderr and "Traceback" not in out.stderr
    assert out.stdout == ""
    path = tmp_path / "x.png"
    out = cli("chart", "control", "--excitation", "bump", *args, "--out", path)
    assert out.returncode == 2 and not path.exists()
    assert not list(tmp_path.iterdir())


def test_bad_input_api():
    rig = DEFAULT_RIG
    with pytest.raises(InputError, match="skyhook_damping"):
        C.control_parameters(rig, skyhook_damping=-1.0)
    with pytest.raises(InputError, match="c_min"):
        C.control_parameters(rig, minimum_damping=500.0, maximum_damping=400.0)
    with pytest.raises(InputError, match="battery_capacity"):
        C.control_parameters(rig, battery_capacity=0.0)
    with pytest.raises(InputError, match="battery_capacity"):
        ControlParameters(1.0, 1.0, 0.0, 1.0, 1.0, battery_capacity=-3.0)
    with pytest.raises(InputError, match="strategy"):
        C.simulate_strategies(rig, ["skyhook-ideal"], [SpeedHump()],
                              C.control_parameters(rig))
    for make in (lambda: SpeedHump(duration=0.0), lambda: SpeedHump(width=0.0),
                 lambda: SpeedHump(speed=0.0), lambda: Harmonic(duration=0.0),
                 lambda: Chirp(duration=0.0), lambda: RandomRoad(duration=0.0),
                 lambda: Chirp(duration=-1.0)):
        with pytest.raises(InputError, match="zero length|outside"):
            make()
    with pytest.raises(InputError, match="excitation"):
        C.excitation("pothole")
