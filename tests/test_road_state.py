"""The time domain of any model (symsusp.stochastic.road_state): the generic road state
space against the model's transfer functions with the footprint and comfort filters
applied (independent: no state space), and the thesis rig's registered fast path against
the generic path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG, load_rig
from symsusp.models import FAST_PATHS, Model, get_model
from symsusp.roads import iso8608
from symsusp.stochastic.road_state import road_state_space

OMEGA = np.array([0.2, 1.5, 7.0, 25.0, 80.0, 300.0, 1500.0])     # rad/s
CAR = load_rig("examples/rigs/passenger_car.toml")


def _response(system, omega):
    A, B, C, D = system
    eye = np.eye(A.shape[0])
    return np.array([(C @ np.linalg.solve(1j * w * eye - A, B) + D)[:, 0] for w in omega]).T


def _expected(model, params, speed, footprint, weighting, omega):
    """(a_w, ż, z, ẍ) per unit road velocity from H(iω)/(iω), the footprint low-pass and
    the comfort weighting."""
    s = 1j * omega
    low_pass = 1.0
    if footprint > 0:
        wc = float(iso8608.tire_cutoff(speed, footprint))
        low_pass = wc / (s + wc)
    wnum, wden = iso8608.weighting(weighting)
    weight = np.polyval(np.asarray(wnum, float)[::-1], s) / np.polyval(
        np.asarray(wden, float)[::-1], s)

    def h(name):
        return model.frequency_response(name, omega, **params) / s * low_pass
    accel = h("body_acceleration")
    return np.array([accel * weight, h(model.stroke_velocity), h(model.stroke), accel])


@pytest.mark.parametrize("footprint", [0.0, 0.1])
@pytest.mark.parametrize("weighting", ["thesis", "iso2631"])
def test_generic_road_state_space_equals_the_transfer_functions(footprint, weighting):
    model = get_model("quarter-car")
    params = model.parameters(CAR, electrical_damping=800.0)
    got = _response(road_state_space(model, params, 22.0, footprint, weighting), OMEGA)
    want = _expected(model, params, 22.0, footprint, weighting, OMEGA)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=0)


def test_the_rig_fast_path_equals_the_generic_path():
    rig = get_model("rig")
    assert "road_state_space" in FAST_PATHS["rig"] and rig.fast_path("road_state_space")
    generic = Model(rig._gen)                       # the same model without its fast path
    generic.name = "rig (generic)"
    rng = np.random.default_rng(11)
    for _ in range(5):
        k, c = rng.uniform(1e4, 8e4), rng.uniform(0, DEFAULT_RIG.maximum_damping)
        speed, footprint = rng.uniform(2, 40), rng.uniform(0.02, 0.3)
        params = rig.parameters(DEFAULT_RIG, spring_constant=k, electrical_damping=c)
        fast = _response(road_state_space(rig, params, speed, footprint), OMEGA)
        slow = _response(road_state_space(generic, params, speed, footprint), OMEGA)
        np.testing.assert_allclose(fast, slow, rtol=1e-9, atol=0)
        want = _expected(rig, params, speed, footprint, "thesis", OMEGA)
        np.testing.assert_allclose(fast, want, rtol=1e-9, atol=0)


def test_point_contact_of_a_model_driven_by_the_road_acceleration_is_refused():
    generic = Model(get_model("rig")._gen)
    generic.name = "rig (generic)"
    params = generic.parameters(DEFAULT_RIG, spring_constant=25220.0, electrical_damping=300.0)
    with pytest.raises(InputError, match="footprint = 0 m: .* road acceleration"):
        road_state_space(generic, params, 20.0, 0.0)
    assert math.isfinite(float(np.abs(_response(road_state_space(
        generic, params, 20.0, 0.1), OMEGA)).max()))
