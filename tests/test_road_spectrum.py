"""The harmonic and the stochastic analyses joined (thesis §7.2, future work 1): the
road-weighted integral of the harmonic transmissibility, by quadrature, equals the closed
forms of Ch. 4 (Åström's recursion) at random designs."""

import numpy as np
import pytest

from conftest import ROOT
from symsusp.core.rig import DEFAULT_RIG, load_rig
from symsusp.harmonic.road_spectrum import expectation, road_displacement_psd
from symsusp.models import get_model
from symsusp.roads import iso8608
from symsusp.stochastic.analysis import Road

CAR = load_rig(ROOT / "examples/rigs/passenger_car.toml")


@pytest.mark.parametrize("seed", range(4))
def test_the_weighted_transmissibility_integral_is_the_closed_form(seed):
    rng = np.random.default_rng(seed)
    road = Road.from_class(rng.choice(list("ABCDE")), rng.uniform(5, 35),
                           rng.uniform(0.05, 0.3))
    cases = [("rig", DEFAULT_RIG, ("body_acceleration", "stroke", "stroke_velocity")),
             ("quarter-car", CAR, ("body_acceleration", "suspension_travel",
                                   "dynamic_tyre_load", "stroke_velocity"))]
    for name, rig, responses in cases:
        model = get_model(name)
        params = model.design_parameters(rig, spring_constant=rng.uniform(1.2e4, 6e4),
                                         electrical_damping=rng.uniform(50, 2000))
        for response in responses:
            # the rig's unweighted acceleration has an infinite variance (its inertance
            # passes the road acceleration through)
            weightings = (("thesis", "iso2631") if name == "rig" else
                          ("none", "thesis", "iso2631"))
            for weighting in (weightings if response == "body_acceleration" else ("none",)):
                got = expectation(model, road, response, weighting, **params)
                want = float(model.variance(response, road, weighting, **params))
                assert got == pytest.approx(want, rel=1e-9), (name, response, weighting)


def test_point_contact_and_the_road_spectrum():
    """With point contact the quarter car's expectations still agree (the rig's need the
    footprint), and G_y(f) = G_d(n0) n0² V / f² times the footprint low-pass."""
    model = get_model("quarter-car")
    road = Road.from_class("C", 22.0, 0.0)
    params = model.design_parameters(CAR, spring_constant=2e4, electrical_damping=700.0)
    for response in ("body_acceleration", "dynamic_tyre_load"):
        assert expectation(model, road, response, **params) == pytest.approx(
            float(model.variance(response, road, **params)), rel=1e-9)
    g = road_displacement_psd(road, 2.0)
    n0 = iso8608.REFERENCE_SPATIAL_FREQUENCY
    assert g == pytest.approx(road.roughness * n0**2 * 22.0 / 4.0, rel=1e-15)
    soft = road_displacement_psd(Road.from_class("C", 22.0, 0.1), 2.0)
    wc = float(iso8608.tire_cutoff(22.0, 0.1))
    assert soft == pytest.approx(g * wc**2 / ((4 * np.pi) ** 2 + wc**2), rel=1e-15)


def test_the_bump_through_the_frequency_domain_is_the_time_domain_engine():
    """The passive speed hump: F⁻¹[H · F[y]] equals the control engine's exact
    per-period propagation, on the rig (stroke) and the quarter car (travel and body
    acceleration); the rig's acceleration jumps with ÿ through its inertance, where a
    Fourier series converges only away from the jumps, so it is left out."""
    from symsusp.control import runs as C
    from symsusp.control import vehicle as V
    from symsusp.control.excitations import SpeedHump
    from symsusp.harmonic.road_spectrum import transient_response
    bump = SpeedHump(duration=1.0)
    rig = get_model("rig")
    p = C.control_parameters(DEFAULT_RIG)
    (run,) = C.simulate_strategies(DEFAULT_RIG, ["passive"], [bump], p)
    params = rig.design_parameters(DEFAULT_RIG, spring_constant=DEFAULT_RIG.spring_constant,
                                   electrical_damping=p.passive_damping)
    z = transient_response(rig, "stroke", bump, run.times, **params)
    assert np.abs(z - run.stroke).max() <= 1e-8 * np.abs(run.stroke).max()   # seen 1.3e-9
    car = get_model("quarter-car")
    vp = V.vehicle_control_parameters(CAR, load_resistance=40.0)
    (run,) = V.simulate_strategies(CAR, ["passive"], [bump], vp)
    params = car.design_parameters(CAR, spring_constant=CAR.spring_constant,
                                   electrical_damping=vp.base.passive_damping)
    for response, series in (("suspension_travel", run.suspension_travel),
                             ("body_acceleration", run.body_acceleration)):
        got = transient_response(car, response, bump, run.times, **params)
        assert np.abs(got - series).max() <= 1e-8 * np.abs(series).max(), response
