"""Control strategies on the 2-DOF quarter car: sampled-data runs, metrics, energy ledger.

Model
-----
The plant is the generated quarter car (:meth:`symsusp.models.Model.state_space` with
the electrical damping c = 0): state x = (x_s, x_u, ẋ_s, ẋ_u) (m, m/s), road input
w = (y, ẏ, ÿ), and the damper force command u (+u on the body, −u on the wheel). The
passive part of the damper (c_f, inertance m') is in the plant; a controller sets only
the electrical force F_d, which resists the stroke z = x_s − x_u (F_d = c ż for a passive
resistor), so u = −F_d.

Every law is piecewise linear in the state, F_d = K_j · x in mode j. The Ch. 6 laws of
:mod:`symsusp.control.laws` carry over with the damper's lower end moving with the wheel:
their gains (α, β, γ) on (z, ż, ẏ) act here on (z, ż, ẋ_u), so the skyhook velocity
ż + ẋ_u is the body velocity ẋ_s, and their mode selection
(:func:`symsusp.control.laws.select_modes`) is applied with ẏ → ẋ_u (a tested identity).
Two laws of the quarter-car literature are added:

* groundhook (semi-active): the force of a damper c_gnd from the wheel to the ground,
  F_d = −c_gnd ẋ_u, where it dissipates (−ẋ_u ż ≥ 0), realised as c ż with c clipped to
  [c_min, c_max]; else c_min ż. ``groundhook-active`` is the unconstrained −c_gnd ẋ_u.
* hybrid (semi-active):
  F* = α c_sky ẋ_s [ẋ_s ż ≥ 0] − (1 − α) c_gnd ẋ_u [−ẋ_u ż ≥ 0]
  (each part only where it dissipates), realised as c ż with c = F*/ż clipped to
  [c_min, c_max].

Integration
-----------
As in :mod:`symsusp.control.engine`: the law decides at every controller period h and
holds its mode for the period, within which the closed loop ẋ = A_j x + B_r w(t) is
linear and time-invariant. A period is integrated exactly: Φ_j = exp(A_j h)
(:func:`matrix_exponential`, once per mode), the input convolution by 4-node
Gauss-Legendre quadrature (the excitations are closed forms; ÿ jumps only on period
boundaries). The states at the Gauss nodes (for RMS values and energies) use the same
quadrature on [0, hξ_q]. The period recursion is a plain-Python float loop per member.

Energy ledger
-------------
Road work ∫ −F_t ẏ dt (F_t = k_t (x_u − y) + c_t (ẋ_u − ẏ), the dynamic tyre load) =
Δ(½m_s ẋ_s² + ½m_u ẋ_u² + ½m' ż² + ½k z² + ½k_t (x_u − y)²) + ∫c_f ż²
+ ∫c_t (ẋ_u − ẏ)² + ∫I²R_int + ∫(F_d ż − E_m I) + harvested − spent, every integral by
Gauss-Legendre over the exact trajectory. The self-powered battery is that of the 1-DOF
engine: the negative force is chosen only when the stored energy covers the exact
terminal energy of the coming period (a quadratic form in the state), so the store never
goes below zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.control import laws as _laws
from symsusp.control.engine import _tall_matmul, time_grid
from symsusp.control.excitations import Harmonic
from symsusp.control.laws import CLIP, OFF, ON, UNFUNDED, ControlParameters
from symsusp.control.runs import FrequencyResponse
from symsusp.control.ledger import (ControlSummary, close_ledger, machine_outputs,
                                    motor_constants, summary_fields)
from symsusp.core.backend import backend
from symsusp.core.errors import InputError, require_choice, require_range
from symsusp.core.limits import CONTROL_MEMBER_STEPS, require_size
from symsusp.generated import control as _ctl

VEHICLE_STRATEGIES = _laws.STRATEGIES + ("groundhook-active", "groundhook", "hybrid")
"""Strategy names on the quarter car: every Ch. 6 law, groundhook and the hybrid law."""

SKY_ONLY, GROUND_ONLY = 4, 5      # extra modes of the hybrid law (0: both parts on)
DEFAULT_TIME_STEP = 1e-3          # s
GAUSS_NODES = 4
_xi, _w = np.polynomial.legendre.leggauss(GAUSS_NODES)
XI = 0.5 * (_xi + 1.0)            # nodes on [0, 1]
WEIGHTS = 0.5 * _w                # weights, sum 1
STROKE = np.array([1.0, -1.0, 0.0, 0.0])            # z = x_s − x_u
STROKE_VELOCITY = np.array([0.0, 0.0, 1.0, -1.0])   # ż
VEHICLE_DISSIPATION = ("dissipated_inherent", "dissipated_tyre", "dissipated_internal",
                       "conversion_loss")
"""The quarter car's ledger dissipations, in the order :func:`close_ledger` sums them."""


