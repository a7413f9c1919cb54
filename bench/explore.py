"""The design explorer's update after a control change (issue 25: under 100 ms for a
200 × 200 chart).

* ``explore_update_<model>``: the page's whole recomputation after a change of the speed
  (:meth:`symsusp.explore.page._Page._compute` on a Bokeh document: the
  200 × 200 chart of comfort, travel, road holding and power, the design's numbers by
  ``symsusp stochastic`` in-process, its frequency responses, the figures' data), best of
  five, against the same chart from per-point calls of the model's variances (one design
  at a time, timed on a subsample of 200 points and scaled to 40 000);
* ``explore_browser_design_move`` and ``explore_browser_chart_change``: where Chromium and
  ChromeDriver are installed, the time from setting a control in the page (JavaScript) to
  the page showing the new numbers and saying "updated", in headless Chromium against
  ``symsusp explore`` (quarter car), median of ten: the load resistance (the design moves,
  the chart stands) and the speed (a new 200 × 200 chart goes to the page).
"""

from __future__ import annotations

import json
import math
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CAR = str(ROOT / "examples/rigs/passenger_car.toml")
MODELS = {"rig": ("rig", None), "quarter_car": ("quarter-car", CAR),
          "seat_car": (str(ROOT / "examples/models/seat_car.toml"), None)}
TARGET_MS = 100.0
SUBSAMPLE = 200


def _per_point_chart_seconds(explorer, setting) -> float:
    """Seconds the 200 × 200 chart takes one design at a time (a subsample, scaled)."""
    from symsusp.explore.design import CHART_POINTS
    m, rig, road = explorer.model, explorer.rig_for(setting), explorer.road(setting)
    k = np.linspace(*explorer.spring_range(), CHART_POINTS)
    c = np.linspace(rig.maximum_damping / CHART_POINTS, rig.maximum_damping, CHART_POINTS)
    rng = np.random.default_rng(1)
    values = dict(setting.values) if explorer.is_file else {}
    start = time.perf_counter()
    for i, j in zip(rng.integers(0, CHART_POINTS, SUBSAMPLE),
                    rng.integers(0, CHART_POINTS, SUBSAMPLE)):
        params = m.design_parameters(rig, **{**values, "spring_constant": float(k[j]),
                                             "electrical_damping": float(c[i])})
        m.variance(explorer.comfort, road, setting.weighting, **params)
        m.variance(explorer.travel, road, **params)
        m.harvested_power(road, rig, **params)
        if "dynamic_tyre_load" in m.responses:
            m.variance("dynamic_tyre_load", road, **params)
    return (time.perf_counter() - start) * CHART_POINTS**2 / SUBSAMPLE


def _update_seconds(explorer, repeats=5) -> float:
    from bokeh.document import Document

    from symsusp.explore.page import _Page
    page = _Page(Document(), explorer)
    page.build()
    best = math.inf
    for i in range(repeats):
        page.setting = page.setting.changed("speed_kmh", 60.0 + i)      # a new chart
        start = time.perf_counter()
        page._compute()
        best = min(best, time.perf_counter() - start)
        assert "updated in" in page.status.text, page.status.text
    return best


def _browser_round_trip(quiet) -> dict | None:
    if not (shutil.which("chromium") and shutil.which("chromedriver")):
        return None
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.options import Options
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        return None
    proc = subprocess.Popen([sys.executable, "-m", "symsusp", "explore", "--no-browser",
                             "--port", "0", "--model", "quarter-car", "--rig", CAR],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    url = re.search(r"(http://127\.0\.0\.1:\d+/)", proc.stdout.readline()).group(1)
    options = Options()
    options.binary_location = shutil.which("chromium")
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--window-size=1400,1000"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)
    script = """
        const [name, value, done] = [arguments[0], arguments[1],
                                     arguments[arguments.length - 1]];
        const doc = Bokeh.documents[0];
        const status = doc.get_model_by_name('status');
        const json = doc.get_model_by_name('design-json');
        const before = json.get_column('text')[0];
        const start = performance.now();
        doc.get_model_by_name(name).value = value;
        (function poll() {
            const text = json.get_column('text')[0];
            if (text !== before && status.text.includes('updated')) {
                done(performance.now() - start);
            } else { setTimeout(poll, 2); }
        })();"""
    try:
        driver.set_script_timeout(30)
        driver.get(url)
        for _ in range(400):
            status = driver.execute_script(
                "return window.Bokeh && Bokeh.documents.length ? "
                "Bokeh.documents[0].get_model_by_name('status').text : ''")
            if "updated" in (status or ""):
                break
            time.sleep(0.05)
        times = {"design_move": [], "chart_change": []}
        for i in range(10):
            times["design_move"].append(
                driver.execute_async_script(script, "load_resistance", 20.0 + 0.5 * i))
            times["chart_change"].append(
                driver.execute_async_script(script, "speed_kmh", 60.0 + 2.0 * i))
    finally:
        driver.quit()
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=20)
    out = {}
    for kind, values in times.items():
        ms = float(np.median(values))
        if not quiet:
            print(f"  browser round trip, {kind.replace('_', ' ')} (quarter car): median "
                  f"{ms:.0f} ms of 10, largest {max(values):.0f} ms (target "
                  f"{TARGET_MS:.0f} ms)")
        out[f"explore_browser_{kind}"] = {
            "ratio": TARGET_MS / ms, "baseline": f"the {TARGET_MS:.0f} ms target",
            "round_trip_ms": ms, "round_trips_ms": [round(t, 1) for t in values],
            "target_ms": TARGET_MS}
    return out


def run(quiet: bool = False) -> dict:
    from symsusp.explore.design import Explorer
    out = {}
    for key, (model, rig) in MODELS.items():
        explorer = Explorer(model, rig)
        update = _update_seconds(explorer)
        per_point = _per_point_chart_seconds(explorer, explorer.default_setting())
        out[f"explore_update_{key}"] = {
            "ratio": per_point / update,
            "baseline": "the chart from per-point calls of the model's variances, "
                        f"{SUBSAMPLE} points scaled to 40 000",
            "update_ms": 1e3 * update, "per_point_chart_s": per_point,
            "target_ms": TARGET_MS}
        if not quiet:
            print(f"  {key}: update {1e3 * update:.1f} ms (target {TARGET_MS:.0f} ms); "
                  f"per-point chart {per_point:.1f} s, ratio {per_point / update:.0f}")
    out.update(_browser_round_trip(quiet) or {})
    return out


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
