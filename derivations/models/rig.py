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


def transfer_functions():
    """X/Y and Z/Y of the rig from the model engine, checked against the Laplace transform.

    The Ch. 3 and Ch. 4 derivations take their transfer functions from here: the engine
    assembles them from the elements above; :func:`derivations.damper.transfer_functions`
    derives them independently by Laplace-transforming Newton's law.

    Returns
    -------
    dict
        ``{"x": X/Y, "z": Z/Y}`` as rational functions of ``s``.
    """
    import sympy

    from derivations import damper, linear

    A, road, _ = linear.transfer_functions(MODEL)
    out = {"x": sympy.factor(road["body_displacement"].as_expr() / A.as_expr()),
           "z": sympy.factor(road["stroke"].as_expr() / A.as_expr())}
    laplace = damper.transfer_functions()
    for key, value in out.items():
        if sympy.simplify(value - laplace[key]) != 0:
            raise linear.ModelError(f"rig: the engine's {key}/Y differs from the Laplace "
                                    "transform of the equation of motion")
    return out
