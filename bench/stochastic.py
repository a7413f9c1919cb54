"""Ch. 4 benchmarks: closed-form E_P and RMS_a, and the closed-form c_opt, over 10⁶ points.

Both baselines are run at equal accuracy, measured in the same run against a
high-precision reference (mpmath, 30-40 digits):

* ``stochastic_closed_form_1e6``: E_P and weighted RMS_a on a 1000 × 1000 design grid of
  (k, c) on the City road with :func:`symsusp.stochastic.analysis.grid_metrics` (the public call
  for a grid, Hurwitz check off as for any inner loop, results written into preallocated
  arrays with ``out=`` like the streaming pass; the allocating call is timed too)
  against a per-point Python loop of adaptive ``scipy.integrate.quad`` of the two
  spectral densities (plain Python complex arithmetic, split at the resonance). The
  reference is ``mpmath.quad`` of the same densities at 30 digits on random grid points.
  The closed form's worst relative error there is ε_cf; quad's ``epsrel`` is the loosest
  of a ladder (1e-4 … 1.2e-14, quad's floor) whose worst error on the same points is
  ≤ ε_cf, or the tightest if none reaches it. Also measured in the same run: the
  general kernels at 10⁶ scattered points (``scattered_ns_per_point``) and a plain
  streaming pass ``out[:] = k + c`` over 10⁶-point input and output arrays
  (memory-bound limit).
* ``stochastic_c_opt_1e6``: :func:`symsusp.stochastic.analysis.power_optimal_damping` at 10⁶
  random (k, V, W) points against a per-point ``scipy.optimize.minimize_scalar``
  (bounded on (0, c_max)) of E_P. The reference maximiser is ``mpmath.findroot`` of
  ∂E_P/∂c at 40 digits. ``xatol`` is the loosest of a ladder whose worst c error is
  within 1.5× of the best the ladder reaches (a bounded Brent search on a smooth
  maximum cannot resolve c better than ≈ √ε_machine; tighter ``xatol`` only adds
  iterations). Two baselines are timed: the generated E_P kernel called with scalars (what
  a symsusp user would otherwise do; the reported ``ratio``) and the closed-form E_P typed
  as a plain Python expression (the cheapest possible objective;
  ``ratio_vs_plain_python_objective``).
"""

from __future__ import annotations

import math
import time
import warnings

import mpmath
import numpy as np
from scipy.integrate import IntegrationWarning, quad
from scipy.optimize import minimize_scalar

from symsusp.stochastic import analysis as st
from symsusp.generated import stochastic as gen
from symsusp.core.rig import DEFAULT_RIG

N = 1_000_000
SUBSAMPLE = 20
REPEATS = 25
QUAD_LADDER = (1e-4, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1.2e-14)
XATOL_LADDER = (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-12)    # × c_max


def _closed(rig, road, k, c, c_h):
    resp = gen.stochastic_response(spring_constant=k, electrical_damping=c,
                                   sprung_mass=rig.sprung_mass,
                                   inherent_damping=rig.inherent_damping, inertance=rig.inertance,
                                   speed=road.speed, road_roughness=road.roughness,
                                   footprint=road.footprint)
    return np.sqrt(resp.E_a2), c_h * resp.E_zdot2


def _quad_point(m, mi, cf, k, c, c_h, speed, roughness, footprint, epsrel=1e-12):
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
    opts = {"epsabs": 0.0, "epsrel": epsrel, "limit": 400}
    e_a2 = quad(a2, 0, wn, **opts)[0] + quad(a2, wn, math.inf, **opts)[0]
    e_v2 = quad(v2, 0, wn, **opts)[0] + quad(v2, wn, math.inf, **opts)[0]
    return math.sqrt(e_a2), c_h * e_v2


