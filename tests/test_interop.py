"""python-control interop against symsusp's own responses."""

from __future__ import annotations

import numpy as np
import pytest

control = pytest.importorskip("control")

from symsusp.core.rig import DEFAULT_RIG  # noqa: E402
from symsusp.models import MODELS  # noqa: E402
from symsusp.models import interop  # noqa: E402

CAR = dict(sprung_mass=320.0, unsprung_mass=45.0, spring_constant=2.2e4, inherent_damping=150.0,
           electrical_damping=1300.0, inertance=12.0, tyre_stiffness=2.1e5, tyre_damping=80.0)


def _params(model):
    if model.name == "rig":
        return model.parameters(DEFAULT_RIG, electrical_damping=700.0)
    if model.name == "golden_car":
        return dict(k1=653.0, k2=63.3, c=6.0, mu=0.15)
    return CAR


@pytest.mark.parametrize("name", list(MODELS))
def test_transfer_functions_match(name):
    model = MODELS[name]
    p = _params(model)
    for response in model.responses:
        tf = interop.transfer_function(model, response, **p)
        for w in (0.7, 8.0, 63.0, 400.0):
            ref = model.frequency_response(response, w, **p)
            assert complex(tf(1j * w)) == pytest.approx(ref, rel=1e-10), response


@pytest.mark.parametrize("name", list(MODELS))
def test_state_space_matches(name):
    model = MODELS[name]
    p = _params(model)
    sys = interop.state_space(model, **p)
    for w in (1.3, 20.0):
        g = sys(1j * w)                                   # outputs × inputs
        road = g[:, 0] + 1j * w * g[:, 1] - w**2 * g[:, 2]  # y = 1, ẏ = iω, ÿ = −ω²
        for i, response in enumerate(model.responses):
            ref = model.frequency_response(response, w, **p)
            assert road[i] == pytest.approx(ref, rel=1e-9), response
    # python-control's own step response stays finite and settles (stable model)
    poles = control.poles(sys)
    assert np.all(poles.real < 0)


def test_force_input_and_errors():
    model = MODELS["quarter-car"]
    tf = interop.transfer_function(model, "suspension_travel", source="force", **CAR)
    ss = interop.state_space(model, **CAR)
    w = 9.0
    row = ss.output_labels.index("suspension_travel")
    col = ss.input_labels.index("damper_force_command")
    assert complex(tf(1j * w)) == pytest.approx(complex(ss(1j * w)[row, col]), rel=1e-9)
    with pytest.raises(Exception, match="scalar"):
        interop.transfer_function(model, "suspension_travel",
                                  **dict(CAR, sprung_mass=np.array([300.0, 400.0])))
    with pytest.raises(Exception, match="road, force"):
        interop.transfer_function(model, "suspension_travel", source="wind", **CAR)