@dataclass(frozen=True)
class VehicleControlParameters:
    """The Ch. 6 damping levels and battery plus the groundhook terms (SI units).

    Parameters
    ----------
    base : symsusp.control.laws.ControlParameters
        c, c_sky, c_min, c_max (N·s/m), k (N/m), battery capacity and initial energy (J).
    groundhook_damping : float
        c_gnd, N·s/m.
    hybrid_weight : float
        α of the hybrid law, in [0, 1] (1: skyhook, 0: groundhook).
    """

    base: ControlParameters
    groundhook_damping: float
    hybrid_weight: float = 0.5

    def __post_init__(self):
        require_range("groundhook_damping", self.groundhook_damping, 0.0, math.inf,
                      low_open=False, high_open=True, unit="N·s/m")
        require_range("hybrid_weight", self.hybrid_weight, 0.0, 1.0, low_open=False,
                      unit="(α: 1 skyhook, 0 groundhook)")


def vehicle_control_parameters(rig, groundhook_damping=None, hybrid_weight=0.5, **kw):
    """As :func:`symsusp.control.runs.control_parameters` (same keywords, same defaults)
    plus c_gnd (default c_sky) and α (default 0.5)."""
    from symsusp.control.runs import control_parameters
    base = control_parameters(rig, **kw)
    cg = base.skyhook_damping if groundhook_damping is None else float(groundhook_damping)
    return VehicleControlParameters(base, cg, float(hybrid_weight))


@dataclass(frozen=True)
class VehicleLaw:
    """One member's law: force gains per mode, F_d = gains[j] · x (N per m, N·s/m)."""

    strategy: str
    gains: np.ndarray              # (J, 4) on x = (x_s, x_u, ẋ_s, ẋ_u)
    table: object                  # the laws.LawTable of a Ch. 6 law, else None
    self_powered: bool
    c_sky: float
    c_gnd: float
    c_min: float
    c_max: float
    weight: float
    battery_capacity: float
    initial_energy: float


def _state_gain(alpha, beta, gamma):
    """(α, β, γ) on (z, ż, ẋ_u) as a gain on x = (x_s, x_u, ẋ_s, ẋ_u)."""
    return np.array([alpha, -alpha, beta, gamma - beta])


def vehicle_law(strategy: str, p: VehicleControlParameters) -> VehicleLaw:
    """The mode gains of ``strategy`` on the quarter car."""
    require_choice("strategy", strategy, VEHICLE_STRATEGIES)
    b = p.base
    cs, cg, cmin, cmax, a = (b.skyhook_damping, p.groundhook_damping, b.minimum_damping,
                             b.maximum_damping, p.hybrid_weight)
    table = None
    if strategy in _laws.STRATEGIES:
        table = _laws.law_table(strategy, b)
        gains = np.array([_state_gain(*row) for row in table.gains])
    else:
        low, high = _state_gain(0, cmin, 0), _state_gain(0, cmax, 0)
        ground = np.array([0.0, 0.0, 0.0, -cg])
        if strategy == "groundhook-active":
            gains = np.array([ground] * 4)
        elif strategy == "groundhook":
            gains = np.array([ground, low, high, low])
        else:
            sky = np.array([0.0, 0.0, cs, 0.0])
            gains = np.array([a * sky + (1 - a) * ground, low, high, low, a * sky,
                              (1 - a) * ground])
    sp = strategy == "self-powered"
    return VehicleLaw(strategy, gains, table, sp, cs, cg, cmin, cmax, a,
                      b.battery_capacity if sp else math.inf, b.initial_energy)


def _selector(law: VehicleLaw):
    """select(z, ż, ẋ_s, ẋ_u) -> mode, in plain floats (funding is decided by the loop:
    OFF of a self-powered law is returned as OFF)."""
    s, cs, cg, cmin, cmax, a = (law.strategy, law.c_sky, law.c_gnd, law.c_min, law.c_max,
                                law.weight)
    if s in ("passive", "skyhook-active", "groundhook-active"):
        return lambda z, zd, vs, vu: ON

    def clipped(desired, zd, mode):
        """c = F*/ż clipped to [c_min, c_max] (compared as F* ż against c ż²)."""
        if zd == 0:
            return CLIP if desired != 0 else mode
        demand, zz = desired * zd, zd * zd
        if demand > cmax * zz:
            return CLIP
        if demand < cmin * zz:
            return OFF
        return mode

    if s == "skyhook-continuous":
        def select(z, zd, vs, vu):
            if vs * zd >= 0:
                return clipped(cs * vs, zd, ON)
            return OFF
    elif s in ("skyhook-onoff", "modified-skyhook", "modified-skyhook-zero", "self-powered"):
        def select(z, zd, vs, vu):
            return ON if vs * zd >= 0 else OFF
    elif s in ("rakheja-sankar", "rakheja-sankar-onoff"):
        def select(z, zd, vs, vu):
            return ON if -(z * zd) >= 0 else OFF
    elif s == "groundhook":
        def select(z, zd, vs, vu):
            if -vu * zd >= 0:
                return clipped(-cg * vu, zd, ON)
            return OFF
    else:  # hybrid
        def select(z, zd, vs, vu):
            sky, ground = vs * zd >= 0, -vu * zd >= 0
            demand = (a * cs * vs if sky else 0.0) - ((1 - a) * cg * vu if ground else 0.0)
            mode = ON if sky and ground else SKY_ONLY if sky else GROUND_ONLY if ground else OFF
            return clipped(demand, zd, mode)
    return select


