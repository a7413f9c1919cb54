"""Errata evidence for Ch. 5: the printed piecewise spring (eqs. 130, 134), the printed
steady phase (eq. 163) against the derived one and harmonic balance, and the physical
spring vs synthesised inductor order (Sec. 5.3)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.result import Result
from symsusp.generated import piecewise as _gp
from symsusp.nonlinear import duffing as _duffing
from symsusp.nonlinear import piecewise as _piecewise

#: (α_N A/Wb³, Y m, f Hz) of the Sec. 5.3 spring vs inductor cases (R_load = 490 Ω).
POWER_CASES = ((0.05, 0.004, 4.0), (0.3, 0.004, 4.5), (1.0, 0.006, 5.0), (0.3, 0.002, 3.0))


@dataclass(frozen=True)
class PiecewisePrintedForms(Result):
    """Eqs. 130 and 134 as printed vs derived on the piecewise rig.

    Attributes
    ----------
    clearance : float
        x_d of the eq. 130 comparison, m.
    force_printed : float
        Eq. 130's third branch at x = −x_d/2 (where the middle branch holds), N.
    force_derived : float
        k1 · (−x_d/2), N.
    restoring_printed : float
        Eq. 134's g1/m_eq at z = Δ/2, m/s².
    restoring_derived : float
        ω1² Δ/2, m/s².
    restoring_jump : float
        The jump of the printed g1 at z = Δ, m/s² (g of eq. 132 is continuous).
    """

    clearance: float
    force_printed: float
    force_derived: float
    restoring_printed: float
    restoring_derived: float
    restoring_jump: float


def piecewise_printed_forms(pr, clearance=0.004) -> PiecewisePrintedForms:
    """Evaluate eqs. 130 and 134 as printed on ``pr``.

    Parameters
    ----------
    pr : symsusp.nonlinear.piecewise.PiecewiseRig
        The piecewise rig (k1, k2 in N/m, gap Δ in m, m_eq in kg).
    clearance : float
        x_d of eq. 130, m.

    Returns
    -------
    PiecewisePrintedForms
    """
    z_half = pr.gap / 2
    k1, k2, m_eq = pr.first_stiffness, pr.second_stiffness, pr.equivalent_mass
    xd = clearance
    return PiecewisePrintedForms(
        clearance=xd, force_printed=(k1 + k2) * (-xd / 2) + k2 * xd,
        force_derived=k1 * -xd / 2, restoring_printed=(k1 + k2) / m_eq * z_half,
        restoring_derived=k1 / m_eq * z_half,
        restoring_jump=(k1 + k2) / m_eq * pr.gap - ((k1 + k2) / m_eq * pr.gap
                                                    - k2 / m_eq * pr.gap))


@dataclass(frozen=True)
class Phase163Erratum(Result):
    """Eq. 163 at the first engaged averaging state (4-10 Hz) where the printed
    arctangent and the derived phase differ by more than 1 rad.

    Attributes
    ----------
    frequency : float
        Excitation frequency, Hz.
    frequency_ratio : float
        ω01 (dimensionless).
    amplitude : float
        Averaging amplitude a (dimensionless).
    printed, derived, harmonic_balance : float
        Steady phase β from eq. 163 as printed, from the derivation
        (generated ``steady_phase``) and from harmonic balance, rad.
    """

    frequency: float
    frequency_ratio: float
    amplitude: float
    printed: float
    derived: float
    harmonic_balance: float


def phase_163_erratum(pr, frequencies=None) -> Phase163Erratum | None:
    """Printed vs derived vs harmonic-balance steady phase (eq. 163) on ``pr``.

    Parameters
    ----------
    pr : symsusp.nonlinear.piecewise.PiecewiseRig
        The piecewise rig.
    frequencies : numpy.ndarray, optional
        Frequencies searched, Hz (default 4-10 Hz, 121 points).

    Returns
    -------
    Phase163Erratum or None
        None when no engaged steady state with cos β < 0 is in the band.
    """
    # a steady state above resonance (cos β < 0) where the printed arctangent
    # and the quadrant-correct phase differ; the HB phase is the independent reference
    f_e = np.linspace(4.0, 10.0, 121) if frequencies is None else np.asarray(frequencies)
    sw = _piecewise.hb_sweeps(pr, f_e)
    z1, rho, w21, dl = pr.ratios()
    amp_e, _ = _piecewise.averaging_sweeps(pr, f_e)
    w_e = pr.frequency_ratio(f_e)
    for j in range(len(f_e)):
        a_j, w_j = amp_e[j], w_e[j]
        if not a_j > dl * 1.01:
            continue
        phi0 = math.asin(dl / a_j)
        H1 = math.pi * w21**2 + math.pi - 2 * w21**2 * phi0
        H2 = -2 * dl * w21**2 * math.cos(phi0)
        printed = math.atan(2 * z1 * a_j * math.pi * w_j
                            / (a_j * math.pi * w_j**2 - a_j * H1 - H2))
        derived = float(_gp.steady_phase(amplitude=a_j, frequency_ratio=w_j,
                                         clearance_ratio=dl, damping_ratio=z1,
                                         mass_ratio=rho, stiffness_frequency_ratio=w21))
        if abs(printed - derived) > 1.0:
            guess = sw.branch.coefficients[int(np.argmin(np.abs(sw.branch.parameter - w_j)))]
            Xq, _ = sw.hb.solve(w_j, guess)
            beta_hb = math.atan2(Xq[0], Xq[1])  # u ≈ a sin(θ + β): a1 = a sinβ, b1 = a cosβ
            return Phase163Erratum(frequency=float(f_e[j]), frequency_ratio=float(w_j),
                                   amplitude=float(a_j), printed=printed, derived=derived,
                                   harmonic_balance=beta_hb)
    return None


@dataclass(frozen=True)
class SpringInductorOrder(Result):
    """Physical cubic spring vs synthesised inductor on computed periodic responses.

    Attributes
    ----------
    comparisons : tuple of symsusp.nonlinear.duffing.PowerComparison
        One per case of :data:`POWER_CASES`.
    worst_order : float
        max over the cases of (P_inductor − P_spring)/P_spring, clipped at 0
        (dimensionless; 0: the spring harvests at least as much in every case).
    """

    comparisons: tuple
    worst_order: float


def spring_inductor_order(rig, cases=POWER_CASES, load_resistance=490.0):
    """Sec. 5.3: average powers of both terminals at ``cases`` (α_N, Y, f).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig.
    cases : sequence of (float, float, float)
        α_N (A/Wb³), base amplitude Y (m), frequency (Hz).
    load_resistance : float
        R_load, Ω.

    Returns
    -------
    SpringInductorOrder
    """
    comparisons = tuple(_duffing.power_comparison(rig, alpha, load_resistance, Y, f)
                        for alpha, Y, f in cases)
    worst = max((r.inductor - r.spring) / r.spring for r in comparisons)
    return SpringInductorOrder(comparisons=comparisons, worst_order=max(float(worst), 0.0))


__all__ = ["POWER_CASES", "Phase163Erratum", "PiecewisePrintedForms", "SpringInductorOrder",
           "phase_163_erratum", "piecewise_printed_forms", "spring_inductor_order"]
