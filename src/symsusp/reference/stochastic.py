"""Independent numerics for the ISO 8608 random-road closed forms (Ch. 4).

Lyapunov solves and adaptive quadrature of a separately built state-space model,
Åström's recursion for the spectral integrals, grid + golden-section maximisation for
c_opt, time-domain simulation and Welch PSDs of generated roads. Each function returns
the worst relative error seen, so the tests and the report's validation table call the
same code.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

from symsusp.roads import iso8608 as road_mod
from symsusp.stochastic import analysis as st
from symsusp.stochastic import spectral
from symsusp.stochastic.simulate import monte_carlo, state_space


def variance_errors(rig, rng, n_points=12):
    """Worst relative error of E[a²], E[ż²], E[z²] against a Lyapunov solve, and of E[ż²]
    against quadrature of the state-space frequency response (epsrel 1e-12), at
    ``n_points`` random roads (all classes, 10-150 km/h, W 0.05-0.5 m) and (k, c).

    Returns
    -------
    worst_lyapunov, worst_quadrature : float
    """
    classes = "ABCDEFGH"
    worst_q = worst_l = 0.0
    for i in range(n_points):
        road = st.Road.from_class(classes[i % 8], rng.uniform(10, 150) / 3.6,
                                  rng.uniform(0.05, 0.5))
        k = float(np.exp(rng.uniform(np.log(5e3), np.log(1e5))))
        c = float(np.exp(rng.uniform(np.log(10), np.log(3000))))
        m = st.metrics(rig, road, k, c)
        A, B, C, _ = state_space(rig, k, c, road.speed, road.footprint)
        g0 = road.roughness * 0.01
        P = solve_continuous_lyapunov(A, -2 * math.pi**2 * g0 * road.speed * B @ B.T)
        var = np.diag(C @ P @ C.T)
        worst_l = max(worst_l, abs(m.E_a2 / var[0] - 1), abs(m.E_zdot2 / var[1] - 1),
                      abs(m.rms_relative_displacement**2 / var[2] - 1))
        cz = C[1]

        def sv(w, row=cz):
            s = 1j * w
            g = row @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B[:, 0])
            return abs(g)**2 * 2 * math.pi * g0 * road.speed
        wn = math.sqrt(k / (rig.sprung_mass + rig.inertance))
        q = sum(quad(sv, lo, hi, epsabs=0, epsrel=1e-12, limit=400)[0]
                for lo, hi in ((0, wn), (wn, 10 * wn), (10 * wn, np.inf)))
        worst_q = max(worst_q, abs(m.E_zdot2 / q - 1))
    return worst_l, worst_q


def spectral_integral_error(rng, per_degree=20):
    """Worst relative difference of the generated closed forms I_1…I_6 from Åström's
    recursion at ``per_degree`` random Hurwitz denominators per degree."""
    worst_s = 0.0
    for n in range(1, 7):
        roots = -rng.uniform(0.2, 5, (per_degree, n))
        a = np.array([np.real(np.poly(r))[::-1] for r in roots])
        b = rng.normal(size=(per_degree, n))
        worst_s = max(worst_s, np.max(np.abs(spectral.spectral_integral_closed_form(b, a) /
                                             spectral.spectral_integral(b, a) - 1)))
    return worst_s


def power_optimum_search_error(rig, rng, n=1000):
    """Worst relative difference of c_opt (quartic ∂E_P/∂c = 0) from a 1200-point grid
    plus golden-section maximisation of E_P, at ``n`` random (k, V, W); where E_P is too
    flat for the search to locate c (changes below 1e-13 over ±1e-6 of c, or the maximum
    below the grid), the relative shortfall of E_P(c_opt) from the best E_P found
    instead (0 when the closed form is at least as good)."""
    kk = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, n)
    V = rng.uniform(10, 150, n) / 3.6
    W = rng.uniform(0.05, 0.5, n)
    road = st.Road(1e-4, V, W)
    c_opt = st.power_optimal_damping(rig, road, kk)
    road_col = st.Road(1e-4, V[:, None], W[:, None])
    grid = np.geomspace(1e-6 * rig.maximum_damping, rig.maximum_damping * (1 - 1e-9), 1200)
    vals = st.expected_power(rig, road_col, kk[:, None], grid[None, :])
    j = np.argmax(vals, axis=1)
    lo, hi = grid[np.maximum(j - 1, 0)], grid[np.minimum(j + 1, grid.size - 1)]
    f = lambda x: st.expected_power(rig, road_col, kk[:, None], x[:, None])[:, 0]  # noqa: E731
    gr = (math.sqrt(5) - 1) / 2
    a_, b_ = lo.copy(), hi.copy()
    for _ in range(90):
        x1, x2 = b_ - gr * (b_ - a_), a_ + gr * (b_ - a_)
        left = f(x1) > f(x2)
        a_, b_ = np.where(left, a_, x1), np.where(left, x2, b_)
    c_num = 0.5 * (a_ + b_)
    # Where E_P is too flat for the search to locate its maximiser (c_f = 0 at low speed:
    # E_P changes by < 1e-13 over ±1e-6 of c, or the maximum lies below the grid), compare
    # the power instead: the relative shortfall of E_P(c_opt) from the best E_P found.
    c_safe = np.where(np.isnan(c_opt), c_num, c_opt)
    e_opt = st.expected_power(rig, road, kk, c_safe)
    flat = (e_opt - np.maximum(st.expected_power(rig, road, kk, c_safe * (1 - 1e-6)),
                               st.expected_power(rig, road, kk, c_safe * (1 + 1e-6)))
            ) <= 1e-13 * e_opt
    resolved = (j > 0) & ~flat
    if np.any(np.isnan(c_opt) & resolved):   # the search found an interior maximum the
        return math.inf                      # closed form says does not exist
    worst = float(np.max(np.abs(c_opt[resolved] / c_num[resolved] - 1), initial=0.0))
    if not resolved.all():
        best = np.maximum(f(c_num), vals[:, 0])[~resolved]
        shortfall = (best - e_opt[~resolved]) / best
        worst = max(worst, float(np.max(shortfall, initial=0.0)))
    return worst


def time_domain_error(rig, points=(("highway-1", 73320.0, 1500.0), ("city", 25220.0, 300.0)),
                      duration=150.0, seeds=4):
    """Worst relative difference of E_P and RMS_a (closed forms) from the time-domain
    simulation (exact ZOH) on white-noise ISO roads, ``seeds`` × ``duration`` s, at
    (situation, k in N/m, c in N·s/m) ``points``."""
    worst_t = 0.0
    for key, k, c in points:
        road = st.situation(key).road()
        m = st.metrics(rig, road, k, c)
        mc = monte_carlo(rig, road, k, c, duration=duration, seeds=seeds)
        worst_t = max(worst_t, abs(mc.E_P / float(m.E_P) - 1),
                      abs(math.sqrt(mc.E_a2) / float(m.rms_a) - 1))
    return worst_t


def road_psd_error(keys=("highway-1", "city"), duration=600.0, sample_rate=200.0, seed=1):
    """Worst band error of the Welch PSD of generated profiles against the ISO 8608
    target (3 bands/decade over 0.05-2 cycle/m)."""
    worst_r = 0.0
    for key in keys:
        road = st.situation(key).road()
        t, y, _ = road_mod.harmonic_profile(road.speed, road.roughness, duration, sample_rate,
                                            seed=seed)
        worst_r = max(worst_r, road_mod.psd_band_error(t, y, road.speed, road.roughness))
    return worst_r
