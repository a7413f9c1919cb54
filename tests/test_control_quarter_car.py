"""symsusp.control.vehicle: the quarter car in the time domain.

Against an independent solve_ivp oracle written from Newton's law
(symsusp.reference.vehicle_ivp), the energy ledger, the Ch. 6 mode selection of
symsusp.control.laws, the closed-form ISO 8608 variances of symsusp.models, and the CLI.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import ROOT
from scipy.linalg import expm

from symsusp.control import vehicle as V
from symsusp.control.excitations import Chirp, Harmonic, RandomRoad, SpeedHump
from symsusp.control.laws import law_columns, select_modes
from symsusp.core.errors import InputError
from symsusp.core.rig import load_rig
from symsusp.models import get_model
from symsusp.reference import vehicle_ivp
from symsusp.stochastic.analysis import Road
from symsusp.stochastic.quarter_car import vehicle_parameters

RIG = load_rig(ROOT / "examples/rigs/passenger_car.toml")
# off the thesis defaults so that every clip, the c_min branch and the battery are used
PARAMS = V.vehicle_control_parameters(RIG, load_resistance=40.0, skyhook_damping=1500.0,
                                      minimum_damping=100.0,
                                      maximum_damping=2500.0, groundhook_damping=1200.0,
                                      hybrid_weight=0.6, battery_capacity=1e4,
                                      initial_energy=5.0)
LINEAR = ("passive", "skyhook-active", "groundhook-active")


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_plant_sign_convention_and_exponential(rng):
    """F_d = c ż through the force column is the generated model with electrical damping c;
    the batched exponential equals scipy.linalg.expm."""
    plant = V.vehicle_plant(RIG)
    c = 1234.5
    p = vehicle_parameters(RIG, electrical_damping=c)
    A_c = get_model("quarter-car").state_space(**p).A
    np.testing.assert_allclose(plant.A + np.outer(plant.force, c * V.STROKE_VELOCITY), A_c,
                               rtol=1e-13, atol=1e-12)
    law = V.vehicle_law("hybrid", PARAMS)
    M = (plant.A[None] + plant.force[None, :, None] * law.gains[:, None, :]) * 1e-3
    M = np.concatenate([M, rng.normal(size=(3, 4, 4)) * 3.0])
    got = V.matrix_exponential(M)
    for g, m in zip(got, M):
        np.testing.assert_allclose(g, expm(m), rtol=1e-12, atol=1e-13 * np.abs(expm(m)).max())


@pytest.mark.parametrize("strategy", V.VEHICLE_STRATEGIES)
def test_bump_against_solve_ivp(strategy):
    """Every strategy on the speed hump: states, accelerations, RMS values, energies and the
    battery against the per-period DOP853 oracle (identical mode sequences)."""
    exc = SpeedHump(duration=0.24)
    (r,) = V.simulate_strategies(RIG, [strategy], [exc], PARAMS, time_step=2e-3)
    h = r.times[1] - r.times[0]
    ref = vehicle_ivp.simulate(RIG, strategy, PARAMS, exc, h, n_periods=r.times.size - 1)
    tol = 1e-9                                 # observed 1e-14 .. 7e-13
    assert _rel(r.states, ref.states) < tol
    assert _rel(r.body_acceleration[:-1], ref.body_acceleration) < tol
    peak_ref = np.abs(ref.body_acceleration).max()
    assert abs(np.abs(r.body_acceleration[:-1]).max() / peak_ref - 1) < tol
    assert abs(r.mean_square["body_acceleration"] / ref.mean_square_acceleration - 1) < tol
    assert abs(r.mean_square["dynamic_tyre_load"] / ref.mean_square_tyre_load - 1) < tol
    assert abs(r.mean_square["suspension_travel"] / ref.mean_square_travel - 1) < tol
    travel_ref = np.abs(ref.states[:, 0] - ref.states[:, 1]).max()
    assert abs(r.metrics.peak_suspension_travel / travel_ref - 1) < tol
    assert abs(r.ledger["work_input"] / ref.work_input - 1) < tol
    flow = r.ledger["harvested"] + r.ledger["spent_active"]
    terminal = r.ledger["harvested"] - r.ledger["spent_active"]
    assert abs(terminal - ref.terminal_energy) < tol * flow
    assert np.abs(r.stored_energy - ref.stored_energy).max() < tol * max(flow, 1.0)
    if strategy not in LINEAR:
        assert np.count_nonzero(np.diff(r.modes)) > 3      # the law really switches


@pytest.mark.parametrize("strategy", ["hybrid", "self-powered"])
def test_road_and_chirp_against_solve_ivp(strategy):
    # few cosines: the oracle evaluates the road at every right-hand-side call
    road = RandomRoad(road_class="D", speed=20.0, duration=0.12, seed=11, components=12)
    chirp = Chirp(start_frequency=8.0, sweep_rate=20.0, amplitude=0.01, duration=0.12)
    for exc in (road, chirp):
        (r,) = V.simulate_strategies(RIG, [strategy], [exc], PARAMS, time_step=2e-3)
        h = r.times[1] - r.times[0]
        ref = vehicle_ivp.simulate(RIG, strategy, PARAMS, exc, h, n_periods=r.times.size - 1)
        assert _rel(r.states, ref.states) < 1e-9
        assert abs(r.mean_square["body_acceleration"] / ref.mean_square_acceleration
                   - 1) < 1e-9
        assert abs(r.mean_square["dynamic_tyre_load"] / ref.mean_square_tyre_load
                   - 1) < 1e-9


def test_energy_ledger_closes_and_battery_never_negative():
    """Every strategy on every excitation: road work = Δ mechanical energy + losses +
    harvested − spent (1e-9 relative); the self-powered store stays in [0, capacity] and
    accounts for harvested − spent − spilled."""
    small = V.vehicle_control_parameters(RIG, skyhook_damping=1500.0, maximum_damping=2500.0,
                                         battery_capacity=40.0, initial_energy=1.0)
    excs = [SpeedHump(), Harmonic(frequency=3.0, duration=1.0),
            Chirp(start_frequency=1.0, sweep_rate=10.0, duration=1.0),
            RandomRoad(road_class="E", speed=15.0, duration=1.0)]
    strategies = [s for s in V.VEHICLE_STRATEGIES if s != "modified-skyhook"] \
        + ["modified-skyhook"]
    results = V.simulate_strategies(RIG, strategies, excs, small)
    spilled = unfunded = 0
    for r in results:
        L = r.ledger
        assert L["balance_error"] < 1e-9, (r.strategy, r.excitation.name, L)
        assert L["store_error"] < 1e-9, (r.strategy, r.excitation.name, L)
        if r.strategy == "self-powered":
            assert r.stored_energy.min() >= 0.0
            assert r.stored_energy.max() <= 40.0
            spilled += L["spilled"] > 0
            unfunded += np.any(r.modes == V.UNFUNDED)
        if r.strategy in ("passive", "skyhook-onoff", "rakheja-sankar-onoff",
                          "modified-skyhook-zero"):
            assert L["spent_active"] == 0.0        # c ż with c ≥ 0 from a resistor
    assert spilled and unfunded                     # the full and the empty battery occur


def test_semi_active_laws_only_dissipate():
    """At every decision the semi-active force resists the stroke: F_d ż ≥ 0."""
    exc = RandomRoad(road_class="D", speed=20.0, duration=2.0)
    semi = ["skyhook-continuous", "skyhook-onoff", "rakheja-sankar-onoff",
            "modified-skyhook-zero", "groundhook", "hybrid"]
    for r in V.simulate_strategies(RIG, semi, [exc], PARAMS):
        power = r.damper_force[:-1] * r.stroke_velocity[:-1]
        assert power.min() >= -1e-12 * np.abs(power).max(), r.strategy
    (active,) = V.simulate_strategies(RIG, ["skyhook-active"], [exc], PARAMS)
    assert (active.damper_force * active.stroke_velocity).min() < 0   # the check can fail


def test_ch6_modes_are_those_of_laws_select_modes():
    """The engine's scalar selection equals symsusp.control.laws.select_modes with the
    damper's lower end on the wheel (ẏ → ẋ_u)."""
    from symsusp.control.laws import STRATEGIES
    names = [s for s in STRATEGIES if s != "self-powered"]
    exc = RandomRoad(road_class="D", speed=20.0, duration=2.0)
    for r in V.simulate_strategies(RIG, names, [exc], PARAMS):
        x = r.states[:-1]
        table = V.vehicle_law(r.strategy, PARAMS).table
        cols = law_columns([table])
        z, zd = x[:, 0] - x[:, 1], x[:, 2] - x[:, 3]
        modes = select_modes(cols, z[None], zd[None], x[None, :, 3],
                             np.ones((1, z.size), bool))[0]
        if np.ptp(table.gains, axis=0).any():
            np.testing.assert_array_equal(r.modes, modes, err_msg=r.strategy)


