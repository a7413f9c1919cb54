"""Independent reference for the quarter-car controller: ``solve_ivp`` per period.

Newton's law written out by hand (not the generated state space): with z = x_s − x_u,

    m_s ẍ_s = −k z − c_f ż − m' z̈ − F_d
    m_u ẍ_u =  k z + c_f ż + m' z̈ + F_d − k_t (x_u − y) − c_t (ẋ_u − ẏ),

solved for (ẍ_s, ẍ_u) by Cramer's rule at every right-hand-side call; the control laws
are scalar rules written from their definitions (thesis eqs. 174-182, Fig. 6.8, and the
groundhook / hybrid laws of :mod:`symsusp.control.vehicle`'s docstring), not the
engine's mode tables. The same sampled-data controller (decision at each period start,
held for one period); DOP853 at tight tolerance. The ODE carries the integrals of ẍ_s²,
F_t², z², the terminal power and the road work, so RMS values and energies are
independent of the engine's quadrature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from symsusp.core.result import Result


def _force_rule(strategy, p, z, zd, vs, vu, stored, draw_if_negative):
    """F_d(x_s, x_u, ẋ_s, ẋ_u) chosen at a period start (positive: resists the stroke)."""
    b = p.base
    cs, cmin, cmax, c = b.skyhook_damping, b.minimum_damping, b.maximum_damping, \
        b.passive_damping
    cg, a = p.groundhook_damping, p.hybrid_weight

    def damping(cc):
        return lambda xs, xu, vs, vu: cc * (vs - vu)

    def semi_active(desired, rule):
        """Realise a desired force F* (``rule``) as c ż with c = F*/ż clipped to
        [c_min, c_max]; at ż = 0 a nonzero F* asks for c_max."""
        if zd == 0:
            return damping(cmax) if desired != 0 else rule
        ratio = desired / zd
        if ratio > cmax:
            return damping(cmax)
        if ratio < cmin:
            return damping(cmin)
        return rule

    if strategy == "passive":
        return damping(c)
    if strategy == "skyhook-active":
        return lambda xs, xu, vs, vu: cs * vs
    if strategy == "groundhook-active":
        return lambda xs, xu, vs, vu: -cg * vu
    if strategy == "skyhook-continuous":
        if vs * zd < 0:
            return damping(cmin)
        return semi_active(cs * vs, lambda xs, xu, vs, vu: cs * vs)
    if strategy == "groundhook":
        if -vu * zd < 0:
            return damping(cmin)
        return semi_active(-cg * vu, lambda xs, xu, vs, vu: -cg * vu)
    if strategy == "hybrid":
        sky, ground = vs * zd >= 0, -vu * zd >= 0
        ws, wg = (a * cs if sky else 0.0), ((1 - a) * cg if ground else 0.0)
        return semi_active(ws * vs - wg * vu, lambda xs, xu, vs, vu: ws * vs - wg * vu)
    if strategy == "skyhook-onoff":
        return damping(cmax if vs * zd >= 0 else cmin)
    if strategy == "rakheja-sankar":
        if z * zd <= 0:
            return lambda xs, xu, vs, vu: -b.spring_constant * (xs - xu)
        return lambda xs, xu, vs, vu: 0.0
    if strategy == "rakheja-sankar-onoff":
        return damping(cmax if z * zd <= 0 else cmin)
    if strategy == "modified-skyhook":
        return damping(cs if vs * zd >= 0 else -cs)
    if strategy == "modified-skyhook-zero":
        return damping(cs if vs * zd >= 0 else 0.0)
    if strategy == "self-powered":
        if vs * zd >= 0:
            return damping(cs)
        negative = damping(-cs)
        if draw_if_negative(negative) + stored >= 0:
            return negative
        return lambda xs, xu, vs, vu: 0.0
    raise ValueError(strategy)


def _machine(rig):
    d = rig.screw_lead / (2 * math.pi)
    transmission = rig.gear_ratio * rig.gearhead_efficiency / (d * rig.screw_efficiency)
    return rig.back_emf_constant * transmission, rig.torque_constant * transmission


@dataclass(frozen=True)
class VehicleReferenceRun(Result):
    """A per-period solve_ivp run of one strategy on the quarter car.

    Attributes
    ----------
    times : numpy.ndarray
        Period boundaries, s (N + 1).
    states : numpy.ndarray
        (x_s, x_u, ẋ_s, ẋ_u) at the boundaries, m and m/s, shape (N + 1, 4).
    body_acceleration : numpy.ndarray
        ẍ_s just after each period start (right limits), m/s² (N).
    stored_energy : numpy.ndarray
        Battery energy at the boundaries, J (N + 1).
    mean_square_acceleration : float
        Time mean of ẍ_s², m²/s⁴.
    mean_square_tyre_load : float
        Time mean of the dynamic tyre load F_t², N².
    mean_square_travel : float
        Time mean of z², m².
    terminal_energy : float
        ∫ terminal power dt, J.
    work_input : float
        Road work ∫ −F_t ẏ dt, J.
    """

    times: np.ndarray
    states: np.ndarray
    body_acceleration: np.ndarray
    stored_energy: np.ndarray
    mean_square_acceleration: float
    mean_square_tyre_load: float
    mean_square_travel: float
    terminal_energy: float
    work_input: float


def simulate(rig, strategy, params, excitation, time_step, n_periods=None, rtol=1e-12,
             atol=1e-14) -> VehicleReferenceRun:
    """Reference run of one strategy (a :class:`VehicleReferenceRun`).

    ``params`` a :class:`symsusp.control.vehicle.VehicleControlParameters`; ``time_step``
    (s) and ``n_periods`` must be the engine's grid (default ``round(duration / h)``).
    """
    ms, mu, k, cf = rig.sprung_mass, rig.unsprung_mass, rig.spring_constant, \
        rig.inherent_damping
    mi, kt, ct = rig.inertance, rig.tyre_stiffness, rig.tyre_damping
    KE, KF = _machine(rig)
    rint = rig.internal_resistance
    det = (ms + mi) * (mu + mi) - mi * mi
    h = float(time_step)
    N = int(round(excitation.duration / h)) if n_periods is None else int(n_periods)
    sp = strategy == "self-powered"
    cap = params.base.battery_capacity if sp else math.inf

    def accelerations(xs, xu, vs, vu, y, yd, F):
        """(ẍ_s, ẍ_u) from the two force balances (mass matrix [[m_s+m', −m'],
        [−m', m_u+m']])."""
        z, zd = xs - xu, vs - vu
        tyre = kt * (xu - y) + ct * (vu - yd)
        r1 = -k * z - cf * zd - F
        r2 = k * z + cf * zd + F - tyre
        return ((mu + mi) * r1 + mi * r2) / det, (mi * r1 + (ms + mi) * r2) / det, tyre

    def rhs_factory(rule, t_mid):
        def rhs(t, w):
            xs, xu, vs, vu = w[:4].tolist()   # Python floats: the same IEEE arithmetic
            y, yd, _ = (float(v) for v in excitation.evaluate(t, side=1 if t < t_mid else -1))
            F = rule(xs, xu, vs, vu)
            a_s, a_u, tyre = accelerations(xs, xu, vs, vu, y, yd, F)
            zd = vs - vu
            current = F / KF
            p_term = KE * zd * current - current * current * rint
            return [vs, vu, a_s, a_u, a_s * a_s, tyre * tyre, (xs - xu) ** 2, p_term,
                    -tyre * yd]
        return rhs

    def run_period(rule, t0, w0):
        sol = solve_ivp(rhs_factory(rule, t0 + 0.5 * h), (t0, t0 + h), w0, method="DOP853",
                        rtol=rtol, atol=atol)
        return sol.y[:, -1]

    w = np.zeros(9)
    stored = params.base.initial_energy
    acc, states, store = [], [w[:4].copy()], [stored]
    for n in range(N):
        t0 = n * h
        y0, yd0, _ = (float(v) for v in excitation.evaluate(t0))
        xs, xu, vs, vu = w[:4]
        start = np.r_[w[:4], np.zeros(5)]
        draw = lambda rule: run_period(rule, t0, start)[7]
        rule = _force_rule(strategy, params, xs - xu, vs - vu, vs, vu, stored, draw)
        acc.append(accelerations(xs, xu, vs, vu, y0, yd0, rule(xs, xu, vs, vu))[0])
        w_new = run_period(rule, t0, start)
        stored = min(cap, stored + w_new[7])
        w = np.r_[w_new[:4], w[4:] + w_new[4:]]
        states.append(w[:4].copy())
        store.append(stored)
    T = N * h
    return VehicleReferenceRun(
        times=h * np.arange(N + 1), states=np.array(states), body_acceleration=np.array(acc),
        stored_energy=np.array(store), mean_square_acceleration=float(w[4] / T),
        mean_square_tyre_load=float(w[5] / T), mean_square_travel=float(w[6] / T),
        terminal_energy=float(w[7]), work_input=float(w[8]))
