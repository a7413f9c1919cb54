"""Figures of thesis Ch. 5 (used by ``symsusp chart duffing|piecewise`` and the report).

Every function takes a path and writes one figure (format from the suffix). matplotlib is
imported lazily with the Agg backend.
"""

from __future__ import annotations

import numpy as np

from symsusp.nonlinear import duffing as D
from symsusp.nonlinear import piecewise as P


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    from symsusp.core.output import atomic_path
    fmt = str(path).rsplit(".", 1)[-1]
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt)
    _plt().close(fig)


# ---------------------------------------------------------------------- Duffing
def mms_curve_axes(curve, ax=None, quantity="a"):
    """A :class:`symsusp.nonlinear.duffing.MultipleScalesCurve` into ``ax``: ``quantity``
    ("a" or "gamma") against σ, stable solid, unstable dotted; returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(5, 3.8))
    st = curve.stable
    values = getattr(curve, quantity)
    ax.plot(np.where(st, curve.sigma, np.nan), np.where(st, values, np.nan), "k-",
            lw=1, label="multiple scales, stable")
    ax.plot(np.where(~st, curve.sigma, np.nan), np.where(~st, values, np.nan), "r:",
            lw=2, label="multiple scales, unstable (eq. 122)")
    return ax


def duffing_response(path, p=None, hb_result=None, sigma_range=(-5.0, 25.0)):
    """Fig. 5.4/5.6: MMS curve (stable/unstable), MMS sweeps, HB branch with Floquet."""
    plt = _plt()
    p = p or D.DuffingParameters()
    cur = D.mms_curve(p)
    s = np.linspace(*sigma_range, 301)
    up, gu = D.mms_sweep(p, s)
    dn, gd = D.mms_sweep(p, s[::-1])
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for axis, key in ((ax[0], "a"), (ax[1], "gamma")):
        mms_curve_axes(cur, axis, key)
    ax[0].plot(s, up, "b--", lw=1, label="sweep up")
    ax[0].plot(s[::-1], dn, "m-.", lw=1, label="sweep down")
    ax[1].plot(s, gu, "b--", lw=1)
    ax[1].plot(s[::-1], gd, "m-.", lw=1)
    if hb_result is None:
        hb, br = D.hb_branch(p, *sigma_range)
    else:
        hb, br = hb_result
    a = hb.first_harmonic(br.coefficients)
    ax[0].plot(np.where(br.stable, br.parameter, np.nan), np.where(br.stable, a, np.nan),
               "g-", alpha=0.6, label="harmonic balance (exact eq. 94), stable")
    ax[0].plot(np.where(~br.stable, br.parameter, np.nan), np.where(~br.stable, a, np.nan),
               "g:", label="harmonic balance, Floquet-unstable")
    ax[0].set_xlim(*sigma_range)
    ax[1].set_xlim(*sigma_range)
    ax[0].set_ylim(0, 1.3 * p.peak_amplitude)
    ax[0].set_xlabel("detuning σ")
    ax[0].set_ylabel("amplitude a")
    ax[1].set_xlabel("detuning σ")
    ax[1].set_ylabel("phase γ (rad)")
    ax[0].legend(fontsize=6)
    fig.suptitle(f"ε={p.epsilon}, μ={p.mu}, f={p.forcing}, k*={p.cubic_stiffness}", fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def duffing_phase_plane(path, p=None):
    """Fig. 5.5: slow-flow trajectories at σ = 10 towards the two foci."""
    plt = _plt()
    p = p or D.DuffingParameters()
    fig, ax = plt.subplots(figsize=(5, 4))
    for (a0, g0), col in (((0.5, 1.1), "b"), ((4.0, 0.1), "r")):
        _, a, g = D.slow_flow(p, 10.0, a0, g0, 12.0, 1500)
        ax.plot(a, np.mod(g, 2 * np.pi), col, lw=1, label=f"start ({a0}, {g0})")
    amp, gam, st = D.mms_steady_states(p, [10.0])
    for a, g, s in zip(amp[0], gam[0], st[0]):
        ax.plot(a, g, "ko" if s else "kx", ms=6)
        ax.annotate(f"({a:.2f}, {g:.2f})", (a, g), fontsize=7)
    ax.set_xlabel("a")
    ax.set_ylabel("γ (rad)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


def duffing_time(path, p=None):
    """Fig. 5.7: transient u(t*) by multiple scales and by integration (σ = −2, 5)."""
    plt = _plt()
    p = p or D.DuffingParameters()
    fig, ax = plt.subplots(2, 1, figsize=(8, 5))
    for axis, sigma in zip(ax, (-2.0, 5.0)):
        amp, gam, st = D.mms_steady_states(p, [sigma])
        j = int(np.nanargmax(np.where(st[0], amp[0], np.nan)))
        t, um, un = D.time_response(p, sigma, 0.5 * amp[0, j], gam[0, j], 80.0, 4000)
        axis.plot(t, un, "k-", lw=0.8, label="numerical (eq. 94)")
        axis.plot(t, um, "r--", lw=0.8, label="multiple scales (eq. 118)")
        axis.set_title(f"σ = {sigma:g}", fontsize=8)
        axis.set_ylabel("u")
    ax[1].set_xlabel("t*")
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


def epsilon_error_axes(errors, ax=None):
    """A :class:`symsusp.reference.duffing.EpsilonErrors` against ε (log-log) with an
    ∝ ε guide; returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(5, 3.6))
    eps, worst = errors.epsilons, errors.worst
    ax.loglog(eps, worst, "o-", label="max |a_MMS − a_HB| / a_HB")
    ax.loglog(eps, eps * worst[0] / eps[0], "k:", label="∝ ε")
    ax.set_xlabel("ε")
    ax.set_ylabel("relative error")
    ax.legend(fontsize=7)
    return ax


