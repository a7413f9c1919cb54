"""The design explorer without a browser (issue 25): its chart, numbers and export
(symsusp.explore.design), the page's callbacks (symsusp.explore.page) and the server's
start, assets and clean stop (symsusp explore)."""

from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.core.rig import Rig
from symsusp.explore.design import CHART_POINTS, Explorer, shell_command

from conftest import ROOT, run_cli

CAR = str(ROOT / "examples/rigs/passenger_car.toml")
SEAT_CAR = str(ROOT / "examples/models/seat_car.toml")
OPENED = {"rig": ("rig", None), "quarter-car": ("quarter-car", CAR),
          "seat-car": (SEAT_CAR, None)}


@pytest.fixture(scope="module", params=sorted(OPENED))
def explorer(request):
    model, rig = OPENED[request.param]
    return Explorer(model, rig, cache=os.environ.get("SYMSUSP_CACHE"))


def _cli_json(argv, cwd=None):
    result = run_cli(*argv, "--json", cwd=cwd)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_the_chart_is_the_closed_forms_point_by_point(explorer, rng):
    """Grid points against one-design calls of the model's variances (another path:
    scalar arguments, no design tables)."""
    setting = explorer.default_setting()
    chart = explorer.chart(setting)
    assert chart.comfort.shape == (CHART_POINTS, CHART_POINTS)
    rig = explorer.rig_for(setting)
    road = explorer.road(setting)
    m = explorer.model
    weighting = setting.weighting if explorer.comfort in explorer.weighted else "none"
    for i, j in zip(rng.integers(0, CHART_POINTS, 4), rng.integers(0, CHART_POINTS, 4)):
        k, c = float(chart.spring_constants[j]), float(chart.dampings[i])
        values = dict(setting.values) if explorer.is_file else {}
        params = m.design_parameters(rig, **{**values, "spring_constant": k,
                                             "electrical_damping": c})
        comfort = math.sqrt(float(m.variance(explorer.comfort, road, weighting, **params)))
        assert chart.comfort[i, j] == pytest.approx(comfort, rel=1e-10)
        travel = math.sqrt(float(m.variance(explorer.travel, road, **params)))
        assert chart.travel[i, j] == pytest.approx(travel, rel=1e-10)
        power = float(m.harvested_power(road, rig, **params))
        assert chart.power[i, j] == pytest.approx(power, rel=1e-10)


def test_the_pareto_set_is_feasible_and_not_dominated(explorer):
    setting = explorer.default_setting().changed("travel_limit", 0.02)
    chart = explorer.chart(setting, points=60)
    comfort, power = chart.comfort[chart.feasible], chart.power[chart.feasible]
    assert chart.pareto_k.size > 0
    kk, cc = np.meshgrid(chart.spring_constants, chart.dampings)
    for k, c in zip(chart.pareto_k, chart.pareto_c):
        (i, j), = np.argwhere((kk == k) & (cc == c))
        assert chart.feasible[i, j]
        better = (comfort <= chart.comfort[i, j]) & (power >= chart.power[i, j]) & (
            (comfort < chart.comfort[i, j]) | (power > chart.power[i, j]))
        assert not better.any()
    if chart.tyre_load is not None:
        assert np.all(chart.feasible <= (chart.tyre_load <= setting.tyre_load_limit))
    assert np.all(chart.feasible <= (chart.travel <= setting.travel_limit))


def test_the_numbers_are_the_command_lines(explorer, tmp_path):
    """The page's numbers are ``symsusp stochastic --json`` on the command it shows, run
    as a child process; with the vehicle or a model file's parameter moved too (the
    vehicle file read back by the command)."""
    setting = explorer.default_setting().changed("load_resistance", 25.0)
    numbers, lines = explorer.numbers(setting)
    assert numbers == _cli_json(explorer.command(setting), cwd=ROOT)
    assert any(line.startswith("mean harvested power E_P") for line in lines)
    name = next(n for n in explorer.parameters if n != "spring_constant")
    moved = setting.changed(name, setting.values[name] * 1.1).changed("spring_constant",
                                                                      setting.values
                                                                      ["spring_constant"] * 1.2)
    numbers_moved, _ = explorer.numbers(moved)
    assert numbers_moved != numbers
    argv = explorer.command(moved)
    if explorer.vehicle_changed(moved):
        assert "--rig" in argv and "vehicle.toml" in argv
        (tmp_path / "vehicle.toml").write_text(explorer.vehicle_file(moved), encoding="utf-8")
        assert Rig.from_toml(tmp_path / "vehicle.toml") == explorer.rig_for(moved)
    else:
        assert "--param" in argv
    argv = [str(ROOT / a) if a.startswith("examples/") else a for a in argv]
    assert numbers_moved == _cli_json(argv, cwd=tmp_path)


def test_a_bad_setting_is_one_line_naming_the_control(explorer):
    s = explorer.default_setting()
    for name, value, message in (("speed_kmh", 1e6, "speed = 1000000 is outside the allowed "
                                  "range [0.036, 360] km/h"),
                                 ("load_resistance", -1.0, "load resistance R_load = -1 is "
                                  "outside the allowed range [0, 1000000000] Ω"),
                                 ("road_class", "Z", "road class = 'Z' is not one of")):
        with pytest.raises(InputError) as info:
            explorer.chart(s.changed(name, value))
        assert str(info.value).startswith(message)
    with pytest.raises(InputError, match="is not a control of the explorer"):
        s.changed("gear_ratio", 3.0)


