"""Scattered-point benchmarks (issue 13): every public call path against a streaming pass.

A user who evaluates scattered points (Monte Carlo over vehicles, a list of candidate
designs) goes through the public calls with their checks on. Each entry times, in
alternation on the same input arrays (best of ``REPEATS``):

* symsusp's public call, checks on, results written into a preallocated result (``out=``,
  as the streaming pass writes into a preallocated array; the allocating call is timed
  too);
* a streaming pass ``np.add(x, y, out=out)`` over the same 10⁶-element inputs (the
  memory-bound floor): ``ratio_to_streaming_pass`` = symsusp / streaming, to meet
  ``target_ratio_to_streaming_pass``;
* a hand-written NumPy version of the same closed forms (whole-array expressions, no
  checks): ``ratio`` = hand-written / symsusp (symsusp must beat it, ratio > 1).

Entries:

* ``stochastic_metrics_scattered_1e6``: :func:`symsusp.stochastic.analysis.metrics` (RMS_a
  thesis-weighted, E[a²], E[ż²], E_P, RMS stroke) of the thesis rig on the City road at
  10⁶ random (k, c). The hand-written version evaluates the same factored forms (the
  tables of ``design_factor_coefficients``) as whole-array NumPy polynomials. Accuracy:
  worst relative deviation from the general generated kernels (``stochastic_response``,
  ``expected_power``) over all points.
* ``stochastic_c_opt_scattered_1e6``: :func:`symsusp.stochastic.analysis.power_optimal_damping`
  at 10⁶ random (k, V, W); the hand-written version is NumPy's batched companion-matrix
  roots of the generated quartic (``np.linalg.eigvals``) on a 10⁴-point subsample.
"""

from __future__ import annotations

import math
import time

import numpy as np

from symsusp.core.rig import DEFAULT_RIG
from symsusp.generated import stochastic as gen
from symsusp.stochastic import analysis as st

N = 1_000_000
REPEATS = 15


def _alternating(fns, repeats=REPEATS):
    """Best wall time of each function, measured in alternation (same machine state)."""
    best = [math.inf] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def _hand_written_metrics(forms, k, c):
    """The factored closed forms as whole-array NumPy expressions (what a user writes)."""
    def poly(name):
        rows = forms.tables[name]
        total = 0.0
        for i, row in enumerate(rows):
            total = total + k**i * sum(a * c**j for j, a in enumerate(row))
        return total

    values = {name: poly(name) for name in forms.tables}
    out = {}
    for name, (gain, factors) in forms.plans.items():
        v = gain
        for f, e in factors.items():
            v = v * values[f] ** e
        out[name] = v
    return np.sqrt(out["E_a2"]), out["E_a2"], out["E_zdot2"], out["E_P"], np.sqrt(out["E_z2"])


def metrics_entry(rig):
    road = st.situation("city").road()
    rng = np.random.default_rng(13)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    c = rng.uniform(0.02, 1.0, N) * rig.maximum_damping
    result = st.metrics(rig, road, k, c)                     # warm-up, and the out= target
    forms = st._design_forms(rig, road)
    stream_out = np.empty(N)
    t_sym, t_alloc, t_nocheck, t_stream, t_hand = _alternating([
        lambda: st.metrics(rig, road, k, c, out=result),
        lambda: st.metrics(rig, road, k, c),
        lambda: st.metrics(rig, road, k, c, check=False, out=result),
        lambda: np.add(k, c, out=stream_out),
        lambda: _hand_written_metrics(forms, k, c),
    ])
    general = st._metrics_general(rig, road, k, c, "thesis", check=False)
    hand = _hand_written_metrics(forms, k, c)
    deviation = max(float(np.max(np.abs(getattr(result, f) / getattr(general, f) - 1)))
                    for f in ("rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement"))
    hand_deviation = max(float(np.max(np.abs(h / getattr(result, f) - 1))) for h, f in
                         zip(hand, ("rms_a", "E_a2", "E_zdot2", "E_P",
                                    "rms_relative_displacement")))
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "metrics(rig, road, k, c, out=result): RMS_a, E[a²], E[ż²], E_P, RMS stroke "
                "at 10⁶ random (k, c), thesis rig, City road, checks on (Hurwitz: k > 0 and "
                "c_f + c > 0 per block; finite outputs)",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        "checks_off_ns_per_point": ns(t_nocheck),
        "streaming_ns_per_point": ns(t_stream),
        "ratio_to_streaming_pass": t_sym / t_stream,
        "target_ratio_to_streaming_pass": 30.0,
        "baseline": "hand-written NumPy: the same factored closed forms as whole-array "
                    "polynomial expressions (no checks)",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_from_general_kernels": deviation,
        "max_relative_deviation_hand_written": hand_deviation,
        "points": N,
        "timing": f"best of {REPEATS}, all five timed in alternation; time.perf_counter",
    }


def c_opt_entry(rig):
    rng = np.random.default_rng(14)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    V = rng.uniform(10.0, 150.0, N) / 3.6
    W = rng.uniform(0.05, 0.5, N)
    road = st.Road(st.situation("city").road().roughness, V, W)
    c_opt = st.power_optimal_damping(rig, road, k)
    stream_out = np.empty(N)
    sub = slice(0, 10_000)
    c_max = rig.maximum_damping

    def hand_written():
        co = gen.power_optimum_polynomial(
            spring_constant=k[sub], sprung_mass=rig.sprung_mass,
            inherent_damping=rig.inherent_damping, inertance=rig.inertance, speed=V[sub],
            footprint=W[sub], **st._chain(rig))
        p = np.stack([co.p_0, co.p_1, co.p_2, co.p_3], axis=-1) / co.p_4[:, None]
        companion = np.zeros((p.shape[0], 4, 4))
        companion[:, 1:, :3] = np.eye(3)
        companion[:, :, 3] = -p
        roots = np.linalg.eigvals(companion)
        real = np.where(np.abs(roots.imag) < 1e-9 * np.abs(roots), roots.real, np.nan)
        inside = np.where((real > 0) & (real < c_max), real, -np.inf)
        return inside.max(axis=1)

    t_sym, t_stream, t_hand = _alternating([
        lambda: st.power_optimal_damping(rig, road, k),
        lambda: np.add(k, V, out=stream_out),
        hand_written,
    ])
    t_hand *= N / 10_000
    hand = hand_written()
    deviation = float(np.nanmax(np.abs(hand / c_opt[sub] - 1)))
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "power_optimal_damping(rig, Road(G_d, V, W), k) at 10⁶ random (k, V, W), "
                "thesis rig, 10-150 km/h, W 0.05-0.5 m",
        "ns_per_point": ns(t_sym),
        "streaming_ns_per_point": ns(t_stream),
        "ratio_to_streaming_pass": t_sym / t_stream,
        "target_ratio_to_streaming_pass": 40.0,
        "baseline": "hand-written NumPy: batched companion-matrix eigenvalues of the generated "
                    "quartic (np.linalg.eigvals), the largest real root in (0, c_max); "
                    "timed on 10⁴ points and scaled",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_hand_written": deviation,
        "points": N,
        "timing": f"best of {REPEATS}, timed in alternation; time.perf_counter",
    }


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    return {"stochastic_metrics_scattered_1e6": metrics_entry(rig),
            "stochastic_c_opt_scattered_1e6": c_opt_entry(rig)}


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
