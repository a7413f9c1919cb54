"""The ASTM E1926 Golden Car: the quarter car of the International Roughness Index, per
unit sprung mass (no regenerative damper: a linear model of the engine without one).

Sprung mass 1, unsprung mass μ, suspension spring k2 and damper c between them, tyre
spring k1 to the road (point contact); the standard's values are k1 = 653 s⁻²,
k2 = 63.3 s⁻², c = 6.0 s⁻¹, μ = 0.15. The IRI is the mean |ż_s − ż_u| per unit distance
at 80 km/h (``symsusp.roads.iri``); ``derivations/golden_car.py`` derives the same car by
its own Laplace transform, and the tests compare the two.
"""

from __future__ import annotations

import sympy

from derivations.models.base import (ROAD, Damper, LinearModel, Mass, Response, Spring,
                                     node_symbols, s)
from symsusp.codegen import Arg

_pos = {"positive": True, "real": True}
k1 = sympy.Symbol("k_1", **_pos)
k2 = sympy.Symbol("k_2", **_pos)
c = sympy.Symbol("c_s", **_pos)
mu = sympy.Symbol("mu", **_pos)

X = node_symbols(("body", "wheel"))

MODEL = LinearModel(
    name="golden_car",
    title="ASTM E1926 Golden Car (per unit sprung mass)",
    nodes=("body", "wheel"),
    elements=(Mass("body", sympy.Integer(1)), Mass("wheel", mu), Spring("body", "wheel", k2),
              Damper("body", "wheel", c), Spring("wheel", ROAD, k1)),
    parameters=(Arg(k1, "tyre stiffness per unit sprung mass k1, 1/s²", (300.0, 1000.0), "k1"),
                Arg(k2, "suspension stiffness per unit sprung mass k2, 1/s²", (30.0, 100.0),
                    "k2"),
                Arg(c, "suspension damping per unit sprung mass c, 1/s", (2.0, 12.0), "c"),
                Arg(mu, "unsprung / sprung mass μ, 1", (0.05, 0.3), "mu")),
    responses=(
        Response("relative_velocity", s * (X["body"] - X["wheel"]),
                 "suspension velocity ż_s − ż_u (the IRI's rectified quantity)", "m/s"),
        Response("suspension_travel", X["body"] - X["wheel"], "suspension stroke z_s − z_u",
                 "m"),
        Response("body_acceleration", s**2 * X["body"], "sprung-mass acceleration", "m/s²"),
    ),
    damper=None, stroke_velocity=None, stroke=None,
)
