"""Piecewise-linear spring suspension (thesis Ch. 5.4): averaging and exact numerics.

The rig: m_eq z̈ + c_eq ż + g(z) = −m ÿ, y = Y sin ωt, with g(z) = k1 z below the
clearance Δ and a second spring k2 engaged beyond it (eq. 132). The averaging results come
from :mod:`symsusp.generated.piecewise`; the exact reference is harmonic balance (AFT,
continuation, Floquet) and stepped-sine time integration. The City-road simulation of
Figs. 5.23-5.26 takes its road from :mod:`symsusp.roads.iso8608`. SI units at the interface
(frequencies in Hz), nondimensional u = z/Y and τ = ω1 t inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import odeint

from symsusp.roads import iso8608 as _road
from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.core.result import NOT_IN_DICT, Result
from symsusp.generated import piecewise as _gen
from symsusp.nonlinear.hbm import Branch, HarmonicBalance, Oscillator, sweep_from_branch


@dataclass(frozen=True)
class PiecewiseRig:
    """The rig of Fig. 5.11.

    Attributes
    ----------
    rig : symsusp.core.rig.Rig
        Mass, inherent damping and the damper chain (Table 2.1).
    first_stiffness : float
        k1, N/m (> 0).
    second_stiffness : float
        k2, N/m (≥ 0).
    amplitude : float
        Base displacement amplitude Y, m (> 0).
    gap : float
        Clearance Δ of the second spring, m (> 0).
    load_resistance : float
        R_load, Ω (> 0).
    """

    rig: object
    first_stiffness: float = 25288.0
    second_stiffness: float = 116109.0
    amplitude: float = 0.007
    gap: float = 0.004
    load_resistance: float = 490.0

    def __post_init__(self):
        require_positive("k1", self.first_stiffness, "N/m")
        require_range("k2", self.second_stiffness, 0.0, math.inf, low_open=False,
                      high_open=True, unit="N/m")
        require_positive("amplitude", self.amplitude, "m")
        require_positive("gap", self.gap, "m")
        require_positive("R-load", self.load_resistance, "Ω")

    # -- derived parameters -----------------------------------------------------------
    @property
    def electrical_damping(self) -> float:
        """c(R_load), N·s/m."""
        return float(self.rig.electrical_damping(self.load_resistance))

    @property
    def equivalent_mass(self) -> float:
        """m_eq = m + m', kg."""
        return self.rig.equivalent_mass

    @property
    def total_damping(self) -> float:
        """c_eq = c_f + c(R_load), N·s/m."""
        return self.rig.inherent_damping + self.electrical_damping

    def nondimensional(self):
        """Named tuple (natural_frequency ω1 rad/s, damping_ratio ζ1, mass_ratio ρ,
        stiffness_frequency_ratio ω21, clearance_ratio δ) of eqs. 134-137."""
        return _gen.nondimensional_parameters(sprung_mass=self.rig.sprung_mass,
                                              equivalent_mass=self.equivalent_mass,
                                              total_damping=self.total_damping,
                                              first_stiffness=self.first_stiffness,
                                              second_stiffness=self.second_stiffness,
                                              base_amplitude=self.amplitude, clearance=self.gap)

    def ratios(self):
        """(ζ1, ρ, ω21, δ) of eqs. 134-137 as floats, all dimensionless."""
        nd = self.nondimensional()
        return (float(nd.damping_ratio), float(nd.mass_ratio),
                float(nd.stiffness_frequency_ratio), float(nd.clearance_ratio))

    def frequency_ratio(self, frequency_hz):
        """ω01 = 2πf/ω1 for frequencies in Hz."""
        return 2 * np.pi * np.asarray(frequency_hz, dtype=float) / float(
            self.nondimensional().natural_frequency)

    def power(self, frequency_hz, amplitude_ratio):
        """Average power P_avg (W) and P̂ = P/(ωY)² (N·s/m) for |z| = Y a (eqs. 168-169)."""
        r = self.rig
        out = _gen.average_power(electrical_damping=self.electrical_damping,
                                 internal_resistance=r.internal_resistance,
                                 back_emf_constant=r.back_emf_constant,
                                 torque_constant=r.torque_constant, gear_ratio=r.gear_ratio,
                                 gearhead_efficiency=r.gearhead_efficiency, screw_lead=r.screw_lead,
                                 screw_efficiency=r.screw_efficiency,
                                 omega=2 * np.pi * np.asarray(frequency_hz, dtype=float),
                                 base_amplitude=self.amplitude, amplitude=amplitude_ratio)
        return out.power, out.normalised_power


