"""Nonlinear springs on random roads (thesis §7.2, future work 2): the Gaussian-closure
stiffness against quadrature, the linear limit against the closed forms, the Monte Carlo
integrator against the exact linear simulation, and linearisation against Monte Carlo."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG
from symsusp.nonlinear.random_road import KEYS, Spring, linearise, monte_carlo
from symsusp.stochastic.analysis import Road, metrics

ROAD = Road.from_class("C", 80 / 3.6)
C40 = float(DEFAULT_RIG.electrical_damping(40.0))
K = DEFAULT_RIG.spring_constant


def _quadrature_stiffness(spring, k, variance):
    """E[z F(z)]/E[z²] for z ~ N(0, σ²), by adaptive quadrature (split at ±Δ)."""
    sigma = math.sqrt(variance)

    def integrand(z):
        return z * float(spring.force(z, k)) * math.exp(-z * z / (2 * variance)) \
            / (sigma * math.sqrt(2 * math.pi))

    points = [] if spring.kind == "duffing" else [spring.gap]
    value = 2 * quad(integrand, 0, 12 * sigma, points=points or None, epsabs=0,
                     epsrel=1e-13, limit=200)[0]
    return value / variance


@pytest.mark.parametrize("seed", range(6))
def test_the_closure_stiffness_is_the_gaussian_expectation(seed):
    rng = np.random.default_rng(seed)
    k, variance = rng.uniform(5e3, 1e5), 10 ** rng.uniform(-7, -3)
    duffing = Spring("duffing", cubic_stiffness=10 ** rng.uniform(6, 11))
    piecewise = Spring("piecewise", gap=rng.uniform(0.2, 3.0) * math.sqrt(variance),
                       second_stiffness=rng.uniform(1e3, 3e5))
    for spring in (duffing, piecewise):
        got = float(spring.equivalent_stiffness(k, variance))
        assert got == pytest.approx(_quadrature_stiffness(spring, k, variance), rel=1e-10)


@pytest.mark.parametrize("spring", [Spring("duffing", cubic_stiffness=0.0),
                                    Spring("piecewise", gap=0.004, second_stiffness=0.0),
                                    Spring("piecewise", gap=1.0, second_stiffness=1e5)],
                         ids=["k3=0", "k_high=0", "gap=1m"])
def test_the_linear_limit_is_the_linear_closed_form(spring):
    lin = linearise(DEFAULT_RIG, ROAD, spring, spring_constant=K, electrical_damping=C40)
    ref = metrics(DEFAULT_RIG, ROAD, K, C40)
    assert lin.k_eq == pytest.approx(K, rel=1e-12)
    for key in KEYS:
        assert getattr(lin, key) == pytest.approx(float(getattr(ref, key)), rel=1e-9), key


@pytest.mark.parametrize("spring", [Spring("duffing", cubic_stiffness=1e9),
                                    Spring("piecewise", gap=0.003, second_stiffness=1.2e5)],
                         ids=["duffing", "piecewise"])
def test_the_linearisation_is_self_consistent(spring):
    lin = linearise(DEFAULT_RIG, ROAD, spring, spring_constant=K, electrical_damping=C40)
    variance = lin.rms_relative_displacement ** 2
    assert float(spring.equivalent_stiffness(K, variance)) == pytest.approx(lin.k_eq,
                                                                           rel=1e-12)
    assert lin.k_eq > 1.3 * K                   # the closure moved the spring
    ref = metrics(DEFAULT_RIG, ROAD, lin.k_eq, C40)
    assert lin.E_P == pytest.approx(float(ref.E_P), rel=1e-12)


def test_the_monte_carlo_integrator_is_the_exact_linear_simulation():
    """k₃ = 0: the RK4 path (spring force put back into the k = 0 state space) against the
    exact zero-order-hold discretisation of symsusp.stochastic.simulate on one road."""
    from symsusp.nonlinear import random_road as R
    from symsusp.roads.iso8608 import white_noise_profile
    from symsusp.stochastic.simulate import simulate
    rate = 4000.0
    v = white_noise_profile(ROAD.speed, ROAD.roughness, 3.0, rate, seed=3)[2]
    exact = simulate(DEFAULT_RIG, K, C40, ROAD.speed, ROAD.footprint, v, 1 / rate)
    A0, B, C, D, g, h, _, stroke = R._plant(R._model(None), DEFAULT_RIG, ROAD, K, C40,
                                            "thesis")
    states = np.empty((1, v.size, A0.shape[0]))
    R._rk4_python(A0, B, g, lambda z: K * z, v[None, :], 1 / rate, stroke, states)
    x = states[0]
    out = x @ C.T + v[:, None] * D + (K * (x @ stroke))[:, None] * h
    for i, series in enumerate((exact.weighted_acceleration, exact.stroke_velocity,
                                exact.stroke, exact.acceleration)):
        # RK4's error, ~ (h λ)⁴ with the footprint filter's λ = 559 1/s at 4 kHz
        # (observed 2.7e-6 of the largest value)
        assert np.abs(out[:, i] - series).max() <= 1e-5 * np.abs(series).max(), i


def test_linearisation_and_monte_carlo_agree_at_moderate_nonlinearity():
    """Duffing rig with k_eq ≈ 1.8 k: the closure's RMS acceleration and mean power within
    5 % of Monte Carlo, and within its 95 % interval; the linear spring too."""
    for spring in (Spring("duffing", cubic_stiffness=0.0),
                   Spring("duffing", cubic_stiffness=1e9)):
        lin = linearise(DEFAULT_RIG, ROAD, spring, spring_constant=K, electrical_damping=C40)
        mc = monte_carlo(DEFAULT_RIG, ROAD, spring, spring_constant=K, electrical_damping=C40,
                         runs=4, duration=20.0)
        for key in ("rms_a", "E_P", "rms_relative_displacement"):
            low, high = mc.ci95[key]
            assert low < mc.estimates[key] < high
            assert getattr(lin, key) == pytest.approx(mc.estimates[key], rel=0.05), key
            assert low * 0.99 <= getattr(lin, key) <= high * 1.01, (spring, key)


CAR_MODEL = "quarter-car"


def _car():
    from conftest import ROOT
    from symsusp.core.rig import load_rig
    from symsusp.models import get_model
    return load_rig(ROOT / "examples/rigs/passenger_car.toml"), get_model(CAR_MODEL)


def test_the_quarter_cars_linear_limit_is_its_closed_form():
    car, model = _car()
    c = float(car.electrical_damping(40.0))
    lin = linearise(car, ROAD, Spring("piecewise", gap=0.01, second_stiffness=0.0),
                    spring_constant=car.spring_constant, electrical_damping=c, model=model)
    ref = model.fast_path("vehicle_metrics")(car, ROAD, car.spring_constant, c,
                                             weighting="thesis")
    assert lin.rms_a == pytest.approx(float(ref.rms_body_acceleration), rel=1e-9)
    assert lin.E_P == pytest.approx(float(ref.E_P), rel=1e-9)


@pytest.mark.parametrize("spring", [Spring("duffing", cubic_stiffness=3e7),
                                    Spring("piecewise", gap=0.015, second_stiffness=4e4)],
                         ids=["duffing", "piecewise"])
def test_a_nonlinear_quarter_car_linearised_against_monte_carlo(spring):
    """k_eq ≈ 1.7-2.1 k on the passenger-car corner (RMS stroke 15 mm): the closure's RMS
    body acceleration and mean power within 5 % of Monte Carlo and inside its interval."""
    car, model = _car()
    c = float(car.electrical_damping(40.0))
    kw = dict(spring_constant=car.spring_constant, electrical_damping=c, model=model)
    lin = linearise(car, ROAD, spring, **kw)
    mc = monte_carlo(car, ROAD, spring, runs=4, duration=20.0, **kw)
    assert lin.k_eq > 1.6 * car.spring_constant
    for key in ("rms_a", "E_P"):
        low, high = mc.ci95[key]
        assert getattr(lin, key) == pytest.approx(mc.estimates[key], rel=0.05), key
        assert low <= getattr(lin, key) <= high, key


def test_springs_are_validated():
    with pytest.raises(InputError, match="k3 = -1 is outside"):
        Spring("duffing", cubic_stiffness=-1.0)
    with pytest.raises(InputError, match="spring = 'bilinear' is not one of"):
        Spring("bilinear")
    with pytest.raises(InputError, match="gap = 0 is outside"):
        Spring("piecewise", gap=0.0, second_stiffness=1e4)


def test_cli_contract(cli):
    out = cli("nonlinear", "random", "--spring", "piecewise", "--gap", "0.004", "--k-high",
              "116109", "--class", "C", "--speed-kmh", "80", "--R-load", "40",
              "--monte-carlo", "2", "--mc-duration", "4", "--json", "--quiet")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    for key in KEYS:
        assert math.isfinite(data[key]) and math.isfinite(data[f"mc_{key}"])
        low, high = data[f"mc_{key}_ci95"]
        assert low <= data[f"mc_{key}"] <= high
    assert data["spring"] == "piecewise" and data["k_eq"] > data["k"]
    car = cli("nonlinear", "random", "--spring", "duffing", "--k3", "3e7", "--class", "C",
              "--speed-kmh", "80", "--R-load", "40", "--model", CAR_MODEL, "--rig",
              "examples/rigs/passenger_car.toml", "--json")
    assert car.returncode == 0, car.stderr
    assert json.loads(car.stdout)["k_eq"] > 2 * 20000.0
    for args, message in (
            (["--spring", "duffing"], "--k3 is missing"),
            (["--spring", "duffing", "--k3", "1e9", "--gap", "0.01"], "is for --spring "
                                                                       "piecewise"),
            (["--spring", "piecewise", "--gap", "0.01"], "--k-high is missing"),
            (["--spring", "duffing", "--k3", "-5"], "--k3 = -5 is outside"),
            (["--spring", "duffing", "--k3", "1e9", "--model", "quarter-car"],
             "has no wheel: --model quarter-car needs"),
            (["--spring", "duffing", "--k3", "1e9", "--model", "my_car.toml"],
             "is a model file: not supported here yet")):
        bad = cli("nonlinear", "random", *args, "--class", "C", "--speed-kmh", "80",
                  "--R-load", "40")
        assert bad.returncode == 2 and message in bad.stderr, (args, bad.stderr)
        assert "Traceback" not in bad.stderr


def test_the_compiled_integrator_gives_the_numpy_one(monkeypatch):
    pytest.importorskip("numba")
    spring = Spring("piecewise", gap=0.002, second_stiffness=1e5)
    out = {}
    for backend in ("numpy", "numba"):
        monkeypatch.setenv("SYMSUSP_BACKEND", backend)
        out[backend] = monte_carlo(DEFAULT_RIG, ROAD, spring, spring_constant=K,
                                   electrical_damping=C40, runs=2, duration=3.0)
    for key in KEYS:
        assert out["numba"].estimates[key] == pytest.approx(out["numpy"].estimates[key],
                                                            rel=1e-12)


def test_the_pareto_mask_is_the_sorted_front_for_two_objectives():
    from symsusp.nonlinear.random_road import non_dominated
    from symsusp.stochastic.analysis import pareto_front
    rng = np.random.default_rng(4)
    rms_a, power = rng.uniform(1, 2, 300), rng.uniform(10, 60, 300)
    mask = non_dominated([rms_a], [power])
    assert set(np.flatnonzero(mask)) == set(pareto_front(rms_a, power))


def test_a_design_grid_is_its_linearisations_and_its_front():
    from symsusp.nonlinear.random_road import designs
    grid = designs(DEFAULT_RIG, ROAD, "duffing", [0.0, 2e9], [20.0, 200.0],
                   spring_constant=K)
    assert grid.rms_a.shape == (4,) and grid.rms_dynamic_tyre_load is None
    for i, (k3, load) in enumerate([(0.0, 20.0), (0.0, 200.0), (2e9, 20.0), (2e9, 200.0)]):
        lin = linearise(DEFAULT_RIG, ROAD, Spring("duffing", cubic_stiffness=k3),
                        spring_constant=K,
                        electrical_damping=float(DEFAULT_RIG.electrical_damping(load)))
        assert (grid.nonlinearity[i], grid.R_load[i]) == (k3, load)
        assert grid.rms_a[i] == lin.rms_a and grid.E_P[i] == lin.E_P
    for i in np.flatnonzero(~grid.pareto):      # each dominated design has a dominator
        assert np.any((grid.rms_a <= grid.rms_a[i]) & (grid.E_P >= grid.E_P[i])
                      & ((grid.rms_a < grid.rms_a[i]) | (grid.E_P > grid.E_P[i])))


def test_pareto_cli(cli, tmp_path):
    out = tmp_path / "front.svg"
    run = cli("nonlinear", "pareto", "--spring", "piecewise", "--gap", "0.015",
              "--k-high-range", "0", "60000", "--points", "3", "--class", "C", "--speed-kmh",
              "80", "--model", CAR_MODEL, "--rig", "examples/rigs/passenger_car.toml",
              "--out", out, "--json", "--quiet")
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert len(data["rms_a"]) == 9 and data["pareto_count"] == sum(data["pareto"]) >= 1
    assert all(v > 0 for v in data["rms_dynamic_tyre_load"])
    assert out.read_text().lstrip().startswith("<?xml")
    for args, message in ((["--spring", "duffing"], "--k3-range is missing"),
                          (["--spring", "piecewise", "--k-high-range", "0", "1e4"],
                           "--gap is missing"),
                          (["--spring", "duffing", "--k3-range", "5", "1"],
                           "--k3-range B = 1 must be above A = 5")):
        bad = cli("nonlinear", "pareto", *args, "--class", "C", "--speed-kmh", "80")
        assert bad.returncode == 2 and message in bad.stderr, (args, bad.stderr)
