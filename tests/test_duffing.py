"""Duffing / synthesised inductor (Ch. 5.2-5.3): multiple scales vs exact numerics."""

import numpy as np
import pytest
from scipy.optimize import fsolve

from symsusp.nonlinear import duffing as D
from symsusp.core.errors import InputError
from symsusp.generated import duffing as gen
from symsusp.core.rig import Rig

FIG55 = D.DuffingParameters(0.1, 1.51, 19.10, 1.1)


def test_foci_of_fig_5_5():
    amp, gam, st = D.mms_steady_states(FIG55, [10.0])
    stable = sorted(zip(amp[0][st[0]], gam[0][st[0]]))
    assert len(stable) == 2
    (a1, g1), (a2, g2) = stable
    assert abs(a1 - 0.98) < 0.01 and abs(g1 - 2.99) < 0.01
    assert abs(a2 - 5.18) < 0.01 and abs(g2 - 0.96) < 0.01
    # the thesis trajectories (blue: a0=0.5, γ0=1.1; red: a0=4, γ0=0.1) end at the foci
    _, a, g = D.slow_flow(FIG55, 10.0, 0.5, 1.1, 30.0)
    assert abs(a[-1] - a1) < 1e-6 and abs(np.mod(g[-1], 2 * np.pi) - g1) < 1e-6
    _, a, g = D.slow_flow(FIG55, 10.0, 4.0, 0.1, 30.0)
    assert abs(a[-1] - a2) < 1e-6 and abs(np.mod(g[-1], 2 * np.pi) - g2) < 1e-6
    # independent: fsolve on the modulation right-hand sides
    for a0, g0 in stable:
        def f(y):
            r = gen.modulation(amplitude=y[0], gamma=y[1], sigma=10.0, mu=1.51, forcing=19.10,
                               cubic_stiffness=1.1)
            return [float(r.a_rate), float(r.gamma_rate)]
        sol = fsolve(f, [a0 * 1.05, g0 + 0.05], xtol=1e-13)
        assert np.allclose(sol, [a0, g0], rtol=1e-9)


def test_mms_sweep_matches_slow_flow_integration():
    s = np.linspace(-5, 25, 61)
    up, _ = D.mms_sweep(FIG55, s)
    # slow-flow integration from the previous sweep state lands on the same state
    for i in (10, 30, 40, 45):
        amp, gam, _ = D.mms_steady_states(FIG55, [s[i - 1]])
        j = int(np.nanargmin(np.abs(amp[0] - up[i - 1])))
        _, a, _ = D.slow_flow(FIG55, s[i], amp[0, j], gam[0, j], 40.0)
        assert abs(a[-1] - up[i]) < 1e-6 * up[i]
    folds = D.mms_folds(FIG55)
    assert D.jump_sigmas(s, up) - folds[1] <= s[1] - s[0] + 1e-9
    down, _ = D.mms_sweep(FIG55, s[::-1])
    assert abs(D.jump_sigmas(s[::-1], down) - folds[0]) <= s[1] - s[0] + 1e-9


def _sigma_error(eps):
    p = D.DuffingParameters(eps, 0.5, 2.0, 1.0)
    hb, br = D.hb_branch(p, -5.0, 5.0)
    a = hb.first_harmonic(br.coefficients)
    with np.errstate(invalid="ignore"):       # NaN above the peak amplitude f/(2μ)
        sp, sm = gen.frequency_response(amplitude=a, mu=p.mu, forcing=p.forcing,
                                        cubic_stiffness=p.cubic_stiffness)
    err = np.minimum(np.abs(sp - br.parameter), np.abs(sm - br.parameter))
    inside = np.abs(eps * br.parameter) <= 0.05 + 1e-12
    return np.nanmax(err[inside]), hb, br, p


def test_multiple_scales_vs_harmonic_balance_first_order():
    e1, hb, br, p = _sigma_error(0.01)
    e2, *_ = _sigma_error(0.005)
    # |εσ| ≤ 0.05; detuning error O(ε): a frequency error O(ε²)
    assert e1 < 50 * 0.01
    assert 1.6 < e1 / e2 < 2.4
    # amplitudes at fixed σ: every MMS state has an HB partner within O(ε)
    for sigma in (-3.0, 1.4, 4.0):
        amp, _, st = D.mms_steady_states(p, [sigma])
        num = D.hb_states_at(p, sigma, hb, br)
        mms = amp[0][~np.isnan(amp[0])]
        assert len(num) == len(mms)
        for a_m, s_m, n in zip(mms, st[0][~np.isnan(amp[0])], num):
            assert abs(n["a"] - a_m) < 15 * 0.01 * max(a_m, 0.1)
            assert n["stable"] == s_m
    # turning points agree to O(ε) too
    assert np.allclose(np.sort(br.folds), D.mms_folds(p), atol=50 * 0.01)


