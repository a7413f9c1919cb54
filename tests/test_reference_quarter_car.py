"""The hand-written quarter car references (symsusp.reference.quarter_car): frozen results."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.reference import quarter_car as ref
from symsusp.stochastic.analysis import Road


def test_frequency_responses_result(frozen_result):
    p = ref.random_vehicles(np.random.default_rng(3), 1)[0]
    h = ref.frequency_responses(p, 12.0)
    data = frozen_result(h)
    assert list(data) == ["body_acceleration", "suspension_travel", "tyre_deflection",
                          "dynamic_tyre_load"]
    assert data["tyre_deflection"] == {"real": h.tyre_deflection.real,
                                       "imag": h.tyre_deflection.imag}
    # the load is the tyre's impedance times its deflection
    assert h.dynamic_tyre_load == pytest.approx(
        (p["tyre_stiffness"] + 12j * p["tyre_damping"]) * h.tyre_deflection, rel=1e-14)


@pytest.mark.parametrize("tyre_damping", [False, True])
def test_lyapunov_variances_result(tyre_damping, frozen_result):
    p = ref.random_vehicles(np.random.default_rng(4), 1, tyre_damping)[0]
    v = ref.lyapunov_variances(p, Road.from_class("C", 15.0, footprint=0.0))
    data = frozen_result(v)
    assert list(data) == ["suspension_travel", "stroke_velocity", "tyre_deflection",
                          "body_acceleration"]
    finite = dict(v.finite())
    # the body acceleration is infinite with feed-through of the road velocity (c_t m' > 0)
    assert (v.body_acceleration is None) == (tyre_damping and p["inertance"] > 0)
    assert list(finite) == [k for k in data if data[k] is not None]
    assert all(value > 0 for value in finite.values())
