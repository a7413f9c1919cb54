"""Chapter 2: the electromechanical damper from its component laws.

DC machine (back-EMF, Ohm's law with R_int and R_load, torque constant), planetary
gearhead (ratio k_g, efficiency η_g, inertia J_g), ball screw (lead l, efficiency η_b,
inertia J_b) and the 1-DOF quarter-car rig. SymPy eliminates the internal variables
(θ, I, τ_i, τ_b) and yields the damper force F_b(ż, z̈), the electrical damping c(R_load),
the inertance m', the equations of motion in z and x form, current, voltage, power and
efficiency, and the inverse R_load(c).
"""

from __future__ import annotations

import sympy
from sympy import Eq, Function, solve, sqrt

from derivations.common import (ARG, MOTOR_CHAIN, J_b, J_g, J_m, R_int, R_load, args, c,
                                c_eq, c_f, eta_b, eta_g, k, k_e, k_g, k_t, lead, m, m_eq,
                                m_i)
from derivations.common import require
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

t = sympy.Symbol("t", real=True)
x = Function("x")(t)   # sprung-mass displacement, m
y = Function("y")(t)   # base (road) displacement, m
z = Function("z")(t)   # stroke z = x - y, m

theta, E_m, I, tau_i, tau_b, F_b = sympy.symbols("theta E_m I tau_i tau_b F_b")
zd, zdd = sympy.symbols("zdot zddot", real=True)     # ż, z̈ as plain symbols
V_load = sympy.Symbol("V_load")
d = lead / (2 * sympy.pi)                            # eq. 6, m/rad


def component_laws():
    """The laws of thesis eqs. 1, 2, 4, 5, 7 and 9 in terms of θ(t) and z(t)."""
    th = z / (d * eta_b)                                          # eq. 5: θ = z/(d η_b)
    thd, thdd = th.diff(t), th.diff(t, 2)
    laws = [
        Eq(E_m, k_e * k_g * eta_g * thd),                         # eq. 1: back-EMF
        Eq(I, E_m / (R_int + R_load)),                            # eq. 2: Ohm's law
        Eq(tau_i, k_t * I),                                       # eq. 4: motor torque
        Eq((tau_b - (J_g + J_b) * thdd) / (k_g * eta_g) - tau_i,  # eq. 7: rotor dynamics
           J_m * k_g * eta_g * thdd),
        Eq(tau_b, d * eta_b * F_b),                               # eq. 9: screw torque/force
    ]
    return laws


def damper_force():
    """Solve the component laws for F_b, E_m, I; return them in terms of ż, z̈."""
    sol = solve(component_laws(), [E_m, I, tau_i, tau_b, F_b], dict=True)[0]
    to_sym = {z.diff(t, 2): zdd, z.diff(t): zd}
    return {key: sympy.simplify(val.subs(to_sym)) for key, val in sol.items()}


