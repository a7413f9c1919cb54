"""Piecewise-linear spring (Ch. 5.4): fit, averaging and power vs independent numerics."""

import json

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq, minimize

from symsusp.nonlinear import piecewise as P
from symsusp.core.errors import InputError
from symsusp.generated import damper as gd
from symsusp.generated import piecewise as gen
from symsusp.nonlinear.hbm import HarmonicBalance, Oscillator
from symsusp.core.rig import Rig


def _mse(k1, k2, xd, kN, xm):
    def err(x):
        F = k1 * x if x < xd else (k1 + k2) * x - k2 * xd
        return (F - kN * x**3) ** 2
    return (quad(err, 0, xd, epsabs=0, epsrel=1e-13)[0]
            + quad(err, xd, xm, epsabs=0, epsrel=1e-13)[0]) / xm


@pytest.mark.parametrize("kN,xm", [(1e8, 0.01), (3e9, 0.004)])
def test_least_squares_fit_vs_optimiser(kN, xm):
    fit = gen.least_squares_fit(cubic_stiffness=kN, maximum_displacement=xm)
    s = kN * xm**2

    def obj(v):
        return _mse(v[0] * s, v[1] * s, v[2] * xm, kN, xm) / (kN**2 * xm**6)
    res = minimize(obj, [0.3, 2.0, 0.5], method="Nelder-Mead",
                   options={"xatol": 1e-11, "fatol": 1e-16, "maxiter": 8000})
    assert np.allclose(res.x, [fit.first_stiffness / s, fit.second_stiffness / s,
                               fit.clearance / xm], rtol=1e-5)
    at = gen.fit_at_clearance(cubic_stiffness=kN, maximum_displacement=xm, fit_clearance=0.3 * xm)
    assert abs(at.mean_square_error - _mse(at.first_stiffness, at.second_stiffness,
                                           0.3 * xm, kN, xm)) < 1e-9 * at.mean_square_error


def test_averaged_flow_vs_quadrature():
    rng = np.random.default_rng(4)
    for _ in range(20):
        a, dl = rng.uniform(1.0, 3.0), rng.uniform(0.1, 0.9)
        beta, w = rng.uniform(-3, 0), rng.uniform(0.3, 3)
        z, rho, w21 = rng.uniform(0.02, 0.5), rng.uniform(0.3, 1), rng.uniform(0.5, 3)

        def g2(u):
            return w21**2 * (u - dl * np.sign(u)) if abs(u) >= dl else 0.0

        def rhs(ph):      # eq. 143 right-hand side / ω01
            return (a * (w**2 - 1) * np.sin(ph) - 2 * z * a * w * np.cos(ph)
                    + rho * w**2 * np.sin(ph - beta) - g2(a * np.sin(ph))) / w
        pts = [np.arcsin(dl / a), np.pi - np.arcsin(dl / a), np.pi + np.arcsin(dl / a),
               2 * np.pi - np.arcsin(dl / a)]
        ap = quad(lambda ph: rhs(ph) * np.cos(ph), 0, 2 * np.pi, points=pts,
                  epsabs=1e-14, limit=200)[0] / (2 * np.pi)
        abp = quad(lambda ph: -rhs(ph) * np.sin(ph), 0, 2 * np.pi, points=pts,
                   epsabs=1e-14, limit=200)[0] / (2 * np.pi)
        r = gen.averaged_flow(amplitude=a, phase=beta, frequency_ratio=w, clearance_ratio=dl,
                              damping_ratio=z, mass_ratio=rho, stiffness_frequency_ratio=w21)
        assert abs(r.a_rate - ap) < 1e-10
        assert abs(r.beta_rate * a - abp) < 1e-10


def _amplitude_error(eps):
    """Worst relative first-harmonic amplitude error, averaging vs HB, ω01 ∈ 1 ± 3ε."""
    z1, rho, k2, dl = eps * 0.5, eps * 1.0, eps * 2.0, 0.4
    w21 = np.sqrt(k2)
    osc = Oscillator(2 * z1, lambda x: x + k2 * np.where(np.abs(x) > dl, x - dl * np.sign(x), 0),
                     lambda x: 1.0 + k2 * (np.abs(x) > dl), 0.0, rho, 0.0, 1.0)
    hb = HarmonicBalance(osc, 7, 1024)
    worst = 0.0
    X = hb.linear_guess(1 - 3 * eps)
    grid = np.linspace(1 - 3 * eps, 1 + 3 * eps, 41)
    for w in grid:          # no turning points at these parameters: natural continuation
        X, ok = hb.solve(w, X)
        assert ok
        a_hb = hb.first_harmonic(X)[0]
        # averaging amplitude: root of the eq. 155 residual nearest to the HB amplitude
        aa = np.linspace(dl * (1 + 1e-9), 3.0, 20001)
        res = gen.amplitude_residual(amplitude=aa, frequency_ratio=w, clearance_ratio=dl,
                                     damping_ratio=z1, mass_ratio=rho,
                                     stiffness_frequency_ratio=w21)
        lin = gen.linear_amplitude(frequency_ratio=w, damping_ratio=z1, mass_ratio=rho).amplitude
        idx = np.nonzero(np.sign(res[:-1]) != np.sign(res[1:]))[0]
        roots = [brentq(lambda a: float(gen.amplitude_residual(
            amplitude=a, frequency_ratio=w, clearance_ratio=dl, damping_ratio=z1, mass_ratio=rho,
            stiffness_frequency_ratio=w21)),
                        aa[i], aa[i + 1], xtol=1e-14) for i in idx]
        if lin <= dl:
            roots.append(lin)
        a_av = min(roots, key=lambda r: abs(r - a_hb))
        worst = max(worst, abs(a_av - a_hb) / a_hb)
    return worst


