"""Independent reference for the control engine: ``scipy.integrate.solve_ivp`` per period.

The same sampled-data controller as :mod:`symsusp.control.engine` (the law decides at each
period start and holds its choice for one period), but written from the thesis' equations
directly (scalar code, no mode tables) and integrated with DOP853 at tight tolerance. The
ODE carries, besides (z, ż), the integrals of ẍ², of the terminal power, and of the Ch. 2
harvested power of a passive resistor (``generated.damper.electrical_response``), so the
RMS and energies are independent of the engine's quadrature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from symsusp.core.result import Result
from symsusp.generated import damper as _damper


def _force_rule(strategy, p, z, zd, yd, stored, draw_if_negative):
    """The force rule F(z, ż, ẏ) chosen at a period start (thesis eqs. 174-182, Fig. 6.8)."""
    xd = zd + yd
    cs, cmin, cmax, c = (p.skyhook_damping, p.minimum_damping, p.maximum_damping,
                         p.passive_damping)
    if strategy == "passive":
        return lambda z, zd, yd: c * zd
    if strategy == "skyhook-active":
        return lambda z, zd, yd: cs * (zd + yd)
    if strategy == "skyhook-continuous":
        if xd * zd < 0:
            return lambda z, zd, yd: cmin * zd
        if zd == 0:
            return lambda z, zd, yd: cmax * zd if xd != 0 else cs * (zd + yd)
        ratio = cs * xd / zd
        if ratio > cmax:
            return lambda z, zd, yd: cmax * zd
        if ratio < cmin:
            return lambda z, zd, yd: cmin * zd
        return lambda z, zd, yd: cs * (zd + yd)
    if strategy == "skyhook-onoff":
        cc = cmax if xd * zd >= 0 else cmin
        return lambda z, zd, yd: cc * zd
    if strategy == "rakheja-sankar":
        if z * zd <= 0:
            return lambda z, zd, yd: -p.spring_constant * z
        return lambda z, zd, yd: 0.0
    if strategy == "rakheja-sankar-onoff":
        cc = cmax if z * zd <= 0 else cmin
        return lambda z, zd, yd: cc * zd
    if strategy == "modified-skyhook":
        cc = cs if xd * zd >= 0 else -cs
        return lambda z, zd, yd: cc * zd
    if strategy == "modified-skyhook-zero":
        cc = cs if xd * zd >= 0 else 0.0
        return lambda z, zd, yd: cc * zd
    if strategy == "self-powered":
        if xd * zd >= 0:
            return lambda z, zd, yd: cs * zd
        negative = lambda z, zd, yd: -cs * zd
        if draw_if_negative(negative) + stored >= 0:
            return negative
        return lambda z, zd, yd: 0.0
    raise ValueError(strategy)


def _ch2_power(rig, load_resistance):
    """ż ↦ the Ch. 2 harvested power (W) of ``generated.damper.electrical_response`` at
    one stroke velocity (m/s), for a right-hand side called ~10⁵ times per run.

    The kernel's arguments other than ż are converted once; each call runs the kernel's
    body on the same 0-d float64 arrays the kernel's own ``evaluate`` would pass it (so
    the value is the kernel's to the last bit), without the per-call argument mapping.
    """
    kernel = _damper.electrical_response
    kwargs = rig.kernel_args(kernel, load_resistance=load_resistance, zdot=0.0)
    names = kernel.arg_names
    fixed = [np.asarray(kwargs[n], dtype=float) for n in names]
    slot = names.index("zdot")
    body = _damper._electrical_response_block
    power = kernel.output_names.index("power")

    def ch2_power(zdot):
        args = fixed.copy()
        args[slot] = np.asarray(zdot, dtype=float)
        return float(body(*args)[power])
    return ch2_power


@dataclass(frozen=True)
class ReferenceRun(Result):
    """A per-period solve_ivp run of one strategy on the period grid.

    Attributes
    ----------
    times : numpy.ndarray
        Period boundaries t_n, s (N + 1).
    acceleration : numpy.ndarray
        ẍ just after each period start (right limits), m/s² (N).
    acceleration_left : numpy.ndarray
        ẍ just before each period end (left limits), m/s² (N).
    stroke : numpy.ndarray
        z at the period boundaries, m (N + 1).
    stroke_velocity : numpy.ndarray
        ż at the period boundaries, m/s (N + 1).
    stored_energy : numpy.ndarray
        Battery energy at the period boundaries, J (N + 1).
    mean_square_acceleration : float
        Time mean of ẍ², m²/s⁴.
    terminal_energy : float
        ∫ terminal power dt (positive: harvested), J.
    passive_harvested_ch2 : float
        ∫ Ch. 2 harvested power of the passive resistor dt, J.
    """

    times: np.ndarray
    acceleration: np.ndarray
    acceleration_left: np.ndarray
    stroke: np.ndarray
    stroke_velocity: np.ndarray
    stored_energy: np.ndarray
    mean_square_acceleration: float
    terminal_energy: float
    passive_harvested_ch2: float


def simulate(rig, strategy, params, excitation, time_step, n_periods=None, rtol=1e-12,
             atol=1e-14, start_period=0, initial_state=(0.0, 0.0),
             initial_energy=None) -> ReferenceRun:
    """Reference run: grid arrays (a⁺, a⁻, z, ż, stored) and integrals (a ReferenceRun).

    ``time_step`` (s) and ``n_periods`` must be the engine's grid for a like-for-like
    comparison (default: ``round(duration / time_step)`` periods of ``time_step``).
    ``start_period``, ``initial_state`` (z m, ż m/s) and ``initial_energy`` (J) start the
    run inside the excitation (periods ``start_period`` … ``start_period + n_periods``).
    """
    m, k, cf, mi = rig.sprung_mass, rig.spring_constant, rig.inherent_damping, rig.inertance
    meq = m + mi
    ke, kt, rint = rig.back_emf_constant, rig.torque_constant, rig.internal_resistance
    d = rig.screw_lead / (2 * math.pi)
    KE = ke * rig.gear_ratio * rig.gearhead_efficiency / (d * rig.screw_efficiency)
    KF = kt * rig.gear_ratio * rig.gearhead_efficiency / (d * rig.screw_efficiency)
    r_load = float(rig.call(_damper.load_resistance, electrical_damping=params.passive_damping))
    h = float(time_step)
    N = int(round(excitation.duration / h)) if n_periods is None else int(n_periods)
    sp = strategy == "self-powered"
    cap = params.battery_capacity if sp else math.inf

    ch2_power = _ch2_power(rig, r_load)

    def rhs_factory(rule, t_mid):
        def rhs(t, w):
            z, zd = float(w[0]), float(w[1])   # Python floats: the same IEEE arithmetic
            # one-sided input at the period ends: ÿ may jump at a breakpoint there
            _, yd, ydd = excitation.evaluate(t, side=1 if t < t_mid else -1)
            yd, ydd = float(yd), float(ydd)
            F = rule(z, zd, yd)
            zdd = (-k * z - cf * zd - F - m * ydd) / meq
            a = zdd + ydd
            I = F / KF
            p_term = KE * zd * I - I * I * rint
            return [zd, zdd, a * a, p_term, ch2_power(zd)]
        return rhs

    def run_period(rule, t0, w0, tol=rtol):
        sol = solve_ivp(rhs_factory(rule, t0 + 0.5 * h), (t0, t0 + h), w0, method="DOP853",
                        rtol=tol, atol=atol)
        return sol.y[:, -1]

    w = np.zeros(5)
    w[:2] = initial_state
    stored = params.initial_energy if initial_energy is None else initial_energy
    a_plus, a_minus, zs, zds, store = [], [], [w[0]], [w[1]], [stored]
    for n in range(start_period, start_period + N):
        t0 = n * h
        _, yd0, ydd0 = (float(v) for v in excitation.evaluate(t0))
        draw = lambda rule: run_period(rule, t0, np.r_[w[:2], 0, 0, 0])[3]
        rule = _force_rule(strategy, params, w[0], w[1], yd0, stored, draw)
        F0 = rule(w[0], w[1], yd0)
        a_plus.append((-k * w[0] - cf * w[1] - F0 + mi * ydd0) / meq)
        w_new = run_period(rule, t0, np.r_[w[:2], 0, 0, 0])
        t1 = t0 + h
        _, yd1, ydd1 = (float(v) for v in excitation.evaluate(t1, side=-1))
        F1 = rule(w_new[0], w_new[1], yd1)
        a_minus.append((-k * w_new[0] - cf * w_new[1] - F1 + mi * ydd1) / meq)
        stored = min(cap, stored + w_new[3])
        w = np.r_[w_new[:2], w[2:] + w_new[2:]]
        zs.append(w[0])
        zds.append(w[1])
        store.append(stored)
    return ReferenceRun(times=h * np.arange(start_period, start_period + N + 1),
                        acceleration=np.array(a_plus), acceleration_left=np.array(a_minus),
                        stroke=np.array(zs), stroke_velocity=np.array(zds),
                        stored_energy=np.array(store),
                        mean_square_acceleration=float(w[2] / (N * h)),
                        terminal_energy=float(w[3]), passive_harvested_ch2=float(w[4]))


def engine_errors(rig, params, bump):
    """Worst relative difference of the control engine from per-period solve_ivp on
    ``bump`` for every strategy (bump peaks and mean-square ẍ), and of the passive
    harvested energy from the integral of the Ch. 2 power; returns (worst, ch2, members)."""
    from symsusp.control import runs as C
    from symsusp.control.laws import STRATEGIES
    res = C.simulate_strategies(rig, STRATEGIES, [bump], params)
    worst = 0.0
    for r in res:
        ref = simulate(rig, r.strategy, params, bump, r.times[1] - r.times[0],
                       n_periods=r.times.size - 1)

        class _M:
            pass
        m = _M()
        m.excitation, m.times = bump, ref.times
        m.acceleration = np.append(ref.acceleration, ref.acceleration_left[-1])
        m.acceleration_left = np.insert(ref.acceleration_left, 0, ref.acceleration[0])
        pk = np.array(C.bump_peaks(m))
        worst = max(worst, float(np.max(np.abs(np.array(C.bump_peaks(r)) / pk - 1))),
                    abs(r.mean_square_acceleration / ref.mean_square_acceleration - 1))
        if r.strategy == "passive":
            ch2 = abs(r.ledger["harvested"] / ref.passive_harvested_ch2 - 1)
    return worst, ch2, len(res)
