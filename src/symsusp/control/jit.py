"""The rig's sampled-data controller loop, compiled with numba (the ``jit`` extra).

:func:`symsusp.control.engine.integrate` precomputes, per member and mode j, the one-period
map Φ_j and the input terms g_{j,n} (NumPy, vectorised over all periods), and, for the
self-powered law, the exact terminal energy of a period as a quadratic form in the state.
What is left is sequential: each period's mode depends on the state just reached. This
module is that loop, period by period, with the same arithmetic in the same order as the
engine's plain-Python loop (``plain_steps``), so both back ends give the same trajectory
(tested to 1e-10 relative; in practice they agree to the last bit or within a few ulp).

Mode selection (thesis Ch. 6, :func:`symsusp.control.laws.select_modes`): ON where
w_sky ẋ ż + w_rs z ż ≥ 0 (the continuous skyhook clips at c_max and drops to c_min), else
OFF; a self-powered member takes OFF only where the stored energy covers the coming
period's draw, else UNFUNDED (no force).
"""

from __future__ import annotations

import numpy as np

from symsusp.control.laws import CLIP, OFF, ON, UNFUNDED


def step_member(P, G0, G1, YD, n0, z, zd, m, wsky, wrs, cont, csky, cmin, cmax, battery,
                E, cap, Q, q0, q1, r, has_energy, states, modes, stored):
    """Advance one member from period ``n0`` to the end of the run.

    Parameters
    ----------
    P : (J, 4) float array
        Φ_j(h) of each mode, row-major (p00, p01, p10, p11).
    G0, G1 : (J, N) float arrays
        Input terms g_{j,n} (m, m/s) of each mode and period.
    YD : (N + 1,) float array
        ẏ at the period boundaries (right limits), m/s.
    n0 : int
        First period; ``z``, ``zd`` (m, m/s) the state and ``m`` the mode there.
    wsky, wrs : float
        Weights of ẋ ż and z ż in the switching product.
    cont : bool
        Continuous skyhook (CLIP and the c_min floor); ``csky``, ``cmin``, ``cmax`` N·s/m.
    battery : bool
        Self-powered: ``E`` J stored at n0, ``cap`` J capacity, ``Q`` (J, 4), ``q0``,
        ``q1``, ``r`` (J, N) the terminal-energy forms, ``has_energy`` (J,) which modes
        have a force.
    states : (N + 1, 2) float array
        Written from row n0 + 1 on; ``modes`` (N,) from n0, ``stored`` (N + 1,) from
        n0 + 1 (battery members only).

    Returns
    -------
    (z, zd, m, E, spill) : the last state, the mode selected there, the stored and the
    spilled energy (J).
    """
    N = G0.shape[1]
    n = n0
    spill = 0.0
    p00, p01, p10, p11 = P[m, 0], P[m, 1], P[m, 2], P[m, 3]
    pending = 0.0
    have_pending = False
    while n < N:
        modes[n] = m
        if battery:
            if have_pending:
                dE = pending
                have_pending = False
            elif not has_energy[m]:
                dE = 0.0
            else:
                dE = ((Q[m, 0] * z + Q[m, 1] * zd + q0[m, n]) * z
                      + (Q[m, 2] * z + Q[m, 3] * zd + q1[m, n]) * zd + r[m, n])
            raw = E + dE
            if raw > cap:
                spill += raw - cap
                E = cap
            else:
                E = raw
            stored[n + 1] = E
        z, zd = p00 * z + p01 * zd + G0[m, n], p10 * z + p11 * zd + G1[m, n]
        states[n + 1, 0] = z
        states[n + 1, 1] = zd
        n += 1
        if n >= N:
            break
        xd = zd + YD[n]
        if wsky * (xd * zd) + wrs * (z * zd) >= 0:
            new = ON
            if cont:
                demand, zz = csky * xd * zd, zd * zd
                if demand > cmax * zz or (zd == 0 and xd != 0):
                    new = CLIP
                elif demand < cmin * zz:
                    new = OFF
        elif battery:
            d_off = ((Q[OFF, 0] * z + Q[OFF, 1] * zd + q0[OFF, n]) * z
                     + (Q[OFF, 2] * z + Q[OFF, 3] * zd + q1[OFF, n]) * zd + r[OFF, n])
            total = E + d_off
            if total >= 0 and total >= 1e-12 * (abs(E) + abs(d_off)):
                new = OFF
                pending = d_off
                have_pending = True
            else:
                new = UNFUNDED
        else:
            new = OFF
        if new != m:
            m = new
            p00, p01, p10, p11 = P[m, 0], P[m, 1], P[m, 2], P[m, 3]
    return z, zd, m, E, spill


