"""The rejected alternative: fixed-step RK4 with the switching law in every stage.

Integrates the continuous-time laws (the mode is re-selected at every RK stage, vectorised
over members with ``numpy.where`` through :func:`symsusp.control.laws.select_modes`).
Used only to measure why symsusp does not integrate this way: a switch inside a step
makes the local error O(h²) instead of O(h⁵), so the global error is first order.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from symsusp.control.laws import law_columns, select_modes
from symsusp.core.result import Result
from symsusp.generated import control as _ctl


def rk4(rig, laws, excitation, step):
    """RK4 over (B, 2) states; returns times (N+1,), states (B, N+1, 2), accelerations.

    Per stage the work is one excitation evaluation (the two mid-step stages share
    theirs), one law selection and the generated ``accelerations`` kernel's body, called on
    the arrays its ``evaluate`` would pass it (the same values to the last bit, without
    the per-call argument handling: the stages are ~10⁵ small calls).
    """
    gains = np.stack([t.gains for t in laws])                  # (B, J, 3)
    cols = law_columns(laws)
    B = len(laws)
    N = int(round(excitation.duration / step))
    h = excitation.duration / N
    rows = np.arange(B)
    funded = np.ones((B, 1), dtype=bool)
    kernel = _ctl.accelerations
    names = kernel.arg_names
    fixed = [np.asarray(v, dtype=float) for v in rig.kernel_args(
        kernel, stroke=0.0, stroke_velocity=0.0, base_acceleration=0.0,
        damper_force=0.0).values()]
    slots = [names.index(n) for n in ("stroke", "stroke_velocity", "base_acceleration",
                                      "damper_force")]
    body = _ctl._accelerations_block
    stroke_acceleration = kernel.output_names.index("stroke_acceleration")

    def inputs(t):
        _, yd, ydd = (float(v) for v in excitation.evaluate(t))
        return np.full((B, 1), yd), yd, np.asarray(ydd, dtype=float)

    def rhs(inp, s):
        yd_column, yd, ydd = inp
        z, zd = s[:, 0], s[:, 1]
        mode = select_modes(cols, s[:, 0:1], s[:, 1:2], yd_column, funded)[:, 0]
        g = gains[rows, mode]
        F = g[:, 0] * z + g[:, 1] * zd + g[:, 2] * yd
        args = fixed.copy()
        for slot, value in zip(slots, (z, zd, ydd, F)):
            args[slot] = value
        rate = np.empty((B, 2))
        rate[:, 0] = zd
        rate[:, 1] = body(*args)[stroke_acceleration]
        return rate

    s = np.zeros((B, 2))
    out = np.zeros((B, N + 1, 2))
    for n in range(N):
        t = n * h
        mid = inputs(t + h / 2)
        k1 = rhs(inputs(t), s)
        k2 = rhs(mid, s + h / 2 * k1)
        k3 = rhs(mid, s + h / 2 * k2)
        k4 = rhs(inputs(t + h), s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[:, n + 1] = s
    return h * np.arange(N + 1), out


@dataclass(frozen=True)
class MethodComparison(Result):
    """RK4 with the switching law in every stage vs symsusp's exact per-period engine.

    Attributes
    ----------
    strategies : tuple of str
        The laws of the batch.
    rk4_error : float
        Worst over the batch of max |z(h) − z(h/2)| / max |z(h/2)| at h = 4e-5 s
        (dimensionless).
    rk4_step_cost : float
        Wall time per RK4 step of the batch at h = 2e-5 s, s.
    engine_seconds : float
        Wall time of the engine for the same batch and excitation, s.
    """

    strategies: tuple
    rk4_error: float
    rk4_step_cost: float
    engine_seconds: float


def method_comparison(rig, params, excitation,
                      strategies=("skyhook-onoff", "rakheja-sankar-onoff", "passive"),
                      steps=(4e-5, 2e-5)) -> MethodComparison:
    """Measure RK4's step-halving error and cost against the engine (method choice).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig.
    params : symsusp.control.laws.ControlParameters
        Control parameters of the laws.
    excitation : symsusp.control.excitations.SpeedHump
        The excitation of every member (a short bump).
    strategies : tuple of str
        Laws of the batch.
    steps : (float, float)
        RK4 step h and h/2, s.

    Returns
    -------
    MethodComparison
    """
    from symsusp.control import runs
    from symsusp.control.laws import law_table
    laws = [law_table(s, params) for s in strategies]
    coarse, fine = steps
    rk = {}
    for h in steps:
        t0 = time.perf_counter()
        _, states = rk4(rig, laws, excitation, h)
        rk[h] = (states[:, ::int(round(coarse / h)), 0], time.perf_counter() - t0,
                 states.shape[1] - 1)
    err = np.abs(rk[coarse][0] - rk[fine][0]).max(axis=1) / np.abs(rk[fine][0]).max(axis=1)
    t0 = time.perf_counter()
    runs.simulate_strategies(rig, strategies, [excitation], params)
    return MethodComparison(strategies=tuple(strategies), rk4_error=float(err.max()),
                            rk4_step_cost=rk[fine][1] / rk[fine][2],
                            engine_seconds=time.perf_counter() - t0)