@dataclass
class VehiclePlant:
    """Open-loop quarter car without electrical damping (SI units)."""

    A: np.ndarray          # (4, 4)
    force: np.ndarray      # (4,) ẋ per N of F_d (= −B_u)
    road: np.ndarray       # (4, 3) columns y, ẏ, ÿ
    C: dict                # response rows (4,)
    D_road: dict           # (3,)
    D_force: dict          # per N of F_d
    params: dict


def vehicle_plant(rig) -> VehiclePlant:
    """The quarter car of ``rig`` (needs ``unsprung_mass`` and ``tyre_stiffness``)."""
    from symsusp.models import get_model
    from symsusp.stochastic.quarter_car import vehicle_parameters
    p = vehicle_parameters(rig, electrical_damping=0.0)
    ss = get_model("quarter-car").state_space(**p)
    iu = ss.inputs.index("damper_force_command")
    road = [ss.inputs.index(n) for n in ("y", "ydot", "yddot")]
    return VehiclePlant(ss.A, -ss.B[:, iu], ss.B[:, road],
                        {r: np.asarray(v) for r, v in ss.C.items()},
                        {r: np.asarray(v)[road] for r, v in ss.D.items()},
                        {r: -float(np.asarray(v)[iu]) for r, v in ss.D.items()}, p)


def _road_inputs(excitation, times, side=1):
    """(y, ẏ, ÿ) stacked on the last axis, m, m/s, m/s²."""
    return np.stack(excitation.evaluate(times, side=side), axis=-1)


def matrix_exponential(M, order=16):
    """exp(M) for a stack of small matrices (..., n, n): Taylor series of degree ``order``
    on M/2^s with ‖M/2^s‖₁ ≤ 1/2, then s squarings (truncation below 1e-19 relative).

    Batched NumPy products: :func:`scipy.linalg.expm` (the reference in the tests) takes
    ~10 ms per 4×4 matrix on the loaded 2-core machine (its Padé solve stalls in threaded
    LAPACK), this ~3 µs.
    """
    M = np.asarray(M, dtype=float)
    norm = np.abs(M).sum(axis=-2).max(axis=-1)
    s = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / 0.5))).astype(int)
    X = M / np.ldexp(1.0, s)[..., None, None]
    eye = np.broadcast_to(np.eye(M.shape[-1]), M.shape)
    E, term = eye.copy(), eye.copy()
    for k in range(1, order + 1):
        term = term @ X / k
        E = E + term
    for i in range(int(s.max(initial=0))):
        E = np.where((s > i)[..., None, None], E @ E, E)
    return E


@dataclass
class _Modes:
    """Per-mode closed-loop maps of one law (h fixed)."""

    A: np.ndarray            # (J, 4, 4)
    phi: np.ndarray          # (J, 4, 4) expm(A h)
    phi_nodes: np.ndarray    # (J, Q, 4, 4) expm(A h ξ_q)
    conv: np.ndarray         # (J, Q, 4, 3) h w_q expm(A h(1 − ξ_q)) B_r
    inner: np.ndarray        # (J, Q, R, 4, 3) h ξ_q w_r expm(A h ξ_q (1 − ξ_r)) B_r


def _mode_maps(plant, gains, h):
    """Closed-loop matrices and their exponentials for every mode (one batched expm)."""
    A = plant.A[None] + plant.force[None, :, None] * gains[:, None, :]
    J, Q = gains.shape[0], XI.size
    taus = np.concatenate([[h], h * XI, h * (1 - XI),
                           (h * XI[:, None] * (1 - XI[None, :])).ravel()])
    E = matrix_exponential(A[:, None] * taus[None, :, None, None])   # (J, T, 4, 4)
    phi, phi_nodes = E[:, 0], E[:, 1:1 + Q]
    conv = (h * WEIGHTS)[None, :, None, None] * (E[:, 1 + Q:1 + 2 * Q] @ plant.road)
    inner = ((h * XI[:, None] * WEIGHTS[None, :])[None, :, :, None, None]
             * (E[:, 1 + 2 * Q:].reshape(J, Q, Q, 4, 4) @ plant.road))
    return _Modes(A, phi, phi_nodes, conv, inner)


