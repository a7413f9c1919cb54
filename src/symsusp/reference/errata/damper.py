"""Errata evidence for Ch. 2: the printed eqs. 10, 14, 16, 18 against the derived damper."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.result import Result
from symsusp.reference.damper import solve_component_laws

#: Rig fields scaled by a factor in [0.5, 2] for the random rigs of :func:`damper_errata`.
SCALED_FIELDS = ("sprung_mass", "spring_constant", "motor_inertia", "torque_constant",
                 "back_emf_constant", "internal_resistance", "gear_ratio", "screw_lead")


def printed_damper_forms(rig, load_resistance):
    """The thesis' eqs. 14, 16 and 18 evaluated as printed.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (SI units).
    load_resistance : float
        R_load, Ω.

    Returns
    -------
    c, inertance, damping_ratio : float
        Electrical damping c (N·s/m, eq. 14), inertance m' (kg, eq. 16) and equivalent
        damping ratio ζ_eq (dimensionless, eq. 18).
    """
    d = rig.screw_lead / (2 * math.pi)
    num = rig.back_emf_constant * rig.torque_constant * rig.gear_ratio**2 \
        * rig.gearhead_efficiency**2
    c = num / ((rig.internal_resistance + load_resistance) * d**2 * rig.screw_efficiency**2)
    m_prime = (rig.motor_inertia * rig.gear_ratio**2 * rig.gearhead_efficiency**2
               + rig.gearhead_inertia + rig.screw_inertia) / (d**2 * rig.screw_efficiency**2)
    zeta = (rig.inherent_damping + c) / (2 * np.sqrt(rig.spring_constant
                                                     * (rig.sprung_mass + m_prime)))
    return c, m_prime, zeta


def random_rigs(rig, n, rng):
    """``n`` rigs around ``rig``: :data:`SCALED_FIELDS` scaled by U(0.5, 2), efficiencies
    U(0.5, 1)."""
    def scale():
        return rng.uniform(0.5, 2.0)
    return [rig.replace(**{f: getattr(rig, f) * scale() for f in SCALED_FIELDS},
                        gearhead_efficiency=rng.uniform(0.5, 1.0),
                        screw_efficiency=rng.uniform(0.5, 1.0))
            for _ in range(n)]


@dataclass(frozen=True)
class DamperErrata(Result):
    """Worst relative differences, printed or numerical vs derived, over random rigs.

    Attributes
    ----------
    points : int
        Random rigs (one random R_load, ż, z̈ each).
    force : float
        Eq. 10: derived F_b = c ż + m' z̈ vs a numerical linear solve of the component
        laws (dimensionless).
    electrical_damping : float
        Eq. 14 as printed vs the derived c (dimensionless).
    inertance : float
        Eq. 16 as printed vs the derived m' (dimensionless).
    damping_ratio : float
        Eq. 18 as printed vs the derived ζ_eq (dimensionless).
    """

    points: int
    force: float
    electrical_damping: float
    inertance: float
    damping_ratio: float


def damper_errata(rig, rng, points=200) -> DamperErrata:
    """Eqs. 10, 14, 16, 18 at ``points`` random rigs around ``rig``.

    Per rig: R_load ~ U(0, 1000) Ω, ż ~ U(−1, 1) m/s, z̈ ~ U(−50, 50) m/s² (drawn from
    ``rng`` after the rigs, in this order).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        Centre of the random rigs.
    rng : numpy.random.Generator
        Source of the random points.
    points : int
        Number of random rigs.

    Returns
    -------
    DamperErrata
    """
    worst = {"force": 0.0, "electrical_damping": 0.0, "inertance": 0.0,
             "damping_ratio": 0.0}
    for r in random_rigs(rig, points, rng):
        R = rng.uniform(0, 1000)
        c_p, m_p, z_p = printed_damper_forms(r, R)
        c = float(r.electrical_damping(R))
        eq = r.equivalent(c)
        worst["electrical_damping"] = max(worst["electrical_damping"], abs(c / c_p - 1))
        worst["inertance"] = max(worst["inertance"], abs(r.inertance / m_p - 1))
        worst["damping_ratio"] = max(worst["damping_ratio"], abs(eq.damping_ratio / z_p - 1))
        zd, zdd = rng.uniform(-1, 1), rng.uniform(-50, 50)
        f_solve = solve_component_laws(r, R, zd, zdd)[4]
        f_kernel = c * zd + r.inertance * zdd
        worst["force"] = max(worst["force"],
                             abs(f_kernel - f_solve) / max(abs(f_solve), 1e-300))
    return DamperErrata(points=points, **{k: float(v) for k, v in worst.items()})


__all__ = ["DamperErrata", "SCALED_FIELDS", "damper_errata", "printed_damper_forms",
           "random_rigs"]