def node_states_member(modes, s0, phi, W, b1, b2, yd6, ydd6, z, zd):
    """States at the Gauss nodes of one member's periods, for the mode each period held.

    ``modes`` (P,) and ``s0`` (P, 2) the modes and period-start states; ``phi`` (J, Q, 2, 2)
    Φ_j(h ξ_q); ``W`` (J, Q, 6, 2) the node responses to the six interpolation inputs
    (:func:`symsusp.control.engine.node_response_weights`); ``b1``, ``b2`` (J,) the input
    gains; ``yd6``, ``ydd6`` (P, 6) ẏ, ÿ at the six points of each period. Writes z, ż
    (P, Q) (m, m/s): Φ_j(hξ_q) s₀ + Σ_k W_j[q, k] (b1_j ẏ_k + b2_j ÿ_k), only the held
    mode's (the NumPy path forms every mode's, then gathers).
    """
    for n in range(modes.shape[0]):
        j = modes[n]
        a, b = s0[n, 0], s0[n, 1]
        for q in range(phi.shape[1]):
            u0 = phi[j, q, 0, 0] * a + phi[j, q, 0, 1] * b
            u1 = phi[j, q, 1, 0] * a + phi[j, q, 1, 1] * b
            for k in range(6):
                f = b1[j] * yd6[n, k] + b2[j] * ydd6[n, k]
                u0 += W[j, q, k, 0] * f
                u1 += W[j, q, k, 1] * f
            z[n, q] = u0
            zd[n, q] = u1


SELECT_ON, SELECT_SKY_CONTINUOUS, SELECT_SKY, SELECT_RS, SELECT_GROUND, SELECT_HYBRID = range(6)
"""Mode selectors of the quarter car's laws (:func:`symsusp.control.vehicle._selector`)."""
SKY_ONLY, GROUND_ONLY = 4, 5


def _clipped(desired, zd, mode, cmin, cmax):
    """c = F*/ż clipped to [c_min, c_max] (compared as F* ż against c ż²)."""
    if zd == 0:
        return CLIP if desired != 0 else mode
    demand, zz = desired * zd, zd * zd
    if demand > cmax * zz:
        return CLIP
    if demand < cmin * zz:
        return OFF
    return mode


def _select(selector, z, zd, vs, vu, cs, cg, cmin, cmax, a):
    if selector == SELECT_ON:
        return ON
    if selector == SELECT_SKY_CONTINUOUS:
        return _clipped(cs * vs, zd, ON, cmin, cmax) if vs * zd >= 0 else OFF
    if selector == SELECT_SKY:
        return ON if vs * zd >= 0 else OFF
    if selector == SELECT_RS:
        return ON if -(z * zd) >= 0 else OFF
    if selector == SELECT_GROUND:
        return _clipped(-cg * vu, zd, ON, cmin, cmax) if -vu * zd >= 0 else OFF
    sky, ground = vs * zd >= 0, -vu * zd >= 0
    demand = (a * cs * vs if sky else 0.0) - ((1 - a) * cg * vu if ground else 0.0)
    if sky and ground:
        mode = ON
    elif sky:
        mode = SKY_ONLY
    elif ground:
        mode = GROUND_ONLY
    else:
        mode = OFF
    return _clipped(demand, zd, mode, cmin, cmax)


def _energy(Qm, q, r, j, n, x0, x1, v0, v1):
    i = 4 * n
    return ((Qm[j, 0] * x0 + Qm[j, 1] * x1 + Qm[j, 2] * v0 + Qm[j, 3] * v1 + q[j, i]) * x0
            + (Qm[j, 4] * x0 + Qm[j, 5] * x1 + Qm[j, 6] * v0 + Qm[j, 7] * v1 + q[j, i + 1]) * x1
            + (Qm[j, 8] * x0 + Qm[j, 9] * x1 + Qm[j, 10] * v0 + Qm[j, 11] * v1
               + q[j, i + 2]) * v0
            + (Qm[j, 12] * x0 + Qm[j, 13] * x1 + Qm[j, 14] * v0 + Qm[j, 15] * v1
               + q[j, i + 3]) * v1
            + r[j, n])


