"""Ch. 4 closed forms against quadrature of the spectral density and a Lyapunov solve;
optimal damping against numerical optimisation; bad input; CLI contract."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import solve_continuous_lyapunov

from symsusp.roads import iso8608 as road_mod
from symsusp.stochastic import analysis as st
from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic.simulate import state_space

CLASSES = "ABCDEFGH"


def random_points(rng, n):
    return [dict(cls=CLASSES[rng.integers(8)], kmh=rng.uniform(10, 150),
                 W=rng.uniform(0.05, 0.5), k=np.exp(rng.uniform(np.log(5e3), np.log(1e5))),
                 c=np.exp(rng.uniform(np.log(10.0), np.log(3000.0)))) for _ in range(n)]


def _horner(coefficients, s):
    """Σ coefficients[i] s^i (ascending powers) in Python complex arithmetic."""
    value = 0j
    for a in reversed(coefficients):
        value = value * s + a
    return value


def quadrature(rig, road, k, c, weighting="thesis"):
    """Variances ∫_0^∞ |H(iω)|² G_d(ω) dω with H from Newton's law, evaluated pointwise.

    The integrand is plain Python scalar arithmetic (QUADPACK calls it ~2500 times per
    variance): the road PSD is g/ω² (ISO 8608, waviness 2) with g and the shape taken
    from ``road_mod.temporal_psd_angular``, the weighting is the polynomial ratio of
    ``road_mod.weighting`` (checked against ``road_mod.frequency_response``).
    """
    mi, meq = rig.inertance, rig.sprung_mass + rig.inertance
    ceq, k = float(rig.inherent_damping + c), float(k)
    wc = float(road_mod.tire_cutoff(road.speed, road.footprint))
    wnum, wden = road_mod.weighting(weighting)
    num, den = [float(a) for a in wnum], [float(a) for a in wden]
    g = float(road_mod.temporal_psd_angular(1.0, road.speed, road.roughness))
    probe = np.array([0.3, 7.0, 2e3])
    np.testing.assert_allclose(road_mod.temporal_psd_angular(probe, road.speed,
                                                             road.roughness),
                               g / probe**2, rtol=1e-14, atol=0)
    np.testing.assert_allclose([_horner(num, 1j * w) / _horner(den, 1j * w) for w in probe],
                               road_mod.frequency_response(wnum, wden, probe),
                               rtol=1e-14, atol=0)

    def transfer(w, key):
        s = 1j * w
        x_over_y = (mi * s * s + ceq * s + k) / (meq * s * s + ceq * s + k)
        tire = wc / (s + wc)
        if key == "a":
            return s * s * x_over_y * tire * (_horner(num, s) / _horner(den, s))
        return (s if key == "zdot" else 1.0) * (x_over_y - 1) * tire

    def variance(key):
        f = lambda w: abs(transfer(w, key)) ** 2 * g / (w * w)  # noqa: E731
        wn = np.sqrt(k / meq)
        pts = sorted({wn / 3, wn, 3 * wn, wc, 2 * np.pi * 12.5, 2 * np.pi * 100})
        total, lo = 0.0, 1e-300
        for hi in pts + [np.inf]:
            total += quad(f, lo, hi, epsabs=0, epsrel=1e-13, limit=400)[0]
            lo = hi
        return total

    return {"E_a2": variance("a"), "E_zdot2": variance("zdot"), "E_z2": variance("z")}


def lyapunov(rig, road, k, c):
    A, B, C, _ = state_space(rig, k, c, road.speed, road.footprint)
    g0 = road.roughness * 0.01
    intensity = 2 * np.pi**2 * g0 * road.speed      # two-sided PSD of ẏ per Hz
    P = solve_continuous_lyapunov(A, -intensity * B @ B.T)
    var = np.diag(C @ P @ C.T)
    return {"E_a2": var[0], "E_zdot2": var[1], "E_z2": var[2]}


def test_closed_forms_match_quadrature_and_lyapunov(rng):
    """≥ 100 random points over all classes, 10-150 km/h, footprints 0.05-0.5 m."""
    worst = {"quad": 0.0, "lyap": 0.0}
    seen = set()
    for p in random_points(rng, 110):
        road = st.Road.from_class(p["cls"], p["kmh"] / 3.6, p["W"])
        m = st.metrics(DEFAULT_RIG, road, p["k"], p["c"])
        q = quadrature(DEFAULT_RIG, road, p["k"], p["c"])
        ly = lyapunov(DEFAULT_RIG, road, p["k"], p["c"])
        closed = {"E_a2": m.E_a2, "E_zdot2": m.E_zdot2,
                  "E_z2": m.rms_relative_displacement ** 2}
        for key, val in closed.items():
            worst["quad"] = max(worst["quad"], abs(val / q[key] - 1))
            worst["lyap"] = max(worst["lyap"], abs(val / ly[key] - 1))
        c_h = DEFAULT_RIG.harvesting_coefficient(p["c"])
        assert m.E_P == pytest.approx(c_h * q["E_zdot2"], rel=1e-9)
        assert m.rms_a == pytest.approx(np.sqrt(q["E_a2"]), rel=1e-9)
        seen.add(p["cls"])
    assert seen == set(CLASSES)
    assert worst["quad"] < 1e-9, worst
    assert worst["lyap"] < 1e-9, worst


def test_iso2631_weighting_matches_quadrature(rng):
    for p in random_points(rng, 15):
        road = st.Road.from_class(p["cls"], p["kmh"] / 3.6, p["W"])
        got = st.metrics(DEFAULT_RIG, road, p["k"], p["c"], weighting="iso2631").E_a2
        ref = quadrature(DEFAULT_RIG, road, p["k"], p["c"], weighting="iso2631")["E_a2"]
        assert got == pytest.approx(ref, rel=1e-9)


def test_metrics_broadcast_over_k_and_c():
    road = st.situation("city").road()
    k = np.linspace(1e4, 7e4, 5)[:, None]
    c = np.geomspace(50, 3000, 7)[None, :]
    m = st.metrics(DEFAULT_RIG, road, k, c)
    for v in m.arrays().values():
        assert v.shape == (5, 7)
    one = st.metrics(DEFAULT_RIG, road, float(k[2, 0]), float(c[0, 3]))
    assert m.E_P[2, 3] == pytest.approx(float(one.E_P), rel=1e-14)


def _rigs():
    return [DEFAULT_RIG, DEFAULT_RIG.replace(sprung_mass=45.0, internal_resistance=3.0),
            DEFAULT_RIG.replace(inherent_damping=20.0, screw_lead=0.02, sprung_mass=8.0)]


def _golden_max(f, lo, hi, iterations=90):
    """Vectorised golden-section search for a maximum of f on [lo, hi] (one per row)."""
    g = (np.sqrt(5) - 1) / 2
    a, b = lo.copy(), hi.copy()
    x1, x2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = f(x1), f(x2)
    for _ in range(iterations):
        left = f1 > f2                      # the maximum lies in [a, x2]
        a, b = np.where(left, a, x1), np.where(left, x2, b)
        new = np.where(left, b - g * (b - a), a + g * (b - a))
        f_new = f(new)
        x1, x2, f1, f2 = (np.where(left, new, x2), np.where(left, x1, new),
                          np.where(left, f_new, f2), np.where(left, f1, f_new))
    return 0.5 * (a + b)


def _numerical_extremum(f, c_max, n, sign):
    """Global grid search then golden section (vectorised over n points)."""
    grid = np.geomspace(1e-6 * c_max, c_max * (1 - 1e-9), 1500)
    values = sign * f(grid[None, :])
    j = np.argmax(values, axis=1)
    lo = grid[np.maximum(j - 1, 0)]
    hi = grid[np.minimum(j + 1, grid.size - 1)]
    g = lambda c: sign * f(c[:, None])[:, 0]  # noqa: E731
    return _golden_max(g, lo, hi), j


def test_power_optimum_matches_numerical_maximisation(rng):
    """c_opt against a vectorised grid + golden-section maximisation, 3 × 3400 points."""
    failures, total = 0, 0
    for rig in _rigs():
        n = 3400
        k = np.exp(rng.uniform(np.log(5e3), np.log(1e5), n))
        V = rng.uniform(10, 150, n) / 3.6
        W = rng.uniform(0.05, 0.5, n)
        c_max = rig.maximum_damping
        road = st.Road(256e-6, V, W)        # the kernels broadcast over speed and footprint
        c_opt = st.power_optimal_damping(rig, road, k)
        road_col = st.Road(256e-6, V[:, None], W[:, None])
        f = lambda c: st.expected_power(rig, road_col, k[:, None], c)  # noqa: E731
        c_num, _ = _numerical_extremum(f, c_max, n, +1)
        ep_opt = f(c_opt[:, None])[:, 0]
        ep_num = f(c_num[:, None])[:, 0]
        ok = (np.abs(c_opt / c_num - 1) < 1e-6) & (ep_opt >= ep_num * (1 - 1e-12))
        ok &= (c_opt > 0) & (c_opt < c_max)
        failures += int((~ok).sum())
        total += n
    assert total >= 10_000
    assert failures == 0


def test_comfort_optimum_matches_numerical_minimisation(rng):
    rig = DEFAULT_RIG
    n = 2000
    k = np.exp(rng.uniform(np.log(5e3), np.log(1e5), n))
    V = rng.uniform(10, 150, n) / 3.6
    W = rng.uniform(0.05, 0.5, n)
    interior = 0
    for i in range(0, n, 500):
        sl = slice(i, i + 500)
        road = st.Road(1e-4, V[sl], W[sl])
        c_an = st.comfort_optimal_damping(rig, road, k[sl])
        road_col = st.Road(1e-4, V[sl, None], W[sl, None])
        f = lambda c: st.metrics(rig, road_col, k[sl, None], c, check=False).E_a2  # noqa: E731
        c_num, j = _numerical_extremum(f, rig.maximum_damping, 500, -1)
        at_edge = (j == 0) | (j == 1499)
        # NaN exactly where the minimum is on the boundary of (0, c_max)
        assert np.array_equal(np.isnan(c_an), at_edge)
        ok = ~at_edge
        # E[a²] depends on c through c_eq = c_f + c: compare the location on that scale
        # (the numerical argmin of a flat minimum is good to ~1e-6 of it) and require the
        # analytic point to be at least as good
        c_eq = rig.inherent_damping + c_num[ok]
        assert np.max(np.abs(c_an[ok] - c_num[ok]) / c_eq) < 1e-5
        f_an = f(np.where(ok, c_an, 1.0)[:, None])[:, 0]
        f_num = f(c_num[:, None])[:, 0]
        assert np.all(f_an[ok] <= f_num[ok] * (1 + 1e-12))
        interior += int(ok.sum())
    assert interior > 1000


def test_load_resistance_realises_c_opt():
    road = st.situation("city").road()
    s = st.summary(DEFAULT_RIG, road, 25220.0, 500.0)
    assert float(DEFAULT_RIG.electrical_damping(s.R_load_opt)) == pytest.approx(s.c_opt,
                                                                                rel=1e-12)
    assert s.E_P_max >= s.E_P
    assert list(s.to_dict()) == ["rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement",
                                 "c_opt", "R_load_opt", "E_P_max"]
    assert np.isnan(st.load_resistance_for(DEFAULT_RIG, 2 * DEFAULT_RIG.maximum_damping))


def test_optimize_and_pareto():
    road = st.situation("highway-1").road()
    res = st.optimize(DEFAULT_RIG, road, n_k=21, n_c=41).to_dict()
    front = res["pareto"]
    rms = [p["rms_a"] for p in front]
    ep = [p["E_P"] for p in front]
    assert rms == sorted(rms) and all(b > a for a, b in zip(ep, ep[1:]))
    # brute force: no grid point dominates a front point
    ks = np.linspace(*res["k_range"], 21)[:, None]
    cs = np.geomspace(*res["c_range"], 41)[None, :]
    m = st.metrics(DEFAULT_RIG, road, ks, cs)
    for p in front:
        dominated = (m.rms_a <= p["rms_a"]) & (m.E_P >= p["E_P"]) & (
            (m.rms_a < p["rms_a"]) | (m.E_P > p["E_P"]))
        assert not dominated.any()
    assert res["comfort"]["rms_a"] <= m.rms_a.min() + 1e-12
    assert res["power"]["E_P"] >= m.E_P.max() - 1e-12


@pytest.mark.parametrize("make, match", [
    (lambda: st.Road.from_class("Q", 10.0), "road class"),
    (lambda: st.Road.from_class("C", 0.0), "speed"),
    (lambda: st.Road.from_class("C", -5.0), "speed"),
    (lambda: st.metrics(DEFAULT_RIG, st.Road.from_class("C", 10.0, footprint=0.0), 25220.0,
                        500.0), "footprint"),  # point contact: finite only for the quarter car
    (lambda: st.Road.from_class("C", 10.0, footprint=-0.2), "footprint"),
    (lambda: st.Road.from_class("C", 10.0, waviness=0.0), "waviness"),
    (lambda: st.Road.from_class("C", 10.0, waviness=-2.0), "waviness"),
    (lambda: st.situation("autobahn"), "situation"),
])
def test_bad_road_input(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_waviness_other_than_2_refused_by_closed_forms():
    road = st.Road.from_class("C", 10.0, waviness=2.5)
    with pytest.raises(InputError, match="waviness"):
        st.metrics(DEFAULT_RIG, road, 25220.0, 500.0)
    with pytest.raises(InputError, match="waviness"):
        st.power_optimal_damping(DEFAULT_RIG, road, 25220.0)


@pytest.mark.parametrize("k, c, name", [(-1000.0, 500.0, "spring_constant"),
                                        (25220.0, -300.0, "electrical_damping"),
                                        (0.0, 100.0, "spring_constant")])
def test_non_hurwitz_is_refused(k, c, name):
    """Unstable designs are refused: by the range a spring and a load resistance realise
    (k > 0, 0 ≤ c ≤ c_max, inside which the rig is always stable), and by the Hurwitz test
    itself."""
    road = st.situation("city").road()
    with pytest.raises(InputError, match=f"{name} = .* is outside the allowed range"):
        st.metrics(DEFAULT_RIG, road, k, c)
    with pytest.raises(InputError, match=f"{name} = .* is outside the allowed range"):
        st.metrics(DEFAULT_RIG, road, np.array([25220.0, k]), np.array([500.0, c]))
    with pytest.raises(InputError, match="Hurwitz"):
        st.check_hurwitz(DEFAULT_RIG, road, k, c)


def test_unknown_weighting():
    with pytest.raises(InputError, match="weighting"):
        st.metrics(DEFAULT_RIG, st.situation("city").road(), 25220.0, 500.0, weighting="w_d")


# -- CLI -------------------------------------------------------------------------------

def test_cli_stochastic_contract(cli):
    r = cli("stochastic", "--class", "C", "--speed-kmh", "50", "--R-load", "100", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    for key in ("rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement", "c_opt",
                "R_load_opt", "E_P_max"):
        assert key in out
    road = st.Road.from_class("C", 50 / 3.6)
    c = float(DEFAULT_RIG.electrical_damping(100.0))
    m = st.metrics(DEFAULT_RIG, road, DEFAULT_RIG.spring_constant, c)
    assert out["E_P"] == pytest.approx(float(m.E_P), rel=1e-12)
    assert out["rms_a"] ** 2 == pytest.approx(out["E_a2"], rel=1e-12)
    r2 = cli("stochastic", "--class", "c", "--speed-kmh", "50", "--c", str(c), "--k", "25220",
             "--weighting", "iso2631", "--footprint", "0.2", "--json")
    assert r2.returncode == 0, r2.stderr
    assert json.loads(r2.stdout)["E_P"] != out["E_P"]   # footprint changes the result


def test_cli_optimize_and_chart(cli, tmp_path):
    r = cli("optimize", "stochastic", "--situation", "off-road", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert {"comfort", "power", "pareto"} <= set(out)
    assert out["power"]["E_P"] >= out["comfort"]["E_P"]
    path = tmp_path / "chart.svg"
    r = cli("chart", "stochastic", "--situation", "city", "--out", path)
    assert r.returncode == 0, r.stderr
    assert path.read_text().lstrip().startswith("<?xml")


@pytest.mark.parametrize("args, match", [
    (["--class", "X", "--speed-kmh", "50", "--c", "100"], "--class"),
    (["--class", "C", "--speed-kmh", "-1", "--c", "100"], "--speed-kmh"),
    (["--class", "C", "--speed-kmh", "50", "--c", "100", "--footprint", "0"], "--footprint"),
    (["--class", "C", "--speed-kmh", "50", "--c", "100", "--waviness", "0"], "--waviness"),
    (["--class", "C", "--speed-kmh", "50", "--c", "100", "--waviness", "2.5"], "waviness"),
    (["--class", "C", "--speed-kmh", "50", "--c", "-400"], "--c = -400"),   # below 0
    (["--class", "C", "--speed-kmh", "50", "--c", "100", "--k", "-1"], "--k = -1"),
    (["--class", "C", "--speed-kmh", "50", "--R-load", "-1"], "--R-load"),
    (["--class", "C", "--speed-kmh", "50", "--c", "100", "--weighting", "x"], "--weighting"),
])
def test_cli_stochastic_bad_input(cli, args, match):
    r = cli("stochastic", *args)
    assert r.returncode == 2
    assert match in r.stderr and "Traceback" not in r.stderr


def test_cli_chart_bad_input_leaves_no_file(cli, tmp_path):
    path = tmp_path / "x.svg"
    r = cli("chart", "stochastic", "--situation", "moon", "--out", path)
    assert r.returncode == 2 and "situation" in r.stderr
    r = cli("chart", "stochastic", "--situation", "city", "--footprint", "-1", "--out", path)
    assert r.returncode == 2 and "--footprint" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_grid_metrics_matches_kernels_and_quadrature(rng):
    """The rational-in-c grid path equals the general kernels, and quadrature at a few points."""
    road = st.Road.from_class("B", 90 / 3.6, 0.3)
    ks = np.linspace(8e3, 9e4, 40)
    cs = np.geomspace(20.0, 3000.0, 50)
    rms_a, e_p = st.grid_metrics(DEFAULT_RIG, road, ks, cs)
    m = st.metrics(DEFAULT_RIG, road, ks[:, None], cs[None, :])
    np.testing.assert_allclose(rms_a, m.rms_a, rtol=1e-12)
    np.testing.assert_allclose(e_p, m.E_P, rtol=1e-12)
    for i, j in zip(rng.integers(0, 40, 5), rng.integers(0, 50, 5)):
        q = quadrature(DEFAULT_RIG, road, ks[i], cs[j])
        assert rms_a[i, j] == pytest.approx(np.sqrt(q["E_a2"]), rel=1e-9)
    with pytest.raises(InputError, match="electrical_damping = -500 is outside the allowed"):
        st.grid_metrics(DEFAULT_RIG, road, ks, np.array([-500.0, 100.0]))
    soft = DEFAULT_RIG.replace(inherent_damping=0.0)
    with pytest.raises(InputError, match="Hurwitz"):
        st.grid_metrics(soft, road, ks, np.array([0.0, 100.0]))


def test_power_optimum_fast_path_matches_general_path(rng):
    """The branch-free two-real-root path equals the all-roots path (2 × 10⁵ points per
    rig, including points with four real roots that go to the general path)."""
    n = 200_000
    for rig in _rigs():
        k = np.exp(rng.uniform(np.log(5e3), np.log(1e5), n))
        V = rng.uniform(10, 150, n) / 3.6
        W = rng.uniform(0.05, 0.5, n)
        road = st.Road(256e-6, V, W)
        fast = st.power_optimal_damping(rig, road, k)
        general = st._power_optimal_damping_general(rig, road, k)
        np.testing.assert_array_equal(np.isnan(fast), np.isnan(general))
        finite = np.isfinite(general)
        np.testing.assert_allclose(fast[finite], general[finite], rtol=1e-12)


def test_grid_metrics_needs_one_road():
    road = st.Road(256e-6, np.array([10.0, 20.0]), 0.1)
    with pytest.raises(InputError, match="scalar speed"):
        st.grid_metrics(DEFAULT_RIG, road, [2e4, 3e4], [100.0, 200.0])


def test_grid_metrics_into_preallocated_arrays():
    road = st.Road.from_class("C", 50 / 3.6)
    ks, cs = np.linspace(1e4, 9e4, 7), np.geomspace(50.0, 3000.0, 9)
    expected = st.grid_metrics(DEFAULT_RIG, road, ks, cs)
    out = (np.full((7, 9), np.nan), np.full((7, 9), np.nan))
    got = st.grid_metrics(DEFAULT_RIG, road, ks, cs, out=out)
    assert got[0] is out[0] and got[1] is out[1]
    np.testing.assert_array_equal(got[0], expected[0])
    np.testing.assert_array_equal(got[1], expected[1])
    with pytest.raises(InputError, match=r"out\[1\]"):
        st.grid_metrics(DEFAULT_RIG, road, ks, cs, out=(out[0], np.empty((9, 7))))


def test_power_optimum_several_interior_maxima_with_road_arrays(rng):
    """c_f = 0 gives points with two interior maxima; with speed and footprint arrays the
    general path picks the larger E_P per point (it once broadcast the whole road against
    the few such points). Each point alone must give the same c_opt, and no interior
    candidate of the quartic may give a larger E_P."""
    rig = DEFAULT_RIG.replace(inherent_damping=0.0)
    n = 2000
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, n)
    V, W = rng.uniform(10, 150, n) / 3.6, rng.uniform(0.05, 0.5, n)
    together = st.power_optimal_damping(rig, st.Road(1e-4, V, W), k)
    alone = np.array([st.power_optimal_damping(rig, st.Road(1e-4, v, w), np.array([kk]))[0]
                      for kk, v, w in zip(k[:300], V[:300], W[:300])])
    np.testing.assert_array_equal(np.isnan(together[:300]), np.isnan(alone))
    ok = np.isfinite(alone)
    np.testing.assert_allclose(together[:300][ok], alone[ok], rtol=1e-12)
    grid = np.geomspace(1e-4, 1 - 1e-9, 4000) * rig.maximum_damping
    road = st.Road(1e-4, V[:, None], W[:, None])
    best = st.expected_power(rig, road, k[:, None], grid[None, :]).max(axis=1)
    finite = np.isfinite(together)
    got = st.expected_power(rig, st.Road(1e-4, V[finite], W[finite]), k[finite],
                            together[finite])
    assert np.all(got >= best[finite] * (1 - 1e-9))


def test_power_optimal_damping_into_a_preallocated_array(rng):
    """out= gets the same bits as the allocating call, on the fast and the general path
    (c_f = 0 sends some points there), and a wrong array is refused."""
    rig = DEFAULT_RIG.replace(inherent_damping=0.0)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, (40, 50))
    road = st.Road(1e-4, rng.uniform(10, 150, (40, 1)) / 3.6, 0.2)
    want = st.power_optimal_damping(rig, road, k)
    out = np.full((40, 50), -1.0)
    assert st.power_optimal_damping(rig, road, k, out=out) is out
    np.testing.assert_array_equal(out, want)
    for bad in (np.empty((50, 40)), np.empty((40, 50), dtype=np.float32),
                np.empty((50, 40)).T):
        with pytest.raises(InputError, match="out"):
            st.power_optimal_damping(rig, road, k, out=bad)


@pytest.mark.parametrize("c", [-100.0, -1e-9, "10 c_max"])
def test_metrics_refuse_damping_no_load_resistance_realises(c):
    """c < 0 or c > c_max gave E_P < 0 (−5.9 W at −100 N·s/m, −3112 W at 10 c_max)."""
    c = 10 * DEFAULT_RIG.maximum_damping if c == "10 c_max" else c
    road = st.Road.from_class("C", 50 / 3.6)
    with pytest.raises(InputError, match="electrical_damping = .* is outside the allowed "
                       r"range \[0, "):
        st.metrics(DEFAULT_RIG, road, 25220.0, c)
    with pytest.raises(InputError, match="electrical_damping"):
        st.metrics(DEFAULT_RIG, road, np.array([25220.0, 3e4]), np.array([300.0, c]))
    edge = st.metrics(DEFAULT_RIG, road, 25220.0, np.array([0.0, DEFAULT_RIG.maximum_damping]))
    assert np.all(edge.E_P >= 0) and edge.E_P[1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("k", [-5.0, 0.0, np.nan])
def test_power_optimal_damping_refuses_a_spring_that_is_not_positive(k):
    road = st.Road.from_class("C", 50 / 3.6)
    with pytest.raises(InputError, match="spring_constant"):
        st.power_optimal_damping(DEFAULT_RIG, road, np.array([2e4, k]))