def test_passive_random_road_matches_closed_form_variance():
    """Passive car on a long random road: the steady-state mean squares over one period T
    of the cosine sum equal the discrete spectral sum Σ a_i²/2 |H(iω_i)|² of the generated
    transfer functions (components f_i = f_lo + Δf(i + ½) with f_lo/Δf an integer, so
    every cross and double-frequency term averages to zero over T = 1/Δf), and the ISO
    8608 closed form (symsusp.models.Model.variance) within the road's band truncation."""
    car = get_model("quarter-car")
    c = PARAMS.base.passive_damping
    speed, lo, hi, K = 20.0, 0.2, 30.2, 300      # Δf = 0.1 Hz, T = 10 s
    period = K / (hi - lo)
    h = period / round(period / 4e-3)            # (hω)^8 < 1e-1 at 30 Hz: GL error ~1e-8
    settle = round(10.0 / h)      # slowest mode e^{-σt}, σ = 1.07 1/s: ~2e-5 left
    n_period = round(period / h)
    road = RandomRoad(road_class="C", speed=speed, low_frequency=lo, high_frequency=hi,
                      components=K, seed=3, duration=(settle + n_period) * h)
    (r,) = V.simulate_strategies(RIG, ["passive"], [road], PARAMS, time_step=h)
    assert r.times.size - 1 == settle + n_period
    p = vehicle_parameters(RIG, electrical_damping=c)
    omega, amp, _ = road._table
    closed = Road.from_class("C", speed, 0.0)
    for name, band_tol in (("suspension_travel", 1e-3), ("body_acceleration", 0.04),
                           ("dynamic_tyre_load", 0.08)):
        time_ms = r.period_square[name][-n_period:].sum() / (n_period * h)
        H = car.frequency_response(name, omega, **p)
        spectral = float(np.sum(0.5 * amp**2 * np.abs(H)**2))
        assert abs(time_ms / spectral - 1) < 1e-5, name          # observed ≤ 7e-7
        variance = float(car.variance(name, closed, **p))
        truncation = abs(spectral / variance - 1)   # band 0.2-30.2 Hz, Δf = 0.1 Hz
        assert truncation < band_tol, name          # 3e-4, 2.7e-2, 5.8e-2
        assert abs(time_ms / variance - 1) < truncation + 1e-5, name