def check_frequency_range(low: float, high: float) -> None:
    """Raise :class:`InputError` unless 0 < low < high (Hz)."""
    require_positive("f-low", low, "Hz")
    require_positive("f-high", high, "Hz")
    if not low < high:
        raise InputError(f"frequency range f-low = {low:g} Hz, f-high = {high:g} Hz is "
                         "reversed or empty; need f-low < f-high")


# ------------------------------------------------------------------------ averaging
def averaging_states(pr: PiecewiseRig, frequency_hz, grid: int = 600):
    """All averaging steady states at each frequency (free and engaged).

    Returns
    -------
    amplitude, stable : ndarray (len(f), K)
        a = |z|/Y of every steady state (NaN-padded, ascending) and its stability
        (free: always stable; engaged: det J > 0, eq. 167).
    """
    z1, rho, w21, dl = pr.ratios()
    w = np.atleast_1d(pr.frequency_ratio(frequency_hz))
    lin = _gen.linear_amplitude(frequency_ratio=w, damping_ratio=z1, mass_ratio=rho).amplitude
    free_ok = lin <= dl
    a_max = rho * w / (2 * z1) * 1.001 + dl
    s = np.linspace(0, 1, grid)[None, :]
    a = dl * (1 + 1e-12) + (a_max[:, None] - dl) * s**2
    ww = w[:, None]
    res = _gen.amplitude_residual(amplitude=a, frequency_ratio=ww, clearance_ratio=dl,
                                  damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
    sign = np.sign(res)
    rows, cols = np.nonzero(sign[:, :-1] * sign[:, 1:] < 0)
    lo, hi = a[rows, cols], a[rows, cols + 1]
    wr = w[rows]
    flo = _gen.amplitude_residual(amplitude=lo, frequency_ratio=wr, clearance_ratio=dl,
                                  damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        fm = _gen.amplitude_residual(amplitude=mid, frequency_ratio=wr, clearance_ratio=dl,
                                     damping_ratio=z1, mass_ratio=rho,
                                     stiffness_frequency_ratio=w21)
        left = np.sign(fm) == np.sign(flo)
        lo = np.where(left, mid, lo)
        flo = np.where(left, fm, flo)
        hi = np.where(left, hi, mid)
    roots = 0.5 * (lo + hi)
    det = _gen.stability(amplitude=roots, frequency_ratio=wr, clearance_ratio=dl, damping_ratio=z1,
                         stiffness_frequency_ratio=w21).determinant
    K = 1 + (np.bincount(rows, minlength=len(w)).max() if len(rows) else 0)
    amp = np.full((len(w), K), np.nan)
    st = np.zeros((len(w), K), dtype=bool)
    amp[free_ok, 0] = lin[free_ok]
    st[free_ok, 0] = True
    count = free_ok.astype(int)
    for r, root, d in zip(rows, roots, det):
        amp[r, count[r]] = root
        st[r, count[r]] = d > 0
        count[r] += 1
    order = np.argsort(np.where(np.isnan(amp), np.inf, amp), axis=1)
    return np.take_along_axis(amp, order, 1), np.take_along_axis(st, order, 1)


@dataclass(frozen=True)
class FreeBranch(Result):
    """The response while the second spring is not engaged (a ≤ δ): ``f`` (Hz), ``a``
    (amplitude ratio, 1) and ``phase`` (rad), each of shape (n,)."""

    f: np.ndarray
    a: np.ndarray
    phase: np.ndarray


@dataclass(frozen=True)
class EngagedBranch(Result):
    """The engaged response from eq. 155 (both roots of the quadratic in ω01², admissible
    ones only, eqs. 161-162; NaN elsewhere): ``f`` (Hz), ``a`` (1), ``phase`` (rad) and
    ``stable`` (eq. 167), each of shape (2·points,)."""

    f: np.ndarray
    a: np.ndarray
    phase: np.ndarray
    stable: np.ndarray


@dataclass(frozen=True)
class AveragingCurve(Result):
    """Frequency-response curve of the piecewise rig by averaging (Fig. 5.13): the
    ``free`` and the ``engaged`` branch."""

    free: FreeBranch
    engaged: EngagedBranch


def averaging_curve(pr: PiecewiseRig, frequency_hz, points: int = 1500) -> AveragingCurve:
    """Frequency-response curve (Fig. 5.13) from eq. 155 (engaged) and the free response.

    Returns
    -------
    AveragingCurve
        ``free`` {f, a, phase} (a ≤ δ) and ``engaged`` {f, a, phase, stable} (both roots
        of the quadratic in ω01², admissible ones only, eqs. 161-162), f in Hz.
    """
    z1, rho, w21, dl = pr.ratios()
    w1 = float(pr.nondimensional().natural_frequency)
    f = np.asarray(frequency_hz, dtype=float)
    w = pr.frequency_ratio(f)
    lin = _gen.linear_amplitude(frequency_ratio=w, damping_ratio=z1, mass_ratio=rho)
    free = lin.amplitude <= dl
    a_top = rho * w.max() / (2 * z1) + dl
    a = dl + (a_top - dl) * np.linspace(1e-9, 1, points) ** 2
    H = _gen.response_coefficients(amplitude=a, clearance_ratio=dl, damping_ratio=z1,
                                   mass_ratio=rho, stiffness_frequency_ratio=w21)
    disc = H.discriminant
    out = {"f": [], "a": [], "phase": [], "stable": []}
    for sgn in (-1.0, 1.0):
        with np.errstate(invalid="ignore"):
            W = (-H.H4 + sgn * np.sqrt(disc)) / (2 * H.H3)
        ok = (disc >= 0) & (W > 0) & np.isfinite(W)                 # eqs. 161-162
        wr = np.sqrt(np.where(ok, W, 1.0))
        fr = wr * w1 / (2 * np.pi)
        ok &= (fr >= f.min()) & (fr <= f.max())
        with np.errstate(divide="ignore", invalid="ignore"):     # a → δ: cos φ0 → 0
            det = _gen.stability(amplitude=a, frequency_ratio=wr, clearance_ratio=dl,
                                 damping_ratio=z1, stiffness_frequency_ratio=w21).determinant
            ph = _gen.steady_phase(amplitude=a, frequency_ratio=wr, clearance_ratio=dl,
                                   damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
        out["f"].append(np.where(ok, fr, np.nan))
        out["a"].append(np.where(ok, a, np.nan))
        out["phase"].append(np.where(ok, ph, np.nan))
        out["stable"].append(ok & (det > 0))
    engaged = {k: np.concatenate([v[0][::-1], v[1]]) for k, v in out.items()}
    return AveragingCurve(free=FreeBranch(f=f[free], a=lin.amplitude[free],
                                          phase=lin.phase[free]),
                          engaged=EngagedBranch(**engaged))


def _nearest_sweep(amp, stable):
    """Follow the stable state nearest to the previous amplitude along the rows."""
    a_st = np.where(stable, amp, np.nan)
    out = np.zeros(len(amp))
    prev = None
    for i, row in enumerate(a_st):
        if np.all(np.isnan(row)):
            out[i] = np.nan
            continue
        j = int(np.nanargmin(row)) if prev is None else int(np.nanargmin(np.abs(row - prev)))
        out[i] = row[j]
        prev = out[i]
    return out


def averaging_sweeps(pr: PiecewiseRig, frequency_hz):
    """Sweep-up and sweep-down amplitudes a = |z|/Y by averaging (Fig. 5.14)."""
    f = np.asarray(frequency_hz, dtype=float)
    amp, st = averaging_states(pr, f)
    up = _nearest_sweep(amp, st)
    down = _nearest_sweep(amp[::-1], st[::-1])[::-1]
    return up, down


def sweep_phases(pr: PiecewiseRig, frequency_hz, amplitude):
    """Phase β (rad) of averaging steady states a(f) (free: linear phase; engaged: eq. 163)."""
    z1, rho, w21, dl = pr.ratios()
    w = pr.frequency_ratio(frequency_hz)
    a = np.asarray(amplitude, dtype=float)
    free = _gen.linear_amplitude(frequency_ratio=w, damping_ratio=z1, mass_ratio=rho).phase
    eng = _gen.steady_phase(amplitude=np.maximum(a, dl * (1 + 1e-12)), frequency_ratio=w,
                            clearance_ratio=dl, damping_ratio=z1, mass_ratio=rho,
                            stiffness_frequency_ratio=w21)
    return np.where(a > dl, eng, free)


def averaged_slow_flow(pr: PiecewiseRig, frequency_hz, a0, beta0, duration):
    """Integrate the averaged equations (151-152) at one frequency from (a0, β0).

    Parameters
    ----------
    frequency_hz : float
        Excitation frequency, Hz.
    a0, beta0 : float
        Initial amplitude ratio a = |z|/Y (> 0) and phase β (rad).
    duration : float
        Nondimensional time span τ = ω1 t.

    Returns
    -------
    a, beta : float
        State at the end.
    """
    from scipy.integrate import solve_ivp
    require_positive("amplitude ratio a0", a0)
    z1, rho, w21, dl = pr.ratios()
    w = float(pr.frequency_ratio(frequency_hz))

    def rhs(_, y):
        if y[0] > dl:
            r = _gen.averaged_flow(amplitude=y[0], phase=y[1], frequency_ratio=w,
                                   clearance_ratio=dl, damping_ratio=z1, mass_ratio=rho,
                                   stiffness_frequency_ratio=w21)
        else:
            r = _gen.linear_flow(amplitude=y[0], phase=y[1], frequency_ratio=w, damping_ratio=z1,
                                 mass_ratio=rho, stiffness_frequency_ratio=w21)
        return [float(r.a_rate), float(r.beta_rate)]
    sol = solve_ivp(rhs, (0, duration), [a0, beta0], rtol=1e-10, atol=1e-12)
    return float(sol.y[0, -1]), float(sol.y[1, -1])


# ------------------------------------------------------------------- exact numerics
def oscillator(pr: PiecewiseRig) -> Oscillator:
    """Eq. 136 as an :class:`Oscillator` with λ = ω01 (forcing ρω01² sin ω01τ)."""
    z1, rho, w21, dl = pr.ratios()
    k2 = w21**2

    def g(x):
        return x + k2 * np.where(np.abs(x) > dl, x - dl * np.sign(x), 0.0)

    def dg(x):
        return 1.0 + k2 * (np.abs(x) > dl)
    return Oscillator(2 * z1, g, dg, 0.0, rho, 0.0, 1.0)


def harmonic_balance(pr: PiecewiseRig, harmonics: int = 15, samples: int = 512):
    """:class:`HarmonicBalance` of eq. 136 with ``harmonics`` odd harmonics and ``samples``
    AFT time samples per period (nondimensional, λ = ω01)."""
    return HarmonicBalance(oscillator(pr), harmonics, samples)


def hb_branch(pr: PiecewiseRig, f_low, f_high, harmonics=15, samples=512, step=0.01):
    """Continued harmonic-balance branch over [f_low, f_high] Hz.

    Returns
    -------
    hb, branch : HarmonicBalance, Branch
        The solver and the branch in λ = ω01 (``step``: initial arc-length step, 1),
        started in the free (linear) range and trimmed to λ ≥ ω01(f_low).
    """
    hb = harmonic_balance(pr, harmonics, samples)
    w_lo, w_hi = (float(v) for v in pr.frequency_ratio([f_low, f_high]))
    # start where the response is surely free (linear), then keep λ ≥ w_lo
    w_start = min(w_lo, 0.5)
    br = hb.continuation(w_start, w_hi, step=step, step_max=0.1)
    if w_start < w_lo:
        keep = np.arange(len(br.parameter)) >= max(
            int(np.argmax(br.parameter >= w_lo)) - 1, 0)
        br = Branch(br.parameter[keep], br.coefficients[keep], br.stable[keep],
                    br.multipliers[keep], br.folds[br.folds >= w_lo])
    return hb, br


@dataclass(frozen=True)
class HarmonicBalanceSweeps(Result):
    """Sweeps up and down of the piecewise rig by harmonic balance.

    Attributes
    ----------
    frequencies : numpy.ndarray, shape (F,)
        Excitation frequencies, Hz.
    up, down : numpy.ndarray, shape (F,)
        First-harmonic amplitude of u = z/z0 sweeping up and down, 1.
    peak_up, peak_down : numpy.ndarray, shape (F,)
        max |u| over a period, 1.
    rate_up, rate_down : numpy.ndarray, shape (F,)
        Mean u'(τ)² over a period, 1.
    folds_hz : numpy.ndarray
        Turning points of the continued branch, Hz.
    jumps_up_hz, jumps_down_hz : numpy.ndarray
        Frequencies where each sweep jumps, Hz.
    branch, hb
        The continued branch and the solver (for further solves; not in ``to_dict()``).
    """

    frequencies: np.ndarray
    up: np.ndarray
    down: np.ndarray
    peak_up: np.ndarray
    peak_down: np.ndarray
    rate_up: np.ndarray
    rate_down: np.ndarray
    folds_hz: np.ndarray
    jumps_up_hz: np.ndarray
    jumps_down_hz: np.ndarray
    branch: Branch = field(repr=False, metadata=NOT_IN_DICT)
    hb: HarmonicBalance = field(repr=False, metadata=NOT_IN_DICT)


def hb_sweeps(pr: PiecewiseRig, frequency_hz, harmonics=15, samples=512):
    """Sweep up and down by harmonic balance: continuation once, Newton per frequency.

    Returns
    -------
    HarmonicBalanceSweeps
    """
    f = np.asarray(frequency_hz, dtype=float)
    hb, br = hb_branch(pr, f.min(), f.max(), harmonics, samples)
    w = pr.frequency_ratio(f)
    up, ju = sweep_from_branch(hb, br, w, "up")
    down, jd = sweep_from_branch(hb, br, w, "down")
    w1 = float(pr.nondimensional().natural_frequency)
    return HarmonicBalanceSweeps(
        frequencies=f, up=hb.first_harmonic(up), down=hb.first_harmonic(down),
        peak_up=hb.peak(up), peak_down=hb.peak(down), rate_up=hb.mean_square_rate(up, w),
        rate_down=hb.mean_square_rate(down, w), folds_hz=br.folds * w1 / (2 * np.pi),
        jumps_up_hz=np.array(ju) * w1 / (2 * np.pi),
        jumps_down_hz=np.array(jd) * w1 / (2 * np.pi), branch=br, hb=hb)


def _rhs(pr: PiecewiseRig, w):
    """Right-hand side (u, u') → (u', u'') of eq. 136 at ω01 = w, for ``odeint``."""
    z1, rho, w21, dl = (float(r) for r in pr.ratios())
    w = float(w)
    c, k2 = 2 * z1, w21**2
    F = rho * w * w

    def rhs(y, t):
        u, v = y.tolist()   # Python floats: the same IEEE arithmetic as NumPy scalars, faster
        extra = k2 * (u - dl) if u > dl else (k2 * (u + dl) if u < -dl else 0.0)
        return [v, F * math.sin(w * t) - c * v - u - extra]
    return rhs


def time_sweep(pr: PiecewiseRig, frequency_hz, block=20, tol=1e-6, rtol=1e-10):
    """Stepped-sine sweep by time integration (each frequency from the previous state).

    At each frequency whole forcing periods are integrated in blocks until the
    first-harmonic amplitude changes by less than ``tol`` (relative) between blocks.

    Returns
    -------
    first, peak : ndarray
        First-harmonic amplitude and max|u| over the last period, 1.
    """
    f = np.asarray(frequency_hz, dtype=float)
    w_all = pr.frequency_ratio(f)
    y = np.zeros(2)
    first = np.zeros(len(f))
    peak = np.zeros(len(f))
    n = 64
    for i, w in enumerate(w_all):
        rhs = _rhs(pr, w)
        T = 2 * np.pi / w
        t0 = 0.0
        prev = None
        for _ in range(100):
            tt = t0 + np.linspace(0, block * T, block * n + 1)
            sol = odeint(rhs, y, tt, rtol=rtol, atol=rtol * 1e-2, hmax=T / 16)
            y = sol[-1]
            t0 = tt[-1]
            last = sol[-n - 1:-1, 0]
            th = w * tt[-n - 1:-1]
            amp = 2 / n * np.hypot(np.sum(last * np.cos(th)), np.sum(last * np.sin(th)))
            if prev is not None and abs(amp - prev) <= tol * amp:
                break
            prev = amp
        first[i] = amp
        peak[i] = np.max(np.abs(last))
    return first, peak


# --------------------------------------------------------------- bandwidth and FoM
@dataclass(frozen=True)
class HalfPowerBand(Result):
    """Peak and 3 dB points of a power curve: ``f_peak``, ``f_low``, ``f_high`` (Hz) and
    ``P_peak`` (the curve's unit)."""

    f_peak: float
    f_low: float
    f_high: float
    P_peak: float

    @property
    def width(self) -> float:
        """f_high − f_low, Hz."""
        return self.f_high - self.f_low


def half_power_band(f, p_hat) -> HalfPowerBand:
    """Peak and the 3 dB (half-power) points around it (eq. 170), Hz.

    Returns
    -------
    HalfPowerBand
        ``f_peak``, ``f_low``, ``f_high`` (linear interpolation; the range ends where
        the curve does not fall to half), and ``P_peak``.
    """
    f = np.asarray(f, dtype=float)
    p = np.asarray(p_hat, dtype=float)
    i = int(np.nanargmax(p))
    half = p[i] / 2
    lo = f[0]
    for j in range(i, 0, -1):
        if p[j - 1] < half <= p[j]:
            lo = f[j - 1] + (half - p[j - 1]) / (p[j] - p[j - 1]) * (f[j] - f[j - 1])
            break
    hi = f[-1]
    for j in range(i, len(f) - 1):
        if p[j + 1] < half <= p[j]:
            hi = f[j] + (p[j] - half) / (p[j] - p[j + 1]) * (f[j + 1] - f[j])
            break
    return HalfPowerBand(f_peak=float(f[i]), f_low=float(lo), f_high=float(hi),
                         P_peak=float(p[i]))


def jump_frequency(f, a):
    """Frequency of the grid point just after the largest amplitude change, Hz."""
    i = int(np.argmax(np.abs(np.diff(a))))
    return float(f[i + 1])


@dataclass(frozen=True)
class SweepBand(Result):
    """Half-power band of one sweep: ``f_peak``, ``f_low``, ``f_high`` and ``f_jump`` (Hz;
    ``f_jump`` None when the sweeps show no hysteresis)."""

    f_peak: float
    f_low: float
    f_high: float
    f_jump: float | None


@dataclass(frozen=True)
class LinearBand(Result):
    """The linear rig: ``bandwidth_hz`` (Hz), ``E_p`` (band-mean power, W), ``FoM``
    (E_p·Δf, W·Hz) and ``f_peak`` (Hz)."""

    bandwidth_hz: float
    E_p: float
    FoM: float
    f_peak: float


@dataclass(frozen=True)
class PiecewiseBand(Result):
    """The piecewise rig: ``bandwidth_hz`` = f_HU − f_LD (eq. 170, Hz), ``E_p`` (eq. 171,
    W), ``FoM`` (W·Hz) and the ``up`` and ``down`` sweeps (:class:`SweepBand`)."""

    bandwidth_hz: float
    E_p: float
    FoM: float
    up: SweepBand
    down: SweepBand


@dataclass(frozen=True)
class PowerCurves(Result):
    """The curves behind :class:`PiecewiseSummary`, each of shape (points,): ``f`` (Hz);
    amplitudes ``a_up``, ``a_down``, ``a_linear`` (nondimensional, z/Δ-scaled as in
    eq. 155); powers ``P_up``, ``P_down``, ``P_linear`` (W) and ``P_hat_*`` = P/(ωY)²
    (eq. 169, N·s/m)."""

    f: np.ndarray
    a_up: np.ndarray
    a_down: np.ndarray
    a_linear: np.ndarray
    P_up: np.ndarray
    P_down: np.ndarray
    P_linear: np.ndarray
    P_hat_up: np.ndarray
    P_hat_down: np.ndarray
    P_hat_linear: np.ndarray


@dataclass(frozen=True)
class PiecewiseSummary(Result):
    """Bandwidth, E_p and FoM of the linear and the piecewise rig (Table 5.2 style).

    Attributes
    ----------
    method : str
        "averaging" or "numerical" (harmonic balance).
    linear : LinearBand
    nonlinear : PiecewiseBand
    curves : PowerCurves
    """

    method: str
    linear: LinearBand
    nonlinear: PiecewiseBand
    curves: PowerCurves

    def plot(self, ax=None):
        """Fig. 5.15: P̂ of both sweeps and the linear rig with the half-power points
        (:func:`symsusp.plotting.nonlinear.piecewise_power_axes`)."""
        from symsusp.plotting.nonlinear import piecewise_power_axes
        return piecewise_power_axes(self, ax=ax)


def summary(pr: PiecewiseRig, f_low=2.0, f_high=10.0, method="averaging", points=None,
            p_up=0.5):
    """Bandwidth, E_p and FoM of the linear and the piecewise rig (Table 5.2 style).

    Parameters
    ----------
    pr : PiecewiseRig
        The rig.
    f_low, f_high : float
        Excitation band, Hz (0 < f_low < f_high).
    method : {"averaging", "numerical"}
        Averaging (eqs. 155, 169) or harmonic balance (continuation + Newton sweeps).
    points : int, optional
        Frequencies on the uniform grid (default 1601 averaging, 401 harmonic balance).
    p_up : float
        Probability p_U of the sweep-up response (p_D = 1 − p_U), eq. 171-172.

    Returns
    -------
    PiecewiseSummary
        ``linear`` {bandwidth_hz, E_p (W), FoM (W·Hz), f_peak (Hz)} and ``nonlinear``
        {bandwidth_hz, E_p, FoM, up {f_peak, f_low, f_high, f_jump}, down {...}} (f_jump
        is None when the sweeps show no hysteresis, i.e. no jump), plus
        the curves (``f``, ``P_up``, ``P_down``, ``P_linear`` in W).
    """
    check_frequency_range(f_low, f_high)
    require_range("p_U", p_up, 0.0, 1.0, low_open=False)
    if method not in ("averaging", "numerical"):
        raise InputError(f"method = {method!r} is not one of averaging, numerical")
    points = points or (1601 if method == "averaging" else 401)
    f = np.linspace(f_low, f_high, points)
    z1, rho, _, _ = pr.ratios()
    a_lin = _gen.linear_amplitude(frequency_ratio=pr.frequency_ratio(f), damping_ratio=z1,
                                  mass_ratio=rho).amplitude
    up, down = _sweep_amplitudes(pr, f, method)
    P_up, Ph_up = pr.power(f, up)
    P_dn, Ph_dn = pr.power(f, down)
    P_li, Ph_li = pr.power(f, a_lin)
    band_up = half_power_band(f, Ph_up)
    band_dn = half_power_band(f, Ph_dn)
    band_li = half_power_band(f, Ph_li)
    span = f_high - f_low
    E_non = float(np.trapezoid(p_up * P_up + (1 - p_up) * P_dn, f) / span)     # eq. 171
    E_lin = float(np.trapezoid(P_li, f) / span)
    bw_non = band_up.f_high - band_dn.f_low                                  # eq. 170
    bw_lin = band_li.f_high - band_li.f_low
    # a jump needs hysteresis: the two sweeps differ (by > 1 %) somewhere
    hysteresis = bool(np.any(np.abs(up - down) > 0.01 * np.maximum(np.abs(up), np.abs(down))))
    return PiecewiseSummary(
        method=method,
        linear=LinearBand(bandwidth_hz=bw_lin, E_p=E_lin, FoM=E_lin * bw_lin,
                          f_peak=band_li.f_peak),
        nonlinear=PiecewiseBand(
            bandwidth_hz=bw_non, E_p=E_non, FoM=E_non * bw_non,
            up=_sweep_description(band_up, f, up, hysteresis),
            down=_sweep_description(band_dn, f[::-1], down[::-1], hysteresis)),
        curves=PowerCurves(f=f, a_up=up, a_down=down, a_linear=a_lin, P_up=P_up,
                           P_down=P_dn, P_linear=P_li, P_hat_up=Ph_up, P_hat_down=Ph_dn,
                           P_hat_linear=Ph_li))


def _sweep_amplitudes(pr: PiecewiseRig, f, method):
    """Sweep-up and sweep-down amplitude ratios a = |z|/Y at f (Hz) by ``method``.

    For harmonic balance the amplitude is the effective one with the same mean-square
    stroke velocity as the full periodic response (all harmonics), which is what the
    power (∝ mean ż²) needs.
    """
    if method == "averaging":
        return averaging_sweeps(pr, f)
    r = hb_sweeps(pr, f)
    w = pr.frequency_ratio(f)
    return np.sqrt(2 * r.rate_up) / w, np.sqrt(2 * r.rate_down) / w


def _sweep_description(band, f_in_sweep_order, a_in_sweep_order, hysteresis):
    """The :class:`SweepBand` of one sweep; f_jump is None without hysteresis."""
    return SweepBand(f_peak=band.f_peak, f_low=band.f_low, f_high=band.f_high,
                     f_jump=(jump_frequency(f_in_sweep_order, a_in_sweep_order)
                             if hysteresis else None))


# ------------------------------------------------------------------------- road
CITY_ROAD_CLASS = "C"
"""ISO 8608 class of the thesis' City situation (Table 4.1)."""

CITY_SPEED = 50.0 / 3.6
"""Speed of the thesis' City situation (Table 4.1), m/s."""


def city_road(duration=10.0, sample_interval=1e-3, seed=1, road_class=CITY_ROAD_CLASS,
              speed=CITY_SPEED):
    """ISO 8608 road in time from :func:`symsusp.roads.iso8608.harmonic_profile` (Figs. 5.23-5.26).

    The profile is the random-phase harmonic superposition of :mod:`symsusp.roads.iso8608` with the
    geometric-mean G_d(n0) of the class and waviness 2 on the ISO band 0.011-2.83 cycle/m
    (up to 39 Hz at 50 km/h). The record is periodic and band-limited, so the
    acceleration is the exact spectral derivative of the velocity record.

    Parameters
    ----------
    duration : float
        Length of the record, s.
    sample_interval : float
        Spacing of the samples, s.
    seed : int
        Seed of the random phases.
    road_class : str
        ISO 8608 class "A" … "H".
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    time, displacement, acceleration : numpy.ndarray
        s, m and m/s² on the sample grid.
    """
    require_positive("sample_interval", sample_interval, "s")
    roughness = _road.class_roughness(road_class)
    time, displacement, velocity = _road.harmonic_profile(
        speed, roughness, duration, sample_rate=1.0 / sample_interval, seed=seed)
    frequency = np.fft.rfftfreq(time.size, time[1] - time[0])
    acceleration = np.fft.irfft(np.fft.rfft(velocity) * (2j * np.pi * frequency), time.size)
    return time, displacement, acceleration


@dataclass(frozen=True)
class RoadSeries(Result):
    """Time series of one rig on a road record, each of shape (samples,): ``stroke`` z (m),
    ``acceleration`` ẍ = ÿ + z̈ (absolute, m/s²) and ``power`` P = c_h ż² (W)."""

    stroke: np.ndarray
    acceleration: np.ndarray
    power: np.ndarray


@dataclass(frozen=True)
class RoadResponse(Result):
    """The linear and the piecewise rig driven by one road record.

    Attributes
    ----------
    time : numpy.ndarray, shape (samples,)
        Sample times, s.
    linear, piecewise : RoadSeries
        The rig without and with the second spring.
    """

    time: np.ndarray
    linear: RoadSeries
    piecewise: RoadSeries

    def plot(self, ax=None, quantity="stroke"):
        """``quantity`` ("stroke", "acceleration" or "power") of both rigs against time
        (:func:`symsusp.plotting.nonlinear.road_axes`)."""
        from symsusp.plotting.nonlinear import road_axes
        return road_axes(self, ax=ax, quantity=quantity)


def road_response(pr: PiecewiseRig, time, road_acceleration, initial=(0.0, 0.0), rtol=1e-9):
    """Linear (k1 only) and piecewise rig on a sampled road (eq. 131 in time).

    The sampled acceleration is interpolated by a C² cubic spline through the samples
    (the same interpolant at every evaluation) and both rigs are integrated together by
    ``solve_ivp`` (DOP853), whose step control resolves the kinks of g(z) at |z| = Δ.

    Parameters
    ----------
    time : numpy.ndarray
        Increasing sample times, s.
    road_acceleration : numpy.ndarray
        Road acceleration ÿ at ``time``, m/s².
    initial : (float, float)
        Initial stroke z, m, and stroke velocity ż, m/s (both rigs).
    rtol : float
        Relative tolerance of the integrator (absolute: ``rtol`` × 1e-3 m or m/s).

    Returns
    -------
    RoadResponse
        For ``linear`` and ``piecewise``: ``stroke`` z (m), ``acceleration`` ẍ = ÿ + z̈
        (absolute, m/s²) and ``power`` P = c_h ż² (W), at ``time``.
    """
    from scipy.integrate import solve_ivp
    from scipy.interpolate import CubicSpline
    t = np.asarray(time, dtype=float)
    ydd = np.asarray(road_acceleration, dtype=float)
    road = CubicSpline(t, ydd)
    m_eq, c_eq, m = pr.equivalent_mass, pr.total_damping, pr.rig.sprung_mass
    k1, gap = pr.first_stiffness, pr.gap
    k2 = np.array([0.0, pr.second_stiffness])

    def relative_acceleration(z, zd, base):
        spring = k1 * z + k2 * (z - np.clip(z, -gap, gap))
        return (-m * base - c_eq * zd - spring) / m_eq

    def rhs(tt, state):
        return np.concatenate([state[2:], relative_acceleration(state[:2], state[2:],
                                                                road(tt))])
    z0, zd0 = initial
    sol = solve_ivp(rhs, (t[0], t[-1]), [z0, z0, zd0, zd0], method="DOP853", t_eval=t,
                    rtol=rtol, atol=rtol * 1e-3)
    z, zd = sol.y[:2].T, sol.y[2:].T
    zdd = relative_acceleration(z, zd, ydd[:, None])
    c_h = float(pr.rig.harvesting_coefficient(pr.electrical_damping))
    series = [RoadSeries(stroke=z[:, j], acceleration=ydd + zdd[:, j],
                         power=c_h * zd[:, j] ** 2) for j in range(2)]
    return RoadResponse(time=t, linear=series[0], piecewise=series[1])