def test_controls_come_from_the_model_with_units_and_ranges(explorer):
    controls = {c.name: c for c in explorer.controls()}
    assert {"speed_kmh", "load_resistance", "spring_constant", "travel_limit"} <= set(controls)
    for name in explorer.parameters:
        assert name in controls
        c = controls[name]
        assert c.low <= explorer.default_setting().values[name] <= c.high
    assert ("footprint" in controls) == explorer.model.uses_footprint
    assert ("tyre_load_limit" in controls) == explorer.has_tyre
    if explorer.is_file:
        spec = explorer.model.spec.parameters["seat_mass"]
        assert (controls["seat_mass"].low, controls["seat_mass"].high) == spec.range
        assert controls["seat_mass"].unit == "kg"


def test_the_page_updates_and_refuses_in_the_page():
    """The Bokeh document without a server: a control change recomputes the numbers; a
    value the design refuses leaves them and shows its message in the status."""
    pytest.importorskip("bokeh")
    from bokeh.document import Document

    from symsusp.explore.page import _Page
    doc = Document()
    page = _Page(doc, Explorer("quarter-car", CAR))
    page.build()
    before = json.loads(page.json.data["text"][0])
    assert "updated in" in page.status.text
    page.last_update = 1.0                               # a slow page says "computing"
    page.widgets["load_resistance"].value = 15.0          # the callback schedules ...
    assert "computing" in page.status.text
    page._compute()                                      # ... and the next tick computes
    after = json.loads(page.json.data["text"][0])
    assert after["c"] != before["c"] and after["E_P"] != before["E_P"]
    assert json.loads(page.command.data["text"][0])[-1] == "15"
    assert page.last_update < 1.0
    page.widgets["sprung_mass"].value = 351.0             # a quick page says nothing first
    assert "computing" not in page.status.text and page.pending
    page.widgets["sprung_mass"].value = 350.0
    page._compute()
    assert json.loads(page.json.data["text"][0]) == after
    page.widgets["speed_kmh"].value = 1e6
    page._compute()
    assert "refused" in page.status.text and "speed = 1000000" in page.status.text
    assert json.loads(page.json.data["text"][0]) == after
    assert "download the vehicle file" in page.export.text
    assert page.command_line.value.startswith("symsusp stochastic --model quarter-car")
    assert "<td>model</td>" in page.numbers.text


def test_a_click_on_the_chart_moves_the_design_there():
    pytest.importorskip("bokeh")
    from types import SimpleNamespace

    from bokeh.document import Document

    from symsusp.explore.page import _Page
    ex = Explorer("quarter-car", CAR)
    page = _Page(Document(), ex)
    page.build()
    rig = ex.rig_for(page.setting)
    page._on_tap(SimpleNamespace(x=31000.0, y=900.0))
    page._compute()
    design = json.loads(page.json.data["text"][0])
    assert design["k"] == 31000.0 and page.widgets["spring_constant"].value == 31000.0
    assert design["c"] == pytest.approx(900.0, rel=1e-12)
    assert page.widgets["load_resistance"].value == pytest.approx(
        float(rig.load_resistance(900.0)), rel=1e-12)
    assert list(page.sources["design"].data["k"]) == [31000.0]


def test_table_rows_split_the_command_lines_table():
    from symsusp.explore.page import power_levels, table_rows
    assert table_rows(["mean harvested power E_P   53.5 W", "model   rig"]) == [
        ("mean harvested power E_P", "53.5 W"), ("model", "rig")]
    levels = power_levels(np.array([[3.2, 47.9]]))
    assert levels and all(3.2 < v < 47.9 for v in levels)
    assert power_levels(np.array([1.0, 1.0])) == []


@pytest.mark.parametrize("args,message", [
    (["--port", "70000"], "--port = 70000 is outside the allowed range [0, 65535]"),
    (["--port", "x"], "--port = x is not an integer"),
    (["--model", "nope"], "--model = nope is not one of"),
    (["--model", "quarter-car"], "--rig = '(thesis Table 2.1)' has no wheel"),
])
def test_bad_flags_are_one_line_and_exit_2(args, message):
    result = run_cli("explore", "--no-browser", *args)
    assert result.returncode == 2
    assert message in result.stderr and result.stderr.count("\n") == 1


def test_the_server_serves_local_assets_and_stops_on_ctrl_c():
    """``symsusp explore --no-browser --port 0`` prints its URL within 10 s; the page and
    every script it names come from 127.0.0.1; SIGINT stops it with status 0."""
    pytest.importorskip("bokeh")
    start = time.monotonic()
    proc = subprocess.Popen([sys.executable, "-m", "symsusp", "explore", "--no-browser",
                             "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT)
    try:
        line = proc.stdout.readline()
        assert time.monotonic() - start < 10.0
        url = re.search(r"serving (http://127\.0\.0\.1:\d+/)", line).group(1)
        page = urllib.request.urlopen(url, timeout=10).read().decode()
        links = re.findall(r'(?:src|href)="([^"]+)"', page)
        assert links and all(link.startswith("/") or link.startswith(url) for link in links)
        assert "cdn." not in page and "https://" not in page
        for link in links:
            urllib.request.urlopen(url.rstrip("/") + link if link.startswith("/") else link,
                                   timeout=10).read()
    finally:
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0, err
    assert "symsusp explore: stopped" in out
    assert "Traceback" not in err


def test_shell_command_quotes():
    assert shell_command(["stochastic", "--rig", "my car.toml"]) == \
        "symsusp stochastic --rig 'my car.toml'"