@dataclass
class _Inputs:
    """Road input of one excitation on the grid (N periods of h)."""

    grid_right: np.ndarray   # (N+1, 3) at t_n^+
    grid_left: np.ndarray    # (N+1, 3) at t_n^-
    nodes: np.ndarray        # (N, Q, 3) at t_n + h ξ_q
    inner: np.ndarray        # (N, Q, R, 3) at t_n + h ξ_q ξ_r


def _excitation_inputs(excitation, times, h):
    t0 = times[:-1]
    node_t = t0[:, None] + h * XI[None, :]
    inner_t = t0[:, None, None] + h * XI[None, :, None] * XI[None, None, :]
    right = _road_inputs(excitation, times, 1)
    left = _road_inputs(excitation, times, -1) if excitation.breakpoints else right
    return _Inputs(right, left,
                   _road_inputs(excitation, node_t), _road_inputs(excitation, inner_t))


def _node_particular(maps, inp, j, periods):
    """Particular state at the Gauss nodes of ``periods`` in mode j: (P, Q, 4)."""
    w = inp.inner[periods]                                           # (P, Q, R, 3)
    out = np.empty(w.shape[:2] + (4,))
    for q in range(XI.size):
        m = maps.inner[j, q].transpose(0, 2, 1).reshape(-1, 4)       # (R·3, 4)
        _tall_matmul(np.ascontiguousarray(w[:, q].reshape(w.shape[0], -1)), m, out=out[:, q])
    return out


def _period_input(maps, inp, j):
    """Input term g_{j,n} of every period, (N, 4): x_{n+1} = Φ_j x_n + g_{j,n}."""
    m = maps.conv[j].transpose(0, 2, 1).reshape(-1, 4)               # (Q·3, 4)
    return _tall_matmul(inp.nodes.reshape(inp.nodes.shape[0], -1), m)


def _energy_form(rig, maps, inp, gains, j, h):
    """Terminal energy of one period in mode j: ΔE = xᵀQx + q_n·x + r_n (J)."""
    ke, kf = motor_constants(rig)
    kappa, rho = ke / kf, rig.internal_resistance / kf**2
    K = gains[j]
    f = np.einsum("i,qij->qj", K, maps.phi_nodes[j])                 # (Q, 4)
    d = np.einsum("i,qij->qj", STROKE_VELOCITY, maps.phi_nodes[j])
    part = _node_particular(maps, inp, j, slice(None))               # (N, Q, 4)
    F0, D0 = part @ K, part @ STROKE_VELOCITY                        # (N, Q)
    wq = h * WEIGHTS
    Qm = np.einsum("q,qu,qv->uv", wq, kappa * f, d) - np.einsum("q,qu,qv->uv", wq, rho * f, f)
    Qm = 0.5 * (Qm + Qm.T)
    q = (np.einsum("q,nq,qu->nu", wq, kappa * F0, d) + np.einsum("q,nq,qu->nu", wq, kappa * D0, f)
         - np.einsum("q,nq,qu->nu", wq, 2 * rho * F0, f))
    r = np.einsum("q,nq->n", wq, kappa * F0 * D0 - rho * F0 * F0)
    return Qm, q, r


@dataclass
class VehicleTrajectory:
    """States (N+1, 4) at the period boundaries, modes (N,), stored energy (N+1,) J."""

    law: VehicleLaw
    excitation: object
    time_step: float
    times: np.ndarray
    states: np.ndarray
    modes: np.ndarray
    stored_energy: np.ndarray
    spilled_energy: float


