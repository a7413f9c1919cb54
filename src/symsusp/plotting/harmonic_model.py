"""The Ch. 3 design chart of a model (results of :mod:`symsusp.harmonic.model_chart`).

Left panel, Fig. 3.2 of the thesis for the model: normalised RMS_a against normalised
AVG_p with contours of the bounce max |Z/Y|. Right panel (a model with a tyre): the
same grid against the normalised road-holding index (RMS tyre-deflection
transmissibility) with contours of its band maximum. Solid: constant k (c varies);
dashed: constant c (k varies); grey: designs within the limits; red: global optima;
small markers: local optima per k.
"""

from __future__ import annotations

import numpy as np

from symsusp.plotting import pyplot, save_figure
from symsusp.plotting.harmonic import _mapped_contours

_STEPS = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0)
"""Contour intervals to choose from (the thesis draws bounce every 0.2)."""


def contour_step(field, most=12) -> float:
    """The smallest interval of :data:`_STEPS` giving at most ``most`` contour levels."""
    span = float(np.nanmax(field) - np.nanmin(field))
    return next((s for s in _STEPS if span / s <= most), _STEPS[-1])


def _panel(ax, chart, y_name, contour_name, contour_label, y_label):
    x = chart.normalised("rms_a")
    y = chart.normalised(y_name)
    ok = chart.feasible
    ax.scatter(x[ok], y[ok], s=5, color="0.82", marker="s", linewidths=0, zorder=0)
    field = getattr(chart, contour_name)
    _mapped_contours(ax, x, y, field, contour_step(field))
    for i in chart.k_lines:
        ax.plot(x[i], y[i], "k-", lw=1)
        ax.annotate(f"k={chart.k[i] / 1e3:.1f}k", (x[i, 0], y[i, 0]), fontsize=6)
    for j in chart.c_lines:
        ax.plot(x[:, j], y[:, j], "k--", lw=0.7)
    for local, marker, colour, goal in ((chart.local_comfort, "v", "tab:blue", "comfort"),
                                        (chart.local_power, "^", "tab:orange", "power")):
        ax.plot(chart.scale("rms_a", local.rms_a), chart.scale(y_name, getattr(local, y_name)),
                marker, color=colour, ms=4, ls="none", label=f"local {goal} optimum per k")
    for goal, marker in (("comfort", "o"), ("power", "s")):
        best = getattr(chart.optimum, goal)
        ax.plot(chart.scale("rms_a", best.rms_a), chart.scale(y_name, getattr(best, y_name)),
                marker, color="red", ms=8, mfc="none", mew=2,
                label=f"global {goal} optimum: k = {best.k:.0f} N/m, c = {best.c:.0f} N·s/m")
    ax.set_xlabel(r"normalised $\overline{RMS_a}$ (eq. 26)")
    ax.set_ylabel(y_label)
    ax.set_title(f"contours: {contour_label}", fontsize=9)
    ax.grid(alpha=0.2)


def design_chart(chart, axes=None, path=None):
    """Draw a :class:`symsusp.harmonic.model_chart.ModelDesignChart`.

    Parameters
    ----------
    chart : symsusp.harmonic.model_chart.ModelDesignChart
    axes : sequence of matplotlib Axes, optional
        One Axes (a model without a tyre) or two.
    path : path, optional
        Write the figure there (format from the suffix, atomically).

    Returns
    -------
    pathlib.Path or sequence of Axes
    """
    plt = pyplot()
    tyre = chart.rms_tyre_deflection is not None
    if axes is None:
        fig, axes = plt.subplots(1, 2 if tyre else 1, figsize=(13, 6) if tyre else (7.5, 6),
                                 squeeze=False)
        axes = list(axes[0])
    fig = axes[0].figure
    _panel(axes[0], chart, "avg_p", "max_lambda", "bounce max |Z/Y| (eq. 37)",
           r"normalised $\overline{AVG_p}$ (eq. 35)")
    limits = f"max |Z/Y| ≤ {chart.bounce_limit:g}"
    if tyre:
        _panel(axes[1], chart, "rms_tyre_deflection", "max_tyre_deflection",
               "max |(x_u − y)/Y| (road holding)",
               "normalised RMS tyre-deflection transmissibility (road holding)")
        if chart.tyre_deflection_limit is not None:
            limits += f", max |(x_u − y)/Y| ≤ {chart.tyre_deflection_limit:g}"
    axes[0].plot([], [], "k-", label="constant k (c varies)")
    axes[0].plot([], [], "k--", label="constant c (k varies)")
    axes[0].fill([], [], color="0.82", label=f"within the limits: {limits}")
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"Design chart of the {chart.model.replace('_', ' ')}, "
                 f"{chart.f_low:g}-{chart.f_high:g} Hz", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi=130) if path is not None else axes


__all__ = ["contour_step", "design_chart"]
