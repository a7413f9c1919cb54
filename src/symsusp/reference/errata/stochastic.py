"""Errata evidence for Ch. 4: the printed eqs. 46-72 against the derived spectral closed
forms, the rig's state-space model and a Welch estimate of the printed road generator.

The printed equations are transcribed here only to be compared with the derivation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.result import Result
from symsusp.generated import stochastic as _gen
from symsusp.roads import iso8608 as _road
from symsusp.stochastic import analysis as _st
from symsusp.stochastic.simulate import state_space

#: Spring constant (N/m) and electrical damping (N·s/m) of the transfer-function check.
TRANSFER_POINT = (25220.0, 500.0)


def printed_coefficients(rig, road, k, c):
    """Eq. 55 (A_0…A_5, B_0…B_4) and eq. 66 (C_0…C_3, D_2) as printed.

    Returns
    -------
    wc, A, B, C, D2
        Footprint cut-off ω_c (rad/s), the coefficient lists (SI units of the printed
        polynomials) and D_2 = m (kg).
    """
    wc = float(_road.tire_cutoff(road.speed, road.footprint))
    meq, ceq, mi = rig.sprung_mass + rig.inertance, rig.inherent_damping + c, rig.inertance
    A = [1892 * wc * k, 1892 * wc * ceq + (82.17 * wc + 1892) * k,
         1892 * wc * meq + (82.17 * wc + 1892) * ceq + (wc + 82.17) * k,
         (82.17 * wc + 1892) * meq + (wc + 82.17) * ceq + k, (wc + 82.17) * meq + ceq, meq]
    B = [0 * k, 546.1 * k, 546.1 * ceq + 86.51 * k, 546.1 * mi + 86.51 * ceq, 86.51 * mi]
    C = [wc * k, wc * ceq + k, wc * meq + ceq, meq]
    return wc, A, B, C, rig.sprung_mass


def printed_eq56(rig, road, k, c):
    """E[a²] of eq. 56 as printed (thesis normalisation), m²/s⁴."""
    wc, A, B, _, _ = printed_coefficients(rig, road, k, c)
    A0, A1, A2, A3, A4, A5 = A
    _, B1, B2, B3, B4 = B
    g0 = road.roughness * 0.01
    num = (A0 * B4**2 * (A0 * A3**2 + A1**2 * A4 - A0 * A1 * A5 - A1 * A2 * A3)
           + A0 * A5 * (2 * B2 * B4 - B3**2) * (A1 * A2 - A0 * A3)
           + A0 * A5 * (-2 * B1 * B3 + B2**2) * (A0 * A5 - A1 * A4)
           + A0 * A5 * (-B1**2) * (A3 * A4 - A2 * A5))
    den = A0 * A5 * (A0**2 * A5**2 - 2 * A0 * A1 * A4 * A5 - A0 * A2 * A3 * A5
                     + A1 * A2**2 * A5 + A1**2 * A4**2 + A0 * A3**2 * A4 - A1 * A2 * A3 * A4)
    return math.pi * g0 * road.speed * wc**2 * num / den


def printed_eq65_67(rig, road, k, c):
    """E[ż²] (m²/s², eq. 65) and E_P (W, eq. 67) as printed (thesis normalisation)."""
    wc, _, _, C, D2 = printed_coefficients(rig, road, k, c)
    C0, C1, C2, C3 = C
    g0 = road.roughness * 0.01
    e_v2 = math.pi * g0 * road.speed * wc**2 * (-C0 * C1 * D2**2) / (C0 * C3 * (C0 * C3 - C1 * C2))
    tau_c2 = c**2 / rig.maximum_damping          # c² d² η_b² R_int / (k_e k_t k_g² η_g²)
    e_p = (math.pi * g0 * road.speed * wc**2 * C0 * C1 * D2**2 * (tau_c2 - c)
           / (C0 * C3 * (C0 * C3 - C1 * C2)))
    return e_v2, e_p


def printed_eq70(rig, road, k, tau):
    """Eqs. 70-71 as printed, with τ given (complex arithmetic).

    Returns
    -------
    c_opt : complex
        Eq. 70 with the principal cube root ρ5, N·s/m.
    quartic : tuple of float
        (α, β, γ, δ, φ) of eq. 71, the quartic's coefficients from c⁴ down.
    c_alt : complex
        The same Ferrari root with the other sign of ρ6 (another branch of ρ5), N·s/m.
    """
    wc = float(_road.tire_cutoff(road.speed, road.footprint))
    meq, cf = rig.sprung_mass + rig.inertance, rig.inherent_damping
    g = wc**2 * meq + wc * cf + k
    alpha = wc**2 * tau
    beta = 2 * wc * tau * (wc**2 * meq + 2 * wc * cf + k)
    gamma = g * (4 * wc * cf * tau - wc + k * tau) + wc * (wc * cf**2 * tau + cf * k * tau + k)
    delta = -2 * cf * g * (wc - wc * cf * tau - k * tau)
    phi = -cf * g * (wc * cf + k)
    r1 = gamma**2 - 3 * beta * delta + 12 * alpha * phi
    r2 = (2 * gamma**3 - 9 * beta * gamma * delta + 27 * beta**2 * phi + 27 * alpha * delta**2
          - 72 * alpha * gamma * phi)
    r3 = (8 * alpha * gamma - 3 * beta**2) / (8 * alpha**2)
    r4 = (beta**3 - 4 * alpha * beta * gamma + 8 * alpha**2 * delta) / (8 * alpha**3)
    r5 = ((r2 + np.sqrt(complex(r2**2 - 4 * r1**3))) / 2) ** (1 / 3)
    r6 = 0.5 * np.sqrt(-2 / 3 * r3 + (r5 + r1 / r5) / (3 * alpha))
    c_opt = -beta / (4 * alpha) - r6 + 0.5 * np.sqrt(-4 * r6**2 - 2 * r3 + r4 / r6)
    c_alt = -beta / (4 * alpha) + r6 + 0.5 * np.sqrt(-4 * r6**2 - 2 * r3 - r4 / r6)
    return c_opt, (alpha, beta, gamma, delta, phi), c_alt


@dataclass(frozen=True)
class StochasticErrata(Result):
    """Printed eqs. 46-72 vs the derivation, City situation (relative differences are
    dimensionless).

    Attributes
    ----------
    generator_psd_ratio : float
        Welch PSD of the printed generator √(2πG0V)·(unit white noise), 600 s, 1-50 Hz,
        over the ISO one-sided target 4π²G0V (1/π if the printed scaling is π short).
    transfer_acceleration, transfer_stroke_velocity : float
        Eqs. 48 and 61 vs the state-space model at 10 random frequencies (worst).
    coefficients : float
        Eq. 55: A_i/A_5 and ω_c B_i/A_5 vs the generated monic coefficients, 20 random
        (k, c) (worst).
    derivation_agrees_with_eq55 : bool
        The derivation's own symbolic check of eq. 55.
    acceleration_variance, stroke_velocity_variance, power : float
        Eqs. 56, 65, 67 as printed over symsusp's value ÷ π, worst |ratio − 1|.
    spring_constants : numpy.ndarray
        k of the eq. 70 comparison (8 springs k_low…k_high), N/m.
    power_optimum : numpy.ndarray
        symsusp's c_opt at those springs, N·s/m.
    printed_optimum_real, printed_optimum_imag : numpy.ndarray
        Eq. 70 as printed (principal cube root, τ = 1/c_max), N·s/m.
    printed_complex : int
        How many of those are complex (|imag| ≥ 1e-6 |value|).
    alternate_branch : float
        Eq. 70 with ρ6 → −ρ6 vs symsusp's c_opt (worst).
    quartic_residual : float
        Eq. 71's quartic at symsusp's c_opt over its largest term (worst).
    """

    generator_psd_ratio: float
    transfer_acceleration: float
    transfer_stroke_velocity: float
    coefficients: float
    derivation_agrees_with_eq55: bool
    acceleration_variance: float
    stroke_velocity_variance: float
    power: float
    spring_constants: np.ndarray
    power_optimum: np.ndarray
    printed_optimum_real: np.ndarray
    printed_optimum_imag: np.ndarray
    printed_complex: int
    alternate_branch: float
    quartic_residual: float


def _generator_ratio(road):
    g0 = road.roughness * 0.01
    fs, T = 200.0, 600.0
    thesis_v = math.sqrt(2 * math.pi * g0 * road.speed * fs) * \
        np.random.default_rng(1).standard_normal(int(T * fs))
    f, p = _road.welch_psd(thesis_v, fs)
    band = (f > 1) & (f < 50)
    return float(np.mean(p[band]) / (4 * math.pi**2 * g0 * road.speed))


def _transfer_errors(rig, road, w):
    k, c = TRANSFER_POINT
    A, B, C, D = state_space(rig, k, c, road.speed, road.footprint)
    meq, ceq, mi, mm = rig.sprung_mass + rig.inertance, rig.inherent_damping + c, \
        rig.inertance, rig.sprung_mass
    err48 = err61 = 0.0
    wc = float(_road.tire_cutoff(road.speed, road.footprint))
    for wi in w:
        s = 1j * wi
        G = (C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D)[:, 0]
        tire = wc / (s + wc)
        Ha = (mi * s**4 + ceq * s**3 + k * s**2) / (meq * s**2 + ceq * s + k)
        Hv = -mm * s**3 / (meq * s**2 + ceq * s + k)
        err48 = max(err48, abs(G[3] / (Ha / s * tire) - 1))
        err61 = max(err61, abs(G[1] / (Hv / s * tire) - 1))
    return float(err48), float(err61)


def _eq70(rig, road):
    ks = np.linspace(rig.spring_constant_low, rig.spring_constant_high, 8)
    ours = _st.power_optimal_damping(rig, road, ks)
    tau = 1 / rig.maximum_damping
    printed, residual, alt = [], [], []
    for kk, co_ in zip(ks, ours):
        c_opt, (a4, a3, a2, a1, a0), c_alt = printed_eq70(rig, road, kk, tau)
        printed.append(c_opt)
        alt.append(c_alt)
        scale = max(abs(a4 * co_**4), abs(a3 * co_**3), abs(a2 * co_**2), abs(a1 * co_), abs(a0))
        residual.append(abs(a4 * co_**4 + a3 * co_**3 + a2 * co_**2 + a1 * co_ + a0) / scale)
    printed = np.array(printed)
    real = np.abs(printed.imag) < 1e-6 * np.abs(printed)
    return dict(spring_constants=ks, power_optimum=np.asarray(ours, dtype=float),
                printed_optimum_real=printed.real, printed_optimum_imag=printed.imag,
                printed_complex=int(np.sum(~real)),
                alternate_branch=float(np.max(np.abs(np.array(alt) / ours - 1))),
                quartic_residual=float(max(residual)))


def stochastic_errata(rig, rng) -> StochasticErrata:
    """Evaluate the printed eqs. 46-72 in the City situation and compare.

    Draws from ``rng``, in this order: 20 spring constants U(k_low, k_high), 20 damping
    values log-uniform in [50, 3000] N·s/m, then 10 frequencies U(1, 300) rad/s.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (SI units).
    rng : numpy.random.Generator
        Source of the random points.

    Returns
    -------
    StochasticErrata
    """
    road = _st.situation("city").road()
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, 20)
    c = np.exp(rng.uniform(np.log(50.0), np.log(3000.0), 20))
    m = _st.metrics(rig, road, k, c)
    ratio = _generator_ratio(road)
    err48, err61 = _transfer_errors(rig, road, rng.uniform(1, 300, 10))
    co = _gen.acceleration_spectrum_coefficients(spring_constant=k, electrical_damping=c,
                                                 sprung_mass=rig.sprung_mass,
                                                 inherent_damping=rig.inherent_damping,
                                                 inertance=rig.inertance, speed=road.speed,
                                                 footprint=road.footprint)
    wc, Ap, Bp, _, _ = printed_coefficients(rig, road, k, c)
    worst55 = 0.0
    for i in range(6):
        worst55 = max(worst55, np.max(np.abs(co[i] / (Ap[i] / Ap[5]) - 1)))
    for i in range(1, 5):
        worst55 = max(worst55, np.max(np.abs(co[6 + i] / (wc * Bp[i] / Ap[5]) - 1)))
    printed56 = np.array([printed_eq56(rig, road, ki, ci) for ki, ci in zip(k, c)])
    dev56 = np.abs(printed56 / (m.E_a2 * _st.THESIS_NORMALISATION) - 1)
    pv, pp = zip(*[printed_eq65_67(rig, road, ki, ci) for ki, ci in zip(k, c)])
    dev65 = np.abs(np.array(pv) / (m.E_zdot2 * _st.THESIS_NORMALISATION) - 1)
    dev67 = np.abs(np.array(pp) / (m.E_P * _st.THESIS_NORMALISATION) - 1)
    return StochasticErrata(
        generator_psd_ratio=ratio, transfer_acceleration=err48, transfer_stroke_velocity=err61,
        coefficients=float(worst55),
        derivation_agrees_with_eq55=bool(_gen.ACCELERATION_COEFFICIENTS_AGREE_WITH_EQ55),
        acceleration_variance=float(dev56.max()), stroke_velocity_variance=float(dev65.max()),
        power=float(dev67.max()), **_eq70(rig, road))


__all__ = ["StochasticErrata", "TRANSFER_POINT", "printed_coefficients", "printed_eq56",
           "printed_eq65_67", "printed_eq70", "stochastic_errata"]
