"""Independent numerics for the Duffing suspension (Ch. 5.2-5.3): what the multiple-scales
closed forms and the average-power formulas are checked against.

The tests and the report's validation table call these functions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import fsolve

from symsusp.core.result import Result
from symsusp.generated import duffing as gd
from symsusp.nonlinear import duffing as D


def duffing_checks():
    """The σ = 10 foci of eqs. 110-111 and two errors of the multiple-scales closed forms.

    Returns
    -------
    p : DuffingParameters
        The thesis' Fig. 5.5 parameters.
    foci : list of (a, γ)
        The stable steady states at σ = 10 (closed form).
    worst_fsolve : float
        Worst relative difference of the foci from scipy fsolve on the modulation
        right-hand sides started 5 % away.
    worst_small : float
        Worst relative amplitude difference, multiple scales vs harmonic balance
        (5 odd harmonics, continuation) at ε = 0.01, |εσ| ≤ 0.05.
    points : int
        Steady states compared for ``worst_small``.
    """
    p = D.DuffingParameters()
    amp, gam, st = D.mms_steady_states(p, [10.0])
    foci = sorted((a, g) for a, g, s in zip(amp[0], gam[0], st[0]) if s)
    worst_fs = 0.0
    for a0, g0 in foci:
        sol = fsolve(lambda y: [float(v) for v in gd.modulation(
            amplitude=y[0], gamma=y[1], sigma=10.0, mu=p.mu, forcing=p.forcing,
            cubic_stiffness=p.cubic_stiffness)],
                     [a0 * 1.05, g0 + 0.05], xtol=1e-13)
        worst_fs = max(worst_fs, float(np.max(np.abs(sol - [a0, g0]) / [a0, g0])))
    # MMS vs HB, ε = 0.01, |εσ| ≤ 0.05
    worst_small = 0.0
    pts = 0
    for eps in (0.01,):
        q = D.DuffingParameters(eps, 0.5, 2.0, 1.0)
        hb, br = D.hb_branch(q, -5.0, 5.0)
        for s in np.linspace(-5, 5, 11):
            a_m, _, _ = D.mms_steady_states(q, [s])
            num = D.hb_states_at(q, s, hb, br)
            mm = a_m[0][~np.isnan(a_m[0])]
            for x, n in zip(mm, num):
                worst_small = max(worst_small, abs(x - n["a"]) / n["a"])
                pts += 1
    return p, foci, worst_fs, worst_small, pts


def average_power_formula_error(rig, n=20, seed=5):
    """Worst relative difference of the average-power formulas eqs. 127-128 (generated
    ``average_power``) from a trapezoidal period average of P_inst = V·I for
    z = A cos(ωt − γ), at ``n`` random (A, ω, γ, α_N, R_load)."""
    rng = np.random.default_rng(seed)
    worst_formula = 0.0
    for _ in range(n):
        A, w, ph = rng.uniform(0.001, 0.02), rng.uniform(5, 80), rng.uniform(0, 3)
        alpha, R = rng.uniform(0.01, 2), rng.uniform(20, 1000)
        ps, pi = D.average_power_quadrature(rig, A, w, ph, alpha, R)
        fo = rig.call(gd.average_power, stroke_amplitude=A, omega=w,
                      inductor_nonlinearity=alpha, load_resistance=R)
        worst_formula = max(worst_formula, abs(ps - fo.spring) / fo.spring,
                            abs(pi - fo.inductor) / max(abs(fo.spring), abs(fo.inductor)))
    return worst_formula


@dataclass(frozen=True)
class EpsilonErrors(Result):
    """Multiple scales vs harmonic balance as ε grows (μ = 0.5, f = 2, k* = 1).

    Attributes
    ----------
    epsilons : numpy.ndarray
        ε values (dimensionless).
    sigmas : numpy.ndarray
        Detunings σ at which every harmonic-balance steady state is compared.
    worst : numpy.ndarray
        Per ε, the worst relative first-harmonic amplitude error of the nearest
        multiple-scales state (dimensionless; first order in ε).
    """

    epsilons: np.ndarray
    sigmas: np.ndarray
    worst: np.ndarray

    def plot(self, ax=None):
        """The errors against ε on log axes with an ∝ ε guide
        (:func:`symsusp.plotting.nonlinear.epsilon_error_axes`)."""
        from symsusp.plotting.nonlinear import epsilon_error_axes
        return epsilon_error_axes(self, ax=ax)


def epsilon_errors(sigmas=(1.0, 3.0), epsilons=(0.005, 0.01, 0.02, 0.05, 0.1)):
    """Worst relative first-harmonic amplitude error of multiple scales vs harmonic balance.

    Parameters
    ----------
    sigmas : sequence of float
        Detunings σ (dimensionless).
    epsilons : sequence of float
        Small parameters ε.

    Returns
    -------
    EpsilonErrors
    """
    out = []
    for e in epsilons:
        p = D.DuffingParameters(e, 0.5, 2.0, 1.0)
        hb, br = D.hb_branch(p, -6, 8)
        worst = 0.0
        for s in sigmas:
            amp, _, _ = D.mms_steady_states(p, [s])
            num = D.hb_states_at(p, s, hb, br)
            mms = amp[0][~np.isnan(amp[0])]
            for n in num:           # each exact state against the nearest MMS state
                a_m = mms[np.argmin(np.abs(mms - n["a"]))]
                worst = max(worst, abs(a_m - n["a"]) / n["a"])
        out.append(worst)
    return EpsilonErrors(epsilons=np.array(epsilons, dtype=float),
                         sigmas=np.array(sigmas, dtype=float), worst=np.array(out))
