"""Both back ends side by side (issue 22): NumPy (the reference) and the numba loops.

Every entry times the same run on both back ends in this process, in alternation (best
of 3 each, after a warm-up that compiles or loads the cached compiled code):
``ns_per_point`` is the numba back end's wall time per controller step (per member-step
for batched runs), ``ns_per_point_numpy`` the NumPy back end's, ``ratio`` NumPy over
numba, and ``max_relative_difference`` the largest difference of the two runs' strokes
over the run's largest stroke. ``target_ns_per_point`` is the issue's target.

* ``backend_control_road_passive``: the rig, passive, class C at 36 km/h for 65 s at 1 ms
  (the issue's 78 µs per step), one member.
* ``backend_control_road_skyhook``: the same road, semi-active skyhook on-off (a switching
  law: the sequential loop).
* ``backend_control_chirp_batch``: all nine strategies batched on the 70 s chirp.
* ``backend_quarter_car_road_batch``: the passenger-car corner, all twelve quarter-car laws
  but eq. 182's diverging one on class C for 20 s.
* ``backend_campaign_throughput``: ``campaign run --workers 1`` on 400 control runs of 20 s
  (passive and skyhook on-off, class C at 50 km/h, 100 runs per task): runs per second of
  compute time on each back end (``ns_per_point``: numba's per run and controller step).
* ``backend_compile``: the first run on a machine compiles (an empty numba cache), a
  second process loads the cached code: the seconds of each, ratio first/cached.
* ``road_synthesis_grid``: the random road (128 cosines) at the engine's Gauss-node times
  of 65 s at 1 ms by the block product of ``RandomRoad._evaluate_grid`` vs the direct sum.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from symsusp.control import runs as C
from symsusp.control import vehicle as V
from symsusp.control.excitations import Chirp, RandomRoad
from symsusp.core.backend import numba_installed
from symsusp.core.rig import DEFAULT_RIG, load_rig
from bench.table import ROOT

XI = np.polynomial.legendre.leggauss(4)[0] * 0.5 + 0.5


def _best(fn, repeat=3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _both(fn, steps, stroke, repeat=3):
    """The entry's common fields: both back ends timed in alternation (best of ``repeat``
    each, after a warm-up each), so that neither profits from the machine's state."""
    best = {"numpy": float("inf"), "numba": float("inf")}
    runs = {}
    for i in range(repeat + 1):
        for backend in best:
            os.environ["SYMSUSP_BACKEND"] = backend
            t0 = time.perf_counter()
            runs[backend] = fn()
            if i:                          # the first round is the warm-up
                best[backend] = min(best[backend], time.perf_counter() - t0)
    os.environ.pop("SYMSUSP_BACKEND")
    (t_np, ref), (t_jit, jit) = ((best[b], runs[b]) for b in ("numpy", "numba"))
    worst = max(float(np.abs(stroke(a) - stroke(b)).max() / np.abs(stroke(a)).max())
                for a, b in zip(ref, jit))
    return {"ratio": t_np / t_jit, "baseline": "the NumPy back end (same run, this process)",
            "ns_per_point": 1e9 * t_jit / steps, "ns_per_point_numpy": 1e9 * t_np / steps,
            "seconds_numba": t_jit, "seconds_numpy": t_np, "max_relative_difference": worst}