def integrate(rig, law, excitation, time_step=DEFAULT_TIME_STEP, plant=None, inputs=None):
    """One member (a law on an excitation) under the sampled-data controller.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        With a wheel (``unsprung_mass``, ``tyre_stiffness``).
    law : VehicleLaw
    excitation : symsusp.control.excitations.Excitation
    time_step : float
        Controller period h, s (adjusted so the breakpoints fall on the grid).

    Returns
    -------
    VehicleTrajectory
    """
    plant = vehicle_plant(rig) if plant is None else plant
    h, N = time_grid([excitation], time_step)
    times = h * np.arange(N + 1)
    inp = _excitation_inputs(excitation, times, h) if inputs is None else inputs
    maps = _mode_maps(plant, law.gains, h)
    J = law.gains.shape[0]
    single = np.ptp(law.gains, axis=0).max() == 0
    used = [ON] if single else list(range(J))
    states = np.zeros((N + 1, 4))
    modes = np.zeros(N, dtype=np.int64)
    stored = np.full(N + 1, float(law.initial_energy))
    if backend() == "numba":
        spilled = _compiled_run(rig, law, maps, inp, h, used, states, modes, stored)
        _require_bounded(law, states, times)
        return VehicleTrajectory(law, excitation, h, times, states, modes, stored, spilled)
    PP = {j: tuple(maps.phi[j].ravel().tolist()) for j in used}
    GG = {j: _period_input(maps, inp, j).ravel().tolist() for j in used}
    select = _selector(law)
    spilled = 0.0
    x0 = x1 = v0 = v1 = 0.0
    out = []
    mode_list = []
    if not law.self_powered:
        for n in range(N):
            m = select(x0 - x1, v0 - v1, v0, v1)
            p = PP[m]
            g = GG[m]
            i = 4 * n
            x0, x1, v0, v1 = (p[0] * x0 + p[1] * x1 + p[2] * v0 + p[3] * v1 + g[i],
                              p[4] * x0 + p[5] * x1 + p[6] * v0 + p[7] * v1 + g[i + 1],
                              p[8] * x0 + p[9] * x1 + p[10] * v0 + p[11] * v1 + g[i + 2],
                              p[12] * x0 + p[13] * x1 + p[14] * v0 + p[15] * v1 + g[i + 3])
            out.append((x0, x1, v0, v1))
            mode_list.append(m)
    else:
        forms = {}
        for j in (ON, OFF):
            Qm, q, r = _energy_form(rig, maps, inp, law.gains, j, h)
            forms[j] = (tuple(Qm.ravel().tolist()), q.ravel().tolist(), r.tolist())
        E, cap = float(law.initial_energy), float(law.battery_capacity)
        energies = []

        def energy(j, n, x):
            Qm, q, r = forms[j]
            a, b, c, d = x
            i = 4 * n
            return ((Qm[0] * a + Qm[1] * b + Qm[2] * c + Qm[3] * d + q[i]) * a
                    + (Qm[4] * a + Qm[5] * b + Qm[6] * c + Qm[7] * d + q[i + 1]) * b
                    + (Qm[8] * a + Qm[9] * b + Qm[10] * c + Qm[11] * d + q[i + 2]) * c
                    + (Qm[12] * a + Qm[13] * b + Qm[14] * c + Qm[15] * d + q[i + 3]) * d
                    + r[n])

        for n in range(N):
            x = (x0, x1, v0, v1)
            m = select(x0 - x1, v0 - v1, v0, v1)
            if m == ON:
                dE = energy(ON, n, x)
            else:
                d_off = energy(OFF, n, x)
                total = E + d_off
                if total >= 0 and total >= 1e-12 * (abs(E) + abs(d_off)):
                    m, dE = OFF, d_off
                else:
                    m, dE = UNFUNDED, 0.0
            raw = E + dE
            if raw > cap:
                spilled += raw - cap
                E = cap
            else:
                E = raw
            energies.append(E)
            p = PP[m]
            g = GG[m]
            i = 4 * n
            x0, x1, v0, v1 = (p[0] * x0 + p[1] * x1 + p[2] * v0 + p[3] * v1 + g[i],
                              p[4] * x0 + p[5] * x1 + p[6] * v0 + p[7] * v1 + g[i + 1],
                              p[8] * x0 + p[9] * x1 + p[10] * v0 + p[11] * v1 + g[i + 2],
                              p[12] * x0 + p[13] * x1 + p[14] * v0 + p[15] * v1 + g[i + 3])
            out.append((x0, x1, v0, v1))
            mode_list.append(m)
        stored[1:] = energies
    if N:
        states[1:] = out
        modes[:] = mode_list
    _require_bounded(law, states, times)
    return VehicleTrajectory(law, excitation, h, times, states, modes, stored, spilled)


SELECTORS = {"passive": 0, "skyhook-active": 0, "groundhook-active": 0,
             "skyhook-continuous": 1, "skyhook-onoff": 2, "modified-skyhook": 2,
             "modified-skyhook-zero": 2, "self-powered": 2, "rakheja-sankar": 3,
             "rakheja-sankar-onoff": 3, "groundhook": 4, "hybrid": 5}
"""The selector code of each law in :mod:`symsusp.control.jit` (as :func:`_selector`)."""


def _compiled_run(rig, law, maps, inp, h, used, states, modes, stored):
    """The loop of :func:`integrate` in :func:`symsusp.control.jit.vehicle_member`; returns
    the spilled energy, J (``states``, ``modes``, ``stored`` written in place)."""
    from symsusp.control.jit import compiled_vehicle_member
    J, N = law.gains.shape[0], modes.size
    P = np.zeros((J, 16))
    G = np.zeros((J, 4 * N))
    for j in used:
        P[j] = maps.phi[j].ravel()
        G[j] = _period_input(maps, inp, j).ravel()
    Qm, q, r = np.zeros((J, 16)), np.zeros((J, 4 * N)), np.zeros((J, N))
    if law.self_powered:
        for j in (ON, OFF):
            Qj, qj, rj = _energy_form(rig, maps, inp, law.gains, j, h)
            Qm[j], q[j], r[j] = Qj.ravel(), qj.ravel(), rj
    return compiled_vehicle_member()(
        P, G, SELECTORS[law.strategy], float(law.c_sky), float(law.c_gnd),
        float(law.c_min), float(law.c_max), float(law.weight), bool(law.self_powered),
        float(law.initial_energy), float(law.battery_capacity), Qm, q, r, states, modes,
        stored)