def derive() -> Module:
    sol = damper_force()
    force = sympy.expand(sol[F_b])
    c_expr = sympy.factor(force.coeff(zd))                # eq. 14
    inertance = sympy.factor(force.coeff(zdd))            # eq. 16/44
    require(sympy.simplify(force - c_expr * zd - inertance * zdd) == 0)
    current = sympy.factor(sol[I])                        # eq. 27
    emf = sympy.factor(sol[E_m])
    v_load = sympy.factor(current * R_load)               # terminal voltage I·R_load
    p_inst = sympy.factor(current**2 * R_load)            # eq. 28: P = I² R_load

    # Inverse: the load resistance that realises a damping c (eq. 29), and its range.
    c_sym = c
    r_of_c = solve(Eq(c_sym, c_expr), R_load)[0]
    c_max = sympy.factor(c_expr.subs(R_load, 0))          # R_load → 0: most damping
    # Harvested power as a function of c (eq. 30): substitute R_load(c) into I² R_load.
    c_h_of_c = sympy.factor(sympy.simplify((p_inst / zd**2).subs(R_load, r_of_c)))
    eta_gen = sympy.factor(sympy.simplify(p_inst / (emf * current)))  # eq. 20

    # Equations of motion (eqs. 11-12, 40-43), with the derived c and m'.
    eom_z, eom_x = (sympy.expand(e.subs({c: c_expr, m_i: inertance}))
                    for e in equations_of_motion())
    # Collect: z form  m_eq z̈ + c_eq ż + k z = -m ÿ
    zdd_coef = sympy.factor(eom_z.coeff(z.diff(t, 2)))
    require(sympy.simplify(zdd_coef - (m + inertance)) == 0)
    require(sympy.simplify(eom_z.coeff(z.diff(t)) - (c_f + c_expr)) == 0)
    require(sympy.simplify(eom_z.coeff(y.diff(t, 2)) - m) == 0)
    # x form  m_eq ẍ + c_eq ẋ + k x = m' ÿ + c_eq ẏ + k y
    require(sympy.simplify(eom_x.coeff(x.diff(t, 2)) - (m + inertance)) == 0)
    require(sympy.simplify(eom_x.coeff(y.diff(t, 2)) + inertance) == 0)

    mc = args(*MOTOR_CHAIN)
    inertia_args = args("motor_inertia", "gearhead_inertia", "screw_inertia", "gear_ratio",
                        "gearhead_efficiency", "screw_lead", "screw_efficiency")
    zdot_arg = sympy.Symbol("zdot", real=True)
    kernels = [
        Kernel("electrical_damping", "Electrical damping coefficient c(R_load)",
               (ARG["load_resistance"],) + mc,
               (Output("electrical_damping", c_expr, "electrical damping c, N·s/m"),),
               thesis="eq. 14"),
        Kernel("load_resistance", "Load resistance that realises an electrical damping c",
               (ARG["electrical_damping"],) + mc,
               (Output("load_resistance", r_of_c,
                       "load resistance R_load, Ω (negative where c > c_max: not realisable)"),),
               thesis="eq. 29"),
        Kernel("maximum_damping", "Largest electrical damping the machine can give (R_load = 0)",
               mc, (Output("c_max", c_max, "c at R_load = 0, N·s/m"),)),
        Kernel("inertance", "Inertance m' of motor, gearhead and ball screw", inertia_args,
               (Output("inertance", inertance, "inertance m', kg"),), thesis="eq. 16, 44"),
        Kernel("equivalent_parameters", "Equivalent mass, damping and damping ratio",
               args("sprung_mass", "spring_constant", "inherent_damping", "electrical_damping",
                    "inertance"),
               (Output("equivalent_mass", m + m_i, "m_eq = m + m', kg"),
                Output("total_damping", c_f + c, "c_eq = c_f + c, N·s/m"),
                Output("damping_ratio", (c_f + c) / (2 * sqrt(k * (m + m_i))),
                       "ζ_eq = c_eq / (2 √(k m_eq)), 1"),
                Output("natural_frequency", sqrt(k / (m + m_i)), "ω_n = √(k/m_eq), rad/s")),
               thesis="eqs. 16-18"),
        Kernel("harvesting_coefficient", "Harvesting coefficient c_h = P_inst / ż² from c",
               (ARG["electrical_damping"],) + mc,
               (Output("harvesting_coefficient", c_h_of_c, "c_h, N·s/m (P_inst = c_h ż²)"),),
               thesis="eq. 30"),
        Kernel("electrical_response",
               "Current, back-EMF, terminal voltage and power at a stroke velocity",
               (ARG["load_resistance"],) + mc + (
                   Arg(zdot_arg, "stroke velocity ż, m/s", (-1.0, 1.0), "zdot"),),
               (Output("current", current.subs(zd, zdot_arg), "current I, A"),
                Output("back_emf", emf.subs(zd, zdot_arg), "back-EMF E_m, V"),
                Output("terminal_voltage", v_load.subs(zd, zdot_arg), "V_load = I·R_load, V"),
                Output("power", p_inst.subs(zd, zdot_arg), "P_inst = I² R_load, W"),
                Output("generator_efficiency", eta_gen + 0 * zdot_arg,
                       "η_gen = R_load/(R_int + R_load), 1")),
               thesis="eqs. 2, 20, 27-28"),
    ]

    printed_inertance = (J_m * k_g**2 * eta_g**2 + J_g + J_b) / (d**2 * eta_b**2)
    printed_c = k_e * k_t * k_g**2 * eta_g**2 / ((R_int + R_load) * d**2 * eta_b**2)
    require(sympy.simplify(inertance - printed_inertance) == 0)
    require(sympy.simplify(c_expr - printed_c) == 0)
    d_sym = sympy.Symbol("d", positive=True)
    to_d = {lead: 2 * sympy.pi * d_sym}
    F = sympy.Symbol("F_b")
    eqs = [
        Equation("damper:d", d_sym, d, "6"),
        Equation("damper:taub", sympy.Symbol(r"\tau_b"),
                 sympy.factor(sol[tau_b].subs(to_d)), "8",
                 "In terms of the stroke: $\\dot\\theta = \\dot z/(d\\eta_b)$."),
        Equation("damper:Fb", F, (c_expr * zd + inertance * zdd).subs(to_d), "10"),
        Equation("damper:c", sympy.Symbol("c"), c_expr.subs(to_d), "14"),
        Equation("damper:inertance", sympy.Symbol("m'"), inertance.subs(to_d), "16, 44"),
        Equation("damper:eom_z", r"m_{eq}\ddot z + (c_f + c)\dot z + k z",
                 r"-m\ddot y", "12, 43"),
        Equation("damper:eom_x", r"m_{eq}\ddot x + (c_f + c)\dot x + k x",
                 r"m'\ddot y + (c_f + c)\dot y + k y", "40, 42"),
        Equation("damper:zeta", r"\zeta_{eq}", c_eq / (2 * sqrt(k * m_eq)), "18"),
        Equation("damper:I", sympy.Symbol("I"), current.subs(to_d), "27"),
        Equation("damper:P", sympy.Symbol("P_{inst}"), p_inst.subs(to_d), "28",
                 "The thesis' second form $R_{load}c\\dot z^2/(R_{int}+R_{load})$ equals this "
                 "only when $k_e = k_t$ (true in SI units for an ideal machine)."),
        Equation("damper:Rload", sympy.Symbol("R_{load}"), r_of_c.subs(to_d), "29"),
        Equation("damper:Pc", sympy.Symbol("P_{inst}"),
                 (c_h_of_c * zd**2).subs(to_d), "30"),
        Equation("damper:cmax", sympy.Symbol("c_{max}"), c_max.subs(to_d), "",
                 "Feasible damping range: $0 < c \\le c_{max}$ ($R_{load}$ from $\\infty$ "
                 "down to 0)."),
        Equation("damper:etagen", r"\eta_{gen}", eta_gen, "20"),
    ]
    return Module(
        name="damper",
        title="Electromechanical damper (thesis Ch. 2)",
        doc="Electrical damping, inertance, equivalent parameters and electrical response of\n"
            "the DC machine + gearhead + ball-screw damper, derived from the component laws.",
        kernels=kernels,
        equations=eqs,
    )


