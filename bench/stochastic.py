"""Ch. 4 benchmarks: closed-form E_P and RMS_a, and the closed-form c_opt, over 10⁶ points.

* ``stochastic_closed_form_1e6``: E_P and weighted RMS_a on a 1000 × 1000 design grid of
  (k, c) on the City road with :func:`symsusp.stochastic.grid_metrics` (generated
  coefficients of E[a²] and E_P as rational functions of c, one matrix product per
  polynomial) against a per-point Python loop of adaptive ``scipy.integrate.quad`` of the
  two spectral densities (plain Python complex arithmetic, epsrel 1e-12, split at the
  resonance) on a random subsample; the deviation between them is reported ("equal
  accuracy"). Also measured in the same run: the general kernels at 10⁶ scattered points
  (``scattered_ns_per_point``) and a plain streaming pass ``out[:] = k + c`` over 10⁶-point
  input and output arrays (memory-bound limit).
* ``stochastic_c_opt_1e6``: :func:`symsusp.stochastic.power_optimal_damping` at 10⁶
  random (k, V, W) points against a per-point ``scipy.optimize.minimize_scalar``
  (bounded, xatol 1e-9·c_max) of E_P. Two baselines are timed: the generated E_P kernel
  called with scalars (what a symsusp user would otherwise do; the reported ``ratio``) and
  the closed-form E_P typed as a plain Python expression (the cheapest possible objective;
  ``ratio_vs_plain_python_objective``). The deviation is reported.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from symsusp import stochastic as st
from symsusp.generated import stochastic as gen
from symsusp.rig import DEFAULT_RIG

N = 1_000_000
SUBSAMPLE = 30
REPEATS = 15


def _closed(rig, road, k, c, c_h):
    resp = gen.stochastic_response(k, c, rig.sprung_mass, rig.inherent_damping, rig.inertance,
                                   road.speed, road.roughness, road.footprint)
    return np.sqrt(resp.E_a2), c_h * resp.E_zdot2


def _quad_point(m, mi, cf, k, c, c_h, speed, roughness, footprint):
    meq, ceq = m + mi, cf + c
    wc = 0.8 * math.pi * speed / footprint
    s_v = 2 * math.pi * roughness * 0.01 * speed          # one-sided ẏ PSD per rad/s

    def a2(w):
        s = 1j * w
        h = s * (mi * s * s + ceq * s + k) / (meq * s * s + ceq * s + k) * wc / (s + wc) * \
            (86.51 * s + 546.1) / (s * s + 82.17 * s + 1892.0)
        return (h.real * h.real + h.imag * h.imag) * s_v

    def v2(w):
        s = 1j * w
        h = -m * s * s / (meq * s * s + ceq * s + k) * wc / (s + wc)
        return (h.real * h.real + h.imag * h.imag) * s_v

    wn = math.sqrt(k / meq)
    opts = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 400}
    e_a2 = quad(a2, 0, wn, **opts)[0] + quad(a2, wn, math.inf, **opts)[0]
    e_v2 = quad(v2, 0, wn, **opts)[0] + quad(v2, wn, math.inf, **opts)[0]
    return math.sqrt(e_a2), c_h * e_v2


def _best(fn, repeats):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def closed_form_entry(rig):
    road = st.situation("city").road()
    rng = np.random.default_rng(0)
    n_side = 1000
    ks = np.linspace(rig.spring_constant_low, rig.spring_constant_high, n_side)
    cs = np.geomspace(50.0, 3000.0, n_side)
    st.grid_metrics(rig, road, ks[:10], cs[:10])            # warm-up
    fast, (rms_a, e_p) = _best(lambda: st.grid_metrics(rig, road, ks, cs, check=False),
                               REPEATS)
    # scattered points through the general kernels, for comparison
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    c = np.exp(rng.uniform(np.log(50.0), np.log(3000.0), N))
    c_h = rig.harvesting_coefficient(c)
    scattered, _ = _best(lambda: _closed(rig, road, k, c, c_h), 2)
    out = np.empty_like(k)
    stream, _ = _best(lambda: np.add(k, c, out=out), REPEATS)
    picks = rng.choice(N, SUBSAMPLE, replace=False)
    idx = [divmod(int(p), n_side) for p in picks]
    args = [(rig.sprung_mass, rig.inertance, rig.inherent_damping, float(ks[i]), float(cs[j]),
             float(rig.harvesting_coefficient(cs[j])), road.speed, road.roughness,
             road.footprint) for i, j in idx]
    slow, results = _best(lambda: [_quad_point(*a) for a in args], 2)
    slow /= SUBSAMPLE
    worst = max(max(abs(rms_a[i, j] / q[0] - 1), abs(e_p[i, j] / q[1] - 1))
                for (i, j), q in zip(idx, results))
    return {
        "ratio": slow / (fast / N),
        "baseline": f"per-point Python loop of scipy.integrate.quad (epsrel 1e-12) of the "
                    f"weighted-acceleration and relative-velocity spectral densities (plain "
                    f"Python complex arithmetic), {SUBSAMPLE} random grid points",
        "ns_per_point": fast / N * 1e9,
        "baseline_ns_per_point": slow * 1e9,
        "streaming_ns_per_point": stream / N * 1e9,
        "streaming": "out[:] = k + c over 10⁶-point float64 input/output arrays",
        "scattered_ns_per_point": scattered / N * 1e9,
        "scattered": "general kernels (stochastic_response + c_h) at 10⁶ scattered (k, c)",
        "points": N,
        "layout": "1000 × 1000 grid of (k, c), City road, thesis weighting",
        "max_relative_deviation": float(worst),
        "timing": f"best of {REPEATS} passes (symsusp, streaming) and of 2 (baseline, "
                  "scattered); 2 shared CPU cores",
    }


def c_opt_entry(rig):
    rng = np.random.default_rng(1)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    V = rng.uniform(10.0, 150.0, N) / 3.6
    W = rng.uniform(0.05, 0.5, N)
    road = st.Road(st.situation("city").road().roughness, V, W)
    small = st.Road(road.roughness, V[:10], W[:10])
    st.power_optimal_damping(rig, small, k[:10])
    fast, c_opt = _best(lambda: st.power_optimal_damping(rig, road, k), REPEATS)
    m, mi, cf = rig.sprung_mass, rig.inertance, rig.inherent_damping
    c_max = rig.maximum_damping
    kappa = rig.back_emf_constant / rig.torque_constant

    def objective(cc, kk, wc):
        ceq = cf + cc
        c_h = kappa * cc * (1.0 - cc / c_max)
        return -c_h * (wc * ceq + kk) / (ceq * (wc * wc * (m + mi) + wc * ceq + kk))

    picks = rng.choice(N, 200, replace=False)
    pts = [(float(k[i]), 0.8 * math.pi * float(V[i]) / float(W[i])) for i in picks]
    opts = {"xatol": 1e-9 * c_max}

    def baseline_plain():
        return [minimize_scalar(objective, bounds=(0.0, c_max), args=p, method="bounded",
                                options=opts).x for p in pts]

    chain = tuple(st._chain(rig).values())

    def kernel_objective(cc, kk, vv, ww):
        return -float(gen.expected_power(kk, cc, m, cf, mi, vv, road.roughness, ww, *chain))

    pts_kernel = [(float(k[i]), float(V[i]), float(W[i])) for i in picks[:50]]

    def baseline_kernel():
        return [minimize_scalar(kernel_objective, bounds=(0.0, c_max), args=p,
                                method="bounded", options=opts).x for p in pts_kernel]
    slow_plain, xs = _best(baseline_plain, 2)
    slow_plain /= len(pts)
    slow_kernel, xk = _best(baseline_kernel, 2)
    slow_kernel /= len(pts_kernel)
    worst = max(abs(c_opt[i] / x - 1) for i, x in zip(picks, xs))
    worst = max(worst, max(abs(c_opt[i] / x - 1) for i, x in zip(picks[:50], xk)))
    return {
        "ratio": slow_kernel / (fast / N),
        "ratio_vs_plain_python_objective": slow_plain / (fast / N),
        "baseline": "per-point scipy.optimize.minimize_scalar (bounded on (0, c_max), xatol "
                    "1e-9·c_max) of the generated E_P kernel called with scalars, 50 random "
                    "points; second baseline: the same with the closed-form E_P as a plain "
                    "Python expression, 200 points",
        "ns_per_point": fast / N * 1e9,
        "baseline_ns_per_point": slow_kernel * 1e9,
        "plain_python_baseline_ns_per_point": slow_plain * 1e9,
        "points": N,
        "layout": "10⁶ random (k, V, W): k in [k_low, k_high], 10-150 km/h, W 0.05-0.5 m",
        "max_relative_deviation": float(worst),
        "timing": f"best of {REPEATS} passes (symsusp) and of 2 (baselines); 2 shared CPU "
                  "cores",
    }


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    return {"stochastic_closed_form_1e6": closed_form_entry(rig),
            "stochastic_c_opt_1e6": c_opt_entry(rig)}


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
