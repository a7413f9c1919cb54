"""Harmonic indices over a 200×200 (k, c) grid: exact closed forms vs per-point quadrature.

symsusp: one vectorised call of :func:`symsusp.harmonic.analysis.band_indices` (RMS_a, AVG_p,
RMS λ and max λ at every point). Baseline: for a subsample of grid points, a Python loop
of ``scipy.integrate.quad`` (epsrel 1e-8) for the band means of a², p, λ² and a bounded
scalar maximisation of λ, with the cheapest honest integrand: the transfer functions
evaluated in plain Python complex arithmetic (no array overhead). The deviation between
the two is checked against the state-space reference of :mod:`symsusp.reference.harmonic`
on the same subsample. The ratio is per point.

``harmonic_scattered_1e6``: the rig's band indices at 10⁶ scattered (k, c) against a
streaming pass and a hand-written NumPy closed form. ``quarter_car_band_indices_scattered_1e6``:
the quarter car's (:func:`symsusp.harmonic.model.band_indices`, six indices) at 10⁶
scattered (k, c) against a streaming pass, per-point scipy quad + dense grid/Brent on a
subsample (also the accuracy reference) and a hand-written NumPy version (batched companion
eigenvalues) on 10⁴ of the points; with the ns/point of each stage of one block.
"""

from __future__ import annotations

import time
from collections import Counter

import numpy as np
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from bench._timing import alternating, relative_deviation, versus_streaming
from symsusp.generated import harmonic as _h
from symsusp.harmonic import model as HM
from symsusp.harmonic.analysis import BLOCK_SIZE, band_indices, band_indices_general, band_rad
from symsusp.harmonic.optimize import harmonic_ranges
from symsusp.reference import harmonic as ref
from symsusp.core.rig import DEFAULT_RIG
from symsusp.models import MODELS
from symsusp.stochastic.quarter_car import example_car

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
    fields = ("rms_a", "avg_p", "rms_lambda", "max_lambda")
    general = band_indices_general(rig, k, c)
    deviation = {f: relative_deviation(getattr(result, f), getattr(general, f)) for f in fields}
    hand = _hand_written(rig, k, c, w_lo, w_hi)
    hand_deviation = max(relative_deviation(hand[f], getattr(result, f)) for f in fields)
    ns = lambda t: 1e9 * t / SCATTERED                        # noqa: E731
    return {
        "what": "band_indices(rig, k, c, out=result): RMS_a, AVG_p, RMS λ and max λ over "
                "2-9 Hz at 10⁶ random (k, c), thesis rig (39% of the points over-damped), "
                "checks on (block extremes of k and c)",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        **versus_streaming(t_sym, t_stream, k, c, stream_out, SCATTERED, 30.0),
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
    }, "harmonic_scattered_1e6": scattered_entry(rig),
        "quarter_car_band_indices_scattered_1e6": quarter_car_scattered_entry()}


# -- the quarter car at scattered points ---------------------------------------------------

QC_SUBSAMPLE = 20
QC_HAND_POINTS = 10_000
QC_REPEATS = 5
QC_FIELDS = ("rms_a", "avg_p", "rms_lambda", "max_lambda", "rms_tyre_deflection",
             "max_tyre_deflection")
QC_GRID = 4001


