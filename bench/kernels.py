"""Generated-kernel benchmarks: block evaluation against whole-array evaluation.

``kernels_blocked_1e6``: :func:`symsusp.generated.stochastic.stochastic_response` (E[a²],
E[ż²], E[z²]; the largest kernel the numeric layers call per point) at 10⁶ scattered
(k, c) points, the rest of the City road and the Table 2.1 rig as scalars, timed

* as generated: CSE temporaries evaluated in blocks of
  :data:`symsusp.core.kernel_support.BLOCK_SIZE` elements (the reported time);
* over the whole array at once (``BLOCK_SIZE`` raised above 10⁶ for the call: the
  evaluation of every kernel before block evaluation); the ``ratio`` is this time over
  the blocked one;
* a streaming pass ``np.add(k, c, out=out)`` over the same input arrays (the memory-bound
  floor, ``ratio_to_streaming_pass``).

The blocked and whole-array outputs are compared bit for bit in the same run.
"""

from __future__ import annotations

import time

import numpy as np

from symsusp.core import kernel_support
from symsusp.core.rig import DEFAULT_RIG
from symsusp.generated import stochastic as gen
from symsusp.stochastic import analysis as st

N = 1_000_000
REPEATS = 7


def _best(fn, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    road = st.situation("city").road()
    rng = np.random.default_rng(7)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    c = rng.uniform(0.05, 1.0, N) * rig.maximum_damping
    fixed = dict(sprung_mass=rig.sprung_mass, inherent_damping=rig.inherent_damping,
                 inertance=rig.inertance, speed=road.speed, road_roughness=road.roughness,
                 footprint=road.footprint)

    def call():
        return gen.stochastic_response(spring_constant=k, electrical_damping=c, **fixed)

    blocked = call()
    t_blocked = _best(call)
    saved = kernel_support.BLOCK_SIZE
    try:
        kernel_support.BLOCK_SIZE = 2 * N
        whole = call()
        t_whole = _best(call)
    finally:
        kernel_support.BLOCK_SIZE = saved
    identical = all(np.array_equal(a, b) for a, b in zip(blocked, whole))
    out = np.empty(N)
    t_stream = _best(lambda: np.add(k, c, out=out), repeats=3 * REPEATS)
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "kernels_blocked_1e6": {
            "what": "stochastic_response (E[a²], E[ż²], E[z²]) at 10⁶ scattered (k, c), "
                    f"blocks of {saved} elements",
            "baseline": "the same kernel evaluated over the whole array at once (each CSE "
                        "temporary a 10⁶-element array)",
            "ratio": t_whole / t_blocked,
            "ns_per_point": ns(t_blocked),
            "whole_array_ns_per_point": ns(t_whole),
            "streaming_pass_ns_per_point": ns(t_stream),
            "ratio_to_streaming_pass": t_blocked / t_stream,
            "block_size": saved,
            "bit_identical_to_whole_array": bool(identical),
            "points": N,
        },
    }