def _reference_point(m, mi, cf, k, c, c_h, speed, roughness, footprint):
    """RMS_a and E_P by mpmath.quad of the spectral densities at 30 digits."""
    mp = mpmath.mp
    with mpmath.workdps(30):
        m, mi, cf, k, c, c_h, speed, roughness, footprint = map(
            mpmath.mpf, (m, mi, cf, k, c, c_h, speed, roughness, footprint))
        meq, ceq = m + mi, cf + c
        wc = mpmath.mpf(4) / 5 * mp.pi * speed / footprint
        s_v = 2 * mp.pi * roughness * speed / 100
        b0, b1 = mpmath.mpf("546.1"), mpmath.mpf("86.51")      # thesis eq. 49, exact
        a0, a1 = mpmath.mpf(1892), mpmath.mpf("82.17")

        def a2(w):
            s = mpmath.mpc(0, w)
            h = s * (mi * s * s + ceq * s + k) / (meq * s * s + ceq * s + k) * wc / (s + wc) \
                * (b1 * s + b0) / (s * s + a1 * s + a0)
            return abs(h) ** 2 * s_v

        def v2(w):
            s = mpmath.mpc(0, w)
            return abs(-m * s * s / (meq * s * s + ceq * s + k) * wc / (s + wc)) ** 2 * s_v

        wn = mpmath.sqrt(k / meq)
        pts = sorted([mpmath.mpf(0), wn / 2, wn, 2 * wn, mpmath.sqrt(a0), wc]) + [mp.inf]
        return float(mpmath.sqrt(mpmath.quad(a2, pts))), float(c_h * mpmath.quad(v2, pts))


def _relative_error(values, reference):
    return max(abs(v / r - 1) for pair_v, pair_r in zip(values, reference)
               for v, r in zip(pair_v, pair_r))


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
    results = (np.empty((n_side, n_side)), np.empty((n_side, n_side)))
    fast, (rms_a, e_p) = _best(lambda: st.grid_metrics(rig, road, ks, cs, check=False,
                                                       out=results), REPEATS)
    allocating, _ = _best(lambda: st.grid_metrics(rig, road, ks, cs, check=False), REPEATS)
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
    reference = [_reference_point(*a) for a in args]
    closed_error = _relative_error([(rms_a[i, j], e_p[i, j]) for i, j in idx], reference)
    with warnings.catch_warnings():       # the loosest rungs may warn; their error is measured
        warnings.simplefilter("ignore", IntegrationWarning)
        ladder = {eps: _relative_error([_quad_point(*a, epsrel=eps) for a in args], reference)
                  for eps in QUAD_LADDER}
    matching = [eps for eps in QUAD_LADDER if ladder[eps] <= closed_error]
    epsrel = matching[0] if matching else QUAD_LADDER[-1]
    slow, results = _best(lambda: [_quad_point(*a, epsrel=epsrel) for a in args], 3)
    slow /= SUBSAMPLE
    choice = "the loosest" if matching else "none reaches the closed form; the tightest"
    worst = max(max(abs(rms_a[i, j] / q[0] - 1), abs(e_p[i, j] / q[1] - 1))
                for (i, j), q in zip(idx, results))
    return {
        "ratio": slow / (fast / N),
        "baseline": f"per-point Python loop of scipy.integrate.quad (epsrel {epsrel:g}, "
                    f"{choice} of {list(QUAD_LADDER)} at the closed form's accuracy) of the "
                    f"weighted-acceleration and relative-velocity spectral densities (plain "
                    f"Python complex arithmetic), {SUBSAMPLE} random grid points",
        "ns_per_point": fast / N * 1e9,
        "symsusp": "grid_metrics(rig, road, ks, cs, check=False, out=(rms_a, E_P)) into "
                   "preallocated result arrays (as the streaming pass)",
        "allocating_ns_per_point": allocating / N * 1e9,
        "ratio_allocating": slow / (allocating / N),
        "allocating": "the same call returning fresh result arrays (16 MB per call, page "
                      "zeroing by the OS included when the allocator returns new pages)",
        "baseline_ns_per_point": slow * 1e9,
        "streaming_ns_per_point": stream / N * 1e9,
        "streaming": "out[:] = k + c over 10⁶-point float64 input/output arrays",
        "scattered_ns_per_point": scattered / N * 1e9,
        "scattered": "general kernels (stochastic_response + c_h) at 10⁶ scattered (k, c)",
        "points": N,
        "layout": "1000 × 1000 grid of (k, c), City road, thesis weighting",
        "accuracy": f"worst relative error vs mpmath.quad (30 digits) on {SUBSAMPLE} grid "
                    "points: closed form / quad at each epsrel",
        "closed_form_relative_error": float(closed_error),
        "baseline_relative_error": float(ladder[epsrel]),
        "quad_relative_error_by_epsrel": {f"{eps:g}": float(v) for eps, v in ladder.items()},
        "baseline_epsrel": epsrel,
        "max_relative_deviation": float(worst),
        "timing": f"best of {REPEATS} passes (symsusp, streaming), of 3 (baseline) and of 2 "
                  "(scattered); time.perf_counter; 2 shared CPU cores",
    }


