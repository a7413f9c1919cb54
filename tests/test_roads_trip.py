"""Trips (symsusp.roads.trip): speed traces, quasi-stationary and time-domain paths."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.core.rig import load_rig
from symsusp.roads import iri, iso8608, trip
from symsusp.roads import profile as pr
from symsusp.stochastic.analysis import Road, metrics
from symsusp.stochastic.simulate import simulate


@pytest.fixture(scope="module")
def setting():
    rig = load_rig()
    return rig, rig.spring_constant, 1000.0


def _trace(tmp_path, rows, header="time_s,speed_kmh"):
    path = tmp_path / "trace.csv"
    path.write_text("\n".join([header] + [f"{t},{v}" for t, v in rows]) + "\n")
    return path


def test_speed_trace_reader(tmp_path):
    tr = trip.read_speed_trace(_trace(tmp_path, [(0, 0), (10, 36), (20, 36)]))
    np.testing.assert_allclose(tr.speed, [0.0, 10.0, 10.0])
    assert tr.distance() == pytest.approx(50.0 + 100.0)
    assert tr.duration == 20.0


@pytest.mark.parametrize("rows, match", [
    ([(0, 0), (10, -5)], "line 3: speed_kmh = -5"),
    ([(0, 0), (0, 5)], "line 3: time_s = 0 .*must increase"),
    ([(0, 0), (1, "nan")], "line 3: .* finite"),
    ([(0, 0), (1, "")], "line 3: 2 values"),
    ([(0, 0)], "samples = 1"),
])
def test_speed_trace_refused(tmp_path, rows, match):
    with pytest.raises(InputError, match=match):
        trip.read_speed_trace(_trace(tmp_path, rows))


def test_speed_trace_header_required(tmp_path):
    with pytest.raises(InputError, match="header"):
        trip.read_speed_trace(_trace(tmp_path, [(0, 0), (1, 1)], header="t,v"))


def test_varying_speed_simulation_is_simulate_at_constant_speed(setting):
    rig, k, c = setting
    profile = pr.generate("C", 200.0, 0.02, 3, spatial_band=(0.005, 25.0))
    speed = 14.0                                 # on the SPEED_STEP grid
    v = speed * np.diff(profile.elevation) / profile.spacing
    dt = profile.spacing / speed
    ref = simulate(rig, k, c, speed, 0.1, v, dt)
    got = trip.simulate_varying_speed(rig, k, c, v, np.full(v.size, speed), dt)
    assert got.time_step == ref.time_step
    for name in ("weighted_acceleration", "stroke_velocity", "stroke", "acceleration", "power"):
        want = getattr(ref, name)
        scale = np.max(np.abs(want))
        np.testing.assert_allclose(getattr(got, name), want, rtol=0, atol=1e-10 * scale)


def test_block_speeds_carry_state(setting):
    """Two speeds: the block-wise run equals two separate runs chained by their state
    (checked through the continuity of the stroke at the switch)."""
    rig, k, c = setting
    rng = np.random.default_rng(5)
    v = rng.normal(0, 0.1, 4000)
    speed = np.r_[np.full(2000, 10.0), np.full(2000, 20.0)]
    out = trip.simulate_varying_speed(rig, k, c, v, speed, 1e-3)
    head = trip.simulate_varying_speed(rig, k, c, v[:2000], speed[:2000], 1e-3)
    np.testing.assert_allclose(out.stroke[:2000], head.stroke, rtol=1e-12, atol=1e-15)
    assert abs(out.stroke[2000] - out.stroke[1999]) < 5 * np.std(np.diff(out.stroke))


def test_quasi_stationary_constant_speed_is_closed_form(setting):
    rig, k, c = setting
    tr = trip.SpeedTrace(np.array([0.0, 100.0]), np.array([15.0, 15.0]))
    qs = trip.quasi_stationary(rig, 256e-6, tr, k, c)
    m = metrics(rig, Road(256e-6, 15.0), k, c)
    assert qs.energy == pytest.approx(100.0 * float(m.E_P), rel=1e-12)
    assert qs.rms_a == pytest.approx(float(m.rms_a), rel=1e-12)


def test_standstill_harvests_nothing(setting):
    rig, k, c = setting
    tr = trip.SpeedTrace(np.array([0.0, 10.0, 20.0]), np.array([0.0, 0.0, 0.0]))
    with pytest.raises(InputError, match="distance = 0"):
        trip.trip(rig, tr, k, c, road_class="C")
    tr = trip.SpeedTrace(np.array([0.0, 10.0, 20.0, 30.0]), np.array([0.0, 0.0, 10.0, 10.0]))
    full = trip.quasi_stationary(rig, 256e-6, tr, k, c)
    moving = trip.quasi_stationary(rig, 256e-6, trip.SpeedTrace(tr.time[1:] - 10.0,
                                                                 tr.speed[1:]), k, c)
    assert full.energy == pytest.approx(moving.energy, rel=1e-3)


def test_trip_time_domain_beside_quasi_stationary(setting):
    """A stop-and-go trace on class C: the time domain (generated road to 10 cycle/m)
    lies below the closed forms over all frequencies and close to the closed forms over
    its band; the Wh/km figure is energy over distance."""
    rig, k, c = setting
    tr = trip.SpeedTrace(np.array([0.0, 10.0, 70.0, 80.0, 90.0]),
                         np.array([0.0, 50.0, 50.0, 0.0, 0.0]) / 3.6)
    result = trip.trip(rig, tr, k, c, road_class="C", seed=2)
    td = result.time_domain
    assert result.distance_km == pytest.approx(tr.distance() / 1000.0)
    assert result.energy_wh_per_km == pytest.approx(result.energy_wh / result.distance_km)
    assert td.spatial_band == trip.GENERATED_BAND
    assert td.expected_energy_wh < result.energy_wh and td.energy_wh < result.energy_wh
    assert td.energy_wh == pytest.approx(td.expected_energy_wh, rel=0.03)
    assert td.rms_a == pytest.approx(td.expected_rms_a, rel=0.03)


def _reconstructed_band_power(rig, k, c, speed, footprint, band, spacing, dt):
    """E_P over the band by adaptive quadrature of the model's frequency response, the
    road's power weighted by the time domain's two linear reconstructions (the profile
    between its samples, sinc²(nΔ) in amplitude; the road velocity held over each step,
    sinc²(f Δt)): a lower bound of what the simulation keeps (images are left out)."""
    import math

    from scipy.integrate import quad

    from symsusp.models import get_model
    model = get_model("rig")
    p = model.design_parameters(rig, spring_constant=k, electrical_damping=c)
    wc = 0.8 * math.pi * speed / footprint
    g0 = iso8608.class_roughness("C") * iso8608.REFERENCE_SPATIAL_FREQUENCY ** 2

    def integrand(w):
        h = model.frequency_response(model.stroke_velocity, np.array([w]), **p)[0]
        gain = (np.sinc(w / (2 * math.pi * speed) * spacing)
                * np.sinc(w / (2 * math.pi) * dt)) ** 4
        return abs(h / (1j * w) / (1 + 1j * w / wc)) ** 2 * gain

    w1, w2 = (2 * math.pi * n * speed for n in band)
    value = quad(integrand, w1, w2, limit=400, epsrel=1e-10)[0]
    return float(rig.harvesting_coefficient(c)) * 2 * math.pi * g0 * speed * value


def test_one_road_one_answer_for_the_time_domain(setting):
    """Issue 21, item 4: at a constant 50 km/h on class C the time domain's mean power
    over four seeds equals the closed forms over the generated road's band, within four
    standard errors plus the loss of its linear road reconstruction (bounded by the
    sinc⁴ quadrature); the closed forms over all frequencies lie outside that."""
    rig, k, c = setting
    speed, duration = 50 / 3.6, 120.0
    tr = trip.SpeedTrace(np.array([0.0, duration]), np.array([speed, speed]))
    results = [trip.trip(rig, tr, k, c, road_class="C", seed=s) for s in range(1, 5)]
    power = np.array([r.time_domain.mean_power for r in results])
    expected = results[0].time_domain.expected_energy_wh * 3600.0 / duration
    error = power.std(ddof=1) / 2.0
    rate = max(2000.0, 2 * speed / trip.GENERATED_SPACING)
    bound = _reconstructed_band_power(rig, k, c, speed, iso8608.DEFAULT_FOOTPRINT,
                                      trip.GENERATED_BAND, trip.GENERATED_SPACING, 1 / rate)
    assert bound < power.mean() + 4 * error
    assert power.mean() < expected + 4 * error
    assert (expected - bound) / expected < 0.02           # the constant's docstring
    assert results[0].mean_power - expected > 20 * (expected - bound)


def test_band_variance_is_the_band_integral(setting, rng):
    """Model.band_variance against adaptive quadrature of |H F / (iω)|² over the band,
    random bands and designs, footprint and thesis weighting included."""
    import math

    from scipy.integrate import quad

    from symsusp.models import get_model
    rig, k, _ = setting
    model = get_model("rig")
    wnum, wden = iso8608.weighting("thesis")
    for _ in range(4):
        c = rng.uniform(100.0, 3000.0)
        speed, footprint = rng.uniform(5.0, 35.0), rng.uniform(0.05, 0.3)
        road = Road(iso8608.class_roughness("C"), speed, footprint)
        low = rng.uniform(0.5, 20.0)
        high = low * rng.uniform(1.5, 50.0)
        p = model.design_parameters(rig, spring_constant=k, electrical_damping=c)
        wc = 0.8 * math.pi * speed / footprint
        g0 = road.roughness * iso8608.REFERENCE_SPATIAL_FREQUENCY ** 2
        for response, weighting in (("stroke_velocity", "none"),
                                    ("body_acceleration", "thesis")):
            def integrand(w):
                h = model.frequency_response(response, np.array([w]), **p)[0]
                weight = (iso8608.frequency_response(wnum, wden, w)
                          if weighting == "thesis" else 1.0)
                return abs(h * weight / (1j * w) / (1 + 1j * w / wc)) ** 2

            reference = 2 * math.pi * g0 * speed * quad(integrand, low, high, limit=400,
                                                        epsrel=1e-12)[0]
            value = model.band_variance(response, road, low, high, weighting, **p)
            assert float(value) == pytest.approx(reference, rel=1e-9)


def test_trip_from_iri_uses_the_inverse(setting):
    rig, k, c = setting
    tr = trip.SpeedTrace(np.array([0.0, 60.0]), np.array([15.0, 15.0]))
    result = trip.trip(rig, tr, k, c, iri_value=4.0, time_domain_path=False)
    assert result.roughness == pytest.approx(iri.roughness_from_iri(4.0))
    assert result.time_domain is None
    assert result.to_dict()["time_domain"] is None


def test_short_profile_repeated(setting):
    rig, k, c = setting
    profile = pr.generate("B", 200.0, 0.05, 1)
    tr = trip.SpeedTrace(np.array([0.0, 60.0]), np.array([10.0, 10.0]))
    result = trip.trip(rig, tr, k, c, profile=profile)
    assert "repeated 3.00 times" in result.time_domain.notes[0]
    assert result.roughness == pytest.approx(iso8608.class_roughness("B"), rel=0.3)


@pytest.fixture(scope="module")
def car():
    from pathlib import Path
    rig = load_rig(Path(__file__).resolve().parent.parent / "examples/rigs/passenger_car.toml")
    return rig, rig.spring_constant, float(rig.electrical_damping(40.0))


def test_quarter_car_state_space_matches_model_transfer(car, rng):
    """The augmented state space (road velocity in, comfort filter) against the model
    engine's transfer functions from the road displacement."""
    from symsusp.stochastic import quarter_car
    rig, k, c = car
    A, B, C, D = quarter_car.road_state_space(rig, k, c)
    p = quarter_car.vehicle_parameters(rig, k, c)
    wnum, wden = iso8608.weighting("thesis")
    for omega in rng.uniform(0.5, 300.0, 10):
        x = np.linalg.solve(1j * omega * np.eye(A.shape[0]) - A, B[:, 0])
        per_displacement = (C @ x + D[:, 0]) * 1j * omega        # v = iω y
        stroke = quarter_car.MODEL.frequency_response("stroke_velocity", omega, **p)
        body = quarter_car.MODEL.frequency_response("body_acceleration", omega, **p)
        weight = iso8608.frequency_response(wnum, wden, omega)
        np.testing.assert_allclose(per_displacement[1], stroke, rtol=1e-9)
        np.testing.assert_allclose(per_displacement[3], body, rtol=1e-9)
        np.testing.assert_allclose(per_displacement[0], body * weight, rtol=1e-9)