s = sympy.Symbol("s")


def equations_of_motion():
    """Newton's law for the sprung mass with the derived damper force.

    Returns
    -------
    eom_z, eom_x : sympy.Expr
        Left-hand side minus right-hand side (``= 0``) in terms of z(t), y(t) and of
        x(t), y(t), with c and m' as the symbols ``common.c`` and ``common.m_i``.
    """
    F_b_t = c * z.diff(t) + m_i * z.diff(t, 2)
    newton = m * x.diff(t, 2) + k * (x - y) + c_f * (x - y).diff(t) + F_b_t.subs(z, x - y)
    eom_x = sympy.expand(newton.doit())
    eom_z = sympy.expand(newton.subs(x, z + y).doit())
    return eom_z, eom_x


def transfer_functions():
    """Transfer functions from the base displacement Y(s), by the Laplace transform.

    The equations of motion are transformed with zero initial conditions
    (``sympy.laplace_transform``) and solved for the response.

    Returns
    -------
    dict
        ``{"x": X/Y, "z": Z/Y}`` as rational functions of ``s`` in m, k, c_f, c, m'.
    """
    from sympy import laplace_transform
    X, Y, Z = sympy.symbols("X Y Z")
    eom_z, eom_x = equations_of_motion()
    out = {}
    for name, eom, resp, fn in (("x", eom_x, X, x), ("z", eom_z, Z, z)):
        lt = laplace_transform(eom, t, s, noconds=True)
        lt = lt.subs({sympy.LaplaceTransform(fn, t, s): resp,
                      sympy.LaplaceTransform(y, t, s): Y})
        lt = lt.subs({fn.subs(t, 0): 0, y.subs(t, 0): 0})
        lt = lt.subs({sympy.Subs(fn.diff(t), t, 0): 0, sympy.Subs(y.diff(t), t, 0): 0})
        lt = lt.replace(lambda e: isinstance(e, sympy.Subs), lambda e: 0)
        out[name] = sympy.factor(sympy.solve(lt, resp)[0] / Y)
    return out
