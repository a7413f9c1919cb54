"""Independent numerics for the harmonic analysis (used by tests, the report and bench).

Nothing here uses the generated kernels: the plant is a state-space model built from
Newton's law for the sprung mass, solved with ``numpy.linalg.solve``; band indices come
from ``scipy.integrate.quad``, the bounce maximum from bounded scalar optimisation, and
energies from ``scipy.integrate.solve_ivp``. SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from symsusp.core.result import Result


def plant(rig, spring_constant, electrical_damping):
    """(m, m', k, c_eq) for the rig: kg, kg, N/m, N·s/m (m' from its printed eq. 16)."""
    d = rig.screw_lead / (2 * math.pi)
    inertance = (rig.motor_inertia * rig.gear_ratio**2 * rig.gearhead_efficiency**2
                 + rig.gearhead_inertia + rig.screw_inertia) / (d * rig.screw_efficiency)**2
    return (rig.sprung_mass, inertance, float(spring_constant),
            rig.inherent_damping + float(electrical_damping))


def state_space(m, inertance, k, c_eq):
    """State-space model of the quarter car, state q = (x, ẋ), input u = (y, ẏ, ÿ).

    Newton: m ẍ = −k(x − y) − c_eq(ẋ − ẏ) − m'(ẍ − ÿ), i.e.
    (m + m') ẍ = −k x − c_eq ẋ + k y + c_eq ẏ + m' ÿ.

    Returns
    -------
    A, B, C, D : numpy.ndarray
        q̇ = A q + B u; outputs (x, ẍ) = C q + D u.
    """
    m_eq = m + inertance
    A = np.array([[0.0, 1.0], [-k / m_eq, -c_eq / m_eq]])
    B = np.array([[0.0, 0.0, 0.0], [k / m_eq, c_eq / m_eq, inertance / m_eq]])
    C = np.array([[1.0, 0.0], A[1]])
    D = np.array([[0.0, 0.0, 0.0], B[1]])
    return A, B, C, D


@dataclass(frozen=True)
class PhasorResponse(Result):
    """Complex responses per unit base displacement y = e^{iωt} (state-space model).

    Attributes
    ----------
    omega : numpy.ndarray
        Angular frequencies ω, rad/s.
    displacement : numpy.ndarray
        X/Y (dimensionless, complex).
    stroke : numpy.ndarray
        Z/Y (dimensionless, complex).
    acceleration : numpy.ndarray
        Ẍ/Y, 1/s² (complex).
    stroke_velocity : numpy.ndarray
        Ż/Y, 1/s (complex).
    """

    omega: np.ndarray
    displacement: np.ndarray
    stroke: np.ndarray
    acceleration: np.ndarray
    stroke_velocity: np.ndarray

    def to_dict(self) -> dict:
        """JSON-ready data: ``omega`` and each response as ``{"real": [...], "imag": [...]}``."""
        out = {"omega": self.omega.tolist()}
        for f in fields(self)[1:]:
            value = getattr(self, f.name)
            out[f.name] = {"real": value.real.tolist(), "imag": value.imag.tolist()}
        return out


def frequency_response(m, inertance, k, c_eq, omega) -> PhasorResponse:
    """Complex responses per unit base displacement from the state-space model.

    Parameters
    ----------
    m, inertance : float
        Sprung mass m and inertance m', kg.
    k : float
        Spring constant, N/m.
    c_eq : float
        Total damping c_f + c, N·s/m.
    omega : float or numpy.ndarray
        Angular frequencies, rad/s.

    Returns
    -------
    PhasorResponse
        ``displacement`` X/Y, ``stroke`` Z/Y, ``acceleration`` Ẍ/Y (1/s²),
        ``stroke_velocity`` Ż/Y (1/s), arrays over ``omega`` (rad/s).
    """
    A, B, C, D = state_space(m, inertance, k, c_eq)
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    u = np.stack([np.ones_like(omega), 1j * omega, -omega**2], axis=-1)  # y = e^{iωt}
    lhs = 1j * omega[:, None, None] * np.eye(2) - A
    q = np.linalg.solve(lhs, (u @ B.T)[..., None])[..., 0]
    out = q @ C.T + u @ D.T
    x, xdd = out[:, 0], out[:, 1]
    z = x - 1.0
    return PhasorResponse(omega=omega, displacement=x, stroke=z, acceleration=xdd,
                          stroke_velocity=1j * omega * z)


@dataclass(frozen=True)
class BandQuadrature(Result):
    """Band means and the band maximum by quadrature and bounded maximisation.

    Attributes
    ----------
    mean_a2 : float
        Band mean of a² = |Ẍ/Y|², 1/s⁴.
    avg_p : float
        Band mean of p = ½ c_h |Ż/Y|², W/m².
    mean_lambda2 : float
        Band mean of λ² = |Z/Y|² (dimensionless).
    max_lambda : float
        Band maximum of λ (dimensionless).
    """

    mean_a2: float
    avg_p: float
    mean_lambda2: float
    max_lambda: float


def band_indices_quad(m, inertance, k, c_eq, c_h, omega_low, omega_high,
                      epsrel=1e-12) -> BandQuadrature:
    """Band means of a², p, λ² and the maximum of λ by quadrature / optimisation.

    Parameters
    ----------
    m, inertance : float
        Sprung mass and inertance, kg.
    k : float
        Spring constant, N/m.
    c_eq : float
        Total damping, N·s/m.
    c_h : float
        Harvesting coefficient (P = c_h ż²), N·s/m.
    omega_low, omega_high : float
        Band, rad/s.
    epsrel : float
        Relative tolerance of ``scipy.integrate.quad``.

    Returns
    -------
    BandQuadrature
    """
    from scipy.integrate import quad
    from scipy.optimize import minimize_scalar

    def resp(w, key):
        return getattr(frequency_response(m, inertance, k, c_eq, w), key)[0]

    width = omega_high - omega_low
    opts = {"epsabs": 0.0, "epsrel": epsrel, "limit": 400}
    mean_a2 = quad(lambda w: abs(resp(w, "acceleration"))**2, omega_low, omega_high,
                   **opts)[0] / width
    avg_p = quad(lambda w: 0.5 * c_h * abs(resp(w, "stroke_velocity"))**2, omega_low,
                 omega_high, **opts)[0] / width
    mean_l2 = quad(lambda w: abs(resp(w, "stroke"))**2, omega_low, omega_high,
                   **opts)[0] / width
    lam = lambda w: abs(resp(w, "stroke"))  # noqa: E731
    res = minimize_scalar(lambda w: -lam(w), bounds=(omega_low, omega_high), method="bounded",
                          options={"xatol": 1e-9 * omega_high})
    max_l = max(-res.fun, lam(omega_low), lam(omega_high))
    return BandQuadrature(mean_a2=mean_a2, avg_p=avg_p, mean_lambda2=mean_l2, max_lambda=max_l)


@dataclass(frozen=True)
class CycleEnergies(Result):
    """Energies of one steady-state cycle by time integration.

    Attributes
    ----------
    electrical : float
        ∮ c ż² dt, J.
    viscous : float
        ∮ c_f ż² dt, J.
    input_work : float
        ∮ m ω² Y sin ωt ż dt, J.
    oscillation : float
        max ½ m_eq ż² + max ½ k z² (sampled densely), J.
    closure : float
        How far the orbit is from closing after one period: max(|Δz|, |Δż|/ω), m.
    """

    electrical: float
    viscous: float
    input_work: float
    oscillation: float
    closure: float


def cycle_energies_ivp(m, inertance, k, c, c_f, omega, amplitude,
                       samples=20001) -> CycleEnergies:
    """Energies of one steady-state cycle by time integration of the z equation of motion.

    The state is started on the steady orbit (from the state-space phasor) and
    integrated over one period with the energy integrals as extra states.

    Parameters
    ----------
    m, inertance : float
        Sprung mass and inertance, kg.
    k : float
        Spring constant, N/m.
    c, c_f : float
        Electrical and inherent damping, N·s/m.
    omega : float
        Excitation frequency, rad/s.
    amplitude : float
        Base amplitude Y, m.
    samples : int
        Samples of the period for the oscillation peaks.

    Returns
    -------
    CycleEnergies
    """
    from scipy.integrate import solve_ivp

    m_eq, c_eq = m + inertance, c + c_f
    zc = frequency_response(m, inertance, k, c_eq, omega).stroke[0] * amplitude
    z0, zd0 = zc.imag, (1j * omega * zc).imag      # y = Y sin ωt = Im(Y e^{iωt})

    def rhs(t, s):
        z, zd = s[0], s[1]
        force = m * omega**2 * amplitude * math.sin(omega * t)   # −m ÿ
        zdd = (force - c_eq * zd - k * z) / m_eq
        return [zd, zdd, c * zd * zd, c_f * zd * zd, force * zd]

    period = 2 * math.pi / omega
    t = np.linspace(0.0, period, samples)
    sol = solve_ivp(rhs, (0.0, period), [z0, zd0, 0.0, 0.0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-16, t_eval=t)
    z, zd = sol.y[0], sol.y[1]
    return CycleEnergies(electrical=float(sol.y[2, -1]), viscous=float(sol.y[3, -1]),
                         input_work=float(sol.y[4, -1]),
                         oscillation=float(0.5 * m_eq * np.max(zd**2) + 0.5 * k * np.max(z**2)),
                         closure=float(max(abs(z[-1] - z0), abs(zd[-1] - zd0) / omega)))


# -- comparisons used by the tests and the report's validation table ------------------

def random_plants(rng, n, near_critical=0):
    """``n`` random plants (m, m', k, c_f, c, c_h = 0.6 c, ω_low, ω_high) in SI units; the
    first ``near_critical`` within 1e-14-1e-6 of critical damping."""
    out = []
    for i in range(n):
        m, mi = rng.uniform(5, 60), rng.uniform(1, 40)
        k = float(np.exp(rng.uniform(np.log(5e3), np.log(1e5))))
        cf = rng.uniform(10, 300)
        if i < near_critical:
            offset = rng.choice([-1, 1]) * 10**rng.uniform(-14, -6)
            c = math.sqrt(4 * k * (m + mi)) * (1 + offset) - cf
            if c <= 0:
                c = 100.0
        else:
            c = float(np.exp(rng.uniform(np.log(10), np.log(4000))))
        w_lo = rng.uniform(2, 30)
        out.append((m, mi, k, cf, c, 0.6 * c, w_lo, w_lo + rng.uniform(5, 90)))
    return out


def band_mean_errors(points):
    """Worst relative error of the exact band means of a², p, λ² (eqs. 25, 34) against
    quadrature, and of the band maximum of λ (eq. 37) against bounded maximisation, at
    ``points`` (of :func:`random_plants`); returns (worst_means, worst_max)."""
    from symsusp.generated import harmonic as gen
    from symsusp.harmonic import analysis as H
    worst_band, worst_max = 0.0, 0.0
    for m, mi, k, cf, c, ch, w_lo, w_hi in points:
        roots = gen.characteristic_roots(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                         electrical_damping=c, inertance=mi)
        dd_F, dd_H = H.divided_differences(w_lo, w_hi, roots.root_mean,
                                           roots.root_half_difference_squared, roots.root_product)
        means = gen.band_means(omega_low=w_lo, omega_high=w_hi, sprung_mass=m, spring_constant=k,
                               total_damping=cf + c, inertance=mi, harvesting_coefficient=ch,
                               dd_F=dd_F, dd_H=dd_H)
        lam, _ = H.max_stroke_transmissibility(w_lo, w_hi, m, k, cf, c, mi)
        q = band_indices_quad(m, mi, k, cf + c, ch, w_lo, w_hi)
        for got, want in ((means.mean_acceleration_squared, q.mean_a2),
                          (means.mean_power, q.avg_p),
                          (means.mean_stroke_squared, q.mean_lambda2)):
            worst_band = max(worst_band, abs(float(got) / want - 1))
        worst_max = max(worst_max, abs(float(lam) / q.max_lambda - 1))
    return worst_band, worst_max


def transmissibility_errors(points):
    """Worst relative error of the generated frequency responses and transmissibilities
    (eqs. 24, 32, 37) against the state-space model at 9 frequencies per point."""
    from symsusp.generated import harmonic as gen
    worst_tr = 0.0
    for m, mi, k, cf, c, ch, w_lo, w_hi in points:
        w = np.linspace(w_lo, w_hi, 9)
        fr = gen.frequency_response(omega=w, sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                    electrical_damping=c, inertance=mi)
        tr = gen.transmissibilities(omega=w, sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                    electrical_damping=c, inertance=mi, harvesting_coefficient=ch)
        ss = frequency_response(m, mi, k, cf + c, w)
        for name in ("displacement", "stroke", "acceleration", "stroke_velocity"):
            want = getattr(ss, name)
            worst_tr = max(worst_tr, float(np.max(np.abs(getattr(fr, name) - want)
                                                  / np.abs(want))))
        for name in ("acceleration", "stroke_velocity", "stroke"):
            worst_tr = max(worst_tr, float(np.max(np.abs(getattr(tr, name)
                                                         / np.abs(getattr(ss, name)) - 1))))
    return worst_tr


def cycle_energy_errors(rig, cases=((5.0, 30.0), (8.0, 30.0), (3.0, 490.0), (7.0, 10.0)),
                        amplitude=0.01):
    """Worst relative error of E_c, E_f and E_c + E_f per cycle (eq. 19,
    ``energy_balance``) against solve_ivp over one steady cycle, at (f in Hz, R_load in
    Ω) ``cases`` and base amplitude ``amplitude`` (m)."""
    from symsusp.harmonic import analysis as H
    worst_e = 0.0
    for f, R in cases:
        e = H.energy_balance(rig, f, R, amplitude)
        c = float(rig.electrical_damping(R))
        m, mi, k, _ = plant(rig, rig.spring_constant, c)
        r = cycle_energies_ivp(m, mi, k, c, rig.inherent_damping, 2 * math.pi * f,
                                   amplitude)
        for got, want in ((e.electrical, r.electrical), (e.viscous, r.viscous),
                          (e.electrical + e.viscous, r.input_work)):
            if want == 0.0:   # E_f with c_f = 0: compare with the input work instead
                worst_e = max(worst_e, abs(float(got)) / abs(r.input_work))
            else:
                worst_e = max(worst_e, abs(float(got) / want - 1))
    return worst_e