def _qc_quad_point(model, car, k, c, w_lo, w_hi):
    """Baseline at one point: scipy quad (epsrel 1e-10, the in-band resonances as break
    points) of |H|² for the four band means, and for the two band maxima a dense grid of
    QC_GRID frequencies refined by bounded Brent; the transfer functions in plain Python
    complex arithmetic (Horner on the point's coefficients)."""
    p = {name: float(np.asarray(v)) for name, v in
         HM.design_parameters(model, car, k, c).items()}
    den = [float(x) for x in model.denominator(**p)]
    nums = {name: [float(x) for x in model.transfer(name, **p)[0]]
            for name in ("body_acceleration", model.stroke, HM.TYRE_RESPONSE)}

    def horner(coeffs, s):
        out = 0j
        for a in reversed(coeffs):
            out = out * s + a
        return out

    def h2(name, w):
        s = 1j * w
        return abs(horner(nums[name], s) / horner(den, s)) ** 2

    peaks = [w for w in np.abs(np.roots(den[::-1])) if w_lo < w < w_hi] or None
    opts = {"epsabs": 0.0, "epsrel": 1e-10, "limit": 400, "points": peaks}
    width = w_hi - w_lo

    def mean(f):
        return quad(f, w_lo, w_hi, **opts)[0] / width

    def maximum(name):
        grid = np.linspace(w_lo, w_hi, QC_GRID)
        values = [h2(name, w) for w in grid]
        i = int(np.argmax(values))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
        res = minimize_scalar(lambda w: -h2(name, w), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10 * hi})
        return max(values[i], -res.fun) ** 0.5

    c_h = float(car.harvesting_coefficient(c))
    return {"rms_a": mean(lambda w: h2("body_acceleration", w)) ** 0.5,
            "avg_p": 0.5 * c_h * mean(lambda w: w * w * h2(model.stroke, w)),
            "rms_lambda": mean(lambda w: h2(model.stroke, w)) ** 0.5,
            "max_lambda": maximum(model.stroke),
            "rms_tyre_deflection": mean(lambda w: h2(HM.TYRE_RESPONSE, w)) ** 0.5,
            "max_tyre_deflection": maximum(HM.TYRE_RESPONSE)}


