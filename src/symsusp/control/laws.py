"""The control laws of thesis Ch. 6 as piecewise-linear damper forces.

Every law sets the electrical damper force F_d as one of at most four linear forms
F_d = α z + β ż + γ ẏ ("modes"), chosen by the sign of a switching product:

=====  ===========================  ====================================================
mode   name                         used for
=====  ===========================  ====================================================
0      on                           ẋ(ẋ-ẏ) ≥ 0 (skyhook family), (x-y)(ẋ-ẏ) ≤ 0 (R-S)
1      off                          the opposite sign (continuous skyhook: also c < c_min)
2      on, clipped at c_max         continuous skyhook only (eq. 178)
3      off, not funded              self-powered only: the battery cannot pay the step
=====  ===========================  ====================================================

:func:`select_modes` is vectorised over members and time (``numpy.where``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_choice, require_range

ON, OFF, CLIP, UNFUNDED = 0, 1, 2, 3
N_MODES = 4

STRATEGIES = ("passive", "skyhook-active", "skyhook-continuous", "skyhook-onoff",
              "rakheja-sankar", "rakheja-sankar-onoff", "modified-skyhook",
              "modified-skyhook-zero", "self-powered")
"""Strategy names (CLI spelling). ``modified-skyhook`` is eq. 182 with the negative force
(externally powered), ``modified-skyhook-zero`` the zero-force alternative."""

THESIS_EQ = {"passive": "42-43", "skyhook-active": "174", "skyhook-continuous": "178",
             "skyhook-onoff": "179", "rakheja-sankar": "180", "rakheja-sankar-onoff": "181",
             "modified-skyhook": "182 (negative force)", "modified-skyhook-zero":
             "182 (zero force)", "self-powered": "186-190, Fig. 6.8"}

WH = 3600.0  # J per W·h


@dataclass(frozen=True)
class ControlParameters:
    """Damping levels and battery of the controlled damper (SI units).

    Parameters
    ----------
    passive_damping : float
        Electrical damping c of the passive damper, N·s/m (c(R_load)).
    skyhook_damping : float
        c_sky, N·s/m (thesis: c(40 Ω)).
    minimum_damping, maximum_damping : float
        c_min, c_max of the semi-active laws, N·s/m (thesis: 0 and c_sky).
    spring_constant : float
        k, N/m (the Rakheja-Sankar force cancels k z).
    battery_capacity : float
        Self-powered battery capacity, J (thesis 24 kWh).
    initial_energy : float
        Energy stored at t = 0, J (thesis 0: fully discharged).
    """

    passive_damping: float
    skyhook_damping: float
    minimum_damping: float
    maximum_damping: float
    spring_constant: float
    battery_capacity: float = 24e3 * WH
    initial_energy: float = 0.0

    def __post_init__(self):
        for name in ("passive_damping", "skyhook_damping", "minimum_damping",
                     "maximum_damping"):
            require_range(name, getattr(self, name), 0.0, math.inf, low_open=False,
                          high_open=True, unit="N·s/m")
        if self.minimum_damping > self.maximum_damping:
            raise InputError(f"minimum_damping c_min = {self.minimum_damping:g} N·s/m must "
                             f"not exceed maximum_damping c_max = {self.maximum_damping:g} "
                             "N·s/m; allowed range [0, c_max]")
        require_range("battery_capacity", self.battery_capacity, 0.0, math.inf,
                      high_open=True, unit="J")
        require_range("initial_energy", self.initial_energy, 0.0, self.battery_capacity,
                      low_open=False, unit="J (0 to the battery capacity)")


@dataclass(frozen=True)
class LawTable:
    """One member's law: gains (N_MODES, 3) of (α, β, γ) and the selection flags."""

    strategy: str
    gains: np.ndarray
    skyhook_weight: float     # weight of ẋ ż in the switching product
    rs_weight: float          # weight of z ż
    continuous: bool
    self_powered: bool
    skyhook_damping: float
    minimum_damping: float
    maximum_damping: float
    battery_capacity: float   # inf for externally powered strategies
    initial_energy: float


