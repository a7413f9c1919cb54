"""Benchmarks of the Ch. 6 control engine on the thesis' 70 s chirp (2 → 9 Hz, 20 mm).

* ``control_chirp_all_strategies``: every strategy in one batched engine run vs a
  per-strategy loop of per-period ``solve_ivp`` (DOP853, rtol 1e-10: less accurate than
  the engine, whose per-period propagation is exact to rounding). The loop would take
  minutes for 70 s × 9 strategies, so it is timed on three 1 s windows (start, middle, end
  of the sweep, started from the engine's state there) and scaled by 70/3; its cost per
  period is flat along the sweep. The windows also give the accuracy comparison.
* ``control_chirp_realtime``: one strategy (semi-active skyhook on-off, eq. 179) on the
  full chirp: simulated time / wall time (best of 5 runs). The entry also lists the factor
  of every strategy and the slowest one. Laws with one mode (passive, active skyhook)
  advance in NumPy chunks; switching laws period by period in plain Python floats from
  precomputed per-mode maps (``symsusp.control.engine``); the self-powered law also precomputes
  the per-period battery energy forms. ``realtime_factor_chunks_by_strategy`` is the same
  with every member in the speculative-chunk path (the alternative, measured).
"""

from __future__ import annotations

import time

import numpy as np

from symsusp.control import runs as C
from symsusp.control.laws import STRATEGIES, law_table
from symsusp.control.excitations import Chirp
from symsusp.reference import control_ivp as R
from symsusp.core.rig import DEFAULT_RIG
from symsusp.control.engine import integrate


def _best(fn, repeat=2):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    params = C.control_parameters(rig)
    chirp = Chirp()
    laws = [law_table(s, params) for s in STRATEGIES]
    t_batch, traj = _best(lambda: integrate(rig, laws, [chirp] * len(laws)))
    N = traj.modes.shape[1]
    h = traj.time_step

    windows = (0, N // 2, N - 1000)
    t_ref = 0.0
    worst = 0.0
    for b, s in enumerate(STRATEGIES):
        for start in windows:
            t0 = time.perf_counter()
            ref = R.simulate(rig, s, params, chirp, h, n_periods=1000, rtol=1e-10,
                             atol=1e-13, start_period=start,
                             initial_state=traj.states[b, start],
                             initial_energy=float(traj.stored_energy[b, start]))
            t_ref += time.perf_counter() - t0
            scale = np.abs(traj.states[b, start:start + 1001, 0]).max()
            worst = max(worst, float(np.abs(ref.stroke - traj.states[b, start:start + 1001,
                                                                           0]).max() / scale))
    t_loop = t_ref * N / (1000 * len(windows))
    entries = {
        "control_chirp_all_strategies": {
            "ratio": t_loop / t_batch,
            "baseline": "per-strategy loop of per-period solve_ivp (DOP853 rtol 1e-10), "
                        "timed on 3 × 1 s windows of the chirp and scaled to 70 s",
            "symsusp": "one batched run of all 9 strategies (exact per-period propagation)",
            "seconds_symsusp": t_batch,
            "seconds_baseline": t_loop,
            "ns_per_point": 1e9 * t_batch / (N * len(laws)),
            "worst_relative_stroke_difference": worst,
            "iterations": traj.iterations,
        }
    }
    factors, chunked = {}, {}
    for s in STRATEGIES:
        law = [law_table(s, params)]
        t, _ = _best(lambda: integrate(rig, law, [chirp]), repeat=5)
        factors[s] = chirp.duration / t
        t, _ = _best(lambda: integrate(rig, law, [chirp], method="chunks"), repeat=2)
        chunked[s] = chirp.duration / t
    headline = "skyhook-onoff"
    loop_singles = sum(chirp.duration / f for f in factors.values())
    entries["control_chirp_all_strategies"]["seconds_engine_strategy_loop"] = loop_singles
    entries["control_chirp_realtime"] = {
        "ratio": factors[headline],
        "baseline": "real time (70 s of simulated time)",
        "strategy": headline,
        "seconds_symsusp": chirp.duration / factors[headline],
        "ns_per_point": 1e9 * chirp.duration / factors[headline] / N,
        "realtime_factor_by_strategy": factors,
        "slowest_strategy": min(factors, key=factors.get),
        "ratio_slowest_strategy": min(factors.values()),
        "realtime_factor_chunks_by_strategy": chunked,
    }
    return entries


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
