"""Figures of the quarter car (results of :mod:`symsusp.stochastic.quarter_car`)."""

from __future__ import annotations

import numpy as np

from symsusp.plotting import pyplot, save_figure


def design_chart(grid, ax=None, optimum=None, path=None):
    """Comfort and power over (k, c) with the travel and road-holding limits.

    Parameters
    ----------
    grid : symsusp.stochastic.quarter_car.QuarterCarGrid
    ax : matplotlib Axes, optional
    optimum : symsusp.stochastic.quarter_car.QuarterCarOptimum, optional
        Marks its comfort and power designs and shades what breaks its limits.
    path : path, optional
        Write the figure there (format from the suffix, atomically).
    """
    plt = pyplot()
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
    else:
        fig = ax.figure
    K, C = np.meshgrid(grid.k, grid.c, indexing="ij")
    cs = ax.contour(K / 1e3, C, grid.rms_body_acceleration, levels=10, cmap="viridis")
    ax.clabel(cs, fmt="%.2f", fontsize=7)
    ps = ax.contour(K / 1e3, C, grid.E_P, levels=8, colors="tab:red", linestyles="--",
                    linewidths=0.8)
    ax.clabel(ps, fmt="%.0f W", fontsize=7)
    if optimum is not None:
        infeasible = ((grid.rms_suspension_travel > optimum.travel_limit)
                      | (grid.tyre_load_ratio > optimum.tyre_load_limit))
        ax.contourf(K / 1e3, C, infeasible.astype(float), levels=[0.5, 1.5], colors="0.8",
                    alpha=0.6)
        for design, marker, label in ((optimum.comfort, "o", "comfort optimum"),
                                      (optimum.power, "s", "power optimum")):
            if design is not None:
                ax.plot(design.k / 1e3, design.c, marker, color="k", mfc="w", label=label)
        if optimum.comfort is not None or optimum.power is not None:
            ax.legend(fontsize=8, loc="upper right")   # none feasible: nothing to label
    ax.set_xscale("log")
    from matplotlib.ticker import ScalarFormatter
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(ScalarFormatter())
    ax.tick_params(axis="x", which="minor", labelsize=7)
    ax.set_xlabel("suspension spring constant k (kN/m)")
    ax.set_ylabel("electrical damping c (N·s/m)")
    ax.set_title(f"RMS body acceleration (m/s², {grid.weighting}) and E_P (W, dashed)",
                 fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path) if path is not None else ax


def inertance_chart(study, axes=None, path=None):
    """Comfort, road holding and harvested power against the damper's inertance m'.

    Parameters
    ----------
    study : symsusp.stochastic.quarter_car.InertanceStudy
    axes : sequence of 3 matplotlib Axes, optional
    path : path, optional
        Write the figure there (format from the suffix, atomically).
    """
    plt = pyplot()
    if axes is None:
        fig, axes = plt.subplots(1, 3, figsize=(9.6, 3.0))
    else:
        fig = axes[0].figure
    series = ((study.rms_body_acceleration, "RMS body acceleration (m/s²)"),
              (study.tyre_load_ratio, "RMS dynamic / static tyre load"),
              (study.E_P, "harvested power E_P (W)"))
    for ax, (values, label) in zip(axes, series):
        ax.plot(study.inertance, values)
        ax.set_xlabel("inertance m' (kg)")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"c = {study.electrical_damping:.0f} N·s/m held fixed", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path) if path is not None else axes


__all__ = ["design_chart", "inertance_chart"]