def test_quarter_car_trip_time_domain_matches_closed_forms(car):
    """Point contact: the quarter car's stroke velocity is band-limited by the tyre, so
    the time domain on a generated class C road agrees with the closed forms."""
    rig, k, c = car
    tr = trip.SpeedTrace(np.array([0.0, 120.0]), np.array([15.0, 15.0]))
    result = trip.trip(rig, tr, k, c, road_class="C", seed=3, model="quarter-car")
    td = result.time_domain
    assert td.energy_wh == pytest.approx(result.energy_wh, rel=0.03)
    assert td.rms_a == pytest.approx(result.rms_a, rel=0.03)


def test_trip_results_are_frozen_with_the_cli_keys(setting, frozen_result):
    rig, k, c = setting
    tr = trip.SpeedTrace(np.array([0.0, 5.0, 20.0]), np.array([0.0, 10.0, 10.0]))
    qs = trip.quasi_stationary(rig, 256e-6, tr, k, c)
    assert frozen_result(qs, ["energy", "mean_power", "rms_a"])["energy"] == qs.energy
    profile = pr.generate("C", 300.0, 0.05, 4)
    td = trip.time_domain(rig, profile, tr, k, c)
    assert isinstance(td, trip.TripEnergy)
    assert frozen_result(td, ["energy", "mean_power", "rms_a", "notes"])["notes"] == []
    result = trip.trip(rig, tr, k, c, road_class="C", seed=2)
    data = frozen_result(result, ["energy_wh", "energy_wh_per_km", "distance_km", "rms_a",
                                  "mean_power", "duration_s", "roughness", "model",
                                  "time_domain"])
    assert list(data["time_domain"]) == ["energy_wh", "energy_wh_per_km", "rms_a",
                                         "mean_power", "notes", "spatial_band",
                                         "expected_energy_wh", "expected_rms_a"]
    assert data["time_domain"]["energy_wh"] == result.time_domain.energy_wh
    assert data["energy_wh"] == result.energy_wh and data["model"] == "rig"


