"""Figures of thesis Ch. 4: design charts (4.1), local optimisation (4.2), Pareto fronts,
road profile and PSD (4.3-4.4), time responses at the optima (4.7-4.8).

pyplot is imported lazily with the Agg backend (``import symsusp`` stays fast).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symsusp.core.result import Result
from symsusp.plotting import save_figure

from symsusp.roads import iso8608 as _road
from symsusp.stochastic import analysis as _st


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    save_figure(fig, path, tight=True)


def _mark_optima(ax, opt):
    ax.plot(opt.comfort.rms_a, opt.comfort.E_P, "o", color="red", ms=8,
            label=f"comfort optimum k={opt.comfort.k:.0f}, c={opt.comfort.c:.0f}")
    ax.plot(opt.power.rms_a, opt.power.E_P, "s", color="green", ms=8,
            label=f"power optimum k={opt.power.k:.0f}, c={opt.power.c:.0f}")


def pareto_plot(optimum, ax=None, title="", optima=True):
    """The Pareto front of a :class:`symsusp.stochastic.analysis.StochasticOptimum`
    (RMS_a in m/s² vs E_P in W, coloured by k) with its optima; returns the scatter."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(5, 3.8))
    front = np.array([[p.rms_a, p.E_P, p.k] for p in optimum.pareto])
    sc = ax.scatter(front[:, 0], front[:, 1], c=front[:, 2], s=6, cmap="viridis")
    if optima:
        _mark_optima(ax, optimum)
        ax.set_ylabel("E_P, W")
    ax.set_title(title)
    ax.set_xlabel("RMS_a, m/s²")
    ax.grid(alpha=0.3)
    return sc


def design_chart(rig, sit, road, path, k_range=None, c_range=None, n_lines=8, ax=None):
    """Fig. 4.1: RMS_a vs E_P, solid curves of constant k, dashed of constant c, optima
    (global comfort: red circle, global power: green square) and the Pareto front."""
    plt = _plt()
    k_lo, k_hi = k_range or (rig.spring_constant_low, rig.spring_constant_high)
    c_lo, c_hi = c_range or _st.damping_range(rig)
    ks = np.linspace(k_lo, k_hi, n_lines)
    cs = np.geomspace(c_lo, c_hi, n_lines)
    dense_c = np.geomspace(c_lo, c_hi, 200)
    dense_k = np.linspace(k_lo, k_hi, 200)
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
    m = _st.metrics(rig, road, ks[:, None], dense_c[None, :])
    for i, k in enumerate(ks):
        ax.plot(m.rms_a[i], m.E_P[i], "b-", lw=0.9,
                label="constant k" if i == 0 else None)
    m = _st.metrics(rig, road, dense_k[:, None], cs[None, :])
    for j in range(cs.size):
        ax.plot(m.rms_a[:, j], m.E_P[:, j], "k--", lw=0.7,
                label="constant c" if j == 0 else None)
    opt = _st.optimize(rig, road, (k_lo, k_hi), (c_lo, c_hi), n_k=81, n_c=161)
    front = np.array([[p.rms_a, p.E_P] for p in opt.pareto])
    ax.plot(front[:, 0], front[:, 1], "-", color="orange", lw=2, alpha=0.6,
            label="Pareto front")
    _mark_optima(ax, opt)
    ax.set_xlabel("RMS_a (weighted), m/s²")
    ax.set_ylabel("E_P, W")
    ax.set_title(f"{sit.title}: class {sit.road_class}, {sit.speed_kmh:g} km/h")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    if own:
        _save(fig, path)
    return opt


def design_charts(rig, path, footprint=_road.DEFAULT_FOOTPRINT):
    """Fig. 4.1 (a-d): the four situations of Table 4.1 in one figure."""
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    optima = {}
    for ax, sit in zip(axes.flat, _st.SITUATIONS.values()):
        optima[sit.key] = design_chart(rig, sit, sit.road(footprint), None, ax=ax)
    _save(fig, path)
    return optima


@dataclass(frozen=True)
class LocalPowerOptima(Result):
    """The analytic power optima that :func:`local_optimisation` marks.

    Attributes
    ----------
    spring_constants : numpy.ndarray
        The springs k drawn, N/m.
    optimal_damping : numpy.ndarray
        c_opt at each k (the root of ∂E_P/∂c = 0), N·s/m.
    """

    spring_constants: np.ndarray
    optimal_damping: np.ndarray


