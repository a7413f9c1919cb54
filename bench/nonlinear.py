"""Benchmark: a 200-frequency up-and-down sweep of the piecewise-spring rig (Ch. 5.4).

symsusp (best of three runs): harmonic-balance continuation (15 odd harmonics, AFT with
512 samples, Floquet stability on every branch point) once over 2-10 Hz, then one Newton
solve per sweep frequency on the stable run the sweep is on.
Baseline: what a user would write — a per-frequency ``scipy.integrate.solve_ivp`` loop
(RK45, rtol 1e-5, the loosest that meets 1e-3) continuing from the previous end state and
integrating blocks of 10 forcing periods until the amplitude changes by < 1e-4 between
blocks (steady state).
The baseline is timed on a subsample (three contiguous blocks of frequencies, each
started from the steady state of the frequency before it, which is not timed) and scaled
per frequency to the 400 solves of the full sweep. Both are checked against a
tight-tolerance integration (odeint, rtol 1e-11) at the same subsample: first-harmonic
amplitude of z within 1e-3 relative.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from symsusp.nonlinear import piecewise as P
from symsusp.core.rig import Rig


def _baseline_block(pr, freqs, y0, rtol=1e-5, atol=1e-8):
    """Per-frequency solve_ivp to steady state; returns (first-harmonic amplitudes, end state)."""
    nd = pr.nondimensional()
    c = 2 * float(nd.damping_ratio)
    rho = float(nd.mass_ratio)
    k2 = float(nd.stiffness_frequency_ratio) ** 2
    dl = float(nd.clearance_ratio)
    y = np.array(y0, dtype=float)
    peaks = []
    for w in pr.frequency_ratio(freqs):
        def rhs(t, s, w=w):
            u, v = s
            extra = k2 * (u - dl) if u > dl else (k2 * (u + dl) if u < -dl else 0.0)
            return [v, rho * w * w * np.sin(w * t) - c * v - u - extra]
        T = 2 * np.pi / w
        t0 = 0.0
        prev = None
        for _ in range(200):
            sol = solve_ivp(rhs, (t0, t0 + 10 * T), y, rtol=rtol, atol=atol,
                            dense_output=True)
            y = sol.y[:, -1]
            tt = np.linspace(t0 + 9 * T, t0 + 10 * T, 256, endpoint=False)
            u = sol.sol(tt)[0]
            pk = 2 / 256 * np.hypot(np.sum(u * np.cos(w * tt)), np.sum(u * np.sin(w * tt)))
            t0 += 10 * T
            if prev is not None and abs(pk - prev) < 1e-4 * pk:
                break
            prev = pk
        peaks.append(pk)
    return np.array(peaks), y


def run(quiet: bool = False) -> dict:
    """Time both sweeps (s) and check their amplitude error; the entry for bench/results.json."""
    pr = P.PiecewiseRig(Rig())
    f = np.linspace(2.0, 10.0, 200)
    t_hb = np.inf
    for _ in range(3):                       # best of three (shared machine)
        t0 = time.perf_counter()
        res = P.hb_sweeps(pr, f)
        t_hb = min(t_hb, time.perf_counter() - t0)

    # subsample: three contiguous blocks of the sweep-up order
    blocks = [np.arange(40, 44), np.arange(110, 114), np.arange(160, 164)]
    t_base = 0.0
    n_base = 0
    base_peaks, ref_peaks, hb_peaks = [], [], []
    for idx in blocks:
        _, y = _baseline_block(pr, f[idx[0] - 3:idx[0]], [0.0, 0.0])   # untimed lead-in
        t1 = time.perf_counter()
        pk, _ = _baseline_block(pr, f[idx], y)
        t_base += time.perf_counter() - t1
        n_base += len(idx)
        ref, _ = P.time_sweep(pr, f[idx[0] - 3:idx[-1] + 1], rtol=1e-11, tol=1e-9)
        base_peaks.append(pk)
        ref_peaks.append(ref[3:])
        hb_peaks.append(res.up[idx])
    base_peaks, ref_peaks, hb_peaks = map(np.concatenate, (base_peaks, ref_peaks, hb_peaks))
    err_hb = float(np.max(np.abs(hb_peaks - ref_peaks) / ref_peaks))
    err_base = float(np.max(np.abs(base_peaks - ref_peaks) / ref_peaks))
    baseline_full = t_base / n_base * 2 * len(f)
    entry = {
        "ratio": baseline_full / t_hb,
        "baseline": "per-frequency solve_ivp (RK45, rtol 1e-5) to steady state, timed on "
                    f"{n_base} of the 400 sweep frequencies and scaled per frequency",
        "symsusp_s": t_hb,
        "baseline_s_scaled": baseline_full,
        "baseline_s_per_frequency": t_base / n_base,
        "ns_per_point": t_hb / (2 * len(f)) * 1e9,
        "max_rel_error_symsusp": err_hb,
        "max_rel_error_baseline": err_base,
        "accuracy_target": 1e-3,
        "method": "harmonic balance, 15 odd harmonics, AFT 512 samples, pseudo-arclength "
                  "continuation + Floquet, Newton per frequency",
    }
    if not quiet:
        print(f"piecewise_sweep_200: HB {t_hb:.3f} s, baseline {baseline_full:.1f} s "
              f"(scaled), ratio {entry['ratio']:.1f}, errors {err_hb:.1e} / {err_base:.1e}")
    return {"piecewise_sweep_200": entry}


if __name__ == "__main__":
    run()