def _compile_times() -> dict:
    code = ("import time; t = time.perf_counter(); "
            "from symsusp.control.jit import compiled_step_member, compiled_vehicle_member; "
            "import numpy as np; "
            "from symsusp.control import runs as C; from symsusp.control.excitations "
            "import SpeedHump; from symsusp.core.rig import DEFAULT_RIG; "
            "C.simulate_strategies(DEFAULT_RIG, ['skyhook-onoff'], [SpeedHump()], "
            "C.control_parameters(DEFAULT_RIG)); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, SYMSUSP_BACKEND="numba")
        first, cached = (float(subprocess.run([sys.executable, "-c", code], env=env,
                                              check=True, capture_output=True, text=True,
                                              cwd=ROOT).stdout) for _ in range(2))
    return {"ratio": first / cached, "baseline": "the first run on a machine (compiles)",
            "seconds_first_run": first, "seconds_cached_run": cached,
            "symsusp": "a second process: the compiled loop loaded from the disk cache"}


CAMPAIGN = """
[campaign]
name = "throughput-400"
seed = 2026
analysis = "control"
duration = 20.0
batch = 100
[grid]
strategy = ["passive", "skyhook-onoff"]
road_class = ["C"]
speed_kmh = [50]
[sample]
replicates = 200
"""


def _campaign_throughput() -> dict:
    from symsusp.campaign import spec as S
    from symsusp.campaign.execute import run_campaign
    rate = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "spec.toml")
        with open(path, "w") as f:
            f.write(CAMPAIGN)
        spec = S.load_spec(path)
        for backend in ("numpy", "numba"):
            os.environ["SYMSUSP_BACKEND"] = backend     # the workers inherit it
            result = run_campaign(spec, os.path.join(tmp, backend), workers=1, quiet=True)
            rate[backend] = result.runs / result.compute_seconds
        os.environ.pop("SYMSUSP_BACKEND")
    steps = 20.0 / 1e-3
    return {"ratio": rate["numba"] / rate["numpy"],
            "baseline": "the NumPy back end (same spec, one worker)",
            "runs_per_second_numba": rate["numba"], "runs_per_second_numpy": rate["numpy"],
            "target_runs_per_second": 300.0, "runs": 400,
            "ns_per_point": 1e9 / rate["numba"] / steps,
            "symsusp": "campaign run --workers 1, 400 control runs of 20 s, 100 per task"}


def run(quiet: bool = False) -> dict:
    if not numba_installed():
        return {}
    params = C.control_parameters(DEFAULT_RIG)
    road = RandomRoad(duration=65.0)
    entries = {}
    for strategy, key in (("passive", "backend_control_road_passive"),
                          ("skyhook-onoff", "backend_control_road_skyhook")):
        N = round(road.duration / 1e-3)
        entries[key] = _both(lambda s=strategy: C.simulate_strategies(
            DEFAULT_RIG, [s], [road], params), N, lambda r: r.stroke)
        entries[key].update(target_ns_per_point=200.0,
                            symsusp=f"one {strategy} run, 65 s class C road at 1 ms")
    chirp = Chirp()
    N = round(chirp.duration / 1e-3)
    entries["backend_control_chirp_batch"] = _both(
        lambda: C.simulate_strategies(DEFAULT_RIG, list(C.STRATEGIES), [chirp], params),
        N * len(C.STRATEGIES), lambda r: r.stroke)
    entries["backend_control_chirp_batch"].update(
        target_ns_per_point=50.0, symsusp="nine strategies batched, 70 s chirp at 1 ms")
    car = load_rig(ROOT / "examples/rigs/passenger_car.toml")
    car_params = V.vehicle_control_parameters(car, load_resistance=40.0)
    names = [s for s in V.VEHICLE_STRATEGIES if s != "modified-skyhook"]
    road20 = RandomRoad(duration=20.0)
    entries["backend_quarter_car_road_batch"] = _both(
        lambda: V.simulate_strategies(car, names, [road20], car_params),
        round(road20.duration / 1e-3) * len(names), lambda r: r.suspension_travel)
    entries["backend_quarter_car_road_batch"].update(
        target_ns_per_point=50.0,
        symsusp=f"{len(names)} quarter-car laws, 20 s class C road at 1 ms")
    entries["backend_campaign_throughput"] = _campaign_throughput()
    entries["backend_compile"] = _compile_times()

    h, n = 1e-3, 65000
    t = h * np.arange(n)[:, None] + h * XI[None, :]
    omega, amp, phase = road._table

    def direct():
        arg = None
        y = np.zeros(t.shape)
        for w, a, p in zip(omega, amp, phase):
            arg = w * t + p
            y -= a * w * np.sin(arg)
        return y

    t_direct, ref = _best(direct, repeat=1)
    t_grid, got = _best(lambda: road.evaluate(t))
    entries["road_synthesis_grid"] = {
        "ratio": t_direct / t_grid, "baseline": "direct cosine sum (ẏ only), 128 components",
        "symsusp": "block product: y, ẏ, ÿ at once", "ns_per_point": 1e9 * t_grid / t.size,
        "max_relative_difference": float(np.abs(got[1] - ref).max() / np.abs(ref).max())}
    return entries


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
