"""Timing helpers shared by the scattered-point benchmarks (not a benchmark itself)."""

from __future__ import annotations

import math
import time

import numpy as np


def stream_alone(x, y, out, repeats=45):
    """Best time of the streaming pass ``np.add(x, y, out=out)`` run on its own, back to
    back (its floor: the arrays stay hot). The ratios use the faster of this and the time
    measured in alternation."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.add(x, y, out=out)
        best = min(best, time.perf_counter() - t0)
    return best


def alternating(fns, repeats):
    """Best wall time of each function, measured in alternation (same machine state)."""
    best = [math.inf] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def relative_deviation(got, want) -> float:
    """Largest |got/want − 1| over the points (accuracy of one result against another)."""
    return float(np.max(np.abs(np.asarray(got) / np.asarray(want) - 1)))


def versus_streaming(t_sym, t_stream_alternating, x, y, out, points, target) -> dict:
    """The streaming-pass fields of an entry: the pass ``np.add(x, y, out=out)`` timed on
    its own here and the faster of that and its time in the alternation
    (``t_stream_alternating``) as the floor; times in s for ``points`` points."""
    t_stream = min(t_stream_alternating, stream_alone(x, y, out))
    return {"streaming_ns_per_point": 1e9 * t_stream / points,
            "streaming_alternating_ns_per_point": 1e9 * t_stream_alternating / points,
            "ratio_to_streaming_pass": t_sym / t_stream,
            "target_ratio_to_streaming_pass": target}
