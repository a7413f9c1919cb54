"""The 2-DOF quarter car: body (sprung mass m_s) and wheel (unsprung mass m_u), the
suspension spring k and the regenerative damper of Ch. 2 between them, and the tyre
(stiffness k_t, damping c_t) between the wheel and the road (point contact)."""

from __future__ import annotations

import sympy

from derivations.common import ARG, c, c_f, k, m, m_i
from derivations.models.base import (ROAD, ROAD_DISPLACEMENT, ControlForce, Damper,
                                     LinearModel, Mass, RegenerativeDamper, Response, Spring,
                                     node_symbols, s)
from symsusp.codegen import Arg

_pos = {"positive": True, "real": True}
m_u = sympy.Symbol("m_u", **_pos)
k_tyre = sympy.Symbol("k_tyre", **_pos)
c_tyre = sympy.Symbol("c_tyre", **_pos)

UNSPRUNG_MASS = Arg(m_u, "unsprung mass m_u, kg", (15.0, 80.0), "unsprung_mass")
TYRE_STIFFNESS = Arg(k_tyre, "tyre stiffness k_t, N/m", (1e5, 4e5), "tyre_stiffness")
TYRE_DAMPING = Arg(c_tyre, "tyre damping c_t, N·s/m", (1.0, 500.0), "tyre_damping")
SPRUNG_MASS = Arg(m, "sprung mass m_s (quarter of the body), kg", (150.0, 700.0),
                  "sprung_mass")
SPRING = Arg(k, "suspension spring constant k, N/m", (1e4, 8e4), "spring_constant")

X = node_symbols(("body", "wheel"))
Y = ROAD_DISPLACEMENT
damper = RegenerativeDamper("body", "wheel", electrical_damping=c, inertance=m_i,
                            inherent_damping=c_f)
tyre_deflection = X["wheel"] - Y

MODEL = LinearModel(
    name="quarter_car",
    title="2-DOF quarter car with the regenerative damper",
    nodes=("body", "wheel"),
    elements=(Mass("body", m), Mass("wheel", m_u), Spring("body", "wheel", k), damper,
              Spring("wheel", ROAD, k_tyre), Damper("wheel", ROAD, c_tyre),
              ControlForce("body", "wheel", "damper_force_command")),
    parameters=(SPRUNG_MASS, UNSPRUNG_MASS, SPRING, ARG["inherent_damping"],
                ARG["electrical_damping"], ARG["inertance"], TYRE_STIFFNESS, TYRE_DAMPING),
    responses=(
        Response("body_acceleration", s**2 * X["body"], "absolute body acceleration ẍ_s",
                 "m/s²"),
        Response("suspension_travel", X["body"] - X["wheel"],
                 "suspension travel (damper stroke) z = x_s − x_u", "m"),
        Response("stroke_velocity", s * (X["body"] - X["wheel"]), "stroke velocity ż", "m/s"),
        Response("tyre_deflection", tyre_deflection, "tyre deflection x_u − y", "m"),
        Response("dynamic_tyre_load", (k_tyre + c_tyre * s) * tyre_deflection,
                 "dynamic tyre load k_t (x_u − y) + c_t (ẋ_u − ẏ) (positive: compression "
                 "unloads the road)", "N"),
        Response("wheel_acceleration", s**2 * X["wheel"], "absolute wheel acceleration ẍ_u",
                 "m/s²"),
    ),
    damper=damper,
    stroke_velocity="stroke_velocity",
    stroke="suspension_travel",
)


DESIGN_SPECIALISATION = {"tyre_damping": 0}
"""The design tables (closed forms at scattered (k, c)) are derived for c_t = 0, the
usual point-contact tyre: the factorisation with a tyre dashpot takes minutes. With
c_t > 0 the run time uses the general path (Åström's recursion)."""