def test_averaging_vs_harmonic_balance_first_order():
    e1, e2 = _amplitude_error(0.01), _amplitude_error(0.005)
    assert e1 < 0.05 * 0.01     # amplitudes agree to O(ε) ...
    assert 1.6 < e1 / e2 < 2.4  # ... and the error is first order in ε


def _low_damping():
    return P.PiecewiseRig(Rig(inherent_damping=50.0), load_resistance=490.0)


def test_turning_points_vs_time_sweep_and_stability():
    pr = _low_damping()
    _, br = P.hb_branch(pr, 8.0, 10.5)
    w1 = float(pr.nondimensional().natural_frequency)
    folds = np.sort(br.folds * w1 / (2 * np.pi))
    assert len(folds) == 2
    assert not br.stable.all() and br.stable[0] and br.stable[-1]
    step = 0.01
    f_up = np.r_[np.arange(8.0, folds[1] - 0.1, 0.2),
                 np.arange(folds[1] - 0.1037, folds[1] + 0.06, step)]
    first, _ = P.time_sweep(pr, f_up)
    assert 0 < P.jump_frequency(f_up, first) - folds[1] <= step
    f_dn = np.r_[np.arange(10.5, folds[0] + 0.1, -0.2),
                 np.arange(folds[0] + 0.1037, folds[0] - 0.06, -step)]
    first_d, _ = P.time_sweep(pr, f_dn)
    assert 0 < folds[0] - P.jump_frequency(f_dn, first_d) <= step
    r = P.hb_sweeps(pr, f_up)
    ok = f_up < folds[1] - step
    assert np.max(np.abs(r.up[ok] - first[ok]) / first[ok]) < 1e-3


def test_averaging_sweep_matches_slow_flow_integration():
    pr = _low_damping()
    f = np.linspace(8.0, 10.5, 126)
    up, down = P.averaging_sweeps(pr, f)
    assert np.any(np.abs(up - down) > 0.05 * up)          # hysteresis at c_f = 50
    for sweep, order in ((up, np.arange(len(f))), (down, np.arange(len(f))[::-1])):
        for i in order[5::20]:
            prev = order[list(order).index(i) - 1]
            b0 = float(P.sweep_phases(pr, f[prev], sweep[prev]))
            a_end, _ = P.averaged_slow_flow(pr, f[i], sweep[prev], b0, 4000.0)
            assert abs(a_end - sweep[i]) < 1e-6 * sweep[i]


def test_power_kernel_vs_instantaneous_power():
    rig = Rig()
    pr = P.PiecewiseRig(rig)
    for f, a in ((3.0, 0.4), (6.0, 2.1)):
        w = 2 * np.pi * f
        t = np.linspace(0, 1 / f, 2048, endpoint=False)
        zdot = pr.amplitude * a * w * np.cos(w * t + 0.3)
        er = rig.call(gd.electrical_response, load_resistance=pr.load_resistance, zdot=zdot)
        P_avg, P_hat = pr.power(f, a)
        assert abs(np.mean(er.power) - P_avg) < 1e-9 * P_avg
        assert abs(P_hat - P_avg / (w * pr.amplitude) ** 2) < 1e-12 * P_hat


def test_summary_and_methods_agree():
    pr = P.PiecewiseRig(Rig())
    s = P.summary(pr, 2, 10, "averaging")
    n = P.summary(pr, 2, 10, "numerical")
    for key in ("bandwidth_hz", "E_p", "FoM", "f_peak"):
        assert abs(getattr(s.linear, key) - getattr(n.linear, key)) < 0.02 * abs(
            getattr(n.linear, key))
    assert s.nonlinear.E_p > s.linear.E_p
    assert abs(s.nonlinear.E_p - n.nonlinear.E_p) < 0.1 * n.nonlinear.E_p


def test_bad_input():
    rig = Rig()
    with pytest.raises(InputError, match="gap"):
        P.PiecewiseRig(rig, gap=0.0)
    with pytest.raises(InputError, match="gap"):
        P.PiecewiseRig(rig, gap=-0.001)
    with pytest.raises(InputError, match="amplitude"):
        P.PiecewiseRig(rig, amplitude=0.0)
    with pytest.raises(InputError, match="k2"):
        P.PiecewiseRig(rig, second_stiffness=-1.0)
    with pytest.raises(InputError, match="reversed"):
        P.check_frequency_range(10.0, 2.0)


def test_cli_piecewise(tmp_path, capsys):
    from symsusp.cli import main
    assert main(["piecewise", "--json"]) in (0, None)
    out = json.loads(capsys.readouterr().out)
    assert set(out["linear"]) >= {"bandwidth_hz", "E_p", "FoM", "f_peak"}
    assert set(out["nonlinear"]["up"]) == {"f_peak", "f_low", "f_high", "f_jump"}
    for bad in (["--gap", "0"], ["--amplitude", "-1"], ["--k2", "-5"],
                ["--f-low", "10", "--f-high", "2"]):
        assert main(["piecewise", *bad]) == 2
    target = tmp_path / "c.svg"
    assert main(["chart", "piecewise", "--gap", "0", "--out", str(target)]) == 2
    assert not target.exists()
