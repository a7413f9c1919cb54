"""The design explorer in a real browser (issue 25): Debian's Chromium and ChromeDriver
driven by Selenium.

Skipped where Chromium, ChromeDriver or Selenium is missing, unless
``SYMSUSP_BROWSER_TESTS=required`` (CI sets it: ``.ci/run`` installs the browser), where
that is a failure. The screenshot goes to ``$SYMSUSP_ARTIFACTS`` (default
``build/artifacts``) as ``explore.png``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT, run_cli

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
CAR = "examples/rigs/passenger_car.toml"
# the flags a root sandbox without a network needs (no background connections)
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--window-size=1400,1250")


def _require(condition, what):
    if condition:
        return
    if os.environ.get("SYMSUSP_BROWSER_TESTS") == "required":
        pytest.fail(f"{what} is missing (SYMSUSP_BROWSER_TESTS=required)")
    pytest.skip(f"{what} is missing")


@pytest.fixture(scope="module")
def server():
    _require(shutil.which("chromium") or Path(CHROMIUM).is_file(), "Chromium")
    _require(shutil.which("chromedriver") or Path(CHROMEDRIVER).is_file(), "ChromeDriver")
    try:
        import bokeh  # noqa: F401
        import selenium  # noqa: F401
    except ImportError as exc:
        _require(False, exc.name)
    proc = subprocess.Popen([sys.executable, "-m", "symsusp", "explore", "--no-browser",
                             "--port", "0", "--model", "quarter-car", "--rig", CAR],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    line = proc.stdout.readline()
    match = re.search(r"serving (http://127\.0\.0\.1:\d+/)", line)
    if match is None:
        proc.kill()
        pytest.fail(f"no URL from symsusp explore: {line!r} {proc.stderr.read()}")
    yield match.group(1)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0 and "stopped" in out, err
    assert "Traceback" not in err


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    options = Options()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


_TEXT = ("const doc = window.Bokeh && Bokeh.documents.length && Bokeh.documents[0];"
         "if (!doc) return null; const m = doc.get_model_by_name(arguments[0]);"
         "if (!m) return null;"
         "return 'text' in m.properties ? m.text : m.get_column('text')[0];")


def _text(driver, name):
    return driver.execute_script(_TEXT, name)


def _wait_updated(driver, timeout=20.0, previous=None):
    """Wait until the status says "updated" (and the numbers differ from ``previous``)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        status = _text(driver, "status") or ""
        numbers = _text(driver, "design-json")
        if "updated in" in status and numbers and numbers != previous:
            return json.loads(numbers)
        if "refused" in status:
            return status
        time.sleep(0.05)
    pytest.fail(f"the page did not update: {_text(driver, 'status')!r}")


def _set(driver, name, value):
    driver.execute_script("Bokeh.documents[0].get_model_by_name(arguments[0]).value = "
                          "arguments[1]", name, value)


def _cli(argv):
    result = run_cli(*argv, "--json", cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_the_page_in_a_browser(server, browser):
    """Load; the numbers equal the CLI's for the design the page shows; move a control,
    the numbers change and equal the CLI's again; a refused value is a message in the
    page; every asset came from 127.0.0.1; a screenshot."""
    start = time.monotonic()
    browser.get(server)
    first = _wait_updated(browser)
    assert time.monotonic() - start < 20.0
    argv = json.loads(_text(browser, "command"))
    assert first == _cli(argv)
    assert argv[argv.index("--R-load") + 1] == "40"

    _set(browser, "load_resistance", 18.5)
    second = _wait_updated(browser, previous=json.dumps(first))
    assert second["c"] != first["c"] and second["E_P"] != first["E_P"]
    argv = json.loads(_text(browser, "command"))
    assert argv[argv.index("--R-load") + 1] == "18.5"
    assert second == _cli(argv)

    _set(browser, "sprung_mass", 420.0)                    # the vehicle: a vehicle file
    third = _wait_updated(browser, previous=json.dumps(second))
    assert "download the vehicle file" in _text(browser, "export")
    argv = json.loads(_text(browser, "command"))
    assert argv[argv.index("--rig") + 1] == "vehicle.toml"
    assert third["rms_body_acceleration"] != second["rms_body_acceleration"]
    table = _text(browser, "numbers")
    assert f"{third['rms_body_acceleration']:.6g} m/s²" in table      # the table follows
    shown = browser.execute_script(                    # what the page shows, not the model
        "const find = (root) => { for (const e of root.querySelectorAll('*')) {"
        " if (e.shadowRoot) { const t = find(e.shadowRoot); if (t) return t; }"
        " if (e.tagName === 'TABLE') return e.innerText; } return null; };"
        "return find(document);")
    assert f"{third['rms_body_acceleration']:.6g} m/s²" in shown

    _set(browser, "speed_kmh", 1e6)
    status = _wait_updated(browser, previous=json.dumps(third))
    assert isinstance(status, str) and "speed = 1000000 is outside the allowed range" in status
    assert json.loads(_text(browser, "design-json")) == third

    resources = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)")
    assert resources and all(r.startswith(server) for r in resources), resources
    folder = Path(os.environ.get("SYMSUSP_ARTIFACTS", ROOT / "build" / "artifacts"))
    folder.mkdir(parents=True, exist_ok=True)
    _set(browser, "speed_kmh", 80.0)                      # back from the refusal
    end = time.monotonic() + 20.0
    while "updated in" not in (_text(browser, "status") or "") and time.monotonic() < end:
        time.sleep(0.05)
    assert "updated in" in _text(browser, "status")
    assert browser.save_screenshot(str(folder / "explore.png"))
