"""derivations.control: Ch. 6 takes its plant from the rig model (a controlled force).

* the generated per-mode first-order form (``generated/control.py``) equals, at random
  parameter and gain points, the closed loop built numerically from the rig model's own
  state space (``generated/model_rig.py``, c = 0, u = −F_d);
* the generated accelerations equal the model's body-acceleration output row;
* the derivation's proof step catches a model whose control force has the wrong sign.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from symsusp.generated import control as _ctl
from symsusp.models import get_model

RIG_NAMES = ("sprung_mass", "spring_constant", "inherent_damping", "inertance")


def _random_rig(rng, n):
    return {"sprung_mass": rng.uniform(50.0, 500.0, n),
            "spring_constant": rng.uniform(1e3, 1e5, n),
            "inherent_damping": rng.uniform(0.0, 500.0, n),
            "inertance": rng.uniform(0.0, 200.0, n)}


def _model_rows(p):
    """ẍ row of the rig model's state space with c = 0: (A[1, :], B[1, :]) per point."""
    ss = get_model("rig").state_space(electrical_damping=0.0, **p)
    assert ss.inputs == ("y", "ydot", "yddot", "damper_force_command")
    return ss, ss.A[..., 1, :], ss.B[..., 1, :]


def test_mode_state_space_is_the_rig_models_closed_loop(rng):
    n = 200
    p = _random_rig(rng, n)
    al, be, ga = (rng.uniform(-3e3, 3e3, n) for _ in range(3))
    _, A1, B1 = _model_rows(p)
    # ẍ = A1·(z + y, ż + ẏ) + B1·(y, ẏ, ÿ, u), u = −(α z + β ż + γ ẏ); z̈ = ẍ − ÿ
    expect = {"stiffness_coefficient": A1[:, 0] - B1[:, 3] * al,
              "damping_coefficient": A1[:, 1] - B1[:, 3] * be,
              "base_velocity_coefficient": A1[:, 1] + B1[:, 1] - B1[:, 3] * ga,
              "base_acceleration_coefficient": B1[:, 2] - 1.0}
    np.testing.assert_allclose(A1[:, 0] + B1[:, 0], 0.0, atol=1e-12 * np.abs(A1[:, 0]).max())
    got = _ctl.mode_state_space(displacement_gain=al, velocity_gain=be, base_velocity_gain=ga,
                                **p)._asdict()
    for name, value in expect.items():
        scale = np.abs(value) + np.abs(got[name]) + 1e-300
        assert np.max(np.abs(got[name] - value) / scale) < 1e-13, name


def test_accelerations_are_the_rig_models_output_rows(rng):
    n = 200
    p = _random_rig(rng, n)
    z, zd = rng.uniform(-0.05, 0.05, n), rng.uniform(-1.0, 1.0, n)
    y, yd, ydd = rng.uniform(-0.1, 0.1, n), rng.uniform(-1.0, 1.0, n), rng.uniform(-50, 50, n)
    force = rng.uniform(-2e3, 2e3, n)
    ss, _, _ = _model_rows(p)
    state = np.stack([z + y, zd + yd], axis=-1)
    w = np.stack([y, yd, ydd, -force], axis=-1)
    out = lambda name: (np.einsum("ni,ni->n", ss.C[name], state)  # noqa: E731
                        + np.einsum("ni,ni->n", ss.D[name], w))
    got = _ctl.accelerations(stroke=z, stroke_velocity=zd, base_acceleration=ydd,
                             damper_force=force, **p)
    for mine, theirs in ((got.absolute_acceleration, out("body_acceleration")),
                         (got.stroke_acceleration, out("body_acceleration") - ydd)):
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max())
    np.testing.assert_allclose(out("stroke"), z, rtol=0, atol=1e-15)


def test_proof_step_rejects_a_control_force_of_the_wrong_sign(monkeypatch):
    from derivations import control
    from derivations.common import DerivationError
    from derivations.models import base, rig

    control.controlled_eom()                     # the committed model passes
    flipped = tuple(base.ControlForce(el.b, el.a, el.name)
                    if isinstance(el, base.ControlForce) else el for el in rig.MODEL.elements)
    monkeypatch.setattr(rig, "MODEL", dataclasses.replace(rig.MODEL, elements=flipped))
    with pytest.raises(DerivationError, match="proof step failed"):
        control.controlled_eom()