def duffing_error(path, errors):
    """MMS vs harmonic balance: worst amplitude error vs ε (an ``EpsilonErrors``), saved
    to ``path``."""
    fig, ax = _plt().subplots(figsize=(5, 3.6))
    epsilon_error_axes(errors, ax=ax)
    fig.tight_layout()
    _save(fig, path)


# ---------------------------------------------------------------------- piecewise
def piecewise_response(path, pr, f=None, hb_result=None):
    """Fig. 5.13/5.14: averaging curve (unstable marked), sweeps, HB branch (Floquet);
    amplitude (a) and phase (b)."""
    plt = _plt()
    f = np.linspace(2, 11, 901) if f is None else f
    cur = P.averaging_curve(pr, f)
    up, dn = P.averaging_sweeps(pr, f)
    ph_up, ph_dn = P.sweep_phases(pr, f, up), P.sweep_phases(pr, f, dn)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    Y = pr.amplitude * 1e3
    nd = pr.nondimensional()
    w1 = float(nd.natural_frequency)
    if hb_result is None:
        hb, br = P.hb_branch(pr, f.min(), f.max())
    else:
        hb, br = hb_result
    fh = br.parameter * w1 / (2 * np.pi)
    a_hb = hb.first_harmonic(br.coefficients)
    ph_hb = np.arctan2(br.coefficients[:, 0], br.coefficients[:, 1])   # u ≈ a sin(θ + β)
    lin = P._gen.linear_amplitude(frequency_ratio=pr.frequency_ratio(f),
                                  damping_ratio=float(nd.damping_ratio),
                                  mass_ratio=float(nd.mass_ratio))
    e, free = cur.engaged, cur.free
    for ax, key, scale, sw_up, sw_dn, hbv, linv in (
            (axes[0], "a", Y, up * Y, dn * Y, a_hb * Y, lin.amplitude * Y),
            (axes[1], "phase", 1.0, ph_up, ph_dn, ph_hb, lin.phase)):
        ax.plot(free.f, getattr(free, key) * scale, "k-", lw=1, label="averaging, free")
        ax.plot(np.where(e.stable, e.f, np.nan), getattr(e, key) * scale, "k-", lw=1,
                label="averaging, engaged")
        ax.plot(np.where(~e.stable, e.f, np.nan), getattr(e, key) * scale, "g.", ms=3,
                label="averaging, unstable (eq. 167)")
        ax.plot(f, sw_up, "b--", lw=1, label="sweep up (averaging)")
        ax.plot(f, sw_dn, "r:", lw=1.5, label="sweep down (averaging)")
        ax.plot(np.where(br.stable, fh, np.nan), hbv, "c-", alpha=0.5, lw=3,
                label="harmonic balance, stable")
        ax.plot(np.where(~br.stable, fh, np.nan), hbv, "m-", alpha=0.7, lw=2,
                label="harmonic balance, Floquet-unstable")
        ax.plot(f, linv, color="0.6", lw=0.8, label="linear (k1 only)")
        ax.set_xlabel("frequency (Hz)")
    axes[0].axhline(pr.gap * 1e3, color="0.8", lw=0.5)
    axes[0].set_ylabel("stroke amplitude |z| (mm)")
    axes[1].set_ylabel("phase β of z = |z| sin(ωt + β) (rad)")
    axes[0].legend(fontsize=6)
    fig.suptitle(f"Y={pr.amplitude*1e3:g} mm, Δ={pr.gap*1e3:g} mm, R_load="
                 f"{pr.load_resistance:g} Ω, c_f={pr.rig.inherent_damping:g} N·s/m", fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def piecewise_power_axes(summary, ax=None):
    """Fig. 5.15 of a :class:`symsusp.nonlinear.piecewise.PiecewiseSummary` into ``ax``:
    P̂ = P/(ωY)² for sweep up, down and the linear rig, with the half-power points."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(6.5, 4))
    c = summary.curves
    ax.plot(c.f, c.P_hat_up, "b-", label="piecewise, sweep up")
    ax.plot(c.f, c.P_hat_down, "r--", label="piecewise, sweep down")
    ax.plot(c.f, c.P_hat_linear, "k-", lw=0.8, label="linear")
    nl = summary.nonlinear
    for sweep, col in ((nl.up, "b"), (nl.down, "r")):
        for f_edge in (sweep.f_low, sweep.f_high):
            ax.axvline(f_edge, color=col, lw=0.5, ls=":")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("P̂ = P_avg/(ωY)² (N·s/m)")
    ax.set_title(f"Δf_non = {nl.bandwidth_hz:.2f} Hz, Δf_lin = "
                 f"{summary.linear.bandwidth_hz:.2f} Hz", fontsize=8)
    ax.legend(fontsize=7)
    return ax


def piecewise_power(path, summary):
    """Fig. 5.15 (see :func:`piecewise_power_axes`) written to ``path``."""
    fig, ax = _plt().subplots(figsize=(6.5, 4))
    piecewise_power_axes(summary, ax)
    fig.tight_layout()
    _save(fig, path)


def fom_sweep(path, xs, foms, xlabel):
    """Figs. 5.21-5.22: FoM against a parameter."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(xs, foms[:, 0], "o-", label="piecewise")
    ax.plot(xs, foms[:, 1], "s--", label="linear")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("FoM (W·Hz)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


def road_figure(path, t, series, ylabel):
    """Figs. 5.23-5.26: one time series per system."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3))
    for label, y in series:
        ax.plot(t, y, lw=0.6, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


_ROAD_LABELS = {"stroke": ("z (mm)", 1e3), "acceleration": ("ẍ (m/s²)", 1.0),
                "power": ("P (W)", 1.0)}


def road_axes(response, ax=None, quantity="stroke"):
    """``quantity`` of both rigs of a :class:`symsusp.nonlinear.piecewise.RoadResponse`
    against time (stroke in mm, acceleration in m/s², power in W); returns ax."""
    if quantity not in _ROAD_LABELS:
        raise ValueError(f"quantity = {quantity!r} is not one of {', '.join(_ROAD_LABELS)}")
    if ax is None:
        _, ax = _plt().subplots(figsize=(7, 3))
    ylabel, scale = _ROAD_LABELS[quantity]
    for label, series in (("linear", response.linear), ("piecewise", response.piecewise)):
        ax.plot(response.time, getattr(series, quantity) * scale, lw=0.6, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    return ax


# ---------------------------------------------------------------- random roads (§7.2)
def designs_axes(designs, ax=None):
    """RMS body acceleration against mean harvested power of
    :class:`symsusp.nonlinear.random_road.NonlinearDesigns`, coloured by the nonlinearity,
    the Pareto set ringed; returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(6.4, 4.4))
    label = "k₃, N/m³" if designs.spring == "duffing" else "k₂ beyond Δ, N/m"
    points = ax.scatter(designs.E_P, designs.rms_a, c=designs.nonlinearity, s=14,
                        cmap="viridis")
    front = designs.pareto
    ax.scatter(designs.E_P[front], designs.rms_a[front], s=60, facecolors="none",
               edgecolors="crimson", linewidths=1.2, label="Pareto set")
    ax.figure.colorbar(points, ax=ax, label=label)
    ax.set_xlabel("mean harvested power E_P, W")
    ax.set_ylabel("RMS body acceleration, m/s²")
    title = (f"{designs.spring} spring (k = {designs.k:g} N/m"
             + (f", Δ = {designs.gap * 1e3:g} mm" if designs.gap is not None else "") + ")")
    ax.set_title(title + ", linearised", fontsize=10)
    ax.legend(loc="best")
    return ax


def designs_figure(designs, path):
    """:func:`designs_axes` written to ``path`` (format from the suffix)."""
    fig, ax = _plt().subplots(figsize=(6.4, 4.4), layout="constrained")
    designs_axes(designs, ax=ax)
    _save(fig, path)
    return path

