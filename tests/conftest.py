"""Shared test fixtures."""

from __future__ import annotations

import io
import os
import runpy
import signal
import subprocess
import sys
import tempfile
import threading
import traceback
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def rng():
    """A seeded generator (each test gets the same stream: failures are reproducible)."""
    return np.random.default_rng(20261214)


_WARNING_FILTERS = warnings.filters[:]     # the interpreter's, before any test changes them


def run_cli(*args, cwd=None):
    """Run ``python -m symsusp ARGS`` in a child process; return CompletedProcess.

    The child is a fork of this (single-threaded, already warm) test process that runs
    ``symsusp/__main__.py`` as ``python -m`` does (``runpy``), with its own working
    folder, environment, standard streams (files, read back as text) and exit status:
    what a fresh interpreter would give, without its ~0.3-0.5 s of start-up and imports
    per call (117 calls in the suite, 41 s of CPU as subprocesses). A fresh interpreter is used
    instead when this process runs other threads (a fork copies only the caller), for
    ``campaign`` (Dask starts worker processes and closes them at exit), and when
    ``SYMSUSP_TEST_SUBPROCESS`` is set. Cold starts stay tested elsewhere (the entry point
    in test_roads_cli, the installed wheel in test_wheel).
    """
    args = [str(a) for a in args]
    env = dict(os.environ, MPLBACKEND="Agg")
    if (threading.active_count() > 1 or (args and args[0] == "campaign")
            or os.environ.get("SYMSUSP_TEST_SUBPROCESS")):
        return subprocess.run([sys.executable, "-m", "symsusp", *args], capture_output=True,
                              text=True, cwd=cwd, env=env, timeout=600)
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        pid = os.fork()
        if pid == 0:                                   # the child: never returns
            _run_cli_child(args, cwd, env, out.fileno(), err.fileno())
        try:
            _, status = os.waitpid(pid, 0)
        except BaseException:                          # a timeout or Ctrl-C in the test
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            raise
        streams = []
        for f in (out, err):
            f.seek(0)
            streams.append(io.TextIOWrapper(f, encoding="utf-8").read())  # universal newlines
    return subprocess.CompletedProcess(["symsusp", *args], os.waitstatus_to_exitcode(status),
                                       *streams)


def _run_cli_child(args, cwd, env, out_fd, err_fd):
    """In the forked child: set up the process like a fresh ``python -m symsusp``, run it,
    leave with its exit status (an uncaught exception: traceback on stderr, status 1)."""
    code = 1
    try:
        os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
        os.dup2(out_fd, 1)
        os.dup2(err_fd, 2)
        sys.stdin = io.TextIOWrapper(io.BufferedReader(io.FileIO(0, "r", closefd=False)))
        sys.stdout = io.TextIOWrapper(io.BufferedWriter(io.FileIO(1, "w", closefd=False)),
                                      encoding="utf-8")
        sys.stderr = io.TextIOWrapper(io.BufferedWriter(io.FileIO(2, "w", closefd=False)),
                                      encoding="utf-8", errors="backslashreplace",
                                      line_buffering=True)
        sys.__stdin__, sys.__stdout__, sys.__stderr__ = sys.stdin, sys.stdout, sys.stderr
        warnings.filters[:] = _WARNING_FILTERS
        os.environ.clear()
        os.environ.update(env)
        if cwd is not None:
            os.chdir(cwd)
        sys.argv = ["symsusp", *args]
        runpy.run_module("symsusp", run_name="__main__", alter_sys=True)
        code = 0
    except SystemExit as exc:
        if exc.code is None or isinstance(exc.code, int):
            code = exc.code or 0
        else:
            print(exc.code, file=sys.stderr)
    except BaseException:
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code & 0xFF)


@pytest.fixture
def cli():
    return run_cli


# --- scheduling on pytest-xdist workers (`make test`: --dist loadgroup --no-loadscope-reorder)
#
# A work unit is a test file (module fixtures such as a Dask cluster or the wheel's venv are
# then built once), except the files in SPLIT, whose slow tests share no fixture and run as
# one unit each, and GROUPS, files that share a session fixture and run as one unit. Units
# are handed out longest first (longest-processing-time scheduling), so that no long unit
# starts last and keeps one worker busy while the other idles. SLOW holds the CPU seconds
# a slow test (per test; a file's entry: its module fixture, once) takes on this machine,
# measured with `pytest --durations` and `getrusage`; the same tests get the `slow` mark,
# which `make test-fast` leaves out. A wrong estimate only changes the order, never what
# runs.