def _squared_in_sigma(c):
    """|C(iω)|² as a polynomial in σ = ω² (ascending, batched rows (N, m + 1))."""
    signs = np.array([(-1.0) ** (j // 2) for j in range(c.shape[1])])
    even, odd = (c * signs)[:, 0::2], (c * signs)[:, 1::2]
    out = np.zeros((c.shape[0], c.shape[1]))
    for i in range(even.shape[1]):
        for j in range(even.shape[1]):
            out[:, i + j] += even[:, i] * even[:, j]
    for i in range(odd.shape[1]):
        for j in range(odd.shape[1]):
            out[:, i + j + 1] += odd[:, i] * odd[:, j]
    return out


def _companion_eigvals(c):
    n = c.shape[1] - 1
    m = np.zeros((c.shape[0], n, n))
    m[:, 1:, :-1] = np.eye(n - 1)
    m[:, :, -1] = -c[:, :-1] / c[:, -1:]
    return np.linalg.eigvals(m)


def _qc_hand_written(model, params, w_lo, w_hi, c_h):
    """What a user writes in NumPy: batched companion eigenvalues (np.linalg.eigvals) for
    the poles, residues R(σ_j)/Q′(σ_j) by np.polyval, np.arctan of complex arguments; for
    the maxima the eigenvalues of the companion of R′Q − RQ′ in t = σ/ω_high², real roots in
    the band, |H| there and at the edges."""
    den = model.denominator(**params)
    Q = _squared_in_sigma(den)
    poles = _companion_eigvals(den)
    sig = -poles**2
    dQ = Q[:, 1:] * np.arange(1, Q.shape[1])
    r = -poles
    F = np.arctan((w_hi - w_lo) * r / (r**2 + w_lo * w_hi)) / r
    nums = {name: model.transfer(name, **params)[0]
            for name in ("body_acceleration", model.stroke, HM.TYRE_RESPONSE)}

    def mean(num, velocity=False):
        if velocity:
            num = np.concatenate([np.zeros((num.shape[0], 1)), num], axis=1)
        P = _squared_in_sigma(num)
        n = Q.shape[1] - 1
        total = np.zeros(num.shape[0])
        for k in range(P.shape[1] - 1, n - 1, -1):
            q = P[:, k] / Q[:, n]
            P[:, k - n:k + 1] -= q[:, None] * Q
            power = 2 * (k - n) + 1
            total += q * (w_hi**power - w_lo**power) / power
        R = P[:, :n]
        resid = (np.polynomial.polynomial.polyval(sig.T, R.T, tensor=False).T
                 / np.polynomial.polynomial.polyval(sig.T, dQ.T, tensor=False).T)
        return (total + np.real(np.sum(resid * F, axis=1))) / (w_hi - w_lo)

    def maximum(num):
        scale = w_hi**2
        R = _squared_in_sigma(num) * scale ** np.arange(num.shape[1])
        Qs = Q * scale ** np.arange(Q.shape[1])
        R /= np.max(np.abs(R), axis=1, keepdims=True)
        Qs /= np.max(np.abs(Qs), axis=1, keepdims=True)
        S = np.zeros((num.shape[0], R.shape[1] + Qs.shape[1] - 2))
        for i in range(R.shape[1]):
            for j in range(Qs.shape[1]):
                if i != j and i + j >= 1:
                    S[:, i + j - 1] += (i - j) * R[:, i] * Qs[:, j]
        keep = np.any(S != 0, axis=0)
        S = S[:, np.argmax(keep):len(keep) - np.argmax(keep[::-1])]
        t = _companion_eigvals(S)
        t_low = (w_lo / w_hi) ** 2
        real = (np.abs(t.imag) < 1e-9) & (t.real >= t_low) & (t.real <= 1.0)
        t = np.concatenate([np.tile([t_low, 1.0], (num.shape[0], 1)),
                            np.where(real, t.real, 1.0)], axis=1)
        s = 1j * w_hi * np.sqrt(t)
        h = np.abs(np.polynomial.polynomial.polyval(s.T, num.T, tensor=False).T
                   / np.polynomial.polynomial.polyval(s.T, den.T, tensor=False).T)
        return np.max(h, axis=1)

    travel, tyre = nums[model.stroke], nums[HM.TYRE_RESPONSE]
    return {"rms_a": np.sqrt(mean(nums["body_acceleration"])),
            "avg_p": 0.5 * c_h * mean(travel, velocity=True),
            "rms_lambda": np.sqrt(mean(travel)), "max_lambda": maximum(travel),
            "rms_tyre_deflection": np.sqrt(mean(tyre)), "max_tyre_deflection": maximum(tyre)}


def _qc_stages(model, car, k, c, w_lo, w_hi):
    """ns/point of the stages of one block of band_indices (best of 5)."""
    from symsusp.models import polynomials as P
    n = HM.BLOCK_POINTS
    params = {name: np.ascontiguousarray(np.broadcast_to(v, (n,)), dtype=float)
              for name, v in HM.design_parameters(model, car, k[:n], c[:n]).items()}
    den = HM._rows(model._call("denominator", params), n)
    num = {name: HM._rows(model._call(f"{name}_numerator", params), n)
           for name in ("body_acceleration", model.stroke_velocity, model.stroke,
                        HM.TYRE_RESPONSE)}
    a, b = np.full(n, w_lo), np.full(n, w_hi)
    poles = P.poles_rows(den)
    stages = {
        "coefficients (generated kernels)": lambda: [HM._rows(model._call(
            f"{name}_numerator", params), n) for name in num] + [HM._rows(
                model._call("denominator", params), n)],
        "poles (Ferrari + Newton)": lambda: P.poles_rows(den),
        "four band means from shared moments": lambda: P.band_mean_squares_rows(
            list(num.values()), den, a, b, poles),
        "bounce maximum (quartic R'Q - RQ')": lambda: HM._candidates(
            num[model.stroke], den, w_lo, w_hi, True),
        "tyre-deflection maximum (quintic R'Q - RQ')": lambda: HM._candidates(
            num[HM.TYRE_RESPONSE], den, w_lo, w_hi, True),
        "whole block": lambda: HM._block_indices(model, params, w_lo, w_hi, True, n),
    }
    return {name: 1e9 * min(alternating([fn], 5)) / n for name, fn in stages.items()}


def quarter_car_scattered_entry():
    """``quarter_car_band_indices_scattered_1e6``: symsusp.harmonic.model.band_indices of
    the quarter car (example car) at 10⁶ random (k, c), 2-9 Hz."""
    model, car = MODELS["quarter-car"], example_car()
    rng = np.random.default_rng(18)
    k = rng.uniform(car.spring_constant_low, car.spring_constant_high, SCATTERED)
    c = rng.uniform(0.02, 0.99, SCATTERED) * car.maximum_damping
    w_lo, w_hi = band_rad(2.0, 9.0)
    result = HM.band_indices(model, car, k, c)                  # warm-up
    stream_out = np.empty(SCATTERED)
    hand = slice(0, QC_HAND_POINTS)
    hand_params = HM.design_parameters(model, car, k[hand], c[hand])
    c_h = car.harvesting_coefficient(c[hand])
    t_sym, t_stream, t_hand = alternating([
        lambda: HM.band_indices(model, car, k, c),
        lambda: np.add(k, c, out=stream_out),
        lambda: _qc_hand_written(model, hand_params, w_lo, w_hi, c_h),
    ], QC_REPEATS)
    t_hand *= SCATTERED / QC_HAND_POINTS
    hand_values = _qc_hand_written(model, hand_params, w_lo, w_hi, c_h)
    hand_deviation = {f: relative_deviation(hand_values[f], getattr(result, f)[hand])
                      for f in QC_FIELDS}
    picks = rng.choice(SCATTERED, QC_SUBSAMPLE, replace=False)
    t0 = time.perf_counter()
    quads = [_qc_quad_point(model, car, k[i], c[i], w_lo, w_hi) for i in picks]
    t_quad = (time.perf_counter() - t0) / QC_SUBSAMPLE
    quad_deviation = {f: max(abs(float(getattr(result, f)[i]) / q[f] - 1)
                             for i, q in zip(picks, quads)) for f in QC_FIELDS}
    ns = lambda t: 1e9 * t / SCATTERED                        # noqa: E731
    return {
        "what": "symsusp.harmonic.model.band_indices(quarter car, example_car(), k, c): "
                "RMS_a, AVG_p, RMS λ, max λ (bounce), RMS and max tyre deflection over 2-9 "
                "Hz at 10⁶ random (k, c), c in (0.02, 0.99) c_max, input checks on",
        "ns_per_point": ns(t_sym),
        **versus_streaming(t_sym, t_stream, k, c, stream_out, SCATTERED, 30.0),
        "baseline": f"per-point scipy quad (epsrel 1e-10) of the four band integrals and a "
                    f"{QC_GRID}-point grid + bounded Brent for the two band maxima, transfer "
                    f"functions in plain Python complex arithmetic, {QC_SUBSAMPLE} random "
                    f"points of the 10⁶",
        "baseline_ns_per_point": 1e9 * t_quad,
        "ratio": 1e9 * t_quad / ns(t_sym),
        "max_relative_deviation_from_quad": quad_deviation,
        "hand_written": "hand-written NumPy: batched companion eigenvalues (np.linalg.eigvals) "
                        "of A(s) and of R'Q - RQ', residues by polyval, np.arctan of complex "
                        f"arguments; timed on {QC_HAND_POINTS} of the points and scaled",
        "hand_written_ns_per_point": ns(t_hand),
        "ratio_hand_written": t_hand / t_sym,
        "max_relative_deviation_hand_written": hand_deviation,
        "stage_ns_per_point": _qc_stages(model, car, k, c, w_lo, w_hi),
        "per_point_work": "poles: Ferrari in real arithmetic (resolvent cubic: 1 cbrt + 1 "
                          "sqrt, or arccos + 3 cos where it has three real roots; 2 sqrt "
                          "for the scale, 3 for the factors) and one complex Newton step per "
                          "conjugate pair (2 complex divisions); band means: per conjugate "
                          "pair 2 complex divisions and atan2 + log1p (the complex "
                          "arctangent), shared by the 4 responses (each then a 4-term dot "
                          "product with the moments; one long-division step for the body "
                          "acceleration); bounce maximum: R'Q - RQ' (a quartic in t = "
                          "ω²/ω_high², ~25 products) and its real roots on the band by "
                          "Ferrari (1 cbrt, 3 sqrt) + one Newton step (4 divisions); "
                          "tyre-deflection maximum: a quintic, Budan-Fourier sign counts at "
                          "both band edges settle ~3/4 of the points (no root, or one root "
                          "bracketed by the band: safeguarded Newton), the rest split at "
                          "the Ferrari roots of its derivative; |H| at the edges and at the "
                          "maxima (1 sqrt, 1 division each); 4 sqrt. All as NumPy passes "
                          f"over blocks of {HM.BLOCK_POINTS} points (cache-resident): the "
                          "time is the number of elementwise passes, ~1 ns per element "
                          "each, against 1 pass for the streaming add",
        "points": SCATTERED,
        "timing": f"best of {QC_REPEATS}, timed in alternation; time.perf_counter; the "
                  "baseline once over its subsample",
    }
