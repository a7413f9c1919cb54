"""The thesis' 1-DOF rig (Ch. 2-4): a sprung mass on a spring and the regenerative damper,
both acting between the mass and the shaker table (the road input)."""

from __future__ import annotations

from derivations.common import ARG, c, c_f, k, m, m_i
from derivations.models.base import (ROAD, ROAD_DISPLACEMENT, ControlForce, LinearModel, Mass,
                                     RegenerativeDamper, Response, Spring, node_symbols, s)

X = node_symbols(("body",))
Y = ROAD_DISPLACEMENT
damper = RegenerativeDamper("body", ROAD, electrical_damping=c, inertance=m_i,
                            inherent_damping=c_f)

MODEL = LinearModel(
    name="rig",
    title="1-DOF regenerative rig",
    nodes=("body",),
    elements=(Mass("body", m), Spring("body", ROAD, k), damper,
              ControlForce("body", ROAD, "damper_force_command")),
    parameters=(ARG["sprung_mass"], ARG["spring_constant"], ARG["inherent_damping"],
                ARG["electrical_damping"], ARG["inertance"]),
    responses=(
        Response("body_acceleration", s**2 * X["body"], "absolute acceleration ẍ of the mass",
                 "m/s²"),
        Response("body_displacement", X["body"], "absolute displacement x of the mass", "m"),
        Response("stroke", X["body"] - Y, "damper stroke z = x − y", "m"),
        Response("stroke_velocity", s * (X["body"] - Y), "stroke velocity ż", "m/s"),
    ),
    damper=damper,
    stroke_velocity="stroke_velocity",
    stroke="stroke",
)
