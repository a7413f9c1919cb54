"""Any model driven by the road velocity in the time domain: one state space for every
model with a regenerative damper and a ``body_acceleration`` response.

:func:`road_state_space` augments the model's own state space (:meth:`Model.state_space`,
inputs y, ẏ, ÿ) with what a road simulation needs: the road elevation (ẏ = v) at point
contact, or the tire-footprint low-pass ω_c/(s + ω_c) of the road velocity (states u, the
filtered velocity, and y_f with ẏ_f = u, ÿ_f = ω_c (v − u)), and the comfort filter
(controllable canonical form) driven by the body acceleration. Its outputs are those of
:func:`symsusp.stochastic.simulate.state_space`: weighted acceleration a_w (m/s²), stroke
velocity ż (m/s), stroke z (m), body acceleration ẍ (m/s²).

A model may register a faster path of its own (:func:`symsusp.models.fast_path`): the
thesis rig's relative-coordinate form of :mod:`symsusp.stochastic.simulate`, tested equal.
"""

from __future__ import annotations

import numpy as np

from symsusp.core.errors import InputError
from symsusp.roads import iso8608 as _road

COMFORT_RESPONSE = "body_acceleration"
"""The response whose (weighted) RMS rates ride comfort."""


def require_road_model(model) -> None:
    """Refuse a model the road analyses cannot rate: they need a regenerative damper (the
    harvested power) and a ``body_acceleration`` response (the comfort)."""
    if COMFORT_RESPONSE not in model.responses or model.stroke_velocity is None:
        raise InputError(f"the {model.title} has no {COMFORT_RESPONSE} response or no "
                         "regenerative damper: the road analyses rate both")


def road_state_space(model, params, speed, footprint, weighting="thesis"):
    """Continuous (A, B, C, D) of ``model`` with input road velocity v (m/s).

    Parameters
    ----------
    model : symsusp.models.Model
        A model with a regenerative damper, a state space and a ``body_acceleration``
        response.
    params : dict
        Its parameters, SI units (scalars).
    speed, footprint : float
        Vehicle speed (m/s) and tyre footprint length (m; 0: point contact).
    weighting : {"thesis", "iso2631"}
        Comfort filter of the first output.

    Returns
    -------
    A, B, C, D : numpy.ndarray
        Shapes (n, n), (n, 1), (4, n), (4, 1).

    Raises
    ------
    InputError
        The model lacks what the time domain needs, or needs the road acceleration at
        point contact (then a footprint > 0 is required).
    """
    fast = model.fast_path("road_state_space")
    if fast is not None:
        return fast(params, speed, footprint, weighting)
    require_road_model(model)
    ss = model.state_space(**params)
    names = (COMFORT_RESPONSE, model.stroke_velocity, model.stroke)
    needs_acceleration = np.any(ss.B[:, 2] != 0) or any(ss.D[r][2] != 0 for r in names)
    if footprint <= 0 and needs_acceleration:
        raise InputError(f"footprint = {footprint:g} m: the {model.title} is driven by the "
                         "road acceleration too, which only the tire-footprint low-pass "
                         "(footprint > 0) gives from a road velocity")
    wnum, wden = _road.weighting(weighting)
    wnum = np.asarray(wnum, dtype=float) / wden[-1]
    wden = np.asarray(wden, dtype=float) / wden[-1]
    nf = wden.size - 1
    n = ss.A.shape[0]
    road_states = 2 if footprint > 0 else 1           # (u, y_f) or (y,)
    size = n + road_states + nf
    A = np.zeros((size, size))
    B = np.zeros((size, 1))
    # the model's inputs w = (y, ẏ, ÿ) as a row over the state and a feedthrough of v
    w_x = np.zeros((3, size))
    w_v = np.zeros(3)
    if footprint > 0:
        wc = float(_road.tire_cutoff(speed, footprint))
        u, y = n, n + 1
        A[u, u], B[u, 0] = -wc, wc                   # u̇ = ω_c (v − u)
        A[y, u] = 1.0                                # ẏ_f = u
        w_x[0, y], w_x[1, u] = 1.0, 1.0
        w_x[2, u], w_v[2] = -wc, wc                  # ÿ_f = ω_c (v − u)
    else:
        y = n
        B[y, 0] = 1.0                                # ẏ = v
        w_x[0, y], w_v[1] = 1.0, 1.0
    B_model = ss.B[:, :3]
    A[:n, :n] = ss.A
    A[:n, :] += B_model @ w_x
    B[:n, 0] += B_model @ w_v

    def row(response):
        C_r, D_r = np.zeros(size), ss.D[response][:3]
        C_r[:n] = ss.C[response]
        return C_r + D_r @ w_x, float(D_r @ w_v)

    accel, accel_v = row(COMFORT_RESPONSE)
    f0 = n + road_states                             # comfort filter driven by ẍ
    for i in range(nf - 1):
        A[f0 + i, f0 + 1 + i] = 1.0
    A[f0 + nf - 1, f0:] -= wden[:-1]
    A[f0 + nf - 1, :] += accel
    B[f0 + nf - 1, 0] += accel_v
    C = np.zeros((4, size))
    D = np.zeros((4, 1))
    C[0, f0:f0 + wnum.size] = wnum
    for i, response in ((1, model.stroke_velocity), (2, model.stroke)):
        C[i], D[i, 0] = row(response)
    C[3], D[3, 0] = accel, accel_v
    return A, B, C, D


__all__ = ["COMFORT_RESPONSE", "require_road_model", "road_state_space"]
