"""The Table 5.2 sensitivity study (thesis rig): how the piecewise-spring model's
bandwidth, power and jumps move with the inherent damping, the load and the band.

It answers whether any c_f explains the thesis' measured widening; it is not a fit.
"""

from __future__ import annotations

from scipy.optimize import brentq

from symsusp.nonlinear import piecewise as P


def summary_at(rig, inherent_damping=None, load_resistance=490.0, f_low=2.0, f_high=10.0):
    """:func:`symsusp.nonlinear.piecewise.summary` (averaging) of ``rig`` with c_f (N·s/m),
    R_load (Ω) and the band f_low-f_high (Hz) changed."""
    c_f = rig.inherent_damping if inherent_damping is None else inherent_damping
    pr = P.PiecewiseRig(rig.replace(inherent_damping=c_f), load_resistance=load_resistance)
    return P.summary(pr, f_low, f_high)


def damping_for_linear_bandwidth(rig, bandwidth, low=50.0, xtol=0.01):
    """The c_f in [``low``, rig's c_f] (N·s/m) at which the linear rig's half-power
    bandwidth (2-10 Hz, 490 Ω) equals ``bandwidth`` (Hz); None when the bandwidths at the
    two ends lie on the same side of it (no such c_f in the interval)."""
    high = rig.inherent_damping

    def gap(c_f):
        return summary_at(rig, c_f).linear.bandwidth_hz - bandwidth
    if not high > low or gap(low) * gap(high) > 0:
        return None
    return brentq(gap, low, high, xtol=xtol)


def hysteresis_threshold(rig, low=20.0, tol=0.1):
    """Largest c_f (N·s/m) in [low, the rig's c_f] at which the averaging sweeps of
    2-10 Hz (490 Ω) still jump (bisection to ``tol``, N·s/m)."""
    high = rig.inherent_damping

    def jumps(c_f):
        pr = P.PiecewiseRig(rig.replace(inherent_damping=c_f))
        return P.summary(pr, 2, 10).nonlinear.up.f_jump is not None
    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if jumps(mid) else (low, mid)
    return 0.5 * (low + high)
