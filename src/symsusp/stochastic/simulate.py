"""Time-domain simulation of the rig on a generated random road (the validation layer).

The state-space model is written from the equation of motion directly (not from the
closed forms): the road velocity v drives the footprint filter
``u̇ = ω_c (v - u)`` (u: filtered road velocity, ÿ_f = u̇), the stroke
``m_eq z̈ + c_eq ż + k z = -m ÿ_f``, the absolute acceleration ``ẍ = z̈ + ÿ_f`` and the
comfort filter ``a_w = H_w(s) ẍ``. It is discretised exactly for a zero-order-hold input
(matrix exponential) and run mode by mode with ``scipy.signal.lfilter`` (diagonalised
transition matrix), so a 10⁶-sample record takes milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import require_finite, require_positive
from symsusp.core.result import Result

from symsusp.roads import iso8608 as _road


def state_space(rig, spring_constant, electrical_damping, speed, footprint,
                weighting="thesis"):
    """Continuous (A, B, C, D) with input road velocity v (m/s).

    Outputs (rows of C): weighted acceleration a_w (m/s²), stroke velocity ż (m/s), stroke
    z (m), absolute acceleration ẍ (m/s²).
    """
    return relative_state_space(rig.sprung_mass, rig.inertance, rig.inherent_damping,
                                spring_constant, electrical_damping, speed, footprint,
                                weighting)


def rig_road_state_space(params, speed, footprint, weighting="thesis"):
    """The thesis rig's fast path of :func:`symsusp.stochastic.road_state.road_state_space`
    (registered on the rig model): :func:`relative_state_space` from the model's
    parameters."""
    return relative_state_space(params["sprung_mass"], params["inertance"],
                                params["inherent_damping"], params["spring_constant"],
                                params["electrical_damping"], speed, footprint, weighting)


def relative_state_space(sprung_mass, inertance, inherent_damping, spring_constant,
                         electrical_damping, speed, footprint, weighting="thesis"):
    """:func:`state_space` from the rig's parameters (SI units), in the stroke coordinates
    (z, ż) and the filtered road velocity u: no integrator of the road elevation."""
    m, mi = sprung_mass, inertance
    meq, ceq, k = m + mi, inherent_damping + electrical_damping, spring_constant
    wc = float(_road.tire_cutoff(speed, footprint))
    wnum, wden = _road.weighting(weighting)
    wden = np.asarray(wden, dtype=float) / wden[-1]
    wnum = np.asarray(wnum, dtype=float) / float(_road.weighting(weighting)[1][-1])
    nf = wden.size - 1
    n = 3 + nf                       # u, z, ż, filter states
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    # u̇ = ω_c (v - u)
    A[0, 0] = -wc
    B[0, 0] = wc
    # ż
    A[1, 2] = 1.0
    # z̈ = (-c_eq ż - k z - m ÿ_f)/m_eq, ÿ_f = ω_c (v - u)
    A[2, 1] = -k / meq
    A[2, 2] = -ceq / meq
    A[2, 0] = m * wc / meq
    B[2, 0] = -m * wc / meq
    # ẍ = (-c_eq ż - k z + m' ÿ_f)/m_eq: row vector xdd_row, feedthrough xdd_d
    xdd_row = np.zeros(n)
    xdd_row[1], xdd_row[2], xdd_row[0] = -k / meq, -ceq / meq, -mi * wc / meq
    xdd_d = mi * wc / meq
    # controllable canonical comfort filter driven by ẍ
    for i in range(nf - 1):
        A[3 + i, 4 + i] = 1.0
    A[3 + nf - 1, 3:] -= wden[:-1]
    A[3 + nf - 1, :] += xdd_row
    B[3 + nf - 1, 0] += xdd_d
    C = np.zeros((4, n))
    D = np.zeros((4, 1))
    C[0, 3:3 + wnum.size] = wnum
    C[1, 2] = 1.0
    C[2, 1] = 1.0
    C[3, :] = xdd_row
    D[3, 0] = xdd_d
    return A, B, C, D


@dataclass(frozen=True)
class Simulation(Result):
    """Outputs of the rig driven by a sampled road velocity (:func:`simulate`).

    Every series has one value per input sample (the state after that step's input
    started, zero-order hold, from rest).

    Attributes
    ----------
    time_step : float
        Sample spacing Δt, s.
    weighted_acceleration : numpy.ndarray
        Comfort-weighted absolute acceleration a_w, m/s².
    stroke_velocity : numpy.ndarray
        Stroke velocity ż, m/s.
    stroke : numpy.ndarray
        Stroke (relative displacement) z, m.
    acceleration : numpy.ndarray
        Absolute (unweighted) acceleration ẍ, m/s².
    power : numpy.ndarray
        Harvested power c_h ż², W.
    """

    time_step: float
    weighted_acceleration: np.ndarray
    stroke_velocity: np.ndarray
    stroke: np.ndarray
    acceleration: np.ndarray
    power: np.ndarray

    @property
    def time(self) -> np.ndarray:
        """Sample times k Δt, s."""
        return np.arange(self.power.size) * self.time_step

    def plot(self, ax=None, quantity="weighted_acceleration"):
        """``quantity`` (a series name) against time
        (:func:`symsusp.plotting.stochastic.simulation_axes`); returns ax."""
        from symsusp.plotting.stochastic import simulation_axes
        return simulation_axes(self, ax=ax, quantity=quantity)


def simulate(rig, spring_constant, electrical_damping, speed, footprint, velocity, dt,
             weighting="thesis") -> Simulation:
    """Outputs for a piecewise-constant road velocity record (zero-order hold).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (sprung mass, inertance, inherent damping, damper constants).
    spring_constant : float
        k, N/m.
    electrical_damping : float
        c, N·s/m.
    speed : float
        Vehicle speed V, m/s.
    footprint : float
        Tyre footprint length W, m (footprint low-pass ω_c = 0.8πV/W,
        :func:`symsusp.roads.iso8608.tire_cutoff`).
    velocity : numpy.ndarray
        Road velocity v, m/s, one value per step of length ``dt`` (s).
    dt : float
        Step, s.
    weighting : str
        Comfort filter of :func:`symsusp.roads.iso8608.weighting`.

    Returns
    -------
    Simulation
        ``weighted_acceleration`` (m/s²), ``stroke_velocity`` (m/s), ``stroke`` (m),
        ``acceleration`` (m/s²) and ``power`` (W, c_h ż²) per sample.
    """
    from scipy.linalg import expm
    from scipy.signal import lfilter
    require_positive("dt", dt, "s")
    require_finite("velocity", velocity)
    A, B, C, D = state_space(rig, spring_constant, electrical_damping, speed, footprint,
                             weighting)
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n:] = A * dt, B * dt
    E = expm(M)
    Ad, Bd = E[:n, :n], E[:n, n:]
    lam, V = np.linalg.eig(Ad)
    beta = np.linalg.solve(V, Bd)[:, 0]
    CV = C @ V
    v = np.asarray(velocity, dtype=float)
    outputs = np.zeros((C.shape[0], v.size))
    for i in range(n):   # x_{k+1} = Ad x_k + Bd v_k, x_0 = 0; mode i: ξ_k
        xi = lfilter([0.0, beta[i]], [1.0, -lam[i]], v)
        outputs += np.real(CV[:, i:i + 1] * xi[None, :])
    outputs += D * v[None, :]
    c_h = float(rig.harvesting_coefficient(electrical_damping))
    return Simulation(time_step=float(dt), weighted_acceleration=outputs[0],
                      stroke_velocity=outputs[1], stroke=outputs[2], acceleration=outputs[3],
                      power=c_h * outputs[1] ** 2)


@dataclass(frozen=True)
class MonteCarloEstimate(Result):
    """Sample estimates from simulated white-noise roads (pooled over the records).

    Attributes
    ----------
    E_a2 : float
        Mean square weighted absolute acceleration, m²/s⁴.
    E_zdot2 : float
        Mean square stroke velocity, m²/s².
    E_P : float
        Mean harvested power, W.
    E_z2 : float
        Mean square stroke, m².
    per_seed : dict of list of float
        The same per record (keys as above).
    seconds : float
        Simulated time used (all records, settling excluded), s.
    """

    E_a2: float
    E_zdot2: float
    E_P: float
    E_z2: float
    per_seed: dict
    seconds: float


def monte_carlo(rig, road, spring_constant, electrical_damping, duration=200.0, seeds=4,
                sample_rate=4000.0, weighting="thesis", settle=5.0):
    """Sample estimates of E[a_w²], E[ż²], E_P, E[z²] from white-noise roads (eq. 72 path).

    ``seeds`` records of ``duration`` s each (the first ``settle`` s discarded) are
    generated with :func:`symsusp.roads.iso8608.white_noise_profile` (seeds 1…seeds) and simulated.

    Returns
    -------
    MonteCarloEstimate
    """
    per = {"E_a2": [], "E_zdot2": [], "E_P": [], "E_z2": []}
    skip = int(settle * sample_rate)
    for seed in range(1, seeds + 1):
        _, _, v = _road.white_noise_profile(road.speed, road.roughness, duration + settle,
                                            sample_rate, seed=seed)
        out = simulate(rig, spring_constant, electrical_damping, road.speed, road.footprint,
                       v, 1.0 / sample_rate, weighting)
        per["E_a2"].append(float(np.mean(out.weighted_acceleration[skip:] ** 2)))
        per["E_zdot2"].append(float(np.mean(out.stroke_velocity[skip:] ** 2)))
        per["E_P"].append(float(np.mean(out.power[skip:])))
        per["E_z2"].append(float(np.mean(out.stroke[skip:] ** 2)))
    return MonteCarloEstimate(**{key: float(np.mean(vals)) for key, vals in per.items()},
                              per_seed=per, seconds=float(duration * seeds))


__all__ = ["MonteCarloEstimate", "Simulation", "monte_carlo", "simulate", "state_space"]
