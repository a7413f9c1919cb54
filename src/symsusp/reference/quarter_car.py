"""Independent numerics for the quarter car: Newton's law written out by hand (not from
the generated model), Lyapunov variances on a white road velocity, direct complex solves.

Shared by the tests (``tests/test_models.py``) and the report's validation checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy import linalg

from symsusp.core.result import Result
from symsusp.roads.iso8608 import REFERENCE_SPATIAL_FREQUENCY as N0


def newton_matrices(p):
    """M, C, K and the road forcing (K_y y + C_y ẏ) of the quarter car, by hand.

    ``p`` holds the quarter car's parameters (SI): the damper c_f + c and the inertance m'
    act between body and wheel, the tyre k_t, c_t between wheel and road.
    """
    ms, mu, mi = p["sprung_mass"], p["unsprung_mass"], p["inertance"]
    c = p["inherent_damping"] + p["electrical_damping"]
    k, kt, ct = p["spring_constant"], p["tyre_stiffness"], p["tyre_damping"]
    M = np.array([[ms + mi, -mi], [-mi, mu + mi]])
    C = np.array([[c, -c], [-c, c + ct]])
    K = np.array([[k, -k], [-k, k + kt]])
    return M, C, K, np.array([0.0, kt]), np.array([0.0, ct])


@dataclass(frozen=True)
class QuarterCarResponses(Result):
    """Complex responses of the quarter car per unit road displacement Y at one ω.

    Attributes
    ----------
    body_acceleration : complex
        Ẍ_s/Y, 1/s².
    suspension_travel : complex
        (X_s − X_u)/Y, 1.
    tyre_deflection : complex
        (X_u − Y)/Y, 1.
    dynamic_tyre_load : complex
        (k_t + iω c_t)(X_u − Y)/Y, N/m.
    """

    body_acceleration: complex
    suspension_travel: complex
    tyre_deflection: complex
    dynamic_tyre_load: complex

    def to_dict(self) -> dict:
        """JSON-ready data: each response as ``{"real": ..., "imag": ...}``."""
        return {f.name: {"real": float(getattr(self, f.name).real),
                         "imag": float(getattr(self, f.name).imag)} for f in fields(self)}


def frequency_responses(p, omega) -> QuarterCarResponses:
    """Body acceleration, suspension travel, tyre deflection and dynamic tyre load per
    unit road displacement at ω (rad/s, a scalar), by a direct complex solve."""
    M, C, K, Ky, Cy = newton_matrices(p)
    X = np.linalg.solve(-(omega**2) * M + 1j * omega * C + K, Ky + 1j * omega * Cy)
    return QuarterCarResponses(
        body_acceleration=complex(-(omega**2) * X[0]),
        suspension_travel=complex(X[0] - X[1]),
        tyre_deflection=complex(X[1] - 1),
        dynamic_tyre_load=complex((p["tyre_stiffness"] + 1j * omega * p["tyre_damping"])
                                  * (X[1] - 1)))


@dataclass(frozen=True)
class LyapunovVariances(Result):
    """Stationary variances of the quarter car on a white road velocity (Lyapunov solve).

    Attributes
    ----------
    suspension_travel : float
        E[(x_s − x_u)²], m².
    stroke_velocity : float
        E[(ẋ_s − ẋ_u)²], m²/s².
    tyre_deflection : float
        E[(x_u − y)²], m².
    body_acceleration : float or None
        E[ẍ_s²], m²/s⁴; None where it is infinite (feed-through of ẏ: c_t > 0 and
        m' > 0).
    """

    suspension_travel: float
    stroke_velocity: float
    tyre_deflection: float
    body_acceleration: float | None = None

    def finite(self) -> tuple:
        """``(name, variance)`` pairs of the finite variances, in field order."""
        return tuple((f.name, getattr(self, f.name)) for f in fields(self)
                     if getattr(self, f.name) is not None)


def lyapunov_variances(p, road) -> LyapunovVariances:
    """E[r²] on an ISO 8608 road (waviness 2, point contact), by a Lyapunov solve.

    The road velocity ẏ is white (one-sided PSD 2π G_d(n0) n0² V). States: deflections
    Z = X − y of both masses and absolute velocities V = Ẋ; since K·1 = K_y and
    C·1 = C_y, Newton's law reads Ż = V − 1 ẏ, M V̇ = −K Z − C V + C_y ẏ.

    Returns
    -------
    LyapunovVariances
        suspension_travel (m²), stroke_velocity (m²/s²), tyre_deflection (m²) and, where
        finite (no feed-through of ẏ: c_t = 0 or m' = 0), body_acceleration (m²/s⁴;
        else None).
    """
    M, C, K, Ky, Cy = newton_matrices(p)
    Minv = np.linalg.inv(M)
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -Minv @ K
    A[2:, 2:] = -Minv @ C
    B = np.concatenate([[-1.0, -1.0], Minv @ Cy])[:, None]
    intensity = 2 * math.pi**2 * road.roughness * N0**2 * road.speed  # 2π S0, S0 = π G0 V
    P = linalg.solve_continuous_lyapunov(A, -intensity * B @ B.T)
    outputs = {
        "suspension_travel": np.array([1, -1, 0, 0.0]),
        "stroke_velocity": np.array([0, 0, 1, -1.0]),
        "tyre_deflection": np.array([0, 1, 0, 0.0]),
    }
    if B[2, 0] == 0:
        outputs["body_acceleration"] = A[2]
    return LyapunovVariances(**{name: float(row @ P @ row) for name, row in outputs.items()})


def worst_variance_error(model, vehicles, road) -> float:
    """Largest relative difference between ``model.variance`` and the Lyapunov solve."""
    worst = 0.0
    for p in vehicles:
        for name, value in lyapunov_variances(p, road).finite():
            worst = max(worst, abs(float(model.variance(name, road, **p)) / value - 1))
    return worst


def random_vehicles(rng, n, tyre_damping=True):
    """``n`` random quarter cars across the envelope of the model's tests (SI)."""
    return [dict(sprung_mass=rng.uniform(150, 700), unsprung_mass=rng.uniform(15, 80),
                 spring_constant=rng.uniform(1e4, 8e4), inherent_damping=rng.uniform(0, 500),
                 electrical_damping=rng.uniform(50, 4000), inertance=rng.uniform(0, 60),
                 tyre_stiffness=rng.uniform(1e5, 4e5),
                 tyre_damping=rng.uniform(0, 500) if tyre_damping else 0.0)
            for _ in range(n)]


__all__ = ["LyapunovVariances", "QuarterCarResponses", "frequency_responses",
           "lyapunov_variances", "newton_matrices", "random_vehicles",
           "worst_variance_error"]
