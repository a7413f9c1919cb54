"""Independent numerics for model files: a state-space Lyapunov solve and a frequency-
domain quadrature, built from the file's elements with NumPy alone (no SymPy, none of the
generated kernels), that the derived kernels are checked against.

State space (every node has inertia): with u = x − y (each node's displacement relative
to the road) and v = ẋ (absolute velocities), Newton's law M ẍ + C u̇ + K u = 0 (every
element acts on differences of displacements, or of a node and the road) gives

    u̇ = v − 1 w,    v̇ = −M⁻¹K u − M⁻¹C v + M⁻¹C 1 w,

driven by the road velocity w = ẏ, white on an ISO 8608 road of waviness 2 with two-sided
spectral density π G_d(n0) n0² V (the one-sided convention of symsusp: variance =
∫_0^∞ G dω). A response's variance is C_r P C_rᵀ with A P + P Aᵀ + 2π S B Bᵀ = 0.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

N0 = 0.1
"""ISO 8608 reference spatial frequency n0, cycles/m."""


def matrices(spec, values):
    """(M, C, K, road) of the model file ``spec`` at parameter ``values`` (with the
    machine's ``electrical_damping``, ``inherent_damping`` and ``inertance``), SI units:
    M ẍ + C ẋ + K x = road["m"] ÿ + road["c"] ẏ + road["k"] y."""
    index = {n: i for i, n in enumerate(spec.nodes)}
    n = len(index)
    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    road = {"m": np.zeros(n), "c": np.zeros(n), "k": np.zeros(n)}
    key = {id(M): "m", id(C): "c", id(K): "k"}

    def tie(mat, a, b, value):
        for this, other in ((a, b), (b, a)):
            if this in index:
                mat[index[this], index[this]] += value
                if other in index:
                    mat[index[this], index[other]] -= value
                elif other == "road":
                    road[key[id(mat)]][index[this]] += value
    for e in spec.elements:
        if e.type == "mass":
            M[index[e.nodes[0]], index[e.nodes[0]]] += values[e.value]
        elif e.type == "spring":
            tie(K, *e.nodes, values[e.value])
        elif e.type == "damper":
            tie(C, *e.nodes, values[e.value])
        elif e.type == "inerter":
            tie(M, *e.nodes, values[e.value])
        else:
            tie(C, *e.nodes, values["inherent_damping"] + values["electrical_damping"])
            tie(M, *e.nodes, values["inertance"])
    return M, C, K, road


def _output_row(spec, response, A, B):
    """(C_r, D_r) of a response in the state (u, v) and input w."""
    n = len(spec.nodes)
    index = {name: i for i, name in enumerate(spec.nodes)}
    row, feed = np.zeros(2 * n), np.zeros(1)
    for node, sign in zip(response.of, (1.0, -1.0)):
        if node not in index:            # the road: u is relative to it already
            if response.kind == "velocity":
                feed -= sign
            continue
        i = index[node]
        if response.kind == "displacement":
            row[i] += sign
        elif response.kind == "velocity":
            row[n + i] += sign
        else:
            row += sign * A[n + i]
            feed += sign * B[n + i]
    if response.kind == "displacement" and len(response.of) == 1:
        raise ValueError(f"{response.name}: an absolute displacement has no finite variance")
    return row, feed


def state_space(spec, values):
    """(A, B) of the module docstring's state space.

    Raises
    ------
    ValueError
        An element ties a node to the ground, or an inertance to the road (then
        relative coordinates do not remove the road from the forces).
    """
    if any("ground" in e.nodes for e in spec.elements):
        raise ValueError("the state-space reference takes models tied to the road only")
    M, C, K, road = matrices(spec, values)
    if np.any(road["m"]):
        raise ValueError("an inertance between a node and the road: use the quadrature")
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    ones = np.ones(n)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.concatenate([-ones, Minv @ C @ ones])
    return A, B


def lyapunov_variances(spec, values, roughness, speed):
    """{response: E[r²]} (and ``"stroke_velocity"``, the regenerative damper's) on an ISO
    8608 road of ``roughness`` G_d(n0) (m³) at ``speed`` (m/s), point contact, by a
    Lyapunov solve.

    Raises
    ------
    ValueError
        A response with feedthrough of the white road velocity (infinite variance).
    """
    A, B = state_space(spec, values)
    density = math.pi * roughness * N0**2 * speed          # two-sided S of ẏ
    P = solve_continuous_lyapunov(A, -2 * math.pi * density * np.outer(B, B))
    out = {}
    responses = list(spec.responses)
    damper = spec.damper
    if damper is not None:
        from symsusp.models.spec import ResponseSpec
        responses.append(ResponseSpec("stroke_velocity", "velocity", damper.nodes))
    for r in responses:
        row, feed = _output_row(spec, r, A, B[:, None])
        if np.any(np.abs(feed) > 0):
            raise ValueError(f"{r.name} follows the white road velocity: infinite variance")
        out[r.name] = float(row @ P @ row)
    return out


def _response(spec, name):
    if name == "stroke_velocity":
        from symsusp.models.spec import ResponseSpec
        return ResponseSpec(name, "velocity", spec.damper.nodes)
    return next(x for x in spec.responses if x.name == name)


def transmissibility(spec, values, response, omega):
    """H(iω) of ``response`` per unit road displacement at one ω (rad/s), from a direct
    solve of D(iω) X = F(iω) (massless nodes allowed); ``response`` is a declared
    response or ``"stroke_velocity"`` (the regenerative damper's)."""
    M, C, K, road = matrices(spec, values)
    index = {n: i for i, n in enumerate(spec.nodes)}
    r = _response(spec, response)
    order = {"displacement": 0, "velocity": 1, "acceleration": 2}[r.kind]
    s = 1j * omega
    X = np.linalg.solve(M * s**2 + C * s + K, road["m"] * s**2 + road["c"] * s + road["k"])
    where = sum(sign * (X[index[n]] if n in index else float(n == "road"))
                for n, sign in zip(r.of, (1.0, -1.0)))
    return s**order * where


def quadrature_variance(spec, values, response, roughness, speed, footprint=0.0):
    """E[r²] of ``response`` by adaptive quadrature of |H(iω)/(iω)|² |F(iω)|² S over
    ω ∈ (0, ∞) (:func:`transmissibility`); F is the tire-footprint low-pass
    ω_c/(s + ω_c), ω_c = 0.8 π V / W (none at W = 0)."""
    cutoff = 0.8 * math.pi * speed / footprint if footprint > 0 else math.inf

    def gain(omega):
        low_pass = 1.0 if math.isinf(cutoff) else cutoff**2 / (omega**2 + cutoff**2)
        return abs(transmissibility(spec, values, response, omega) / (1j * omega)) ** 2 \
            * low_pass
    density = math.pi * roughness * N0**2 * speed
    total = 0.0
    edges = [0.0, 1.0, 10.0, 100.0, 1e3, 1e4, np.inf]
    for lo, hi in zip(edges[:-1], edges[1:]):
        total += quad(gain, lo, hi, limit=400, epsabs=0.0, epsrel=1e-12)[0]
    return 2 * density * total


def band_mean_square(spec, values, response, omega_low, omega_high):
    """Mean of |H(iω)|² over [ω_low, ω_high] (rad/s) by adaptive quadrature."""
    value = quad(lambda w: abs(transmissibility(spec, values, response, w)) ** 2,
                 omega_low, omega_high, limit=400, epsabs=0.0, epsrel=1e-13)[0]
    return value / (omega_high - omega_low)


def band_maximum(spec, values, response, omega_low, omega_high, grid=4001):
    """max |H(iω)| over the band: a dense grid, refined by bounded Brent around the best
    point."""
    from scipy.optimize import minimize_scalar
    w = np.linspace(omega_low, omega_high, grid)
    mag = np.array([abs(transmissibility(spec, values, response, x)) for x in w])
    i = int(np.argmax(mag))
    lo, hi = w[max(i - 1, 0)], w[min(i + 1, grid - 1)]
    found = minimize_scalar(lambda x: -abs(transmissibility(spec, values, response, x)),
                            bounds=(lo, hi), method="bounded", options={"xatol": 1e-12 * hi})
    return float(max(mag[i], -found.fun))