def test_passive_transmissibility_matches_frequency_response():
    """Harmonic road: the steady-state RMS(ẍ_s)/RMS(ÿ) of the passive car equals
    |H(iω)|/ω² of the generated body-acceleration transfer function."""
    freqs = np.array([1.5, 4.0, 11.0])
    resp = V.frequency_response(RIG, ["passive"], PARAMS, frequencies=freqs, duration=16.0,
                                time_step=2e-3)        # transient e^{-σ·14 s} ≈ 3e-7
    p = vehicle_parameters(RIG, electrical_damping=PARAMS.base.passive_damping)
    omega = 2 * math.pi * freqs
    H = np.abs(get_model("quarter-car").frequency_response("body_acceleration", omega, **p))
    np.testing.assert_allclose(resp.transmissibility[0], H / omega**2, rtol=1e-6)  # 4e-8
    assert resp.to_dict()["strategies"] == ["passive"]
    import matplotlib
    matplotlib.use("Agg")
    ax = resp.plot()                     # the 1-DOF FrequencyResponse's Fig. 6.5 axes
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), resp.transmissibility[0])


def test_input_errors():
    with pytest.raises(InputError, match="strategy"):
        V.simulate_strategies(RIG, ["sky"], [SpeedHump()], PARAMS)
    with pytest.raises(InputError, match="hybrid_weight"):
        V.vehicle_control_parameters(RIG, hybrid_weight=1.5)
    with pytest.raises(InputError, match="unsprung_mass"):
        V.vehicle_plant(load_rig())
    with pytest.raises(InputError, match="self-powered"):
        V.simulate_strategies(RIG, ["self-powered"], [SpeedHump()],
                              V.vehicle_control_parameters(RIG, skyhook_damping=5000.0,
                                                           maximum_damping=2500.0))


