"""Duffing suspension with the synthesised nonlinear inductor (thesis Ch. 5.2-5.3).

Multiple-scales results come from :mod:`symsusp.generated.duffing`; the exact reference
is harmonic balance with continuation and Floquet stability (:mod:`symsusp.nonlinear.hbm`) and time
integration of the nondimensional equation (eq. 94)

    u'' + 2εμ u' + u + ε k* u³ = ε f (1 + εσ)² cos((1 + εσ) t*).

All quantities are nondimensional (u = z/z0, t* = ω0 t) except in :func:`power_comparison`
(SI units).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import odeint, solve_ivp

from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.core.result import NOT_IN_DICT, Result
from symsusp.generated import duffing as _gen
from symsusp.nonlinear.hbm import HarmonicBalance, Oscillator, sweep_from_branch


@dataclass(frozen=True)
class DuffingParameters:
    """Scaled parameters of eq. 94 (all nondimensional).

    Attributes
    ----------
    epsilon : float
        Small parameter ε in (0, 1).
    mu : float
        Scaled damping μ = ζ/ε > 0.
    forcing : float
        Scaled forcing f = F*/ε > 0.
    cubic_stiffness : float
        Scaled cubic stiffness k_N* (any sign; thesis uses > 0).
    """

    epsilon: float = 0.1
    mu: float = 1.51
    forcing: float = 19.10
    cubic_stiffness: float = 1.1

    def __post_init__(self):
        require_range("epsilon", self.epsilon, 0.0, 1.0, high_open=True)
        require_positive("mu", self.mu)
        require_positive("f", self.forcing)
        require_range("kN", self.cubic_stiffness)

    @property
    def peak_amplitude(self) -> float:
        """a_p = f/(2μ), 1."""
        return self.forcing / (2 * self.mu)


def check_sigma(p: DuffingParameters, sigma: float, name: str = "sigma") -> None:
    """Raise :class:`InputError` unless ω* = 1 + εσ > 0 (a positive frequency)."""
    require_range(name, sigma, -1.0 / p.epsilon, math.inf, high_open=True,
                  unit=f"(ω* = 1 + εσ must be > 0 at ε = {p.epsilon:g})")


def check_sigma_range(low: float, high: float) -> None:
    """Raise :class:`InputError` unless low < high (a σ range, 1)."""
    require_range("sigma-range low", low)
    require_range("sigma-range high", high)
    if not low < high:
        raise InputError(f"sigma-range = ({low:g}, {high:g}) is reversed or empty; "
                         "need low < high")


# ----------------------------------------------------------------- multiple scales
def mms_steady_states(p: DuffingParameters, sigma):
    """All steady states of the modulation equations at detuning(s) σ.

    Returns
    -------
    amplitude, phase, stable : ndarray (len(σ), 3)
        Roots of the cubic in a² (eq. 114); NaN where fewer than three are real.
        Phase γ in rad (eqs. 112-113); ``stable`` from the sign of det J (eq. 122).
    """
    sigma = np.atleast_1d(np.asarray(sigma, dtype=float))
    c = _gen.amplitude_cubic(sigma=sigma, mu=p.mu, forcing=p.forcing,
                             cubic_stiffness=p.cubic_stiffness)
    if p.cubic_stiffness == 0:              # linear: (σ² + μ²) a² = f²/4, one root
        roots = np.full((len(sigma), 3), np.nan, dtype=complex)
        roots[:, 0] = -c.c0 / c.c1
    else:
        comp = np.zeros((len(sigma), 3, 3))
        comp[:, 0, :] = -np.stack([c.c2, c.c1, c.c0], axis=1) / c.c3[:, None]
        comp[:, 1, 0] = comp[:, 2, 1] = 1.0
        roots = np.linalg.eigvals(comp)
    with np.errstate(invalid="ignore"):
        real = np.abs(roots.imag) < 1e-9 * (1 + np.abs(roots.real))
    a2 = np.where(real & (roots.real > 0), roots.real, np.nan)
    amp = np.sort(np.sqrt(a2), axis=1)
    sig = sigma[:, None] * np.ones((1, 3))
    gamma = _gen.steady_phase(amplitude=np.where(np.isnan(amp), 1.0, amp), sigma=sig, mu=p.mu,
                              forcing=p.forcing, cubic_stiffness=p.cubic_stiffness)
    det = _gen.stability(amplitude=np.where(np.isnan(amp), 1.0, amp), sigma=sig, mu=p.mu,
                         cubic_stiffness=p.cubic_stiffness).determinant
    gamma = np.where(np.isnan(amp), np.nan, gamma)
    return amp, gamma, np.where(np.isnan(amp), False, det > 0)


@dataclass(frozen=True)
class MultipleScalesCurve(Result):
    """The first-order multiple-scales frequency response (eq. 114), one continuous curve
    (the − branch, then the + branch reversed), each of shape (2·points,).

    Attributes
    ----------
    a : numpy.ndarray
        Amplitude, 1.
    sigma : numpy.ndarray
        Detuning σ, 1.
    gamma : numpy.ndarray
        Phase γ, rad.
    stable : numpy.ndarray of bool
        Stability of the steady state (eq. 122).
    """

    a: np.ndarray
    sigma: np.ndarray
    gamma: np.ndarray
    stable: np.ndarray

    def plot(self, ax=None, quantity="a"):
        """``quantity`` ("a" or "gamma") against σ, stable solid, unstable dotted
        (:func:`symsusp.plotting.nonlinear.mms_curve_axes`)."""
        from symsusp.plotting.nonlinear import mms_curve_axes
        return mms_curve_axes(self, ax=ax, quantity=quantity)


def mms_curve(p: DuffingParameters, points: int = 801) -> MultipleScalesCurve:
    """Frequency-response curve from eq. 114, parametrised by a ∈ (0, a_p].

    Returns
    -------
    MultipleScalesCurve
    """
    ap = p.peak_amplitude
    a = np.linspace(ap * 1e-3, ap, points)
    sp, sm = _gen.frequency_response(amplitude=a, mu=p.mu, forcing=p.forcing,
                                     cubic_stiffness=p.cubic_stiffness)
    a_all = np.r_[a, a[::-1]]
    s_all = np.r_[sm, sp[::-1]]
    gamma = _gen.steady_phase(amplitude=a_all, sigma=s_all, mu=p.mu, forcing=p.forcing,
                              cubic_stiffness=p.cubic_stiffness)
    det = _gen.stability(amplitude=a_all, sigma=s_all, mu=p.mu,
                         cubic_stiffness=p.cubic_stiffness).determinant
    return MultipleScalesCurve(a=a_all, sigma=s_all, gamma=gamma, stable=det > 0)


def mms_folds(p: DuffingParameters):
    """σ at the turning points of the multiple-scales curve (det J = 0), sorted."""
    cur = mms_curve(p, 20001)
    s, st = cur.sigma, cur.stable
    idx = np.nonzero(st[:-1] != st[1:])[0]
    return np.sort(0.5 * (s[idx] + s[idx + 1]))


def slow_flow(p: DuffingParameters, sigma, a0, gamma0, duration, points=400):
    """Trajectory of the modulation equations (110-111) in the (a, γ) plane.

    Parameters
    ----------
    sigma : float
        Detuning, 1.
    a0, gamma0 : float
        Initial amplitude (> 0) and phase (rad).
    duration : float
        Slow time T1 span, 1.

    Returns
    -------
    T1, a, gamma : ndarray
        Slow time, amplitude (both 1) and phase (rad).
    """
    require_positive("amplitude", a0)

    def rhs(_, y):
        r = _gen.modulation(amplitude=y[0], gamma=y[1], sigma=sigma, mu=p.mu, forcing=p.forcing,
                            cubic_stiffness=p.cubic_stiffness)
        return [float(r.a_rate), float(r.gamma_rate)]
    T = np.linspace(0, duration, points)
    sol = solve_ivp(rhs, (0, duration), [a0, gamma0], t_eval=T, rtol=1e-10, atol=1e-12)
    return sol.t, sol.y[0], sol.y[1]


def mms_sweep(p: DuffingParameters, sigmas):
    """Quasi-static sweep of σ over the multiple-scales steady states (Fig. 5.6).

    The sweep starts on the smallest stable state and at every σ moves to the stable
    steady state nearest to the previous amplitude, so it stays on a branch until the
    branch ends (turning point) and then jumps. :func:`slow_flow` integration from the
    previous state lands on the same state (checked in the tests).

    Returns
    -------
    a, gamma : ndarray (len(sigmas),)
        Amplitude (1) and phase (rad) along the sweep.
    """
    sigmas = np.asarray(sigmas, dtype=float)
    amp, gam, st = mms_steady_states(p, sigmas)
    amp_st = np.where(st, amp, np.nan)
    a_out = np.zeros(len(sigmas))
    g_out = np.zeros(len(sigmas))
    prev = None
    for i in range(len(sigmas)):
        row = amp_st[i]
        j = int(np.nanargmin(row)) if prev is None else int(np.nanargmin(np.abs(row - prev)))
        a_out[i], g_out[i] = amp[i, j], gam[i, j]
        prev = a_out[i]
    return a_out, g_out


def jump_sigmas(sigmas, amplitude):
    """σ of the grid point just after the largest amplitude change (the jump)."""
    da = np.abs(np.diff(amplitude))
    i = int(np.argmax(da))
    return float(sigmas[i + 1])


def first_order_response(p: DuffingParameters, sigma, t, a, gamma):
    """u(t*) of eq. 118 for slowly varying a(t*), γ(t*) (arrays like t)."""
    return _gen.first_order_solution(time=t, amplitude=a, gamma=gamma, epsilon=p.epsilon,
                                     sigma=sigma, cubic_stiffness=p.cubic_stiffness)


# ------------------------------------------------------------------- exact numerics
def oscillator(p: DuffingParameters) -> Oscillator:
    """Eq. 94 as an :class:`Oscillator` with parameter λ = σ (ω = 1 + εσ)."""
    e, k = p.epsilon, p.cubic_stiffness
    return Oscillator(2 * e * p.mu, lambda x: x + e * k * x**3,
                      lambda x: 1 + 3 * e * k * x**2, e * p.forcing, 0.0, 1.0, e)


def harmonic_balance(p: DuffingParameters, harmonics=5, samples=64) -> HarmonicBalance:
    """:class:`HarmonicBalance` of eq. 94 with ``harmonics`` odd harmonics and ``samples``
    AFT time samples per period (nondimensional, λ = σ)."""
    return HarmonicBalance(oscillator(p), harmonics, samples)


def continuation_range(p: DuffingParameters, low=None, high=None):
    """A σ interval wide enough to include both turning points (ω > 0 kept)."""
    s_peak = 3 / 8 * p.cubic_stiffness * p.peak_amplitude**2
    lo = min(-5.0, -abs(s_peak)) if low is None else low
    hi = max(abs(s_peak) * 3 + 5.0, 10.0) if high is None else high
    lo = max(lo, (0.05 - 1) / p.epsilon)
    return lo, hi


def hb_branch(p: DuffingParameters, low=None, high=None, step=0.05, harmonics=5):
    """Continued harmonic-balance branch over σ ∈ [low, high] (defaults: both folds)."""
    hb = harmonic_balance(p, harmonics)
    lo, hi = continuation_range(p, low, high)
    span = hi - lo
    br = hb.continuation(lo, hi, step=step * span / 30, step_max=span / 100)
    return hb, br


def hb_states_at(p: DuffingParameters, sigma, hb=None, branch=None):
    """Every harmonic-balance periodic solution at σ (crossings of the branch).

    Returns
    -------
    list of dict ``{a, gamma, stable, peak}``: a is the first-harmonic amplitude, γ its
    phase lag behind the forcing (rad), ``peak`` is max |u|.
    """
    if branch is None:
        hb, branch = hb_branch(p, min(sigma - 1, continuation_range(p)[0]),
                               max(sigma + 1, continuation_range(p)[1]))
    lam = branch.parameter
    out = []
    for i in np.nonzero((lam[:-1] - sigma) * (lam[1:] - sigma) <= 0)[0]:
        w = (sigma - lam[i]) / (lam[i + 1] - lam[i]) if lam[i + 1] != lam[i] else 0.0
        guess = (1 - w) * branch.coefficients[i] + w * branch.coefficients[i + 1]
        X, ok = hb.solve(sigma, guess)
        if not ok:
            continue
        if any(np.max(np.abs(X - o["_X"])) < 1e-7 for o in out):
            continue
        mult = hb.floquet(X[None, :], [sigma])[0]
        out.append({"a": float(hb.first_harmonic(X)[0]),
                    "gamma": float(np.mod(np.arctan2(X[1], X[0]), 2 * np.pi)),
                    "stable": bool(np.max(np.abs(mult)) < 1 + 1e-6),
                    "peak": float(hb.peak(X)[0]), "_X": X})
    for o in out:
        del o["_X"]
    return sorted(out, key=lambda o: o["a"])


@dataclass(frozen=True)
class DuffingSweeps(Result):
    """Sweep-up and sweep-down first-harmonic amplitudes of eq. 94 by harmonic balance.

    Attributes
    ----------
    sigmas : numpy.ndarray, shape (S,)
        Detuning σ of the sweep, 1.
    up, down : numpy.ndarray, shape (S,)
        First-harmonic amplitude sweeping up and down, 1.
    jumps_up, jumps_down : list of float
        σ where each sweep jumps.
    folds : numpy.ndarray
        σ of the turning points of the continued branch.
    branch, hb
        The continued branch and the solver (not in ``to_dict()``).
    """

    sigmas: np.ndarray
    up: np.ndarray
    down: np.ndarray
    jumps_up: list
    jumps_down: list
    folds: np.ndarray
    branch: object = field(repr=False, metadata=NOT_IN_DICT)
    hb: HarmonicBalance = field(repr=False, metadata=NOT_IN_DICT)


def hb_sweeps(p: DuffingParameters, sigmas) -> DuffingSweeps:
    """Sweep-up and sweep-down first-harmonic amplitudes by harmonic balance."""
    sigmas = np.asarray(sigmas, dtype=float)
    hb, br = hb_branch(p, min(sigmas.min(), continuation_range(p)[0]),
                       max(sigmas.max(), continuation_range(p)[1]))
    up, jumps_up = sweep_from_branch(hb, br, sigmas, "up")
    down, jumps_down = sweep_from_branch(hb, br, sigmas, "down")
    return DuffingSweeps(sigmas=sigmas, up=hb.first_harmonic(up), down=hb.first_harmonic(down),
                         jumps_up=list(jumps_up), jumps_down=list(jumps_down), folds=br.folds,
                         branch=br, hb=hb)


def _rhs_factory(p: DuffingParameters, sigma):
    """Right-hand side (u, u') → (u', u'') of eq. 94 at σ for ``odeint``, and ω* = 1 + εσ."""
    e, k = p.epsilon, p.cubic_stiffness
    w = 1 + e * sigma
    c = 2 * e * p.mu
    F = e * p.forcing * w * w

    def rhs(y, t):
        u, v = y
        return [v, F * math.cos(w * t) - c * v - u - e * k * u * u * u]
    return rhs, w


def time_sweep(p: DuffingParameters, sigmas, periods=None, tol=1e-6):
    """Time-integration sweep: each σ starts from the end state of the previous one.

    Every σ is integrated for whole forcing periods until the first-harmonic amplitude
    changes by less than ``tol`` (relative) between blocks, like a stepped-sine test.

    Returns
    -------
    ndarray
        First-harmonic amplitude of u at each σ, 1.
    """
    sigmas = np.asarray(sigmas, dtype=float)
    periods = periods or max(10, int(3.0 / (2 * np.pi * p.epsilon * p.mu)) + 5)
    y = np.zeros(2)
    out = np.zeros(len(sigmas))
    for i, s in enumerate(sigmas):
        rhs, w = _rhs_factory(p, s)
        T = 2 * np.pi / w
        phase_t = 0.0
        prev = None
        for _ in range(60):
            tt = np.linspace(phase_t, phase_t + periods * T, periods * 32 + 1)
            sol = odeint(rhs, y, tt, rtol=1e-10, atol=1e-12)
            y = sol[-1]
            phase_t = tt[-1]
            last = sol[-33:-1, 0]
            th = w * tt[-33:-1]
            amp = 2 / 32 * np.hypot(np.sum(last * np.cos(th)), np.sum(last * np.sin(th)))
            if prev is not None and abs(amp - prev) <= tol * max(amp, 1e-12):
                break
            prev = amp
        out[i] = amp
    return out


def time_response(p: DuffingParameters, sigma, a0, gamma0, duration, points=2000):
    """Transient u(t*) by the first-order multiple-scales solution and by integration.

    The slow flow starts at (a0, γ0); the numerical solution starts at the same u, u'.

    Returns
    -------
    t, u_mms, u_numerical : ndarray
        Time t* and u = z/z0 by multiple scales and by odeint, all nondimensional.
    """
    e = p.epsilon
    T1, a, g = slow_flow(p, sigma, a0, gamma0, duration * e, points)
    t = T1 / e
    u_mms = first_order_response(p, sigma, t, a, g)
    dt = 1e-6
    u_dt = first_order_response(p, sigma, dt, a0, gamma0)
    u0 = first_order_response(p, sigma, 0.0, a0, gamma0)
    v0 = float((u_dt - u0) / dt)
    rhs, _ = _rhs_factory(p, sigma)
    sol = odeint(rhs, [float(u0), v0], t, rtol=1e-10, atol=1e-12)
    return t, u_mms, sol[:, 0]


# --------------------------------------------------------------------- section 5.3
@dataclass(frozen=True)
class PowerComparison(Result):
    """Physical cubic spring vs synthesised inductor on one computed periodic response.

    Attributes
    ----------
    spring, inductor : float
        Average power on the computed response, W.
    spring_formula, inductor_formula : float
        Eqs. 127-128 at the first-harmonic amplitude, W.
    amplitude : float
        First-harmonic stroke amplitude, m.
    k_N : float
        Cubic stiffness of the inductor, N/m³.
    converged : bool
        Harmonic balance converged.
    """

    spring: float
    inductor: float
    spring_formula: float
    inductor_formula: float
    amplitude: float
    k_N: float
    converged: bool


def power_comparison(rig, inductor_nonlinearity, load_resistance, base_amplitude, frequency,
                     harmonics=7):
    """Physical cubic spring vs synthesised inductor on the computed periodic response.

    The dimensional equation m_eq z̈ + c_eq ż + k z + k_N z³ = m Y ω² cos ωt is solved by
    harmonic balance (k_N from the inductor, Table 5.1); current, voltage and power of both
    terminals are evaluated on that response and averaged over one period.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        Mass, spring, damping and damper chain (Table 2.1).
    inductor_nonlinearity : float
        α_N, A/Wb³ (> 0).
    load_resistance : float
        R_load, Ω (> 0).
    base_amplitude : float
        Y, m (> 0).
    frequency : float
        Excitation frequency, Hz (> 0).

    Returns
    -------
    PowerComparison
    """
    require_positive("alpha_N", inductor_nonlinearity, "A/Wb³")
    require_positive("R_load", load_resistance, "Ω")
    require_positive("amplitude", base_amplitude, "m")
    require_positive("frequency", frequency, "Hz")
    kN = float(rig.call(_gen.cubic_stiffness, inductor_nonlinearity=inductor_nonlinearity,
                        load_resistance=load_resistance))
    c_eq = rig.inherent_damping + float(rig.electrical_damping(load_resistance))
    z, zdot, amp, ok = _periodic_stroke(rig, c_eq, kN, base_amplitude, frequency, harmonics)
    er = rig.call(_gen.electrical_response, stroke=z, stroke_velocity=zdot,
                  inductor_nonlinearity=inductor_nonlinearity, load_resistance=load_resistance)
    formula = rig.call(_gen.average_power, stroke_amplitude=amp, omega=2 * math.pi * frequency,
                       inductor_nonlinearity=inductor_nonlinearity,
                       load_resistance=load_resistance)
    return PowerComparison(spring=float(np.mean(er.power_spring)),
                           inductor=float(np.mean(er.power_inductor)),
                           spring_formula=float(formula.spring),
                           inductor_formula=float(formula.inductor),
                           amplitude=float(amp), k_N=kN, converged=bool(ok))


def _periodic_stroke(rig, total_damping, cubic_stiffness, base_amplitude, frequency,
                     harmonics, samples=4096):
    """Periodic response of m_eq z̈ + c_eq ż + k z + k_N z³ = m Y ω² cos ωt by harmonic
    balance, continued from 0.2 ω0 on the lower branch to the target frequency.

    Parameters: c_eq (N·s/m), k_N (N/m³), Y (m), f (Hz). Returns z (m) and ż (m/s) on
    ``samples`` points of one period, the first-harmonic amplitude (m) and whether Newton
    converged.
    """
    z0 = base_amplitude
    # nondimensional (eqs. 84-89 with ε = 1): u'' + 2ζu' + u + k*u³ = F ω*² cos ω*t*
    nd = _gen.nondimensional_parameters(equivalent_mass=rig.equivalent_mass,
                                        total_damping=total_damping,
                                        spring_constant=rig.spring_constant,
                                        cubic_stiffness_si=cubic_stiffness,
                                        sprung_mass=rig.sprung_mass, base_amplitude=base_amplitude,
                                        displacement_scale=z0, epsilon=1.0)
    w0 = float(nd.natural_frequency)
    zeta, cub, F = float(nd.damping_ratio), float(nd.cubic_stiffness), float(nd.forcing)
    osc = Oscillator(2 * zeta, lambda x: x + cub * x**3, lambda x: 1 + 3 * cub * x**2,
                     F, 0.0, 0.0, 1.0)
    hb = HarmonicBalance(osc, harmonics, 128)
    w_target = 2 * math.pi * frequency / w0
    br = hb.continuation(0.2, w_target, step=0.01)
    lam = br.parameter
    cross = np.nonzero((lam[:-1] - w_target) * (lam[1:] - w_target) <= 0)[0]
    i = cross[0] if len(cross) else len(lam) - 1
    X, ok = hb.solve(w_target, br.coefficients[i])
    theta = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    x, dx = hb.signal(X, theta)
    zdot = z0 * w0 * w_target * dx                 # dz/dt = z0 ω0 ω* du/dθ
    return z0 * x, zdot, z0 * float(hb.first_harmonic(X)[0]), bool(ok)


def average_power_quadrature(rig, amplitude, omega, phase, inductor_nonlinearity,
                             load_resistance, samples=4096):
    """Numerical period average of P_inst over z = A cos(ωt − γ) (both terminals), W.

    ``amplitude`` in m, ``omega`` in rad/s, ``phase`` in rad; trapezoidal rule over one
    period (exact for trigonometric polynomials of degree < samples).
    """
    t = np.linspace(0, 2 * np.pi / omega, samples, endpoint=False)
    z = amplitude * np.cos(omega * t - phase)
    zdot = -amplitude * omega * np.sin(omega * t - phase)
    er = rig.call(_gen.electrical_response, stroke=z, stroke_velocity=zdot,
                  inductor_nonlinearity=inductor_nonlinearity, load_resistance=load_resistance)
    return float(np.mean(er.power_spring)), float(np.mean(er.power_inductor))
