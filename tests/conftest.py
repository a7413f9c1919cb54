"""Shared test fixtures."""

from __future__ import annotations

import importlib
import io
import json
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

# On xdist workers (`make test`: two workers on two cores) NumPy's and SciPy's OpenBLAS run
# one thread each: a threaded product would start 2 × 2 threads that spin-wait for each
# other (measured on the report, corner-rig, control and sweep tests on -n 2: 11 % less CPU,
# 7 % less wall time). Set before NumPy is imported (OpenBLAS reads it when it loads); an
# explicit setting wins.
if os.environ.get("PYTEST_XDIST_WORKER"):
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

# Model files derived by the tests (and the CLI processes they start) go to a cache of the
# test session's own, never the user's ~/.cache/symsusp.
if not os.environ.get("SYMSUSP_CACHE"):
    import tempfile
    os.environ["SYMSUSP_CACHE"] = tempfile.mkdtemp(prefix="symsusp-test-cache-")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def rng():
    """A seeded generator (each test gets the same stream: failures are reproducible)."""
    return np.random.default_rng(20261214)


def _result_contract(result, keys=None):
    import dataclasses

    from symsusp.core.result import Result
    assert isinstance(result, Result) and dataclasses.is_dataclass(result)
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(result, dataclasses.fields(result)[0].name, 0.0)
    data = result.to_dict()
    json.dumps(data, allow_nan=False)          # plain data, NaN already None
    if keys is not None:
        assert list(data) == keys
    return data


@pytest.fixture
def frozen_result():
    """``frozen_result(result, keys=None)``: assert ``result`` is a frozen
    :class:`~symsusp.core.result.Result` whose ``to_dict()`` is JSON-ready (with exactly
    ``keys``, in order, if given: the CLI's JSON keys) and return that dict."""
    return _result_contract


_WARNING_FILTERS = warnings.filters[:]     # the interpreter's, before any test changes them


def run_cli(*args, cwd=None, fresh=False):
    """Run ``python -m symsusp ARGS`` in a child process; return CompletedProcess.

    The child is forked from a zygote: a process forked from this one at start-up (small,
    single-threaded, before any test ran), which never runs a test and imports the CLI's
    modules once, at the first call. Each child runs ``symsusp/__main__.py`` as ``python -m``
    does (``runpy``) with its own working folder, environment, standard streams (files,
    read back as text) and exit status: what a fresh interpreter gives, without its
    0.3-1 s of start-up and imports per call (117 calls in the suite took 41 s of CPU as
    fresh interpreters). A fresh interpreter is used instead with ``fresh=True`` (a cold
    start of the entry point: test_roads_cli), for ``campaign`` (Dask starts worker
    processes and closes them at exit), when the zygote could not be forked safely (the
    process already ran other threads) and when ``SYMSUSP_TEST_SUBPROCESS`` is set.
    """
    args = [str(a) for a in args]
    env = dict(os.environ, MPLBACKEND="Agg")
    zygote = None
    if not (fresh or (args and args[0] == "campaign")
            or os.environ.get("SYMSUSP_TEST_SUBPROCESS")):
        zygote = _Zygote.get()
    if zygote is None:
        return subprocess.run([sys.executable, "-m", "symsusp", *args], capture_output=True,
                              text=True, cwd=cwd, env=env, timeout=600)
    with tempfile.TemporaryDirectory() as tmp:
        paths = [os.path.join(tmp, "stdout"), os.path.join(tmp, "stderr")]
        code = zygote.run(args, cwd, env, paths)
        streams = []
        for path in paths:
            with open(path, encoding="utf-8") as f:      # universal newlines, as text=True
                streams.append(f.read())
    return subprocess.CompletedProcess(["symsusp", *args], code, *streams)


class _Zygote:
    """A single-threaded process that forks one child per CLI call (see ``run_cli``)."""

    _instance = None

    @classmethod
    def start(cls):
        """Fork the zygote, if this process runs no other thread (a fork copies only the
        calling one); ``get`` returns None otherwise."""
        if cls._instance is None and threading.active_count() == 1:
            cls._instance = cls()

    @classmethod
    def get(cls):
        return cls._instance

    @classmethod
    def stop(cls):
        """Close the request pipe (the zygote leaves) and reap it."""
        if cls._instance is not None:
            cls._instance.requests.close()
            os.waitpid(cls._instance.pid, 0)
            cls._instance = None

    def __init__(self):
        requests_r, requests_w = os.pipe()
        replies_r, replies_w = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(requests_w)
            os.close(replies_r)
            _zygote_loop(requests_r, replies_w)         # never returns
        os.close(requests_r)
        os.close(replies_w)
        self.pid = pid
        self.requests = os.fdopen(requests_w, "w", encoding="utf-8")
        self.replies = os.fdopen(replies_r, "r", encoding="utf-8")

    def run(self, args, cwd, env, paths):
        """Exit status of one CLI run whose stdout and stderr go to ``paths``."""
        self.requests.write(json.dumps([args, None if cwd is None else str(cwd), env,
                                        paths]) + "\n")
        self.requests.flush()
        child = int(self.replies.readline())
        try:
            return int(self.replies.readline())
        except BaseException:                           # a timeout or Ctrl-C in the test
            os.kill(child, signal.SIGKILL)
            self.replies.readline()
            raise