SLOW = {
    # the report, built once for test_report.py and test_report_sections.py
    "tests/test_report.py": 45.0,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[heavy": 15.0,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[readme": 13.2,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[no_inherent": 9.6,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[envelope_heavy": 3.9,
    "tests/test_report_sections.py::test_chapter_5_validators": 2.3,
    "tests/test_wheel.py": 6.0,               # only where CI or SYMSUSP_WHEEL_TEST is set
    "tests/test_campaign.py": 11.5,           # a Dask cluster per module
    "tests/test_readme.py::test_readme_cli_line_runs": 0.8,    # 20 CLI subprocesses
    "tests/test_cli_properties.py": 8.2,      # Hypothesis over every CLI command
    "tests/test_control.py::test_engine_matches_solve_ivp": 3.6,
    "tests/test_control.py::test_ledger_closes_every_strategy_and_excitation": 1.2,
    "tests/test_control_quarter_car.py::test_bump_against_solve_ivp": 0.45,
    "tests/test_control_quarter_car.py::test_cli_contract": 2.3,
    "tests/test_control_quarter_car.py::test_road_and_chirp_against_solve_ivp": 1.1,
    "tests/test_piecewise.py::test_turning_points_vs_time_sweep_and_stability": 6.3,
    "tests/test_piecewise.py::test_averaging_sweep_matches_slow_flow_integration": 1.1,
    "tests/test_piecewise_road.py::test_piecewise_rig_matches_adaptive_integration": 2.4,
    "tests/test_duffing.py::test_turning_points_vs_time_sweep_jumps": 3.3,
    "tests/test_quarter_car.py::test_report_section": 3.6,
    "tests/test_quarter_car.py::test_optimum_respects_limits_and_beats_the_grid": 0.8,
    "tests/test_harmonic_report.py::test_section_builds": 2.1,
    "tests/test_harmonic_optimize.py::test_global_optimum_vs_differential_evolution": 1.4,
    "tests/test_harmonic_optimize.py::test_local_optima_satisfy_eqs_38_39": 1.2,
    "tests/test_harmonic_quarter_car_chart.py::test_cli_optimize_harmonic_quarter_car": 1.6,
    "tests/test_harmonic_quarter_car_chart.py::test_cli_chart_harmonic_quarter_car": 1.7,
    "tests/test_harmonic_cli.py::test_chart_formats": 1.3,
    "tests/test_stochastic.py::test_cli_optimize_and_chart": 2.0,
    "tests/test_model_nonlinear.py::test_piecewise_rig_conserves_energy_by_integration": 1.5,
    "tests/test_model_nonlinear.py::test_cubic_quarter_car_energy_balance_by_integration": 1.0,
    "tests/test_models.py::test_band_mean_square_matches_quadrature": 1.0,
    "tests/test_harmonic_program.py::test_program_over_a_wide_domain": 1.0,
}
# Files of quick tests that still add up (CPU s): ordering only, no `slow` mark.
QUICK_FILES = {"tests/test_generated.py": 9.8, "tests/test_harmonic_quarter_car_chart.py": 5.2,
               "tests/test_control_cli.py": 4.5, "tests/test_stochastic_sim.py": 3.2}
SPLIT = ("tests/test_report_rigs.py", "tests/test_stochastic.py", "tests/test_control.py",
         "tests/test_harmonic_optimize.py", "tests/test_piecewise.py", "tests/test_readme.py",
         "tests/test_harmonic_cli.py")
GROUPS = {"tests/test_report.py": "thesis-report", "tests/test_report_sections.py": "thesis-report"}


def pytest_collection_modifyitems(config, items):
    """Mark the slow tests; on xdist workers, group the tests into units, longest first."""
    for item in items:
        if "thesis_report" in item.fixturenames or any(item.nodeid.startswith(key)
                                                        for key in SLOW):
            item.add_marker(pytest.mark.slow)
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return                     # a plain run keeps the file order (quick files first)
    units, seconds, fixtures = {}, {}, {}
    for item in items:
        file = item.nodeid.split("::")[0]
        if item.get_closest_marker("xdist_group"):
            unit = None            # a group the test file chose itself
        elif file in SPLIT:
            unit = item.nodeid
        else:
            unit = GROUPS.get(file, file)
            item.add_marker(pytest.mark.xdist_group(unit))
        if unit is None:
            mark = item.get_closest_marker("xdist_group")
            unit = mark.args[0] if mark.args else mark.kwargs.get("name", "default")
        units[item.nodeid] = unit
        keys = [k for k in SLOW if item.nodeid.startswith(k)]
        # a file's entry (its module fixture) counts once per unit, a test's once per test
        fixtures.setdefault(unit, set()).update(k for k in keys if "::" not in k)
        seconds[unit] = seconds.get(unit, 0.0) + sum(SLOW[k] for k in keys if "::" in k)
    for unit, keys in fixtures.items():
        seconds[unit] += sum(SLOW[k] for k in keys) + QUICK_FILES.get(unit, 0.0)
    first = {}
    for i, item in enumerate(items):
        first.setdefault(units[item.nodeid], i)
    items.sort(key=lambda item: (-seconds[units[item.nodeid]], first[units[item.nodeid]]))


class ThesisReport:
    """One ``reproduce`` run on the thesis rig (Table 2.1), shared by the report tests.

    Attributes
    ----------
    path : Path
        The HTML report.
    failures : list of str
        The sections that raised (one line each).
    sections : dict
        Section module name -> the Section its ``build`` returned inside that run (before
        ``for_rig``), so the section tests check the numbers of the report itself instead
        of building the chapters a second time.
    """

    def __init__(self, path, failures, sections):
        self.path, self.failures, self.sections = path, failures, sections


@pytest.fixture(scope="session")
def thesis_report(tmp_path_factory):
    """Build the whole report once per test session (both users run in the group
    ``thesis-report``, on one xdist worker)."""
    import symsusp.report as report
    from symsusp.core.rig import DEFAULT_RIG
    sections, load = {}, report.load

    class Recording:
        def __init__(self, name):
            self.name, self.module = name, load(name)

        def build(self, *args, **kwargs):
            section = self.module.build(*args, **kwargs)
            sections[self.name] = section
            return section

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(report, "load", Recording)
        path, failures = report.reproduce(tmp_path_factory.mktemp("report"), DEFAULT_RIG,
                                          quiet=True)
    return ThesisReport(path, failures, sections)