def _reference_c_opt(objective, c0, *args):
    """Maximiser of E_P (``objective`` is -E_P up to a positive factor) at 40 digits."""
    with mpmath.workdps(40):
        args = [mpmath.mpf(a) for a in args]
        return float(mpmath.findroot(
            lambda cc: mpmath.diff(lambda x: objective(x, *args), cc), mpmath.mpf(c0)))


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
    checked = picks[:50]
    reference = [_reference_c_opt(objective, c_opt[i], *p) for i, p in zip(checked, pts)]
    kernel_error = max(abs(c_opt[i] / r - 1) for i, r in zip(checked, reference))

    def minimise(fn, points, xatol):
        return [minimize_scalar(fn, bounds=(0.0, c_max), args=p, method="bounded",
                                options={"xatol": xatol * c_max}).x for p in points]

    ladder = {x: max(abs(c / r - 1) for c, r in zip(minimise(objective, pts[:50], x),
                                                    reference))
              for x in XATOL_LADDER}
    floor = min(ladder.values())
    xatol = next(x for x in XATOL_LADDER if ladder[x] <= 1.5 * floor)

    fixed = dict(sprung_mass=m, inherent_damping=cf, inertance=mi, road_roughness=road.roughness,
                 **st._chain(rig))

    def kernel_objective(cc, kk, vv, ww):
        return -float(gen.expected_power(spring_constant=kk, electrical_damping=cc, speed=vv,
                                         footprint=ww, **fixed))

    pts_kernel = [(float(k[i]), float(V[i]), float(W[i])) for i in picks[:50]]
    slow_plain, xs = _best(lambda: minimise(objective, pts, xatol), 2)
    slow_plain /= len(pts)
    slow_kernel, xk = _best(lambda: minimise(kernel_objective, pts_kernel, xatol), 2)
    slow_kernel /= len(pts_kernel)
    worst = max(abs(c_opt[i] / x - 1) for i, x in zip(picks, xs))
    worst = max(worst, max(abs(c_opt[i] / x - 1) for i, x in zip(picks[:50], xk)))
    return {
        "ratio": slow_kernel / (fast / N),
        "ratio_vs_plain_python_objective": slow_plain / (fast / N),
        "baseline": f"per-point scipy.optimize.minimize_scalar (bounded on (0, c_max), xatol "
                    f"{xatol:g}·c_max: the loosest of {list(XATOL_LADDER)} within 1.5× of the "
                    "best c accuracy the ladder reaches) of the generated E_P kernel called "
                    "with scalars, 50 random points; second baseline: the same with the "
                    "closed-form E_P as a plain Python expression, 200 points",
        "ns_per_point": fast / N * 1e9,
        "baseline_ns_per_point": slow_kernel * 1e9,
        "plain_python_baseline_ns_per_point": slow_plain * 1e9,
        "points": N,
        "layout": "10⁶ random (k, V, W): k in [k_low, k_high], 10-150 km/h, W 0.05-0.5 m",
        "accuracy": "worst relative c error vs mpmath.findroot of ∂E_P/∂c (40 digits) on 50 "
                    "random points: kernel / minimize_scalar at each xatol",
        "kernel_relative_error": float(kernel_error),
        "baseline_relative_error": float(ladder[xatol]),
        "minimize_scalar_relative_error_by_xatol": {f"{x:g}": float(v)
                                                    for x, v in ladder.items()},
        "baseline_xatol_over_c_max": xatol,
        "max_relative_deviation": float(worst),
        "timing": f"best of {REPEATS} passes (symsusp) and of 2 (baselines); "
                  "time.perf_counter; 2 shared CPU cores",
    }


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    return {"stochastic_closed_form_1e6": closed_form_entry(rig),
            "stochastic_c_opt_1e6": c_opt_entry(rig)}


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