def test_varying_speed_simulation_is_a_simulation(setting):
    from symsusp.stochastic.simulate import Simulation
    rig, k, c = setting
    v = np.random.default_rng(2).normal(0.0, 0.1, 300)
    sim = trip.simulate_varying_speed(rig, k, c, v, np.full(v.size, 12.0), 1e-3)
    assert isinstance(sim, Simulation) and sim.time_step == 1e-3
    assert sim.power.shape == v.shape
    np.testing.assert_allclose(sim.power, rig.harvesting_coefficient(c) * sim.stroke_velocity**2,
                               rtol=1e-12)


@pytest.mark.parametrize("rows, message", [
    ("0,50\n0.000001,50\n", r"duration = 1e-06 s is outside the allowed range \[1, ∞\) s"),
    ("0,5000\n10,5000\n", r"line 2: speed_kmh = 5000 is outside the allowed range \[0, 360\]"),
])
def test_speed_traces_outside_the_envelope_are_refused(tmp_path, rows, message):
    """A 1 µs trace was a ZeroDivisionError; a 5000 km/h trace was driven."""
    path = tmp_path / "trace.csv"
    path.write_text("time_s,speed_kmh\n" + rows, encoding="utf-8")
    with pytest.raises(InputError, match=message):
        trip.read_speed_trace(path)


def test_a_speed_trace_that_is_not_utf8_is_one_line(tmp_path):
    path = tmp_path / "trace.csv"
    path.write_bytes("time_s,speed_kmh\n0,50\n10,50\n".encode("utf-16"))
    with pytest.raises(InputError, match="speed trace = .* is not UTF-8 text"):
        trip.read_speed_trace(path)
