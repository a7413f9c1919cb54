"""Harmonic indices over a 200×200 (k, c) grid: exact closed forms vs per-point quadrature.

symsusp: one vectorised call of :func:`symsusp.harmonic.analysis.band_indices` (RMS_a, AVG_p,
RMS λ and max λ at every point). Baseline: for a subsample of grid points, a Python loop
of ``scipy.integrate.quad`` (epsrel 1e-8) for the band means of a², p, λ² and a bounded
scalar maximisation of λ, with the cheapest honest integrand: the transfer functions
evaluated in plain Python complex arithmetic (no array overhead). The deviation between
the two is checked against the state-space reference of :mod:`symsusp.reference.harmonic`
on the same subsample. The ratio is per point.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from symsusp.harmonic.analysis import band_indices
from symsusp.harmonic.optimize import harmonic_ranges
from symsusp.reference import harmonic as ref
from symsusp.core.rig import DEFAULT_RIG

N = 200
SUBSAMPLE = 50
REPEATS = 7


def _quad_point(m, inertance, k, c_eq, c_h, w_lo, w_hi):
    """Baseline indices at one point: quad (epsrel 1e-8) + bounded maximisation."""
    m_eq = m + inertance

    def a2(w):
        h = (k - inertance * w * w + 1j * c_eq * w) / (k - m_eq * w * w + 1j * c_eq * w)
        return abs(w * w * h)**2

    def lam2(w):
        return abs(m * w * w / (k - m_eq * w * w + 1j * c_eq * w))**2

    def p(w):
        return 0.5 * c_h * w * w * lam2(w)

    opts = {"epsabs": 0.0, "epsrel": 1e-8, "limit": 200}
    width = w_hi - w_lo
    res = minimize_scalar(lambda w: -lam2(w), bounds=(w_lo, w_hi), method="bounded",
                          options={"xatol": 1e-6})
    return {"mean_a2": quad(a2, w_lo, w_hi, **opts)[0] / width,
            "avg_p": quad(p, w_lo, w_hi, **opts)[0] / width,
            "mean_lambda2": quad(lam2, w_lo, w_hi, **opts)[0] / width,
            "max_lambda": max(-res.fun, lam2(w_lo), lam2(w_hi)) ** 0.5}


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    ranges = harmonic_ranges(rig)
    k = np.linspace(*ranges.k_range, N)
    c = np.linspace(*ranges.c_range, N)
    band_indices(rig, k[:5, None], c[None, :5])                  # warm-up
    # Best of several passes on both sides (the machine is shared; the minimum is the
    # least disturbed measurement).
    fast = np.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        ind = band_indices(rig, k[:, None], c[None, :])
        fast = min(fast, (time.perf_counter() - t0) / (N * N))

    rng = np.random.default_rng(0)
    picks = rng.choice(N * N, SUBSAMPLE, replace=False)
    w_lo, w_hi = 2 * np.pi * ranges.f_low, 2 * np.pi * ranges.f_high
    worst = 0.0
    points = []
    for p in picks:
        i, j = divmod(int(p), N)
        points.append((ref.plant(rig, k[i], c[j]), float(rig.harvesting_coefficient(c[j]))))
    slow = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        results = [_quad_point(*pl, c_h, w_lo, w_hi) for pl, c_h in points]
        slow = min(slow, (time.perf_counter() - t0) / SUBSAMPLE)
    worst_state_space = 0.0
    for (pl, c_h), q in zip(points[:10], results[:10]):
        r = ref.band_indices_quad(*pl, c_h, w_lo, w_hi, epsrel=1e-10)
        worst_state_space = max(worst_state_space,
                                *(abs(q[key] / getattr(r, key) - 1) for key in q))
    for p, q in zip(picks, results):
        i, j = divmod(int(p), N)
        for got, want in ((ind.rms_a[i, j]**2, q["mean_a2"]), (ind.avg_p[i, j], q["avg_p"]),
                          (ind.rms_lambda[i, j]**2, q["mean_lambda2"]),
                          (ind.max_lambda[i, j], q["max_lambda"])):
            worst = max(worst, abs(got / want - 1))
    return {"harmonic_grid_200x200": {
        "ratio": slow / fast,
        "baseline": f"per-point Python loop of scipy.integrate.quad (epsrel 1e-8) for the "
                    f"band means of a², p, λ² plus bounded scalar maximisation of λ with the "
                    f"transfer functions in plain Python complex arithmetic, {SUBSAMPLE} "
                    f"random points of the grid (scipy imported before timing)",
        "ns_per_point": fast * 1e9,
        "baseline_ns_per_point": slow * 1e9,
        "points": N * N,
        "max_relative_deviation": float(worst),
        "timing": f"best of {REPEATS} passes (symsusp) and of 3 passes (baseline)",
        "baseline_vs_state_space_reference": worst_state_space,
        "band_hz": [ranges.f_low, ranges.f_high],
    }}
