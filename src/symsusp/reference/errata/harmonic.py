"""Errata evidence for Ch. 2.3-3: the printed eqs. 24-37 against the derived harmonic
analysis and the independent state-space numerics of :mod:`symsusp.reference.harmonic`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.result import Result
from symsusp.generated import damper as _damper
from symsusp.harmonic import analysis as H
from symsusp.harmonic.optimize import harmonic_ranges
from symsusp.reference import harmonic as ref

#: Load resistance of the printed-form comparisons, Ω.
LOAD_RESISTANCE = 40.0
#: Back-EMF to torque constant ratio of the rig on which k_e ≠ k_t shows (eqs. 27-30).
EMF_RATIO = 1.3


def _machine_constant(rig):
    """k_e k_t k_g² η_g² / (d² η_b²), N·s·Ω/m (c = K/(R_int + R_load))."""
    d = rig.screw_lead / (2 * math.pi)
    return (rig.back_emf_constant * rig.torque_constant * rig.gear_ratio**2
            * rig.gearhead_efficiency**2 / (d**2 * rig.screw_efficiency**2))


@dataclass(frozen=True)
class HarmonicErrata(Result):
    """Printed eqs. 24-37 vs the derivation (relative differences are dimensionless).

    Attributes
    ----------
    acceleration_derived, acceleration_printed : float
        Eq. 24: worst relative difference of the derived / printed a(ω) from the
        state-space |Ẍ/Y| at 40 Ω over 2-9 Hz (200 frequencies).
    rms_acceleration_printed, rms_acceleration : float
        RMS_a (1/s²) of the printed eq. 24 (trapezoid over the 200 frequencies) and the
        exact band index.
    stroke_velocity : float
        Eq. 32 as printed vs the state-space |Ż/Y|.
    stroke : float
        Eq. 37 as printed vs the state-space |Z/Y|.
    current : float
        Eq. 27 as printed vs the derived current on a rig with k_e = 1.3 k_t.
    power_second_form : float
        Eq. 28's second form vs I² R_load on that rig.
    power_eq30 : float
        Eq. 30 as printed vs I² R_load on that rig.
    load_round_trip : float
        Eq. 29: R_load → c → R_load round trip.
    harvesting_coefficient : float
        Eq. 30's c_h as printed vs the derived c_h on the rig itself.
    band_mean_square : float
        Eq. 25: exact E[a²] over the band vs quadrature, 40 Ω.
    band_power : float
        Eq. 34: exact AVG_p vs quadrature, 40 Ω.
    normalised_min, normalised_max : float
        Eqs. 26, 35: extremes of the normalised RMS_a on the 120 × 120 design grid.
    average_power : float
        Eq. 31: ½ c_h |Ż|² vs the time average of c_h ż² over a steady cycle (solve_ivp,
        5 Hz, 40 Ω).
    power_eq33 : float
        Eq. 33 as printed vs ½ (I² R_load/ż²) |Ż/Y|², 40 Ω, 2-9 Hz (worst).
    """

    acceleration_derived: float
    acceleration_printed: float
    rms_acceleration_printed: float
    rms_acceleration: float
    stroke_velocity: float
    stroke: float
    current: float
    power_second_form: float
    power_eq30: float
    load_round_trip: float
    harvesting_coefficient: float
    band_mean_square: float
    band_power: float
    normalised_min: float
    normalised_max: float
    average_power: float
    power_eq33: float


def harmonic_errata(rig, amplitude=0.01) -> HarmonicErrata:
    """Evaluate the printed eqs. 24-37 and compare with the derivation on ``rig``.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (SI units).
    amplitude : float
        Base amplitude Y of the steady-cycle comparison (eq. 31), m.

    Returns
    -------
    HarmonicErrata
    """
    c = float(rig.electrical_damping(LOAD_RESISTANCE))
    m, mi, k, c_eq = ref.plant(rig, rig.spring_constant, c)
    m_eq = m + mi
    w = np.linspace(4 * math.pi, 18 * math.pi, 200)
    ss = ref.frequency_response(m, mi, k, c_eq, w)
    den = np.sqrt((k - m_eq * w**2)**2 + c_eq**2 * w**2)
    a_true = np.abs(ss.acceleration)
    a_printed = (m / m_eq) * w**2 * np.sqrt(k**2 + c_eq**2 * w**2) / den
    a_derived = H.transmissibilities(rig, w, c).acceleration
    v_printed = m * w**3 / den
    lam_printed = m * w**2 / den

    # eqs. 27-30 on a rig with k_e ≠ k_t (the printed forms assume k_e = k_t)
    odd = rig.replace(back_emf_constant=EMF_RATIO * rig.torque_constant)
    R = LOAD_RESISTANCE
    d = odd.screw_lead / (2 * math.pi)
    zdot = 0.3
    er = odd.call(_damper.electrical_response, load_resistance=R, zdot=zdot)
    I_printed = odd.back_emf_constant * odd.gear_ratio * odd.gearhead_efficiency * zdot / (
        (odd.internal_resistance + R) * d * odd.screw_efficiency)
    c_odd = float(odd.electrical_damping(R))
    P_second = R / (odd.internal_resistance + R) * c_odd * zdot**2
    K = _machine_constant(odd)
    P30 = (c_odd - c_odd**2 * odd.internal_resistance / K) * zdot**2
    R29 = K / c_odd - odd.internal_resistance
    c_h = float(rig.harvesting_coefficient(c))
    K_def = _machine_constant(rig)
    err_default = abs(c_h / (c - c**2 * rig.internal_resistance * (rig.screw_lead / (
        2 * math.pi))**2 * rig.screw_efficiency**2 / (rig.back_emf_constant * rig.torque_constant
        * rig.gear_ratio**2 * rig.gearhead_efficiency**2)) - 1)

    q = ref.band_indices_quad(m, mi, k, c_eq, c_h, 4 * math.pi, 18 * math.pi)
    ind = H.band_indices(rig, None, c)
    ranges = harmonic_ranges(rig)
    grid = H.band_indices(rig, np.linspace(*ranges.k_range, 120)[:, None],
                          np.linspace(*ranges.c_range, 120)[None, :])
    norm = H.normalise(grid.rms_a)
    w5 = 2 * math.pi * 5.0
    cyc = ref.cycle_energies_ivp(m, mi, k, c, rig.inherent_damping, w5, amplitude)
    p_avg_ivp = c_h / c * cyc.electrical / (2 * math.pi / w5)
    v5 = abs(ref.frequency_response(m, mi, k, c_eq, w5).stroke_velocity[0]) * amplitude
    # printed eq. 33 vs ½ (I² R_load/ż²) |Ż/Y|² (I from the component laws, state-space Ż)
    p_printed = (c - c**2 * rig.internal_resistance / K_def) * m**2 * w**6 / (2 * den**2)
    er40 = rig.call(_damper.electrical_response, load_resistance=LOAD_RESISTANCE, zdot=1.0)
    p_true = 0.5 * float(er40.power) * np.abs(ss.stroke_velocity)**2
    return HarmonicErrata(
        acceleration_derived=float(np.max(np.abs(a_derived / a_true - 1))),
        acceleration_printed=float(np.max(np.abs(a_printed / a_true - 1))),
        rms_acceleration_printed=math.sqrt(np.trapezoid(a_printed**2, w) / (w[-1] - w[0])),
        rms_acceleration=float(ind.rms_a),
        stroke_velocity=float(np.max(np.abs(v_printed / np.abs(ss.stroke_velocity) - 1))),
        stroke=float(np.max(np.abs(lam_printed / np.abs(ss.stroke) - 1))),
        current=abs(I_printed / float(er.current) - 1),
        power_second_form=abs(P_second / float(er.power) - 1),
        power_eq30=abs(P30 / float(er.power) - 1),
        load_round_trip=abs(R29 / R - 1),
        harvesting_coefficient=err_default,
        band_mean_square=abs(float(ind.rms_a)**2 / q.mean_a2 - 1),
        band_power=abs(float(ind.avg_p) / q.avg_p - 1),
        normalised_min=float(norm.min()), normalised_max=float(norm.max()),
        average_power=abs(0.5 * c_h * v5**2 / p_avg_ivp - 1),
        power_eq33=float(np.max(np.abs(p_printed / p_true - 1))))


__all__ = ["EMF_RATIO", "HarmonicErrata", "LOAD_RESISTANCE", "harmonic_errata"]