def test_unstable_law_is_reported_not_overflowed():
    """Eq. 182's negative force −c_sky ż (c_sky = c(40 Ω) > c_f) pumps the wheel hop: the
    run stops with an InputError naming the strategy instead of returning inf/NaN."""
    p = V.vehicle_control_parameters(RIG, load_resistance=40.0)
    with pytest.raises(InputError, match="modified-skyhook.* diverges"):
        V.simulate_strategies(RIG, ["modified-skyhook"], [SpeedHump(duration=40.0)], p,
                              time_step=2e-3)
    (r,) = V.simulate_strategies(RIG, ["modified-skyhook"], [SpeedHump(duration=2.0)], p,
                                 time_step=2e-3)
    early = np.abs(r.suspension_travel[:250]).max()
    assert np.abs(r.suspension_travel[-250:]).max() > 10 * early   # growing, still finite


def test_cli_contract(cli):
    import dataclasses

    from symsusp.control.runs import ControlSummary
    rig = ROOT / "examples/rigs/passenger_car.toml"
    out = cli("control", "--model", "quarter-car", "--rig", rig, "--excitation", "bump",
              "--strategy", "all", "--json", "--quiet")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    one_dof = cli("control", "--excitation", "bump", "--strategy", "passive", "--json",
                  "--quiet")
    ref = json.loads(one_dof.stdout)
    assert set(ref) <= set(data)
    assert list(data["strategies"]) == list(V.VEHICLE_STRATEGIES)
    keys = {f.name for f in dataclasses.fields(ControlSummary)}
    for name, v in data["strategies"].items():
        assert keys <= set(v), name
        assert set(ref["strategies"]["passive"]["ledger"]) <= set(v["ledger"])
        for key in ("peak_suspension_travel", "rms_dynamic_tyre_load"):
            assert v[key] > 0, (name, key)
        assert v["energy_balance_error"] < 1e-9
    assert math.isclose(data["parameters"]["c_gnd"], data["parameters"]["c_sky"])
    args = ("--excitation", "harmonic", "--strategy", "passive", "--duration", "0.5",
            "--json", "--quiet")
    one_dof = json.loads(cli("control", *args).stdout)
    out = cli("control", "--model", "quarter-car", "--rig", rig, *args)
    assert out.returncode == 0, out.stderr
    harmonic = json.loads(out.stdout)
    assert set(one_dof) <= set(harmonic)
    assert set(one_dof["strategies"]["passive"]) <= set(harmonic["strategies"]["passive"])
    bad = cli("control", "--model", "quarter-car", "--excitation", "bump")
    assert bad.returncode == 2 and "--rig" in bad.stderr and "Traceback" not in bad.stderr
    bad = cli("control", "--model", "quarter-car", "--rig", rig, "--excitation", "bump",
              "--c-gnd", "-1")
    assert bad.returncode == 2 and "--c-gnd" in bad.stderr
