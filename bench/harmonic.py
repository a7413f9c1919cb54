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
from collections import Counter

import numpy as np
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from bench._timing import alternating, stream_alone
from symsusp.generated import harmonic as _h
from symsusp.harmonic.analysis import BLOCK_SIZE, band_indices, band_indices_general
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


SCATTERED = 1_000_000
SCATTERED_REPEATS = 15


def _hand_written(rig, k, c, w_lo, w_hi):
    """The same closed forms as whole-array NumPy expressions (what a user writes): the
    phase difference T by arctan2, G = atanh(√y)/√y or atan(√−y)/√−y by np.where, the
    moments i₂, i₃, i₄ and the clipped bounce stationary point."""
    m, mi = rig.sprung_mass, rig.inertance
    M = m + mi
    a, b = w_lo, w_hi
    w = b - a
    n = k / M
    q = ((c + rig.inherent_damping) / M)**2
    alpha = np.sqrt(q) / 2
    X = (n - a**2) * (n - b**2) + 4 * alpha**2 * a * b
    Y = 2 * alpha * w * (n + a * b)
    T = np.arctan2(Y, X)
    P = (n + a**2) * (n + b**2) - 4 * a * b * (n - q / 4)
    Q = 2 * w * (n - a * b) / P
    y = (n - q / 4) * Q**2
    r = np.sqrt(np.abs(y))
    with np.errstate(all="ignore"):
        G = np.where(y > 0, np.arctanh(r), np.arctan(r)) / r
    G = np.where(r == 0, 1.0, G)
    U = T / alpha / (4 * w)
    V = Q * G / (4 * w)
    i2 = 1 - (q - n) * U - (3 * n - q) * V
    i3 = (b**3 - a**3) / (3 * w) - (q - 2 * n) * i2 - n**2 * (U - V)
    i4 = (b**5 - a**5) / (5 * w) - (q - 2 * n) * i3 - n**2 * i2
    c_h = rig.harvesting_coefficient(c)
    rms_a = np.sqrt((mi / M)**2 * i4 + (q - 2 * (mi / M) * n) * i3 + n**2 * i2)
    avg_p = 0.5 * c_h * (m / M)**2 * i3
    rms_lambda = np.sqrt((m / M)**2 * i2)
    x = np.clip((n - q / 2) / n**2, 1 / b**2, 1 / a**2)
    max_lambda = (m / M) / np.sqrt((1 - n * x)**2 + q * x)
    return {"rms_a": rms_a, "avg_p": avg_p, "rms_lambda": rms_lambda, "max_lambda": max_lambda}


def _program_work():
    """What bounds the per-point cost: the ufunc passes of BAND_INDEX_PROGRAM per block."""
    counts = Counter(step[0] for step in _h.BAND_INDEX_PROGRAM)
    cheap = sum(v for f, v in counts.items()
                if f not in ("arctan2", "arctan", "arctanh", "sqrt", "divide"))
    return (f"{len(_h.BAND_INDEX_PROGRAM)} ufunc passes over blocks of {BLOCK_SIZE} points "
            f"(L2-resident, {_h.BAND_INDEX_REGISTERS} work registers): "
            f"{counts['arctan2']} arctan2, {counts['arctan']} arctan, {counts['arctanh']} "
            f"arctanh, {counts['sqrt']} square roots, {counts['divide']} divisions, {cheap} "
            f"additions, multiplications and selections; plus 4 reductions (the checks)")


def scattered_entry(rig):
    """``harmonic_scattered_1e6``: band_indices at 10⁶ random (k, c) of the thesis rig,
    2-9 Hz, checks on, vs a streaming pass and the hand-written NumPy closed form."""
    rng = np.random.default_rng(1)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, SCATTERED)
    c = rng.uniform(0.05, 1.0, SCATTERED) * rig.maximum_damping
    w_lo, w_hi = 4 * np.pi, 18 * np.pi
    result = band_indices(rig, k, c)                           # warm-up, and the out= target
    stream_out = np.empty(SCATTERED)
    t_sym, t_alloc, t_stream, t_hand = alternating([
        lambda: band_indices(rig, k, c, out=result),
        lambda: band_indices(rig, k, c),
        lambda: np.add(k, c, out=stream_out),
        lambda: _hand_written(rig, k, c, w_lo, w_hi),
    ], SCATTERED_REPEATS)
    t_stream_alternating = t_stream
    t_stream = min(t_stream, stream_alone(k, c, stream_out))
    fields = ("rms_a", "avg_p", "rms_lambda", "max_lambda")
    general = band_indices_general(rig, k, c)
    deviation = {f: float(np.max(np.abs(getattr(result, f) / getattr(general, f) - 1)))
                 for f in fields}
    hand = _hand_written(rig, k, c, w_lo, w_hi)
    hand_deviation = max(float(np.max(np.abs(hand[f] / getattr(result, f) - 1)))
                         for f in fields)
    ns = lambda t: 1e9 * t / SCATTERED                        # noqa: E731
    return {
        "what": "band_indices(rig, k, c, out=result): RMS_a, AVG_p, RMS λ and max λ over "
                "2-9 Hz at 10⁶ random (k, c), thesis rig (39% of the points over-damped), "
                "checks on (block extremes of k and c)",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        "streaming_ns_per_point": ns(t_stream),
        "streaming_alternating_ns_per_point": ns(t_stream_alternating),
        "ratio_to_streaming_pass": t_sym / t_stream,
        "target_ratio_to_streaming_pass": 30.0,
        "baseline": "hand-written NumPy: the same closed forms (arctan2 phase difference, "
                    "np.where of arctanh/arctan, moment recursion, clipped bounce point) as "
                    "whole-array expressions, no checks",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_from_general_path": deviation,
        "max_relative_deviation_hand_written": hand_deviation,
        "per_point_work": _program_work(),
        "points": SCATTERED,
        "timing": f"best of {SCATTERED_REPEATS}, all four timed in alternation; "
                  "time.perf_counter",
    }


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
    }, "harmonic_scattered_1e6": scattered_entry(rig)}
