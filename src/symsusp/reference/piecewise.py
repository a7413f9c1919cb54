"""Independent numerics for the piecewise-linear spring (Ch. 5.4): what the averaging
closed forms, harmonic balance and the City-road integration are checked against.

Each function returns the worst error seen (a float, relative unless stated) so the tests
and the report's validation table call the same code. Quadrature, least squares,
bisection and the piecewise ODE are written here once, independently of
``symsusp.nonlinear.piecewise``'s methods.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.optimize import minimize

from symsusp.generated import piecewise as gp
from symsusp.nonlinear import piecewise as P
from symsusp.nonlinear.hbm import HarmonicBalance, Oscillator


def averaged_flow_quadrature_error(n=20):
    """Worst absolute difference of the averaged flow (eqs. 151-152, generated
    ``averaged_flow``) from adaptive quadrature of eqs. 147-148 with the true
    g2(a sin φ), at ``n`` random points (seed 7)."""
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(n):
        a, dl = rng.uniform(1.0, 3.0), rng.uniform(0.1, 0.9)
        beta, w = rng.uniform(-3, 0), rng.uniform(0.3, 3)
        z, rho, w21 = rng.uniform(0.02, 0.5), rng.uniform(0.3, 1), rng.uniform(0.5, 3)

        def rhs(ph):
            u = a * np.sin(ph)
            g2 = w21**2 * (u - dl * np.sign(u)) if abs(u) >= dl else 0.0
            return (a * (w**2 - 1) * np.sin(ph) - 2 * z * a * w * np.cos(ph)
                    + rho * w**2 * np.sin(ph - beta) - g2) / w
        p0 = np.arcsin(dl / a)
        pts = [p0, np.pi - p0, np.pi + p0, 2 * np.pi - p0]
        ap = quad(lambda t: rhs(t) * np.cos(t), 0, 2 * np.pi, points=pts, limit=200,
                  epsabs=1e-14)[0] / (2 * np.pi)
        abp = quad(lambda t: -rhs(t) * np.sin(t), 0, 2 * np.pi, points=pts, limit=200,
                   epsabs=1e-14)[0] / (2 * np.pi)
        r = gp.averaged_flow(amplitude=a, phase=beta, frequency_ratio=w, clearance_ratio=dl,
                             damping_ratio=z, mass_ratio=rho, stiffness_frequency_ratio=w21)
        worst = max(worst, abs(r.a_rate - ap), abs(r.beta_rate * a - abp))
    return worst


def jacobian_fd_error(pr):
    """Derived Jacobian (eqs. 164-166) vs central differences of the averaged flow."""
    z1, rho, w21, dl = pr.ratios()
    w1 = float(pr.nondimensional().natural_frequency)
    worst = 0.0
    for w in (1.2, 1.6, 2.0):
        amp, _ = P.averaging_states(pr, w * w1 / (2 * np.pi))
        for a in amp[0][~np.isnan(amp[0])]:
            if a <= dl * 1.01:
                continue
            b = float(gp.steady_phase(amplitude=a, frequency_ratio=w, clearance_ratio=dl,
                                      damping_ratio=z1, mass_ratio=rho,
                                      stiffness_frequency_ratio=w21))
            h = 1e-6

            def flow(x, y):
                r = gp.averaged_flow(amplitude=x, phase=y, frequency_ratio=w, clearance_ratio=dl,
                                     damping_ratio=z1, mass_ratio=rho,
                                     stiffness_frequency_ratio=w21)
                return np.array([float(r.a_rate), float(r.beta_rate)])
            J = np.column_stack([(flow(a + h, b) - flow(a - h, b)) / (2 * h),
                                 (flow(a, b + h) - flow(a, b - h)) / (2 * h)])
            det = float(gp.stability(amplitude=a, frequency_ratio=w, clearance_ratio=dl,
                                     damping_ratio=z1, stiffness_frequency_ratio=w21).determinant)
            worst = max(worst, abs(np.linalg.det(J) - det) / max(abs(det), 1e-3))
    return worst


def least_squares_fit_error():
    """Worst relative difference of the closed-form least-squares fit (k1, k2, x_d) of
    eq. 130 from Nelder-Mead on the quadrature mean-square error; returns (worst, fit)."""
    kN, xm = 1e8, 0.01
    fit = gp.least_squares_fit(cubic_stiffness=kN, maximum_displacement=xm)
    s = kN * xm**2

    def mse(v):
        k1, k2, xd = v[0] * s, v[1] * s, v[2] * xm
        f = lambda x: ((k1 * x if x < xd else (k1 + k2) * x - k2 * xd) - kN * x**3) ** 2  # noqa
        return (quad(f, 0, xd)[0] + quad(f, xd, xm)[0]) / xm / (kN**2 * xm**6)
    res = minimize(mse, [0.3, 2.0, 0.5], method="Nelder-Mead",
                   options={"xatol": 1e-11, "fatol": 1e-16, "maxiter": 8000})
    ref = np.array([fit.first_stiffness / s, fit.second_stiffness / s, fit.clearance / xm])
    return float(np.max(np.abs(res.x - ref) / ref)), fit


def hb_vs_time_error(pr, freqs):
    """Worst relative difference of the harmonic-balance sweep (first harmonic) from
    stepped-sine time integration at ``freqs`` (Hz)."""
    r = P.hb_sweeps(pr, freqs)
    first, _ = P.time_sweep(pr, freqs)
    return float(np.max(np.abs(r.up - first) / first))


def small_parameter_error(eps):
    """Worst relative difference of the averaging amplitude (roots of the generated
    amplitude residual, by bisection) from harmonic balance (7 odd harmonics) in the
    small-parameter regime ζ1 = ε/2, ρ = ε, ω21² = 2ε, δ = 0.4, 25 frequencies."""
    z1, rho, k2, dl = eps * 0.5, eps * 1.0, eps * 2.0, 0.4
    w21 = math.sqrt(k2)
    osc = Oscillator(2 * z1, lambda x: x + k2 * np.where(np.abs(x) > dl, x - dl * np.sign(x), 0),
                     lambda x: 1.0 + k2 * (np.abs(x) > dl), 0.0, rho, 0.0, 1.0)
    hb = HarmonicBalance(osc, 7, 1024)
    X = hb.linear_guess(1 - 3 * eps)
    worst = 0.0
    aa = np.linspace(dl * (1 + 1e-9), 3.0, 4001)
    for w in np.linspace(1 - 3 * eps, 1 + 3 * eps, 25):
        X, _ = hb.solve(w, X)
        a_hb = float(hb.first_harmonic(X)[0])
        res = gp.amplitude_residual(amplitude=aa, frequency_ratio=w, clearance_ratio=dl,
                                    damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
        roots = []
        for i in np.nonzero(np.sign(res[:-1]) != np.sign(res[1:]))[0]:
            lo, hi = aa[i], aa[i + 1]
            for _ in range(50):
                mid = 0.5 * (lo + hi)
                if np.sign(gp.amplitude_residual(amplitude=mid, frequency_ratio=w,
                                                 clearance_ratio=dl, damping_ratio=z1,
                                                 mass_ratio=rho,
                                                 stiffness_frequency_ratio=w21)) == np.sign(
                        gp.amplitude_residual(amplitude=lo, frequency_ratio=w, clearance_ratio=dl,
                                              damping_ratio=z1, mass_ratio=rho,
                                              stiffness_frequency_ratio=w21)):
                    lo = mid
                else:
                    hi = mid
            roots.append(0.5 * (lo + hi))
        lin = float(gp.linear_amplitude(frequency_ratio=w, damping_ratio=z1,
                                        mass_ratio=rho).amplitude)
        if lin <= dl:
            roots.append(lin)
        worst = max(worst, min(abs(r - a_hb) for r in roots) / a_hb)
    return worst


def road_integration_error(pr, duration=2.0, seed=5):
    """Worst stroke error (relative to max|z|) of :func:`piecewise.road_response` against
    DOP853 driven by the exact Fourier-sum road acceleration (no interpolation)."""
    t, _, ydd = P.city_road(duration=duration, seed=seed)
    stroke = P.road_response(pr, t, ydd).piecewise.stroke
    coefficients = np.fft.rfft(ydd) / t.size
    coefficients[1:] *= 2
    omega = 2 * np.pi * np.fft.rfftfreq(t.size, t[1] - t[0])
    m_eq, c_eq, m = pr.equivalent_mass, pr.total_damping, pr.rig.sprung_mass
    k1, k2, gap = pr.first_stiffness, pr.second_stiffness, pr.gap

    def rhs(tt, state):
        z, zd = state
        base = float(np.real(np.sum(coefficients * np.exp(1j * omega * tt))))
        return [zd, (-m * base - c_eq * zd - k1 * z - k2 * (z - min(max(z, -gap), gap))) / m_eq]
    ref = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-14,
                    t_eval=t, max_step=2e-3).y[0]
    return float(np.max(np.abs(stroke - ref)) / np.max(np.abs(ref))), t.size


def turning_point_error(pr_low, step=0.01, f_low=8.0, f_high=10.5):
    """|f_jump − f_fold| (Hz) of time-integration sweeps (step ``step``, Hz) against the
    continuation turning points in ``f_low``-``f_high`` (Hz), worst of sweep up and down;
    None unless the harmonic-balance branch has exactly one pair of turning points (one
    hysteresis loop: the down sweep jumps at the lower, the up sweep at the upper) there."""
    _, br = P.hb_branch(pr_low, f_low, f_high)
    w1 = float(pr_low.nondimensional().natural_frequency)
    folds = np.sort(br.folds * w1 / (2 * np.pi))
    if folds.size != 2:
        return None
    f_up = np.r_[np.arange(f_low, folds[-1] - 0.1, 0.2),
                 np.arange(folds[-1] - 0.1037, folds[-1] + 0.05, step)]
    a_up, _ = P.time_sweep(pr_low, f_up)
    f_dn = np.r_[np.arange(f_high, folds[0] + 0.1, -0.2),
                 np.arange(folds[0] + 0.1037, folds[0] - 0.05, -step)]
    a_dn, _ = P.time_sweep(pr_low, f_dn)
    jerr = max(abs(P.jump_frequency(f_up, a_up) - folds[-1]),
               abs(P.jump_frequency(f_dn, a_dn) - folds[0]))
    return jerr
