"""Independent reference for the damper: the component laws solved numerically."""

from __future__ import annotations

import math

import numpy as np


def solve_component_laws(rig, load_resistance, zdot, zddot):
    """Solve eqs. 1, 2, 4, 5, 7, 9 as a linear system at one operating point.

    Independent of the SymPy elimination: the same laws assembled as a matrix in the
    unknowns (E_m, I, τ_i, τ_b, F_b) and solved with LAPACK.

    Parameters
    ----------
    rig : Rig
        The rig parameters (SI units).
    load_resistance : float
        R_load, Ω.
    zdot, zddot : float
        Stroke velocity ż (m/s) and acceleration z̈ (m/s²).

    Returns
    -------
    numpy.ndarray
        ``[E_m (V), I (A), τ_i (N·m), τ_b (N·m), F_b (N)]``.
    """
    d = rig.screw_lead / (2 * math.pi)
    thd = zdot / (d * rig.screw_efficiency)
    thdd = zddot / (d * rig.screw_efficiency)
    kg, eg = rig.gear_ratio, rig.gearhead_efficiency
    A = np.array([
        [1, 0, 0, 0, 0],                                        # eq. 1
        [-1, rig.internal_resistance + load_resistance, 0, 0, 0],  # eq. 2
        [0, -rig.torque_constant, 1, 0, 0],                     # eq. 4
        [0, 0, -1, 1 / (kg * eg), 0],                           # eq. 7
        [0, 0, 0, 1, -d * rig.screw_efficiency],                # eq. 9
    ], dtype=float)
    b = np.array([
        rig.back_emf_constant * kg * eg * thd,
        0.0,
        0.0,
        rig.motor_inertia * kg * eg * thdd
        + (rig.gearhead_inertia + rig.screw_inertia) * thdd / (kg * eg),
        0.0,
    ])
    return np.linalg.solve(A, b)