def test_turning_points_vs_time_sweep_jumps():
    p = D.DuffingParameters(0.05, 1.0, 4.0, 1.0)
    _, br = D.hb_branch(p)
    assert len(br.folds) == 2
    hi, lo = br.folds.max(), br.folds.min()
    step = 0.02
    s_up = np.r_[np.arange(-5, hi - 0.3, 0.5), np.arange(hi - 0.293, hi + 0.2, step)]
    a_up = D.time_sweep(p, s_up)
    # the grid is offset from the fold: the jump comes at the first point past it
    assert 0 < D.jump_sigmas(s_up, a_up) - hi <= step
    s_dn = np.r_[np.arange(10, lo + 0.3, -0.5), np.arange(lo + 0.293, lo - 0.2, -step)]
    a_dn = D.time_sweep(p, s_dn)
    assert 0 < lo - D.jump_sigmas(s_dn, a_dn) <= step
    # the continued branch and the integration agree on the amplitude before the jump
    r = D.hb_sweeps(p, s_up)
    ok = s_up < hi - step
    assert np.max(np.abs(r.up[ok] - a_up[ok]) / a_up[ok]) < 1e-3


def test_first_order_solution_vs_integration():
    p = D.DuffingParameters(0.02, 1.0, 2.0, 1.0)
    for sigma in (-2.0, 5.0):
        amp, gam, st = D.mms_steady_states(p, [sigma])
        j = int(np.nanargmax(np.where(st[0], amp[0], np.nan)))
        t, u_mms, u_num = D.time_response(p, sigma, amp[0, j] * 0.7, gam[0, j], 600.0, 6000)
        late = t > 400
        assert np.max(np.abs(u_mms[late] - u_num[late])) < 10 * p.epsilon * amp[0, j]


@pytest.mark.parametrize("seed", range(3))
def test_average_power_formula_vs_quadrature(seed):
    rng = np.random.default_rng(seed)
    rig = Rig()
    for _ in range(5):
        A = rng.uniform(0.001, 0.02)
        w = rng.uniform(5, 80)
        alpha = rng.uniform(0.01, 2.0)
        R = rng.uniform(20, 1000)
        ps, pi = D.average_power_quadrature(rig, A, w, rng.uniform(0, 3), alpha, R)
        f = rig.call(gen.average_power, stroke_amplitude=A, omega=w,
                     inductor_nonlinearity=alpha, load_resistance=R)
        assert abs(ps - f.spring) <= 1e-6 * abs(f.spring)
        assert abs(pi - f.inductor) <= 1e-6 * max(abs(f.inductor), abs(f.spring))


def test_physical_spring_harvests_at_least_as_much():
    rig = Rig()
    for alpha in (0.05, 0.3, 1.0):
        for Y in (0.002, 0.006):
            for freq in (3.0, 4.5, 6.0):
                r = D.power_comparison(rig, alpha, 490.0, Y, freq)
                assert r.converged
                assert r.spring >= r.inductor - 1e-12 * r.spring
                # the analytic deficit (eq. 128) on the first harmonic is ≥ 0 as well
                assert r.spring_formula >= r.inductor_formula


def test_bad_input():
    for eps in (0.0, 1.0, -0.1, 1.5):
        with pytest.raises(InputError, match="epsilon"):
            D.DuffingParameters(eps, 1.0, 1.0, 1.0)
    with pytest.raises(InputError, match="reversed"):
        D.check_sigma_range(5.0, -5.0)
    with pytest.raises(InputError, match="sigma"):
        D.check_sigma(D.DuffingParameters(0.1, 1.0, 1.0, 1.0), -50.0)
    with pytest.raises(InputError, match="mu"):
        D.DuffingParameters(0.1, -1.0, 1.0, 1.0)


def test_cli_duffing(tmp_path, capsys):
    from symsusp.cli import main
    import json
    assert main(["duffing", "--epsilon", "0.1", "--mu", "1.51", "--f", "19.10", "--kN", "1.1",
                 "--sigma", "10", "--json"]) in (0, None)
    out = json.loads(capsys.readouterr().out)
    stable = [b for b in out["branches"] if b["stable"]]
    assert len(out["branches"]) == 3 and len(stable) == 2
    assert "numerical" in out
    assert main(["duffing", "--epsilon", "1.5", "--mu", "1", "--f", "1", "--kN", "1",
                 "--sigma", "1"]) == 2
    assert main(["duffing", "--epsilon", "0.1", "--mu", "1", "--f", "1", "--kN", "1",
                 "--sigma-range", "5", "-5"]) == 2
    assert "error" in capsys.readouterr().err


def test_floquet_multipliers_satisfy_liouville_and_fold_sign():
    # det Φ(T) = exp(−c T) for x'' + c x' + g(x) = F(t) (Liouville), on every branch point;
    # between the turning points one multiplier is real and > 1 (saddle)
    p = D.DuffingParameters(0.05, 1.0, 4.0, 1.0)
    _, br = D.hb_branch(p)
    omega = 1 + p.epsilon * br.parameter
    liouville = np.exp(-2 * p.epsilon * p.mu * 2 * np.pi / omega)
    prod = np.prod(br.multipliers, axis=1)
    assert np.max(np.abs(prod.real - liouville) / liouville) < 1e-8
    assert np.max(np.abs(prod.imag)) < 1e-10
    inside = ~br.stable
    assert inside.any()
    lam = br.parameter[inside]
    assert np.all((lam > br.folds.min() - 0.01) & (lam < br.folds.max() + 0.01))
    big = np.max(np.abs(br.multipliers[inside]), axis=1)
    assert np.all(big > 1)