DIVERGED = 1e50
"""|state| (m, m/s) beyond which a run is reported as diverged instead of overflowing."""


def _require_bounded(law, states, times):
    """InputError when the closed loop has diverged (an unstable law, e.g. the negative
    force of eq. 182 on the wheel hop); finite but large values are kept."""
    with np.errstate(invalid="ignore"):
        bad = ~(np.abs(states) <= DIVERGED).all(axis=1)
    if bad.any():
        t = float(times[np.argmax(bad)])
        raise InputError(parameter="strategy", value=law.strategy,
                         detail=f"diverges on this excitation: |x| passes {DIVERGED:g} by "
                                f"t = {t:.6g} s (the closed loop is unstable; for "
                                "modified-skyhook keep c_sky below about c_f, or simulate "
                                "a shorter duration)")


@dataclass
class VehicleMemberResult:
    """Time series, ledger and metrics of one quarter-car run (SI units)."""

    strategy: str
    excitation: object
    times: np.ndarray               # period boundaries, s (N+1)
    states: np.ndarray              # (N+1, 4): x_s, x_u (m), ẋ_s, ẋ_u (m/s)
    body_acceleration: np.ndarray   # ẍ_s(t_n^+), m/s² (last entry a left limit)
    body_acceleration_left: np.ndarray  # ẍ_s(t_n^-), m/s² (first entry a right limit)
    suspension_travel: np.ndarray   # z, m
    stroke_velocity: np.ndarray     # ż, m/s
    dynamic_tyre_load: np.ndarray   # k_t (x_u − y) + c_t (ẋ_u − ẏ), N
    damper_force: np.ndarray        # F_d(t_n^+), N
    reference_current: np.ndarray   # I_ref(t_n^+), A
    load_resistance: np.ndarray     # synthesised R_load(t_n^+), Ω
    terminal_power: np.ndarray      # P_term(t_n^+), W
    stored_energy: np.ndarray       # J
    modes: np.ndarray
    ledger: dict
    mean_square: dict               # (1/T)∫r² dt for body_acceleration, dynamic_tyre_load,
    #                                 suspension_travel
    period_square: dict             # ∫r² dt over each period (N,), same responses
    metrics: object = None


def _energy_terms(plant, x, w):
    """½m_s ẋ_s² + ½m_u ẋ_u² + ½m' ż² + ½k z² + ½k_t (x_u − y)², J.

    ``x`` (…, 4) states, ``w`` (…, 3) road inputs."""
    p = plant.params
    z, zd = x[..., 0] - x[..., 1], x[..., 2] - x[..., 3]
    return 0.5 * (p["sprung_mass"] * x[..., 2]**2 + p["unsprung_mass"] * x[..., 3]**2
                  + p["inertance"] * zd**2 + p["spring_constant"] * z**2
                  + p["tyre_stiffness"] * (x[..., 1] - w[..., 0])**2)


def _response(plant, name, x, w, force):
    return x @ plant.C[name] + w @ plant.D_road[name] + plant.D_force[name] * force


