"""Figures of the electromechanical damper (Ch. 2)."""

from __future__ import annotations

import numpy as np

from symsusp.plotting import pyplot, save_figure


def damping_ratio_chart(rig, path, load_resistances=None, thesis_points=None):
    """Fig. 2.6: damping ratio ζ_eq vs load resistance (eqs. 14, 16, 18).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    path : path
        Output file (format from the suffix), written atomically.
    load_resistances : array_like, optional
        R_load grid, Ω (default 5-500 Ω).
    thesis_points : (R_load, ζ) arrays, optional
        Printed points to overlay (the thesis' Table 2.2, for the thesis rig only).
    """
    plt = pyplot()
    R = np.linspace(5, 500, 400) if load_resistances is None else np.asarray(load_resistances)
    zeta = rig.equivalent(rig.electrical_damping(R)).damping_ratio
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(R, zeta, label="symsusp (eqs. 14, 16, 18)")
    if thesis_points is not None:
        ax.plot(*thesis_points, "o", mfc="none", label="thesis Table 2.2")
    ax.set_xlabel("load resistance $R_{load}$ (Ω)")
    ax.set_ylabel("damping ratio $\\zeta_{eq}$")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return save_figure(fig, path)
