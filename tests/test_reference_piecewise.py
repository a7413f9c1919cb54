"""symsusp.reference.piecewise: thesis-window checks say when they do not apply."""

from __future__ import annotations

from symsusp.core.rig import ENVELOPE_CORNERS, Rig
from symsusp.nonlinear import piecewise as P
from symsusp.reference import piecewise as RP


def test_turning_point_check_needs_one_hysteresis_loop_in_its_window():
    """The light corner's c_f = 50 N·s/m rig has one fold in 8-10.5 Hz, not a loop."""
    light = Rig(**ENVELOPE_CORNERS["light"]).replace(inherent_damping=50.0)
    assert RP.turning_point_error(P.PiecewiseRig(light)) is None
