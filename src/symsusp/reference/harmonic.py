"""Independent numerics for the harmonic analysis (used by tests, the report and bench).

Nothing here uses the generated kernels: the plant is a state-space model built from
Newton's law for the sprung mass, solved with ``numpy.linalg.solve``; band indices come
from ``scipy.integrate.quad``, the bounce maximum from bounded scalar optimisation, and
energies from ``scipy.integrate.solve_ivp``. SI units throughout.
"""

from __future__ import annotations

import math

import numpy as np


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


def frequency_response(m, inertance, k, c_eq, omega):
    """Complex responses per unit base displacement from the state-space model.

    Returns
    -------
    dict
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
    return {"displacement": x, "stroke": z, "acceleration": xdd,
            "stroke_velocity": 1j * omega * z}


def band_indices_quad(m, inertance, k, c_eq, c_h, omega_low, omega_high, epsrel=1e-12):
    """Band means of a², p, λ² and the maximum of λ by quadrature / optimisation.

    Returns
    -------
    dict
        ``mean_a2`` (1/s⁴), ``avg_p`` (W/m²), ``mean_lambda2`` (1), ``max_lambda`` (1).
    """
    from scipy.integrate import quad
    from scipy.optimize import minimize_scalar

    def resp(w, key):
        return frequency_response(m, inertance, k, c_eq, w)[key][0]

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
    return {"mean_a2": mean_a2, "avg_p": avg_p, "mean_lambda2": mean_l2, "max_lambda": max_l}


def cycle_energies_ivp(m, inertance, k, c, c_f, omega, amplitude, samples=20001):
    """Energies of one steady-state cycle by time integration of the z equation of motion.

    The state is started on the steady orbit (from the state-space phasor) and
    integrated over one period with the energy integrals as extra states.

    Returns
    -------
    dict
        ``electrical`` ∮ c ż² dt, ``viscous`` ∮ c_f ż² dt, ``input_work`` ∮ m ω²Y sin ωt ż dt,
        ``oscillation`` max ½ m_eq ż² + max ½ k z² (sampled densely), all in J.
    """
    from scipy.integrate import solve_ivp

    m_eq, c_eq = m + inertance, c + c_f
    zc = frequency_response(m, inertance, k, c_eq, omega)["stroke"][0] * amplitude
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
    return {"electrical": sol.y[2, -1], "viscous": sol.y[3, -1], "input_work": sol.y[4, -1],
            "oscillation": 0.5 * m_eq * np.max(zd**2) + 0.5 * k * np.max(z**2),
            "closure": max(abs(z[-1] - z0), abs(zd[-1] - zd0) / omega)}