def law_table(strategy: str, p: ControlParameters) -> LawTable:
    """The mode gains and switching flags of ``strategy`` for parameters ``p``."""
    require_choice("strategy", strategy, STRATEGIES)
    cs, cmin, cmax, c = (p.skyhook_damping, p.minimum_damping, p.maximum_damping,
                         p.passive_damping)
    g = np.zeros((N_MODES, 3))
    sky, rs, cont, sp = 0.0, 0.0, False, False

    def velocity(*betas):
        for mode, b in enumerate(betas):
            g[mode] = (0.0, b, 0.0)

    if strategy == "passive":
        velocity(c, c, c, c)
    elif strategy == "skyhook-active":
        g[:] = (0.0, cs, cs)                       # F = c_sky ẋ = c_sky (ż + ẏ)
    elif strategy == "skyhook-continuous":
        g[ON] = (0.0, cs, cs)
        g[OFF] = g[UNFUNDED] = (0.0, cmin, 0.0)
        g[CLIP] = (0.0, cmax, 0.0)
        sky, cont = 1.0, True
    elif strategy == "skyhook-onoff":
        velocity(cmax, cmin, cmax, cmin)
        sky = 1.0
    elif strategy == "rakheja-sankar":
        g[ON] = g[CLIP] = (-p.spring_constant, 0.0, 0.0)   # F = -k z
        rs = -1.0
    elif strategy == "rakheja-sankar-onoff":
        velocity(cmax, cmin, cmax, cmin)
        rs = -1.0
    elif strategy == "modified-skyhook":
        velocity(cs, -cs, cs, -cs)
        sky = 1.0
    elif strategy == "modified-skyhook-zero":
        velocity(cs, 0.0, cs, 0.0)
        sky = 1.0
    elif strategy == "self-powered":
        velocity(cs, -cs, cs, 0.0)
        sky, sp = 1.0, True
    cap = p.battery_capacity if sp else math.inf
    return LawTable(strategy, g, sky, rs, cont, sp, cs, cmin, cmax, cap, p.initial_energy)


def select_modes(laws, z, zdot, ydot, funded):
    """The mode each member's law selects at the given states.

    Parameters
    ----------
    laws : dict of numpy.ndarray
        Per-member columns (shape (B, 1)): ``skyhook_weight``, ``rs_weight``,
        ``continuous``, ``self_powered``, ``c_sky``, ``c_min``, ``c_max``.
    z, zdot, ydot : numpy.ndarray
        Stroke (m), stroke velocity (m/s), base velocity (m/s), shape (B, K).
    funded : numpy.ndarray of bool
        Whether the battery can pay one step of the negative force, shape (B, K).

    Returns
    -------
    numpy.ndarray of int, shape (B, K)
    """
    xdot = zdot + ydot
    product = laws["skyhook_weight"] * (xdot * zdot) + laws["rs_weight"] * (z * zdot)
    on = product >= 0
    if laws.get("any_continuous", True):
        demand = laws["c_sky"] * xdot * zdot            # c_sky ẋ ż against c ż²
        zz = zdot * zdot
        clip_hi = laws["continuous"] & ((demand > laws["c_max"] * zz)
                                        | ((zdot == 0) & (xdot != 0)))
        clip_lo = laws["continuous"] & (demand < laws["c_min"] * zz)
        on_mode = np.where(clip_hi, CLIP, np.where(clip_lo, OFF, ON))
    else:
        on_mode = ON
    if laws.get("any_self_powered", True):
        off_mode = np.where(laws["self_powered"] & ~funded, UNFUNDED, OFF)
    else:
        off_mode = OFF
    return np.where(on, on_mode, off_mode)


def law_columns(tables):
    """Stack the selection flags of several :class:`LawTable` into (B, 1) columns."""
    col = lambda v, dt=float: np.array(v, dtype=dt)[:, None]  # noqa: E731
    return {
        "any_continuous": any(t.continuous for t in tables),
        "any_self_powered": any(t.self_powered for t in tables),
        "skyhook_weight": col([t.skyhook_weight for t in tables]),
        "rs_weight": col([t.rs_weight for t in tables]),
        "continuous": col([t.continuous for t in tables], bool),
        "self_powered": col([t.self_powered for t in tables], bool),
        "c_sky": col([t.skyhook_damping for t in tables]),
        "c_min": col([t.minimum_damping for t in tables]),
        "c_max": col([t.maximum_damping for t in tables]),
    }