def vehicle_member(P, G, selector, cs, cg, cmin, cmax, a, battery, E, cap, Qm, q, r,
                   states, modes, stored):
    """One quarter-car member over the whole run (the loop of
    :func:`symsusp.control.vehicle.integrate`, same arithmetic in the same order).

    ``P`` (J, 16) the one-period maps Φ_j (row-major), ``G`` (J, 4N) the input terms;
    ``selector`` one of the ``SELECT_*`` codes with c_sky, c_gnd, c_min, c_max (N·s/m) and
    the hybrid weight α; ``battery``: self-powered, ``E`` J stored at t = 0, ``cap`` J,
    ``Qm`` (J, 16), ``q`` (J, 4N), ``r`` (J, N) the terminal-energy forms (ON and OFF).
    Writes ``states`` (N + 1, 4) from row 1, ``modes`` (N,), ``stored`` (N + 1,) from 1.
    Returns the energy spilled while the battery was full, J.
    """
    N = modes.shape[0]
    x0 = x1 = v0 = v1 = 0.0
    spill = 0.0
    for n in range(N):
        m = _select(selector, x0 - x1, v0 - v1, v0, v1, cs, cg, cmin, cmax, a)
        if battery:
            if m == ON:
                dE = _energy(Qm, q, r, ON, n, x0, x1, v0, v1)
            else:
                d_off = _energy(Qm, q, r, OFF, n, x0, x1, v0, v1)
                total = E + d_off
                if total >= 0 and total >= 1e-12 * (abs(E) + abs(d_off)):
                    m, dE = OFF, d_off
                else:
                    m, dE = UNFUNDED, 0.0
            raw = E + dE
            if raw > cap:
                spill += raw - cap
                E = cap
            else:
                E = raw
            stored[n + 1] = E
        i = 4 * n
        x0, x1, v0, v1 = (P[m, 0] * x0 + P[m, 1] * x1 + P[m, 2] * v0 + P[m, 3] * v1 + G[m, i],
                          P[m, 4] * x0 + P[m, 5] * x1 + P[m, 6] * v0 + P[m, 7] * v1
                          + G[m, i + 1],
                          P[m, 8] * x0 + P[m, 9] * x1 + P[m, 10] * v0 + P[m, 11] * v1
                          + G[m, i + 2],
                          P[m, 12] * x0 + P[m, 13] * x1 + P[m, 14] * v0 + P[m, 15] * v1
                          + G[m, i + 3])
        states[n + 1, 0] = x0
        states[n + 1, 1] = x1
        states[n + 1, 2] = v0
        states[n + 1, 3] = v1
        modes[n] = m
    return spill


_COMPILED = {}


def compiled_step_member():
    """:func:`step_member` compiled by numba (cached on disk; compiled once per process
    at most, and loaded from the cache after the first run on a machine)."""
    if "step" not in _COMPILED:
        import numba
        _COMPILED["step"] = numba.njit(cache=True, nogil=True)(step_member)
    return _COMPILED["step"]


def compiled_vehicle_member():
    """:func:`vehicle_member` compiled by numba (cached on disk, as
    :func:`compiled_step_member`)."""
    if "vehicle" not in _COMPILED:
        import numba
        jit = numba.njit(cache=True, nogil=True)
        # the helpers are compiled first so that the member loop calls compiled code
        global _clipped, _select, _energy
        _clipped, _select, _energy = jit(_clipped), jit(_select), jit(_energy)
        _COMPILED["vehicle"] = jit(vehicle_member)
    return _COMPILED["vehicle"]


def compiled_node_states_member():
    """:func:`node_states_member` compiled by numba (cached on disk)."""
    if "nodes" not in _COMPILED:
        import numba
        _COMPILED["nodes"] = numba.njit(cache=True, nogil=True)(node_states_member)
    return _COMPILED["nodes"]


def empty_forms(J: int, N: int):
    """Placeholder energy forms for a member without a battery (never read)."""
    return (np.zeros((J, 4)), np.zeros((J, 1)), np.zeros((J, 1)), np.zeros((J, 1)),
            np.zeros(J, dtype=np.bool_))


__all__ = ["SELECT_HYBRID", "SELECT_ON", "compiled_node_states_member", "compiled_step_member",
           "compiled_vehicle_member", "empty_forms", "node_states_member", "step_member",
           "vehicle_member"]