def post_process(rig, plant, traj, inputs=None) -> VehicleMemberResult:
    """Responses at the boundaries, RMS integrals and the energy ledger of one member."""
    law, e, h, times = traj.law, traj.excitation, traj.time_step, traj.times
    N = times.size - 1
    inp = _excitation_inputs(e, times, h) if inputs is None else inputs
    maps = _mode_maps(plant, law.gains, h)
    x, md = traj.states, traj.modes
    # states at the Gauss nodes, per mode
    xn = np.empty((N, XI.size, 4))
    for j in np.unique(md):
        sel = np.nonzero(md == j)[0]
        xn[sel] = (np.einsum("qij,pj->pqi", maps.phi_nodes[j], x[sel])
                   + _node_particular(maps, inp, j, sel))
    Kn = law.gains[md]                                        # (N, 4)
    Fn = np.einsum("pqi,pi->pq", xn, Kn)
    zdn = xn @ STROKE_VELOCITY
    wn = inp.nodes
    acc_n = _response(plant, "body_acceleration", xn, wn, Fn)
    tyre_n = _response(plant, "dynamic_tyre_load", xn, wn, Fn)
    travel_n = xn @ STROKE
    p = plant.params
    el = rig.call(_ctl.electrical_power, damper_force=Fn, stroke_velocity=zdn)
    wq = h * WEIGHTS
    quad = lambda v: float(np.einsum("q,pq->", wq, v))
    c_t = p["tyre_damping"]
    tyre_rel = xn[..., 3] - wn[..., 1]
    ledger = {
        "work_input": quad(-tyre_n * wn[..., 1]),
        "dissipated_inherent": quad(p["inherent_damping"] * zdn * zdn),
        "dissipated_tyre": quad(c_t * tyre_rel * tyre_rel),
        "dissipated_internal": quad(el.internal_loss),
        "conversion_loss": quad(el.conversion_loss),
        "harvested": quad(np.maximum(el.terminal_power, 0.0)),
        "spent_active": quad(np.maximum(-el.terminal_power, 0.0)),
        "spilled": float(traj.spilled_energy),
    }
    e_mech = _energy_terms(plant, x[[0, -1]], np.stack([inp.grid_right[0], inp.grid_left[-1]]))
    ledger["mechanical_energy_change"] = float(e_mech[1] - e_mech[0])
    terminal_per = np.einsum("q,pq->p", wq, el.terminal_power)
    if law.self_powered:
        stored = traj.stored_energy
    else:
        stored = law.initial_energy + np.concatenate([[0.0], np.cumsum(terminal_per)])
    ledger["stored_change"] = float(stored[-1] - stored[0])
    close_ledger(ledger, VEHICLE_DISSIPATION)
    # boundary values: right limits use the period's mode, left limits the previous one
    mode_r = np.append(md, md[-1]) if N else np.zeros(1, dtype=int)
    mode_l = np.insert(md, 0, md[0]) if N else np.zeros(1, dtype=int)
    F_r = np.einsum("ni,ni->n", x, law.gains[mode_r])
    F_l = np.einsum("ni,ni->n", x, law.gains[mode_l])
    a_r = _response(plant, "body_acceleration", x, inp.grid_right, F_r)
    a_l = _response(plant, "body_acceleration", x, inp.grid_left, F_l)
    a_r[-1], a_l[0] = a_l[-1], a_r[0]
    tyre = _response(plant, "dynamic_tyre_load", x, inp.grid_right, F_r)
    zd = x @ STROKE_VELOCITY
    el_r, r_syn = machine_outputs(rig, F_r, zd)
    T = times[-1]
    period_square = {name: np.einsum("q,pq->p", wq, v * v) for name, v in
                     (("body_acceleration", acc_n), ("dynamic_tyre_load", tyre_n),
                      ("suspension_travel", travel_n))}
    mean_square = {name: float(v.sum() / T) for name, v in period_square.items()}
    return VehicleMemberResult(
        strategy=law.strategy, excitation=e, times=times, states=x, body_acceleration=a_r,
        body_acceleration_left=a_l, suspension_travel=x @ STROKE, stroke_velocity=zd,
        dynamic_tyre_load=tyre, damper_force=F_r, reference_current=el_r.current,
        load_resistance=r_syn, terminal_power=el_r.terminal_power, stored_energy=stored,
        modes=md, ledger=ledger, mean_square=mean_square, period_square=period_square)


@dataclass(frozen=True)
class VehicleControlSummary(ControlSummary):
    """The CLI contract for one quarter-car member: the fields of the 1-DOF
    :class:`symsusp.control.ledger.ControlSummary` (``peak_acceleration`` is
    [largest |ẍ_s|] over the period boundaries, both one-sided limits, m/s²) plus the
    quarter car's (SI units).

    Attributes
    ----------
    peak_body_acceleration : float
        Same as ``peak_acceleration[0]``, m/s².
    peak_suspension_travel : float
        Largest |z| = |x_s − x_u| at the period boundaries, m.
    rms_suspension_travel : float
        m.
    rms_dynamic_tyre_load : float
        RMS of k_t (x_u − y) + c_t (ẋ_u − ẏ), N.
    peak_dynamic_tyre_load : float
        Largest |dynamic tyre load| at the period boundaries, N.
    """

    peak_body_acceleration: float
    peak_suspension_travel: float
    rms_suspension_travel: float
    rms_dynamic_tyre_load: float
    peak_dynamic_tyre_load: float


def summarise(r: VehicleMemberResult, rig=None) -> VehicleControlSummary:
    """The CLI contract for one member (see :class:`VehicleControlSummary`); ``rig``
    gives the ratings it is flagged against."""
    peak = float(max(np.abs(r.body_acceleration).max(), np.abs(r.body_acceleration_left).max()))
    return VehicleControlSummary(
        **summary_fields([peak], r.mean_square["body_acceleration"], r.ledger,
                         r.stored_energy, r.reference_current, r.load_resistance, rig,
                         float(r.times[-1] - r.times[0]), r.suspension_travel),
        peak_body_acceleration=peak,
        peak_suspension_travel=float(np.abs(r.suspension_travel).max()),
        rms_suspension_travel=math.sqrt(r.mean_square["suspension_travel"]),
        rms_dynamic_tyre_load=math.sqrt(r.mean_square["dynamic_tyre_load"]),
        peak_dynamic_tyre_load=float(np.abs(r.dynamic_tyre_load).max()))


