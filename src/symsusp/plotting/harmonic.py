"""Figures of the harmonic analysis: Figs. 2.7-2.9 and 3.2-3.6 of the thesis.

Every function draws one figure into a file whose format follows the extension (png,
svg, pdf); the file is written atomically (nothing is left behind on error).
matplotlib is imported lazily, with the Agg backend.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from symsusp.core.errors import InputError
from symsusp.harmonic.analysis import (band_indices, energy_balance, frequency_sweep, normalise,
                              time_response)
from symsusp.harmonic.optimize import (harmonic_global_optimum, harmonic_local_optimum,
                              harmonic_ranges, harmonic_spring_constants)
from symsusp.core.output import atomic_path

FORMATS = ("png", "svg", "pdf")


def chart_format(path) -> str:
    """The figure format from the file extension; InputError unless png, svg or pdf."""
    ext = Path(path).suffix.lower().lstrip(".")
    if ext not in FORMATS:
        raise InputError(f"--out {str(path)!r}: extension {('.' + ext) if ext else '(none)'} "
                         f"is not one of .png, .svg, .pdf")
    return ext


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    plt = _pyplot()
    fmt = chart_format(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=130)
    finally:
        plt.close(fig)
    return Path(path)


def _mapped_contours(ax, x, y, field, step):
    """Contours of ``field`` traced on its grid and drawn at the mapped points (x, y)."""
    import contourpy
    from matplotlib import colormaps
    from scipy.ndimage import map_coordinates

    levels = np.arange(np.ceil(field.min() / step) * step, field.max(), step)
    gen = contourpy.contour_generator(z=field)
    cmap = colormaps["viridis"]
    for n, level in enumerate(levels):
        colour = cmap(n / max(len(levels) - 1, 1))
        for line in gen.lines(level):
            cols, rows = line[:, 0], line[:, 1]
            xs = map_coordinates(x, [rows, cols], order=1)
            ys = map_coordinates(y, [rows, cols], order=1)
            ax.plot(xs, ys, color=colour, lw=0.9)
            mid = len(xs) // 2
            ax.annotate(f"{level:.1f}", (xs[mid], ys[mid]), fontsize=6, color=colour)


def design_chart(rig, path, ranges=None, bounce_limit=2.0, k_count=8, c_count=8,
                 dense=120):
    """Fig. 3.2: normalised RMS_a vs AVG_p over (k, c) with bounce contours and optima.

    Solid curves: constant k (``k_count`` values, c varying); dashed: constant c
    (``c_count`` values, k varying); colour contours of max λ (interval 0.2); the
    feasible region max λ ≤ ``bounce_limit`` shaded; global optima marked.
    """
    chart_format(path)
    plt = _pyplot()
    ranges = ranges or harmonic_ranges(rig)
    k = np.linspace(*ranges.k_range, dense)
    c = np.linspace(*ranges.c_range, dense)
    ind = band_indices(rig, k[:, None], c[None, :], ranges.f_low, ranges.f_high)
    lo_a, hi_a = ind.rms_a.min(), ind.rms_a.max()
    lo_p, hi_p = ind.avg_p.min(), ind.avg_p.max()
    x, y = normalise(ind.rms_a), normalise(ind.avg_p)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    lam = ind.max_lambda
    # The map (k, c) -> (RMS_a, AVG_p) folds over, so contours are traced in the (k, c)
    # grid and their vertices mapped into the chart; the feasible set is drawn as the
    # images of the feasible grid points.
    feasible = lam <= bounce_limit
    ax.scatter(x[feasible], y[feasible], s=4, color="0.82", marker="s", linewidths=0,
               zorder=0)
    _mapped_contours(ax, x, y, lam, 0.2)
    for kk in harmonic_spring_constants(ranges, k_count):
        i = band_indices(rig, kk, c, ranges.f_low, ranges.f_high)
        ax.plot((i.rms_a - lo_a) / (hi_a - lo_a), (i.avg_p - lo_p) / (hi_p - lo_p), "k-",
                lw=1)
        ax.annotate(f"k={kk / 1e3:.1f}k", ((i.rms_a[0] - lo_a) / (hi_a - lo_a),
                                           (i.avg_p[0] - lo_p) / (hi_p - lo_p)), fontsize=6)
    for cc in np.linspace(*ranges.c_range, c_count):
        i = band_indices(rig, k, cc, ranges.f_low, ranges.f_high)
        ax.plot((i.rms_a - lo_a) / (hi_a - lo_a), (i.avg_p - lo_p) / (hi_p - lo_p), "k--",
                lw=0.7)
    for goal, marker in (("comfort", "o"), ("power", "s")):
        try:
            best = harmonic_global_optimum(rig, goal, ranges, bounce_limit)
        except InputError:      # no design in the box meets the bounce limit: no marker
            continue
        ax.plot((best.rms_a - lo_a) / (hi_a - lo_a), (best.avg_p - lo_p) / (hi_p - lo_p),
                marker, color="red", ms=8, mfc="none", mew=2,
                label=f"{goal} optimum: k = {best.k:.0f} N/m, c = {best.c:.0f} N·s/m")
    ax.plot([], [], "k-", label="constant k (c varies)")
    ax.plot([], [], "k--", label="constant c (k varies)")
    ax.fill([], [], color="0.85", label=f"feasible: max λ ≤ {bounce_limit:g}")
    ax.set_xlabel(r"normalised $\overline{RMS_a}$ (eq. 26)")
    ax.set_ylabel(r"normalised $\overline{AVG_p}$ (eq. 35)")
    ax.set_title(f"Design chart, {ranges.f_low:g}-{ranges.f_high:g} Hz "
                 f"(contours: max λ, eq. 37)", fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.2)
    fig.tight_layout()
    return _save(fig, path)


def local_optimum_chart(rig, path, goal="comfort", ranges=None, k_count=8, dense=300):
    """Figs. 3.3 (comfort) and 3.4 (power): the index vs c per k with the local optima."""
    chart_format(path)
    plt = _pyplot()
    ranges = ranges or harmonic_ranges(rig)
    c = np.linspace(*ranges.c_range, dense)
    ks = harmonic_spring_constants(ranges, k_count)
    ind = band_indices(rig, ks[:, None], c[None, :], ranges.f_low, ranges.f_high)
    values = ind.rms_a if goal == "comfort" else ind.avg_p
    lo, hi = values.min(), values.max()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for row, kk in zip(values, ks):
        line, = ax.plot(c, (row - lo) / (hi - lo), lw=1, label=f"k = {kk:.0f} N/m")
        opt = harmonic_local_optimum(rig, kk, ranges)
        v = opt.comfort_rms_a if goal == "comfort" else opt.power_avg_p
        ax.plot(getattr(opt, f"{goal}_c"), (v - lo) / (hi - lo), "o", color=line.get_color())
    ax.set_xlabel("electrical damping c (N·s/m)")
    ax.set_ylabel(r"$\overline{RMS_a}$" if goal == "comfort" else r"$\overline{AVG_p}$")
    ax.set_title("Local optimisation for " + ("ride comfort (eq. 38)" if goal == "comfort"
                                               else "power generation (eq. 39)"), fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.2)
    fig.tight_layout()
    return _save(fig, path)


def index_vs_damping_chart(rig, path, goal="comfort", ranges=None, loads=(490, 60, 40, 10)):
    """Figs. 3.5 (RMS_a) and 3.6 (AVG_p) vs damping at the rig's k, normalised."""
    chart_format(path)
    plt = _pyplot()
    ranges = ranges or harmonic_ranges(rig)
    c = np.linspace(*ranges.c_range, 400)
    ind = band_indices(rig, rig.spring_constant, c, ranges.f_low, ranges.f_high)
    values = ind.rms_a if goal == "comfort" else ind.avg_p
    fig, ax = plt.subplots(figsize=(6.5, 4))
    lo, hi = values.min(), values.max()
    ax.plot(c, (values - lo) / (hi - lo), label="symsusp (exact band integral)")
    for R in loads:
        cc = float(rig.electrical_damping(R))
        if ranges.c_range[0] <= cc <= ranges.c_range[1]:
            v = band_indices(rig, rig.spring_constant, cc, ranges.f_low, ranges.f_high)
            vv = float(v.rms_a if goal == "comfort" else v.avg_p)
            ax.plot(cc, (vv - lo) / (hi - lo), "o", mfc="none")
            ax.annotate(f"{R:g} Ω", (cc, (vv - lo) / (hi - lo)), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("electrical damping c (N·s/m)")
    ax.set_ylabel(r"normalised $RMS_a$ (eq. 26)" if goal == "comfort"
                  else r"normalised $AVG_p$ (eq. 35)")
    ax.set_title(f"k = {rig.spring_constant:.0f} N/m, {ranges.f_low:g}-{ranges.f_high:g} Hz",
                 fontsize=10)
    ax.grid(alpha=0.2)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def time_response_chart(rig, path, frequencies=(5.0, 8.0), amplitude=0.01,
                        load_resistance=490.0):
    """Fig. 2.7: stroke and absolute acceleration at 5 and 8 Hz (steady state, from rest)."""
    chart_format(path)
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(frequencies), figsize=(9, 5.5), squeeze=False)
    for col, f in enumerate(frequencies):
        r = time_response(rig, f, amplitude, load_resistance, periods=8)
        for row, (ss, tr, label) in enumerate((
                (r.stroke_steady * 1e3, r.stroke_transient * 1e3, "relative displacement z (mm)"),
                (r.acceleration_steady, r.acceleration_transient,
                 "absolute acceleration ẍ (m/s²)"))):
            ax = axes[row, col]
            ax.plot(r.time, tr, color="tab:blue", lw=0.9, label="from rest (solve_ivp)")
            ax.plot(r.time, ss, color="tab:red", lw=0.9, ls="--", label="steady state (exact)")
            ax.set_ylabel(label, fontsize=8)
            ax.grid(alpha=0.2)
            if row == 0:
                ax.set_title(f"{f:g} Hz, Y = {amplitude * 1e3:g} mm, R_load = "
                             f"{load_resistance:g} Ω", fontsize=9)
            if row == 1:
                ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def frequency_response_chart(rig, path, amplitude=0.01, loads=None):
    """Fig. 2.8: stroke, absolute acceleration and average power, 2-9 Hz, per load."""
    chart_format(path)
    plt = _pyplot()
    sweep = frequency_sweep(rig, amplitude=amplitude) if loads is None else \
        frequency_sweep(rig, loads, amplitude=amplitude)
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    for i, R in enumerate(sweep.load_resistance):
        axes[0].plot(sweep.frequency, sweep.relative_displacement[i] * 1e3, lw=1,
                     label=f"{R:g} Ω")
        axes[1].plot(sweep.frequency, sweep.absolute_acceleration[i], lw=1)
        axes[2].plot(sweep.frequency, sweep.average_power[i], lw=1)
    for ax, lab in zip(axes, ("relative displacement |Z| (mm)", "absolute acceleration "
                              "|Ẍ| (m/s²)", "average power (W)")):
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.2)
    axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle(f"Steady-state amplitudes, Y = {amplitude * 1e3:g} mm", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def efficiency_chart(rig, path, load_resistance=30.0, amplitude=0.01,
                     converter_efficiency=1.0):
    """Fig. 2.9 style: η_mech, E_f/E_all and η = η_mech η_elec over 5-9 Hz."""
    chart_format(path)
    plt = _pyplot()
    f = np.linspace(5.0, 9.0, 81)
    e = energy_balance(rig, f, load_resistance, amplitude, converter_efficiency)
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(f, 100 * e.mechanical_efficiency, label="η_mech = E_c/E_all (eq. 19)")
    ax.plot(f, 100 * e.viscous_loss_ratio, label="E_f/E_all (viscous loss)")
    ax.plot(f, 100 * e.oscillation / e.total, label="E_k/E_all (oscillation)")
    ax.plot(f, 100 * e.efficiency, "--",
            label=f"η = η_mech η_gen η_s (η_gen = {e.generator_efficiency:.2f}, "
                  f"η_s = {converter_efficiency:g})")
    ax.set_xlabel("excitation frequency (Hz)")
    ax.set_ylabel("share of E_all (%)")
    ax.set_title(f"R_load = {load_resistance:g} Ω, Y = {amplitude * 1e3:g} mm", fontsize=10)
    ax.grid(alpha=0.2)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


#: Figure key -> (drawing function, keyword arguments, thesis figure).
FIGURES = {
    "3.2": (design_chart, {}, "Fig. 3.2"),
    "3.3": (local_optimum_chart, {"goal": "comfort"}, "Fig. 3.3"),
    "3.4": (local_optimum_chart, {"goal": "power"}, "Fig. 3.4"),
    "3.5": (index_vs_damping_chart, {"goal": "comfort"}, "Fig. 3.5"),
    "3.6": (index_vs_damping_chart, {"goal": "power"}, "Fig. 3.6"),
    "2.7": (time_response_chart, {}, "Fig. 2.7"),
    "2.8": (frequency_response_chart, {}, "Fig. 2.8"),
    "2.9": (efficiency_chart, {}, "Fig. 2.9"),
}


def draw(figure, rig, path, **kwargs):
    """Draw thesis figure ``figure`` (a key of :data:`FIGURES`) into ``path``."""
    if figure not in FIGURES:
        raise InputError(f"--figure {figure!r} is not one of {', '.join(FIGURES)}")
    fn, defaults, _ = FIGURES[figure]
    return fn(rig, path, **{**defaults, **kwargs})


__all__ = ["FIGURES", "chart_format", "design_chart", "draw", "efficiency_chart",
           "frequency_response_chart", "index_vs_damping_chart", "local_optimum_chart",
           "time_response_chart"]