def local_optimisation(rig, sit, road, path, n_springs=8) -> LocalPowerOptima:
    """Fig. 4.2: E_P against c for k_2, k_4, k_6, k_8 with the analytic c_opt marked;
    returns the optima marked."""
    plt = _plt()
    ks = np.linspace(rig.spring_constant_low, rig.spring_constant_high, n_springs)[1::2]
    c = np.geomspace(10.0, rig.maximum_damping, 400)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    c_opt = _st.power_optimal_damping(rig, road, ks)
    for k, co in zip(ks, c_opt):
        ax.plot(c, _st.expected_power(rig, road, k, c), lw=1.0, label=f"k = {k:.0f} N/m")
        ax.plot(co, _st.expected_power(rig, road, k, co), "ks", ms=5)
    ax.set_xscale("log")
    ax.set_xlabel("electrical damping c, N·s/m")
    ax.set_ylabel("E_P, W")
    ax.set_title(f"Local power optimisation, {sit.title} (squares: analytic c_opt)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, path)
    return LocalPowerOptima(spring_constants=ks, optimal_damping=np.asarray(c_opt, dtype=float))


def pareto_fronts(rig, path, footprint=_road.DEFAULT_FOOTPRINT):
    """Pareto fronts (min RMS_a, max E_P) over (k, c) for each situation (not in the thesis)."""
    plt = _plt()
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for ax, sit in zip(axes, _st.SITUATIONS.values()):
        opt = _st.optimize(rig, sit.road(footprint), n_k=81, n_c=161)
        sc = pareto_plot(opt, ax=ax, title=sit.title, optima=False)
    axes[0].set_ylabel("E_P, W")
    fig.colorbar(sc, ax=axes, label="k, N/m", shrink=0.8)
    save_figure(fig, path)


def road_profiles(path, keys=("highway-1", "city"), duration=10.0, seed=1):
    """Fig. 4.3: road displacement in time (white-noise method, seeded)."""
    plt = _plt()
    fig, axes = plt.subplots(len(keys), 1, figsize=(7, 2.8 * len(keys)), squeeze=False)
    for ax, key in zip(axes[:, 0], keys):
        sit = _st.SITUATIONS[key]
        road = sit.road()
        t, y, _ = _road.white_noise_profile(road.speed, road.roughness, duration, 1000.0, seed)
        t2, y2, _ = _road.harmonic_profile(road.speed, road.roughness, duration, 1000.0, seed)
        ax.plot(t, 1e3 * (y - y.mean()), lw=0.7, label="white noise through G(s) (eq. 72)")
        ax.plot(t2, 1e3 * y2, lw=0.7, label="random-phase harmonics")
        ax.set_ylabel("y, mm")
        ax.set_title(f"{sit.title}: class {sit.road_class}, {sit.speed_kmh:g} km/h")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("time, s")
    _save(fig, path)


def road_psds(path, keys=("highway-1", "city"), duration=600.0, seed=1):
    """Fig. 4.4: Welch PSD of the generated profiles against the ISO 8608 target."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(keys), figsize=(6 * len(keys), 4), squeeze=False)
    for ax, key in zip(axes[0], keys):
        sit = _st.SITUATIONS[key]
        road = sit.road()
        for gen, label in ((_road.white_noise_profile, "white noise (eq. 72)"),
                           (_road.harmonic_profile, "harmonics")):
            t, y, _ = gen(road.speed, road.roughness, duration, 200.0, seed)
            f, p = _road.welch_psd(y, 200.0)
            ax.loglog(f[1:], p[1:], lw=0.8, label=label)
        f = np.geomspace(0.05, 80, 100)
        ax.loglog(f, _road.temporal_psd(f, road.speed, road.roughness), "k--", label="ISO 8608")
        ax.set_xlabel("f, Hz")
        ax.set_ylabel("G_d(f), m²/Hz")
        ax.set_title(sit.title)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    _save(fig, path)


def time_responses(rig, key, path, duration=10.0, seed=1, sample_rate=2000.0,
                   plot_seconds=2.0):
    """Figs. 4.7-4.8: weighted acceleration and power at the comfort and power optima.

    The statistics cover ``duration`` s; the panels show the first ``plot_seconds`` s.
    Returns the RMS of a_w (m/s²) and the mean power (W) of each record.
    """
    from symsusp.stochastic.simulate import simulate
    plt = _plt()
    sit = _st.SITUATIONS[key]
    road = sit.road()
    opt = _st.optimize(rig, road, n_k=41, n_c=81)
    _, _, v = _road.white_noise_profile(road.speed, road.roughness, duration + 2.0,
                                        sample_rate, seed)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6))
    stats = {}
    skip = int(2.0 * sample_rate)
    t = np.arange(v.size - skip) / sample_rate
    shown = t <= plot_seconds
    for col, which in enumerate(("comfort", "power")):
        p = getattr(opt, which)
        out = simulate(rig, p.k, p.c, road.speed, road.footprint, v, 1 / sample_rate)
        a, pw = out.weighted_acceleration[skip:], out.power[skip:]
        stats[which] = {"k": p.k, "c": p.c, "rms_a": float(np.sqrt(np.mean(a**2))),
                        "mean_power": float(np.mean(pw))}
        axes[0, col].plot(t[shown], a[shown], lw=0.6)
        axes[0, col].set_title(f"{which} optimum: k={p.k:.0f} N/m, c={p.c:.0f} N·s/m")
        axes[0, col].set_ylabel("a_w, m/s²")
        axes[1, col].plot(t[shown], pw[shown], lw=0.6, color="green")
        axes[1, col].set_ylabel("P, W")
        axes[1, col].set_xlabel("time, s")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    fig.suptitle(f"{sit.title}: responses at the optima")
    _save(fig, path)
    return stats


_SIMULATION_LABELS = {"weighted_acceleration": "a_w, m/s²", "stroke_velocity": "ż, m/s",
                      "stroke": "z, m", "acceleration": "ẍ, m/s²", "power": "P, W"}


def simulation_axes(simulation, ax=None, quantity="weighted_acceleration"):
    """One series of a :class:`symsusp.stochastic.simulate.Simulation` against time (s),
    in its SI unit; returns ax."""
    if quantity not in _SIMULATION_LABELS:
        raise ValueError(f"quantity = {quantity!r} is not one of "
                         f"{', '.join(_SIMULATION_LABELS)}")
    if ax is None:
        _, ax = _plt().subplots(figsize=(7, 3))
    ax.plot(simulation.time, getattr(simulation, quantity), lw=0.6)
    ax.set_xlabel("time, s")
    ax.set_ylabel(_SIMULATION_LABELS[quantity])
    ax.grid(alpha=0.3)
    return ax


__all__ = ["LocalPowerOptima", "design_chart", "design_charts", "local_optimisation",
           "pareto_fronts", "pareto_plot", "road_profiles", "road_psds", "simulation_axes",
           "time_responses"]
