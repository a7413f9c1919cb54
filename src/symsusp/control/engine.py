"""Batched simulation of the rig under a sampled-data damper controller.

Model
-----
The controller samples the state every ``time_step`` h (s) and holds its mode for one
period (a real SMR controller decides at a finite rate; the thesis' E_d = P_d Δt, eq. 190,
is the energy of one such period). Within a period the damper force is linear in the state,
F_d = α z + β ż + γ ẏ, so the rig is a linear time-invariant system

    s' = A_j s + e₂ (b1_j ẏ(t) + b2 ÿ(t)),     s = (z, ż)      (generated.control)

and one period is integrated exactly: s_{n+1} = Φ_j(h) s_n + g_{j,n} with the 2×2 matrix
exponential in closed form and the input convolution by 4-node Gauss-Legendre quadrature
(the excitations are closed forms, evaluated at the nodes; error ~ (hω)^8).

Advancing the members
---------------------
The rig is time-invariant, so Φ_j(h) is computed once per mode, and the input terms
g_{j,n} of all periods in one vectorised pass (all members together). The mode sequence
is sequential (the next mode depends on the state), so:

* a switching law (``method="auto"``, default) is stepped period by period in plain
  Python floats over precomputed lists, a few multiply-adds and one comparison per
  period (~0.5-1 µs: the 70 s chirp at 1 kHz in 40-110 ms);
* with the numba back end (:mod:`symsusp.core.backend`, ``method="auto"``), every member
  is stepped so, in the compiled loop of :mod:`symsusp.control.jit` (a few ns per period);
* a law with one mode, and every member with ``method="chunks"``, advances in speculative
  chunks of K periods assuming its current mode stays: s_{n+k} = Φ^k s_n +
  Σ_{i<k} Φ^{k-1-i} g_{n+i} (a doubling scan over positive powers of Φ, stable for a
  stiff rig where Φ^{-k} overflows), the law evaluated on the whole chunk and the
  chunk accepted up to the first period whose mode differs; all such members advance
  together, and a chattering one is stepped in plain-Python bursts. Chunks cost ~60 µs
  per switch, so for switching laws (1 500-20 000 switches on the chirp) the plain loop is
  faster (measured in ``bench/control.py``); both give the same modes (tested).

Battery
-------
For self-powered members the energy delivered at the terminals over one period is an
exact quadratic form in s_n (Gauss-Legendre over the period, the node states from the
six-point input interpolant below); the negative force is
selected only if the stored energy covers that period's draw, so the stored energy never
goes below zero. Externally powered strategies have an unbounded store.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.control.laws import CLIP as CLIP_
from symsusp.control.ledger import motor_constants
from symsusp.control.laws import OFF, law_columns, select_modes
from symsusp.control.laws import ON as ON_
from symsusp.control.laws import UNFUNDED as UNFUNDED_
from symsusp.core.errors import InputError
from symsusp.generated import control as _ctl

GAUSS_NODES = 4
_xi, _w = np.polynomial.legendre.leggauss(GAUSS_NODES)
XI = 0.5 * (_xi + 1.0)          # nodes on [0, 1]
WEIGHTS = 0.5 * _w              # weights, sum 1
CHUNK = 256
BURST = 64      # periods per plain-Python burst for a chattering member
SETTLE = 12     # a burst ends once the mode has held this many periods
SHORT_RUN = 8   # a chunk accepted for fewer periods than this starts a burst


def expm2(a21, a22, tau):
    """exp(A τ) for A = [[0, 1], [a21, a22]] in closed form (broadcasting), shape (..., 2, 2).

    ``a21`` (1/s²), ``a22`` (1/s), ``tau`` (s). Exact for real, repeated or complex
    eigenvalues: e^{μτ}[cosh(δτ) I + sinh(δτ)/δ (A - μI)], μ = a22/2, δ² = μ² + a21.
    """
    a21, a22, tau = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a21, a22, tau)))
    mu = 0.5 * a22
    d2 = mu * mu + a21
    x2 = d2 * tau * tau
    small = np.abs(x2) < 1e-6
    root = np.sqrt(np.abs(np.where(small, 1.0, d2)))
    hyper = np.cosh(root * tau), np.sinh(root * tau) / root
    trig = np.cos(root * tau), np.sin(root * tau) / root
    cosh = np.where(d2 >= 0, hyper[0], trig[0])
    sinhc = np.where(d2 >= 0, hyper[1], trig[1])
    cosh = np.where(small, 1 + x2 / 2 + x2 * x2 / 24 + x2**3 / 720, cosh)
    sinhc = np.where(small, tau * (1 + x2 / 6 + x2 * x2 / 120 + x2**3 / 5040), sinhc)
    e = np.exp(mu * tau)
    out = np.empty(a21.shape + (2, 2))
    out[..., 0, 0] = e * (cosh - mu * sinhc)
    out[..., 0, 1] = e * sinhc
    out[..., 1, 0] = e * a21 * sinhc
    out[..., 1, 1] = e * (cosh + mu * sinhc)
    return out


@dataclass
class Plant:
    """Per-member, per-mode coefficients of z̈ = a21 z + a22 ż + b1 ẏ + b2 ÿ (shape (B, J))."""

    a21: np.ndarray
    a22: np.ndarray
    b1: np.ndarray
    b2: np.ndarray


def plant(rig, gains):
    """Mode coefficients from the generated kernel; ``gains`` (B, J, 3) of (α, β, γ)."""
    r = _ctl.mode_state_space(sprung_mass=rig.sprung_mass, spring_constant=rig.spring_constant,
                              inherent_damping=rig.inherent_damping, inertance=rig.inertance,
                              displacement_gain=gains[..., 0], velocity_gain=gains[..., 1],
                              base_velocity_gain=gains[..., 2])
    return Plant(r.stiffness_coefficient, r.damping_coefficient,
                 r.base_velocity_coefficient, r.base_acceleration_coefficient)


QUADRATURE_CONSTANT = 2.9e-7
"""(4!)⁴/(9 (8!)³): the error of 4-point Gauss–Legendre on [0, 1] per unit of the
integrand's 8th derivative. For ∫_0^h e^{λ(h−τ)} f(τ) dτ with a slowly varying input it
makes the relative error per period about 2.9e-7 (h|λ|)⁸."""
QUADRATURE_TOLERANCE = 1e-6
"""Largest relative error per period of the input convolution a run may have."""


def quadrature_error(pl, h) -> tuple[float, float]:
    """(2.9e-7 (hρ)⁸, ρ): ρ the largest |eigenvalue| over the members' modes (1/s), and
    the relative error per period of the input convolution it gives (see
    :data:`QUADRATURE_CONSTANT`)."""
    a21, a22 = np.asarray(pl.a21, dtype=float), np.asarray(pl.a22, dtype=float)
    disc = np.sqrt((0.25 * a22 * a22 + a21).astype(complex))
    rho = float(np.max(np.maximum(np.abs(0.5 * a22 + disc), np.abs(0.5 * a22 - disc))))
    return QUADRATURE_CONSTANT * (h * rho) ** 8, rho


def require_resolved(pl, h) -> None:
    """Refuse a period h (s) the rig's fastest mode is not resolved by: the input
    convolution's error bound above :data:`QUADRATURE_TOLERANCE` (a light, stiff or
    heavily damped rig at a long period)."""
    error, rho = quadrature_error(pl, h)
    if error > QUADRATURE_TOLERANCE:
        longest = (QUADRATURE_TOLERANCE / QUADRATURE_CONSTANT) ** 0.125 / rho
        raise InputError(parameter="time_step", value=h,
                         detail=f"s does not resolve the rig's fastest mode ({rho:.4g} 1/s: "
                                f"{error:.2g} error per period in the input convolution); "
                                f"allowed range (0, {longest:.3g}] s for this rig and law")


def time_grid(excitations, time_step):
    """Common period h (s) and number of periods N: every breakpoint on a period boundary."""
    duration = max(e.duration for e in excitations)
    bps = sorted({b for e in excitations for b in e.breakpoints if b > 0})
    h = float(time_step)
    if bps:
        first = bps[0]
        h = first / math.ceil(first / h - 1e-9)
        for b in bps:
            if abs(b / h - round(b / h)) > 1e-6:
                raise ValueError(f"breakpoint {b} s is not on the grid of period {h} s")
    n = int(math.ceil(duration / h - 1e-9))
    return h, n


def _inputs(excitations, times, side=1):
    """ẏ, ÿ of each member's excitation at ``times``; returns two (B, ...) arrays.

    Members sharing one excitation object are evaluated once. ``side`` -1: left limits.
    """
    cache = {}
    yd, ydd = [], []
    for e in excitations:
        if id(e) not in cache:
            cache[id(e)] = e.evaluate(times, side=side)[1:]
        a, b = cache[id(e)]
        yd.append(a)
        ydd.append(b)
    return np.stack(yd), np.stack(ydd)


# Within a period the excitation is smooth (ÿ jumps only on period boundaries), so the
# particular response at the Gauss nodes is taken from the degree-5 interpolant of the
# input through six points: the period start (right limit), the four Gauss nodes and the
# period end (left limit). Interpolation error ~1.4e-6 (hω)^6 relative (hω = 0.06 for a
# 9 Hz input at 1 ms): below 1e-13, and no excitation evaluations besides the nodes.
INTERP_POINTS = np.concatenate([[0.0], XI, [1.0]])
_vr, _wr = np.polynomial.legendre.leggauss(16)
_VR, _WR = 0.5 * (_vr + 1.0), 0.5 * _wr


def _tall_matmul(a, b, out=None):
    """a @ b for a tall (N, k) and a small (k, n) matrix, in row blocks.

    The blocks stay below OpenBLAS' threading threshold (m·n·k < 2.6e5): one tall
    product is threaded, and on a loaded machine its threads wait for each other
    (measured: median 0.3 ms, outliers 12-40 ms; blocked: 0.4 ms, at most 0.6 ms).
    """
    if out is None:
        out = np.empty((a.shape[0], b.shape[1]))
    rows = max(64, int(2e5 // max(1, a.shape[1] * b.shape[1])))
    for i in range(0, a.shape[0], rows):
        np.matmul(a[i:i + rows], b, out=out[i:i + rows])
    return out


def _lagrange(u):
    """Lagrange basis of :data:`INTERP_POINTS` at ``u`` (dimensionless), shape u.shape + (6,)."""
    u = np.asarray(u, dtype=float)[..., None]
    out = np.ones(u.shape[:-1] + (INTERP_POINTS.size,))
    for k, uk in enumerate(INTERP_POINTS):
        for m_, um in enumerate(INTERP_POINTS):
            if m_ != k:
                out[..., k] *= (u[..., 0] - um) / (uk - um)
    return out


def node_response_weights(a21, a22, h):
    """Particular response at the Gauss nodes to the six interpolation basis inputs.

    W[..., q, k, :] = ∫_0^{hξ_q} exp(A(hξ_q - σ)) e₂ L_k(σ/h) dσ (16-node Gauss-Legendre,
    exact to rounding for these smooth integrands), for A = [[0, 1], [a21, a22]];
    ``a21`` (1/s²), ``a22`` (1/s) of shape S, ``h`` s. Returns shape S + (Q, 6, 2), s.
    """
    tau = h * XI                                                  # (Q,)
    lag = tau[:, None] * (1 - _VR[None, :])                       # (Q, R)
    col = expm2(np.asarray(a21)[..., None, None], np.asarray(a22)[..., None, None],
                lag)[..., :, 1]                                   # S + (Q, R, 2)
    basis = _lagrange(XI[:, None] * _VR[None, :])                 # (Q, R, 6)
    return tau[:, None, None] * np.einsum("r,...qrc,qrk->...qkc", _WR, col, basis)


def six_point_inputs(excitations, times, node_yd, node_ydd, grid=None):
    """ẏ, ÿ at the six interpolation points of every period, two (B, N, 6) arrays.

    ``grid``: the right limits (ẏ, ÿ) at ``times`` if already evaluated, (B, N+1) each.
    Left limits are evaluated only for excitations with breakpoints (elsewhere equal).
    """
    yd_r, ydd_r = _inputs(excitations, times, side=1) if grid is None else grid
    if any(e.breakpoints for e in excitations):
        yd_l, ydd_l = _inputs(excitations, times[1:], side=-1)
    else:
        yd_l, ydd_l = yd_r[:, 1:], ydd_r[:, 1:]
    return (np.concatenate([yd_r[:, :-1, None], node_yd, yd_l[..., None]], axis=-1),
            np.concatenate([ydd_r[:, :-1, None], node_ydd, ydd_l[..., None]], axis=-1))


def particular_at_nodes(weights, b1, b2, yd6, ydd6):
    """Particular state at the Gauss nodes, all modes: (B, J, N, Q, 2) (m, m/s).

    ``weights`` (B, J, Q, 6, 2) from :func:`node_response_weights`; ``b1``, ``b2`` (B, J);
    ``yd6``, ``ydd6`` (B, N, 6).
    """
    B, J, Q = weights.shape[:3]
    N = yd6.shape[1]
    w = np.swapaxes(weights, -2, -3).reshape(B, J, 6, Q * 2)      # (B, J, 6, Q·2)
    # one (N, 12) @ (12, J·Q·2) product per member (BLAS), inputs stacked [ẏ, ÿ]
    m = np.concatenate([b1[:, :, None, None] * w, b2[:, :, None, None] * w], axis=2)
    m = np.moveaxis(m, 1, 2).reshape(B, 12, J * Q * 2)
    out = np.empty((B, N, J * Q * 2))
    for i in range(B):
        _tall_matmul(np.concatenate([yd6[i], ydd6[i]], axis=-1), m[i], out=out[i])
    return np.moveaxis(out.reshape(B, N, J, Q, 2), 2, 1)


def _convolution(pl, weighted_col, yd_q, ydd_q):
    """g[b, j, n] = Σ_q (b1 ẏ + b2 ÿ)(t_n + hξ_q) weighted_col[b, j, q]: (B, J, N, 2).

    One (N, 2Q) @ (2Q, 2) product per member and mode (the input is linear in ẏ, ÿ).
    """
    B, J, Q = weighted_col.shape[:3]
    N = yd_q.shape[1]
    m = np.concatenate([pl.b1[:, :, None, None] * weighted_col,
                        pl.b2[:, :, None, None] * weighted_col], axis=2)   # (B, J, 2Q, 2)
    out = np.empty((B, J, N, 2))
    for i in range(B):
        u = np.concatenate([yd_q[i], ydd_q[i]], axis=-1)                 # (N, 2Q)
        for j in range(J):
            _tall_matmul(u, m[i, j], out=out[i, j])
    return out


@dataclass
class Trajectory:
    """Result of :func:`integrate` (B members, N periods of h seconds)."""

    time_step: float
    times: np.ndarray          # (N+1,) s
    states: np.ndarray         # (B, N+1, 2): z (m), ż (m/s) at the period boundaries
    modes: np.ndarray          # (B, N) mode held over each period
    stored_energy: np.ndarray  # (B, N+1) J (self-powered: the battery; others unbounded)
    spilled_energy: np.ndarray  # (B,) J harvested while the battery was full
    iterations: int
    plant: Plant
    gains: np.ndarray          # (B, J, 3)
    excitations: list
    laws: list
    node_inputs: tuple = None   # ẏ, ÿ at the Gauss nodes, (B, N, Q) each (m/s, m/s²)
    grid_inputs: tuple = None   # ẏ, ÿ at the period boundaries (right limits), (B, N+1)


def integrate(rig, laws, excitations, time_step=1e-3, chunk=CHUNK, initial_state=None,
              scalar=True, method="auto"):
    """Integrate all members in one vectorised run.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    laws : list of symsusp.control.laws.LawTable
        One per member.
    excitations : list of symsusp.control.excitations.Excitation
        One per member (same length as ``laws``).
    time_step : float
        Controller period h, s (the grid is adjusted so breakpoints fall on it).
    chunk : int
        Periods per speculative chunk.
    initial_state : array_like, optional
        (B, 2) initial z (m), ż (m/s); default at rest.
    scalar : bool
        In the chunked path, step chattering members in plain Python for bursts.
    method : {"auto", "chunks", "sequential"}
        How members whose law switches advance: "chunks" (speculative NumPy chunks, all
        such members together), "sequential" (each member period by period in plain
        Python floats over the whole run) or "auto" (sequential: measured faster on every
        switching law, see ``bench/control.py``). Members with one mode always use chunks.

    Returns
    -------
    Trajectory
    """
    B = len(laws)
    h, N = time_grid(excitations, time_step)
    times = h * np.arange(N + 1)
    gains = np.stack([t.gains for t in laws])                      # (B, J, 3)
    pl = plant(rig, gains)
    require_resolved(pl, h)
    cols = law_columns(laws)
    K = int(chunk)

    # Input convolution over each period: g_{b,j,n} = h Σ_q w_q Φ_j(h(1-ξ_q)) e₂ f(t_n+hξ_q)
    node_t = times[:-1, None] + h * XI[None, :]                    # (N, Q)
    yd_q, ydd_q = _inputs(excitations, node_t)                     # (B, N, Q)
    col = expm2(pl.a21[..., None], pl.a22[..., None], h * (1 - XI))[..., :, 1]  # (B,J,Q,2)
    g = _convolution(pl, h * WEIGHTS[:, None] * col, yd_q, ydd_q)  # (B, J, N, 2)
    K_max = max(int(chunk), 16)
    k_steps = h * np.arange(K_max + 1)
    pow_p = expm2(pl.a21[..., None], pl.a22[..., None], k_steps)  # (B, J, K+1, 2, 2)
    grid = _inputs(excitations, times)                              # (B, N+1) right limits
    yd_grid = grid[0]

    self_powered = np.array([t.self_powered for t in laws])
    capacity = np.array([t.battery_capacity for t in laws])
    energy_forms = None
    if self_powered.any():
        # only the self-powered members need the per-period energy inside the loop
        sp = np.nonzero(self_powered)[0]
        sub = Plant(pl.a21[sp], pl.a22[sp], pl.b1[sp], pl.b2[sp])
        Qs, qs, rs = _energy_forms(rig, sub, gains[sp], [excitations[i] for i in sp], h,
                                   times, yd_q[sp], ydd_q[sp], (grid[0][sp], grid[1][sp]))
        Qm = np.zeros((B,) + Qs.shape[1:])
        qv = np.zeros((B,) + qs.shape[1:])
        r = np.zeros((B,) + rs.shape[1:])
        Qm[sp], qv[sp], r[sp] = Qs, qs, rs
        energy_forms = (Qm, qv, r)

    states = np.zeros((B, N + 1, 2))
    if initial_state is not None:
        states[:, 0] = np.asarray(initial_state, dtype=float)
    modes = np.zeros((B, N), dtype=np.int64)
    stored = np.zeros((B, N + 1))
    stored[:, 0] = [t.initial_energy for t in laws]
    spilled = np.zeros(B)

    def step_energy(members, mode, n_idx, s):
        """Terminal energy of one period for (members, mode, n_idx) at states s (A, K, 2)."""
        Qm, qv, r = energy_forms
        mm, mo = members[:, None], mode if mode.ndim == 2 else mode[:, None]
        Q = Qm[mm, mo]                                              # (A, K, 2, 2)
        Qs = (Q @ s[..., None])[..., 0]
        return ((Qs + qv[mm, mo, n_idx]) * s).sum(axis=-1) + r[mm, mo, n_idx]

    def funded_at(members, n_idx, s, energy):
        off = np.full(n_idx.shape, OFF)
        draw = step_energy(members, off, n_idx, s)
        return energy + draw >= 1e-12 * (np.abs(energy) + np.abs(draw))

    pos = np.zeros(B, dtype=np.int64)
    s_cur = states[:, 0].copy()
    e_cur = stored[:, 0].copy()
    zero = np.zeros((B, 1), dtype=np.int64)
    fund0 = funded_at(np.arange(B), zero, s_cur[:, None, :], e_cur[:, None]) \
        if energy_forms is not None else np.ones((B, 1), dtype=bool)
    m_cur = select_modes(cols, s_cur[:, 0:1], s_cur[:, 1:2], yd_grid[:, 0:1], fund0)[:, 0]
    phi1 = pow_p[:, :, 1]                                          # one-period maps
    flags = [(t.skyhook_weight, t.rs_weight, t.continuous, t.self_powered,
              t.skyhook_damping, t.minimum_damping, t.maximum_damping) for t in laws]

    plain_cache = {}

    plain_cache = {}

    def used_modes(t):
        return [ON_, OFF] + ([CLIP_] if t.continuous else []) \
            + ([UNFUNDED_] if t.self_powered else [])

    def plain_lists(b):
        """Member ``b``'s one-period maps, input terms and energy forms as Python floats.

        Only the modes its law can select are converted (the others stay None).
        """
        if b not in plain_cache:
            J = g.shape[1]
            used = used_modes(laws[b])
            pick = lambda arr: [arr[j].tolist() if j in used else None  # noqa: E731
                                for j in range(J)]
            entry = {"P": [tuple(p) for p in phi1[b].reshape(-1, 4).tolist()],
                     "G0": pick(g[b, ..., 0]), "G1": pick(g[b, ..., 1]),
                     "YD": yd_grid[b].tolist()}
            if energy_forms is not None and laws[b].self_powered:
                Qm, qv, r = energy_forms
                entry["Q"] = [tuple(q) for q in Qm[b].reshape(-1, 4).tolist()]
                # modes without force have no terminal energy: no lists (None)
                used = [j for j in used if laws[b].gains[j].any()]
                entry["q0"] = pick(qv[b, ..., 0])
                entry["q1"] = pick(qv[b, ..., 1])
                entry["r"] = pick(r[b])
            plain_cache[b] = entry
        return plain_cache[b]

    def plain_steps(b, stop, settle):
        """Step member ``b`` period by period in plain Python floats up to period ``stop``.

        The same arithmetic as the chunked path and as :func:`select_modes` (a tested
        identity). Used for a whole member whose law switches (``settle`` None), or for a
        burst of a chattering member in the chunked path, which then returns once the mode
        has held for ``settle`` periods. Battery members have their own loop (the energy
        test on every decision); the selection code is the same in both loops.
        """
        L = plain_lists(b)
        PP, GG0, GG1, YD = L["P"], L["G0"], L["G1"], L["YD"]
        wsky, wrs, cont, sp, csky, cmin, cmax = flags[b]
        battery = sp and energy_forms is not None
        n0 = n = int(pos[b])
        z, zd = float(s_cur[b, 0]), float(s_cur[b, 1])
        E, cap, spill = float(e_cur[b]), float(capacity[b]), 0.0
        m = int(m_cur[b])
        p00, p01, p10, p11 = PP[m]
        G0, G1 = GG0[m], GG1[m]
        out_z, out_zd, out_e = [], [], []
        changes = [(n0, m)]          # (first period, mode) of every run
        run = 0
        hold = N + 1 if settle is None else settle
        if not battery:
            while n < stop:
                z, zd = p00 * z + p01 * zd + G0[n], p10 * z + p11 * zd + G1[n]
                out_z.append(z)
                out_zd.append(zd)
                n += 1
                if n >= N:
                    break
                xd = zd + YD[n]
                if wsky * (xd * zd) + wrs * (z * zd) >= 0:
                    new = ON_
                    if cont:
                        demand, zz = csky * xd * zd, zd * zd
                        if demand > cmax * zz or (zd == 0 and xd != 0):
                            new = CLIP_
                        elif demand < cmin * zz:
                            new = OFF
                else:
                    new = OFF
                if new == m:
                    run += 1
                    if run >= hold:
                        break
                else:
                    run = 0
                    m = new
                    changes.append((n, m))
                    p00, p01, p10, p11 = PP[m]
                    G0, G1 = GG0[m], GG1[m]
        else:
            QQ, q0, q1, rr = L["Q"], L["q0"], L["q1"], L["r"]
            O00, O01, O10, O11 = QQ[OFF]
            oq0, oq1, orr = q0[OFF], q1[OFF], rr[OFF]
            Q00, Q01, Q10, Q11 = QQ[m]
            mq0, mq1, mr = q0[m], q1[m], rr[m]
            pending = None   # energy of the coming period, if the funding test computed it
            while n < stop:
                if pending is None:
                    if mq0 is None:          # a mode without force: no terminal energy
                        dE = 0.0
                    else:
                        dE = ((Q00 * z + Q01 * zd + mq0[n]) * z
                              + (Q10 * z + Q11 * zd + mq1[n]) * zd + mr[n])
                else:
                    dE = pending
                    pending = None
                raw = E + dE
                if raw > cap:
                    spill += raw - cap
                    E = cap
                else:
                    E = raw
                out_e.append(E)
                z, zd = p00 * z + p01 * zd + G0[n], p10 * z + p11 * zd + G1[n]
                out_z.append(z)
                out_zd.append(zd)
                n += 1
                if n >= N:
                    break
                xd = zd + YD[n]
                if wsky * (xd * zd) + wrs * (z * zd) >= 0:
                    new = ON_
                    if cont:
                        demand, zz = csky * xd * zd, zd * zd
                        if demand > cmax * zz or (zd == 0 and xd != 0):
                            new = CLIP_
                        elif demand < cmin * zz:
                            new = OFF
                else:
                    d_off = ((O00 * z + O01 * zd + oq0[n]) * z
                             + (O10 * z + O11 * zd + oq1[n]) * zd + orr[n])
                    total = E + d_off
                    # the test of funded_at; total < 0 fails it (its right side is ≥ 0)
                    if total >= 0 and total >= 1e-12 * (abs(E) + abs(d_off)):
                        new = OFF
                        pending = d_off
                    else:
                        new = UNFUNDED_
                if new == m:
                    run += 1
                    if run >= hold:
                        break
                else:
                    run = 0
                    m = new
                    changes.append((n, m))
                    p00, p01, p10, p11 = PP[m]
                    G0, G1 = GG0[m], GG1[m]
                    Q00, Q01, Q10, Q11 = QQ[m]
                    mq0, mq1, mr = q0[m], q1[m], rr[m]
            stored[b, n0 + 1:n + 1] = out_e
            spilled[b] += spill
        states[b, n0 + 1:n + 1, 0] = out_z
        states[b, n0 + 1:n + 1, 1] = out_zd
        starts = [c[0] for c in changes] + [n]
        modes[b, n0:n] = np.repeat([c[1] for c in changes], np.diff(starts))
        pos[b] = n
        s_cur[b] = (z, zd)
        e_cur[b] = E
        m_cur[b] = m

    def compiled_steps(b):
        """As ``plain_steps(b, N, None)``, in the compiled loop of :mod:`symsusp.control.jit`."""
        from symsusp.control.jit import compiled_step_member, empty_forms
        J = g.shape[1]
        battery = bool(laws[b].self_powered and energy_forms is not None)
        if battery:
            Qm, qv, r = energy_forms
            used = used_modes(laws[b])
            forms = (np.ascontiguousarray(Qm[b].reshape(J, 4)),
                     np.ascontiguousarray(qv[b, ..., 0]), np.ascontiguousarray(qv[b, ..., 1]),
                     np.ascontiguousarray(r[b]),
                     np.array([j in used and bool(laws[b].gains[j].any())
                               for j in range(J)]))
        else:
            forms = empty_forms(J, N)
        wsky, wrs, cont, _, csky, cmin, cmax = flags[b]
        z, zd, m, E, spill = compiled_step_member()(
            np.ascontiguousarray(phi1[b].reshape(J, 4)), np.ascontiguousarray(g[b, ..., 0]),
            np.ascontiguousarray(g[b, ..., 1]), np.ascontiguousarray(yd_grid[b]),
            int(pos[b]), float(s_cur[b, 0]), float(s_cur[b, 1]), int(m_cur[b]),
            float(wsky), float(wrs), bool(cont), float(csky), float(cmin), float(cmax),
            battery, float(e_cur[b]), float(capacity[b]), *forms, states[b], modes[b],
            stored[b])
        pos[b] = N
        s_cur[b] = (z, zd)
        e_cur[b] = E
        m_cur[b] = m
        spilled[b] += spill

    if method not in ("auto", "chunks", "sequential"):
        raise ValueError(f"method = {method!r}; allowed auto, chunks, sequential")
    if method != "chunks":
        from symsusp.core.backend import backend
        compiled = backend() == "numba"
        for b, t in enumerate(laws):
            if pos[b] >= N:
                continue
            if compiled:                 # every member: the loop is cheaper than chunks
                compiled_steps(b)
            elif np.ptp(t.gains, axis=0).any():                  # the law has >1 mode
                plain_steps(b, N, None)
    plain_cache.clear()

    iterations = 0
    K = min(64, K_max)
    active = np.nonzero(pos < N)[0]
    lc = {key: (v[active] if isinstance(v, np.ndarray) else v) for key, v in cols.items()}
    while active.size:
        iterations += 1
        ks = np.arange(K)
        n0, j, s0 = pos[active], m_cur[active], s_cur[active]
        idx = np.minimum(n0[:, None] + ks, N - 1)                  # periods n0 .. n0+K-1
        a_col, j_col = active[:, None], j[:, None]
        gk = g[a_col, j_col, idx]                                   # (A, K, 2)
        # s_{n0+k+1} = Φ^{k+1} s_{n0} + Σ_{i≤k} Φ^{k−i} g_{n0+i}: the sum by a doubling
        # scan over positive powers of Φ only (Φ^{-k} overflows for a stiff rig)
        y = gk
        d = 1
        while d < K:
            y = np.concatenate([y[:, :d], y[:, d:] + (pow_p[active, j, d][:, None]
                                                      @ y[:, :-d, :, None])[..., 0]], axis=1)
            d *= 2
        s_next = (pow_p[active, j, 1:K + 1] @ s0[:, None, :, None])[..., 0] + y
        idx1 = np.minimum(idx + 1, N)
        if energy_forms is not None:
            s_prev = np.concatenate([s0[:, None, :], s_next[:, :-1]], axis=1)
            de = step_energy(active, j, idx, s_prev)               # (A, K)
            raw = e_cur[active, None] + np.cumsum(de, axis=1)
            e_seq = np.minimum(raw, capacity[active, None])
            fund = funded_at(active, np.minimum(idx1, N - 1), s_next, e_seq)
        else:
            raw = e_seq = np.broadcast_to(e_cur[active, None], (active.size, K))
            fund = np.ones((1, 1), dtype=bool)
        sel = select_modes(lc, s_next[..., 0], s_next[..., 1], yd_grid[a_col, idx1], fund)
        change = sel != j_col
        first = np.where(change.any(axis=1), np.argmax(change, axis=1) + 1, K)
        L = np.minimum(first, N - n0)
        last = L - 1
        ar = np.arange(active.size)
        if active.size == 1:       # one member: plain slices are cheaper than masks
            b, a, L0 = active[0], n0[0], L[0]
            states[b, a + 1:a + 1 + L0] = s_next[0, :L0]
            modes[b, a:a + L0] = j[0]
            if energy_forms is not None:
                stored[b, a + 1:a + 1 + L0] = e_seq[0, :L0]
        else:
            keep = ks[None, :] < L[:, None]
            rows = np.broadcast_to(a_col, keep.shape)[keep]
            cols_t = (n0[:, None] + 1 + ks)[keep]
            states[rows, cols_t] = s_next[keep]
            modes[rows, cols_t - 1] = np.broadcast_to(j_col, keep.shape)[keep]
            if energy_forms is not None:
                stored[rows, cols_t] = e_seq[keep]
        if energy_forms is not None:
            spilled[active] += raw[ar, last] - e_seq[ar, last]
            e_cur[active] = e_seq[ar, last]
        pos[active] = n0 + L
        s_cur[active] = s_next[ar, last]
        m_cur[active] = sel[ar, last]
        # next chunk length: long when whole chunks were accepted, short when chattering
        longest = int(first.max())
        K = min(K_max, 2 * K) if longest >= K else min(K_max, max(64, 4 * longest))
        if scalar:
            for b in active[(L < SHORT_RUN) & (pos[active] < N)]:
                plain_steps(int(b), min(N, int(pos[b]) + BURST), SETTLE)
        if (pos >= N).any():
            active = np.nonzero(pos < N)[0]
            lc = {key: (v[active] if isinstance(v, np.ndarray) else v)
                  for key, v in cols.items()}
    if energy_forms is None:
        stored[:] = stored[:, :1]      # filled in by the ledger (unbounded store)
    else:
        stored[~self_powered] = stored[~self_powered, :1]
    return Trajectory(h, times, states, modes, stored, spilled, iterations, pl, gains,
                      list(excitations), list(laws), (yd_q, ydd_q), grid)


def node_states(pl, mode_idx, members, excitations, h, t0, s0, inputs=None):
    """States at the Gauss nodes t0 + hξ_q of periods starting at ``t0`` in state ``s0``.

    ``inputs``: (ẏ, ÿ at the nodes (M, P, Q), ẏ, ÿ at the period starts and the end
    (M, P + 1), right limits) if already evaluated (the run's own, sliced), else the
    excitations are evaluated here.

    Parameters
    ----------
    pl : Plant
    mode_idx : numpy.ndarray of int, shape (M, P)
        Mode held in each period.
    members : numpy.ndarray of int, shape (M,)
    excitations : list (one per member row)
    h : float
        Period, s.
    t0 : numpy.ndarray, shape (P,)
        Period start times, s.
    s0 : numpy.ndarray, shape (M, P, 2)
        States at the period starts.

    Returns
    -------
    z, zdot : (M, P, Q) arrays (m, m/s); ydot, yddot at the nodes (M, P, Q)
    """
    from symsusp.core.backend import backend
    rows = np.arange(members.size)[:, None]
    tau = h * XI
    a21m, a22m = pl.a21[members], pl.a22[members]                       # (M, J)
    ends = np.append(t0, t0[-1] + h)
    if inputs is None:
        yd_q, ydd_q = _inputs(excitations, t0[:, None] + tau[None, :])  # (M, P, Q)
        grid = None
    else:
        yd_q, ydd_q, grid = inputs[0], inputs[1], (inputs[2], inputs[3])
    yd6, ydd6 = six_point_inputs(excitations, ends, yd_q, ydd_q, grid)
    weights = node_response_weights(a21m, a22m, h)                      # (M, J, Q, 6, 2)
    if backend() == "numba":
        from symsusp.control.jit import compiled_node_states_member
        loop = compiled_node_states_member()
        phi_j = expm2(a21m[..., None], a22m[..., None], tau)            # (M, J, Q, 2, 2)
        z = np.empty(mode_idx.shape + (tau.size,))
        zd = np.empty_like(z)
        b1, b2 = pl.b1[members], pl.b2[members]
        for i in range(members.size):
            loop(np.ascontiguousarray(mode_idx[i]), np.ascontiguousarray(s0[i]), phi_j[i],
                 weights[i], b1[i], b2[i], yd6[i], ydd6[i], z[i], zd[i])
        return z, zd, yd_q, ydd_q
    phi = expm2(a21m[..., None], a22m[..., None], tau)[rows, mode_idx]  # (M, P, Q, 2, 2)
    hom = (phi @ s0[:, :, None, :, None])[..., 0]
    part = particular_at_nodes(weights, pl.b1[members], pl.b2[members], yd6, ydd6)
    part = np.take_along_axis(part, mode_idx[:, None, :, None, None], axis=1)[:, 0]
    st = hom + part
    return st[..., 0], st[..., 1], yd_q, ydd_q


def _energy_forms(rig, pl, gains, excitations, h, times, yd_q, ydd_q, grid=None):
    """Quadratic forms ΔE = sᵀQ s + qᵀs + r of the terminal energy of one period.

    The force and the stroke velocity at the Gauss nodes are affine in the period-start
    state s and linear in the twelve input values u = (ẏ, ÿ at the six interpolation
    points), so q = uᵀ M and r = uᵀ R u with small per-mode matrices: no per-node arrays.
    Returns Q (B, J, 2, 2), q (B, J, N, 2), r (B, J, N) in J (per member and mode).
    """
    ke, kf = motor_constants(rig)
    kappa = ke / kf
    rho = rig.internal_resistance / kf**2
    B, J = pl.a21.shape
    N = times.size - 1
    Q = XI.size
    tau = h * XI
    phi = expm2(pl.a21[..., None], pl.a22[..., None], tau)               # (B, J, Q, 2, 2)
    yd6, ydd6 = six_point_inputs(excitations, times, yd_q, ydd_q, grid)
    # modes a self-powered law selects and that carry a force (the others: no energy)
    needed = [j for j in range(J) if j != CLIP_ and gains[:, j].any()]
    weights = node_response_weights(pl.a21, pl.a22, h)                   # (B, J, Q, 6, 2)
    select = np.zeros((12, Q))
    select[1 + np.arange(Q), np.arange(Q)] = 1.0          # ẏ at node q is u[1 + q]
    wq = h * WEIGHTS
    Qm = np.zeros((B, J, 2, 2))
    qv = np.zeros((B, J, N, 2))
    r = np.zeros((B, J, N))
    for b in range(B):
        u = np.concatenate([yd6[b], ydd6[b]], axis=-1)                   # (N, 12)
        for jj in needed:
            al, be, ga = gains[b, jj]
            w = np.swapaxes(weights[b, jj], 0, 1)                        # (6, Q, 2)
            part = np.concatenate([pl.b1[b, jj] * w, pl.b2[b, jj] * w])  # (12, Q, 2)
            F0 = al * part[..., 0] + be * part[..., 1] + ga * select     # (12, Q)
            D0 = part[..., 1]
            f1 = al * phi[b, jj, :, 0, :] + be * phi[b, jj, :, 1, :]     # (Q, 2)
            d1 = phi[b, jj, :, 1, :]
            Qb = np.einsum("q,qu,qv->uv", wq, kappa * f1, d1) \
                - np.einsum("q,qu,qv->uv", wq, rho * f1, f1)
            Qm[b, jj] = 0.5 * (Qb + Qb.T)
            M = (F0 * wq) @ (kappa * d1 - 2 * rho * f1) + (D0 * wq) @ (kappa * f1)
            R = (F0 * wq) @ (kappa * D0 - rho * F0).T                    # (12, 12)
            qv[b, jj] = _tall_matmul(u, M)
            r[b, jj] = np.einsum("ni,ni->n", _tall_matmul(u, 0.5 * (R + R.T)), u)
    return Qm, qv, r
