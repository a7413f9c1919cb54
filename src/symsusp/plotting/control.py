"""Figures of thesis Ch. 6 (6.3-6.6, 6.9-6.11) from control runs.

Every function takes results of :mod:`symsusp.control.runs` and a path, and writes one figure.
pyplot is imported lazily (``import symsusp`` stays fast) with the Agg backend.
"""

from __future__ import annotations

import numpy as np

from symsusp.plotting import save_figure

LABELS = {"passive": "passive", "skyhook-active": "active skyhook (174)",
          "skyhook-continuous": "semi-active skyhook, continuous (178)",
          "skyhook-onoff": "semi-active skyhook, on-off (179)",
          "rakheja-sankar": "Rakheja-Sankar, force (180)",
          "rakheja-sankar-onoff": "Rakheja-Sankar, on-off (181)",
          "modified-skyhook": "modified skyhook, negative force (182)",
          "modified-skyhook-zero": "modified skyhook, zero force (182)",
          "self-powered": "self-powered modified skyhook (Fig. 6.8)"}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    save_figure(fig, path, tight=True)


def excitation_profile(excitation, path, duration=None, title=""):
    """Base displacement y(t) in mm (Figs. 6.3, 6.9)."""
    plt = _plt()
    T = duration or excitation.duration
    t = np.linspace(0.0, T, 4001)
    y = excitation.evaluate(t)[0]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, 1e3 * y, lw=0.8)
    ax.set_xlabel("time, s")
    ax.set_ylabel("base displacement y, mm")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    _save(fig, path)


def acceleration_series(results, path, t_max=None, zoom=None, title=""):
    """Absolute acceleration ẍ(t) of each strategy (Figs. 6.4, 6.10); ``zoom`` (t0, t1) s
    adds a second panel."""
    plt = _plt()
    panels = 2 if zoom else 1
    fig, axes = plt.subplots(panels, 1, figsize=(8, 3.4 * panels), squeeze=False)
    for i, ax in enumerate(axes[:, 0]):
        for r in results:
            t = r.times
            lim = zoom if i == 1 else (0.0, t_max or t[-1])
            sel = (t >= lim[0]) & (t <= lim[1])
            ax.plot(t[sel], r.acceleration[sel], lw=0.8, label=LABELS.get(r.strategy,
                                                                         r.strategy))
        ax.set_xlabel("time, s")
        ax.set_ylabel("absolute acceleration ẍ, m/s²")
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title)
    axes[0, 0].legend(fontsize=7)
    _save(fig, path)


def bump_peaks_chart(results, path):
    """|ẍ| at the bump's characteristic points 1-3 per strategy (Fig. 6.4 markers)."""
    from symsusp.control.runs import bump_peaks
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 3.6))
    width = 0.8 / len(results)
    for i, r in enumerate(results):
        ax.bar(np.arange(3) + i * width, bump_peaks(r), width,
               label=LABELS.get(r.strategy, r.strategy))
    ax.set_xticks(np.arange(3) + 0.4 - width / 2, ["Point 1", "Point 2", "Point 3"])
    ax.set_ylabel("|ẍ|, m/s²")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3, axis="y")
    _save(fig, path)


def transmissibility_axes(response, ax=None, strategies=None):
    """Acceleration transmissibility vs frequency of a
    :class:`symsusp.control.runs.FrequencyResponse` into ``ax`` (Fig. 6.5); returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(7, 4))
    for s, tr in zip(strategies or response.strategies, response.transmissibility):
        ax.plot(response.frequencies, tr, marker="o", ms=3, label=LABELS.get(s, s))
    ax.set_xlabel("excitation frequency, Hz")
    ax.set_ylabel("acceleration transmissibility RMS(ẍ)/RMS(ÿ)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return ax


def transmissibility_chart(response, strategies, path):
    """Acceleration transmissibility vs frequency (Fig. 6.5), written to ``path``."""
    fig, ax = _plt().subplots(figsize=(7, 4))
    transmissibility_axes(response, ax, strategies)
    _save(fig, path)


def rms_transmissibility_chart(response, strategies, path):
    """RMS of the transmissibility curve per strategy (Fig. 6.6)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.barh([LABELS.get(s, s) for s in strategies], response.rms_transmissibility)
    ax.set_xlabel("RMS of acceleration transmissibility (2-9 Hz)")
    ax.grid(alpha=0.3, axis="x")
    _save(fig, path)


def battery_chart(result, path):
    """Battery power P_term(t) and stored energy (Fig. 6.11) of one member."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    a1.plot(result.times, result.terminal_power, lw=0.5)
    a1.set_ylabel("battery power P_term, W")
    a1.grid(alpha=0.3)
    a2.plot(result.times, result.stored_energy, lw=1.0)
    a2.set_ylabel("stored energy, J")
    a2.set_xlabel("time, s")
    a2.grid(alpha=0.3)
    a1.set_title(LABELS.get(result.strategy, result.strategy))
    _save(fig, path)


def control_chart(excitation_name, rig, params, strategies, path, excitation_kwargs=None,
                  time_step=1e-3):
    """The CLI chart: bump/chirp/road acceleration series, harmonic transmissibility."""
    from symsusp.control import runs as control
    kw = excitation_kwargs or {}
    if excitation_name == "harmonic":
        response = control.frequency_response(rig, strategies, params, time_step=time_step)
        transmissibility_chart(response, strategies, path)
        return
    exc = control.excitation(excitation_name, **kw)
    results = control.simulate_strategies(rig, strategies, [exc], params,
                                          time_step=time_step)
    zoom = (1.0, 3.0) if excitation_name == "chirp" and exc.duration > 3 else None
    acceleration_series(results, path, zoom=zoom,
                        title=f"{excitation_name}: absolute acceleration")