def _zygote_loop(requests_fd, replies_fd):
    """The zygote: fork a child per request line, reply its pid, then its exit status."""
    code = 0
    try:
        signal.signal(signal.SIGALRM, signal.SIG_DFL)   # pytest-timeout's is the test's
        signal.signal(signal.SIGINT, signal.SIG_IGN)    # Ctrl-C stops the tests, not this
        replies = os.fdopen(replies_fd, "w", encoding="utf-8")
        for i, line in enumerate(os.fdopen(requests_fd, encoding="utf-8")):
            args, cwd, env, (out, err) = json.loads(line)
            if i == 0:
                _warm_up()
            pid = os.fork()
            if pid == 0:
                signal.signal(signal.SIGINT, signal.default_int_handler)
                out_fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
                err_fd = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
                _run_cli_child(args, cwd, env, out_fd, err_fd)
            replies.write(f"{pid}\n")
            replies.flush()
            _, status = os.waitpid(pid, 0)
            replies.write(f"{os.waitstatus_to_exitcode(status)}\n")
            replies.flush()
    except BaseException:
        code = 1
    finally:
        os._exit(code)                                  # the test process closed the pipe


def _warm_up():
    """Import what the CLI commands import (in the zygote, once)."""
    os.environ["MPLBACKEND"] = "Agg"
    import pkgutil

    import symsusp.cli
    for module in pkgutil.iter_modules(symsusp.cli.__path__):
        importlib.import_module(f"symsusp.cli.{module.name}")
    for name in ("matplotlib.pyplot", "scipy.integrate", "scipy.optimize", "scipy.linalg",
                 "scipy.interpolate", "scipy.signal", "symsusp.report", "symsusp.harmonic",
                 "symsusp.stochastic", "symsusp.control", "symsusp.nonlinear", "symsusp.roads",
                 "symsusp.models"):
        try:
            importlib.import_module(name)
        except ImportError:
            pass                            # the child then imports (or fails) as usual


def pytest_configure(config):
    """Start the CLI zygote in each process that runs tests (not in an xdist controller)."""
    if os.environ.get("PYTEST_XDIST_WORKER") or not getattr(config.option, "numprocesses",
                                                            None):
        _Zygote.start()


def pytest_unconfigure(config):
    _Zygote.stop()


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
    "tests/test_report.py": 33.0,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[heavy": 8.0,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[readme": 10.8,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[no_inherent": 7.6,
    "tests/test_report_rigs.py::test_reproduce_on_a_corner_rig[envelope_heavy": 2.6,
    "tests/test_wheel.py": 6.0,               # only where CI or SYMSUSP_WHEEL_TEST is set
    "tests/test_explore_browser.py": 6.0,     # Chromium and a server (skipped without)
    "tests/test_explore.py::test_the_server_serves": 2.5,
    "tests/test_campaign.py": 11.5,           # a Dask cluster per module
    "tests/test_readme.py::test_readme_cli_line_runs": 0.8,    # 20 CLI subprocesses
    "tests/test_cli_properties.py": 8.2,      # Hypothesis over every CLI command
    "tests/test_control.py::test_engine_matches_solve_ivp": 1.5,
    "tests/test_control.py::test_ledger_closes_every_strategy_and_excitation": 1.5,
    "tests/test_control_quarter_car.py::test_bump_against_solve_ivp": 0.2,
    "tests/test_control_quarter_car.py::test_cli_contract": 2.3,
    "tests/test_control_quarter_car.py::test_road_and_chirp_against_solve_ivp": 0.35,
    "tests/test_piecewise.py::test_turning_points_vs_time_sweep_and_stability": 3.6,
    "tests/test_piecewise.py::test_averaging_sweep_matches_slow_flow_integration": 1.1,
    "tests/test_piecewise_road.py::test_piecewise_rig_matches_adaptive_integration": 2.4,
    "tests/test_duffing.py::test_turning_points_vs_time_sweep_jumps": 3.3,
    "tests/test_quarter_car.py::test_report_section_uses_a_rig_with_a_wheel_as_given": 1.2,
    "tests/test_quarter_car.py::test_optimum_respects_limits_and_beats_the_grid": 0.8,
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