def simulate_strategies(rig, strategies, excitations, params, time_step=DEFAULT_TIME_STEP):
    """Every (strategy, excitation) pair on the quarter car, strategy-major.

    ``params`` a :class:`VehicleControlParameters`; ``time_step`` s.

    Returns
    -------
    list of VehicleMemberResult (``metrics`` set to the :class:`VehicleControlSummary`)

    Raises
    ------
    InputError
        Unknown strategy, time step outside (0, 0.01] s, too many member-steps, or a
        self-powered c_sky above c_max of the machine.
    """
    strategies = list(strategies)
    for s in strategies:
        require_choice("strategy", s, VEHICLE_STRATEGIES)
    require_range("time_step", time_step, 0.0, 0.01, unit="s")
    longest = max((e.duration for e in excitations), default=0.0)
    require_size("duration", longest, len(strategies) * len(excitations) * longest / time_step,
                 CONTROL_MEMBER_STEPS, "member-steps (strategies × excitations × duration / "
                 "time_step)", "simulate fewer strategies or excitations, or shorter ones, "
                 "per call", unit="s")
    if params.base.skyhook_damping > rig.maximum_damping and "self-powered" in strategies:
        raise InputError(f"skyhook_damping = {params.base.skyhook_damping:g} N·s/m is above "
                         f"c_max = {rig.maximum_damping:g} N·s/m: the self-powered "
                         "regeneration mode cannot harvest; allowed range [0, c_max]")
    plant = vehicle_plant(rig)
    cache = {}
    results = []
    for s in strategies:
        law = vehicle_law(s, params)
        for e in excitations:
            if id(e) not in cache:
                h, N = time_grid([e], time_step)
                cache[id(e)] = _excitation_inputs(e, h * np.arange(N + 1), h)
            traj = integrate(rig, law, e, time_step, plant=plant, inputs=cache[id(e)])
            res = post_process(rig, plant, traj, inputs=cache[id(e)])
            res.metrics = summarise(res, rig)
            results.append(res)
    return results


@dataclass(frozen=True)
class VehicleFrequencyResponse(FrequencyResponse):
    """Steady-state body-acceleration transmissibility per strategy and frequency: the
    fields (and ``.plot``) of :class:`symsusp.control.runs.FrequencyResponse`, with the
    body acceleration ẍ_s for ẍ (RMS(ẍ_s)/RMS(ÿ) over the whole cycles of the last 2 s,
    1; ``peak`` the largest |ẍ_s| there, m/s²) and ``results`` a strategy-major list of
    :class:`VehicleMemberResult` (not in ``to_dict()``)."""


def _tail_transmissibility(r, span=2.0):
    """RMS(ẍ_s)/RMS(ÿ) and max |ẍ_s| over the whole cycles of the last ``span`` s."""
    e = r.excitation
    h = r.times[1] - r.times[0]
    n_per = int(round(max(2, int(span * e.frequency)) / e.frequency / h))
    msq = r.period_square["body_acceleration"][-n_per:].sum() / (n_per * h)
    base_rms = e.amplitude * (2 * math.pi * e.frequency) ** 2 / math.sqrt(2)
    k = n_per + 1
    peak = max(np.abs(r.body_acceleration[-k:]).max(),
               np.abs(r.body_acceleration_left[-k:]).max())
    return math.sqrt(msq) / base_rms, float(peak)


def frequency_response(rig, strategies, params, frequencies=None, amplitude=0.02, duration=6.0,
                       time_step=DEFAULT_TIME_STEP):
    """Steady-state body-acceleration transmissibility of each strategy (harmonic road).

    Frequencies Hz (default the thesis' 2-9 Hz in 0.5 Hz steps), amplitude m, duration s.

    Returns
    -------
    VehicleFrequencyResponse
    """
    from symsusp.control.runs import THESIS_FREQUENCIES
    freqs = THESIS_FREQUENCIES if frequencies is None else np.asarray(frequencies, float)
    excs = [Harmonic(frequency=float(f), amplitude=amplitude, duration=duration)
            for f in freqs]
    results = simulate_strategies(rig, strategies, excs, params, time_step=time_step)
    S, F = len(strategies), len(excs)
    tr, peak = np.empty(S * F), np.empty(S * F)
    for i, r in enumerate(results):
        tr[i], peak[i] = _tail_transmissibility(r)
    tr, peak = tr.reshape(S, F), peak.reshape(S, F)
    return VehicleFrequencyResponse(tuple(strategies), freqs, tr,
                                    np.sqrt(np.mean(tr**2, axis=1)), peak, results)


__all__ = [
    "VEHICLE_STRATEGIES",
    "VehicleControlParameters",
    "VehicleControlSummary",
    "VehicleFrequencyResponse",
    "VehicleLaw",
    "VehicleMemberResult",
    "frequency_response",
    "integrate",
    "post_process",
    "simulate_strategies",
    "summarise",
    "vehicle_control_parameters",
    "vehicle_law",
    "vehicle_plant",
]
