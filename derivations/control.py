"""Chapter 6: the rig driven by a controlled damper force, and its energy flows.

The damper of Ch. 2 is a rotating mass (the inertance m', always present) plus an
electrical force F_d set by the current through the machine. The controller (passive
resistor, skyhook, Rakheja-Sankar, SMR converter) sets only F_d: it is the controlled
force of the rig model (:mod:`derivations.models.rig`, u = −F_d). From that model and
the component laws of :mod:`derivations.damper` SymPy derives

* the equations of motion with a general F_d (z and absolute x forms), taken from the
  model's dynamic stiffness and proved equal to Newton's law of Ch. 2 with c ż → F_d,
  and their first-order form for a damper force that is linear in the state within one
  control mode, F_d = α z + β ż + γ ẏ, taken from the model's state space;
* the absolute acceleration a = ẍ;
* the electrical side for a general F_d: current (= SMR reference current, eq. 184),
  back-EMF, power delivered at the machine terminals, loss in R_int and the conversion
  term F_d ż - E_m I (zero only when k_e = k_t);
* the synthesised load resistance (eq. 183), the generated power (eq. 186) and the
  power balance of the rig: d/dt(½mẋ² + ½m'ż² + ½kz²) = m ẍ ẏ - c_f ż² - F_d ż.
"""

from __future__ import annotations

import sympy
from sympy import Eq, Rational, solve

from derivations import damper, linear
from derivations.common import (ARG, MOTOR_CHAIN, R_int, R_load, args, c, c_f, eta_b,
                                eta_g, k, k_e, k_g, k_t, lead, m, m_i)
from derivations.common import require
from derivations.models import rig as rig_model
from derivations.models.base import s
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

t, x, y, z = damper.t, damper.x, damper.y, damper.z
_real = {"real": True}

F_d = sympy.Symbol("F_d", **_real)           # controlled electrical damper force, N
alpha = sympy.Symbol("alpha", **_real)       # mode gain on z, N/m
beta = sympy.Symbol("beta", **_real)         # mode gain on ż, N·s/m
gamma = sympy.Symbol("gamma", **_real)       # mode gain on ẏ, N·s/m
zs, zds, zdds = sympy.symbols("z zdot zddot", **_real)
yds, ydds = sympy.symbols("ydot yddot", **_real)
a_sym = sympy.Symbol("a", **_real)
c_sky = sympy.Symbol("c_sky", positive=True)
I_sym = sympy.Symbol("I", **_real)

# Arguments with sample ranges chosen so that the generic kernel test (relative 1e-12
# against 40-digit evaluation) never meets a cancellation: every term keeps one sign.
A = {
    "stroke": Arg(zs, "suspension stroke z = x - y, m", (0.001, 0.05), "stroke"),
    "stroke_velocity": Arg(zds, "stroke velocity ż, m/s", (0.5, 2.0), "stroke_velocity"),
    "base_velocity": Arg(yds, "base (road) velocity ẏ, m/s", (0.01, 1.0), "base_velocity"),
    "base_acceleration": Arg(ydds, "base (road) acceleration ÿ, m/s²", (0.1, 50.0),
                             "base_acceleration"),
    "absolute_acceleration": Arg(a_sym, "absolute acceleration of the sprung mass ẍ, m/s²",
                                 (0.1, 50.0), "absolute_acceleration"),
    "damper_force": Arg(F_d, "electrical damper force F_d (on the stroke), N", (1.0, 100.0),
                        "damper_force"),
    "displacement_gain": Arg(alpha, "mode gain α of F_d on z, N/m", (10.0, 1e4),
                             "displacement_gain"),
    "velocity_gain": Arg(beta, "mode gain β of F_d on ż, N·s/m", (10.0, 3000.0),
                         "velocity_gain"),
    "base_velocity_gain": Arg(gamma, "mode gain γ of F_d on ẏ, N·s/m", (10.0, 3000.0),
                              "base_velocity_gain"),
}


def _electrical():
    """Back-EMF constant K_E (E_m = K_E ż) and force constant K_F (F_d = K_F I), from Ch. 2."""
    sol = damper.damper_force()
    zd = damper.zd
    emf_constant = sympy.factor(sol[damper.E_m] / zd)
    current_per_velocity = sympy.factor(sol[damper.I] / zd)
    force = sympy.expand(sol[damper.F_b])
    c_expr = sympy.factor(force.coeff(zd))
    # The electrical part of F_b is c ż; the current is I; so F_d = (c / (I/ż)) I.
    force_constant = sympy.factor(sympy.simplify(c_expr / current_per_velocity))
    require(force_constant.free_symbols.isdisjoint({R_int, R_load}))
    return emf_constant, force_constant, c_expr, sol


def _to_time(expr, fn):
    """The Laplace-domain polynomial ``expr`` (in s) acting on ``fn``: Σ a_k fn^(k)(t)."""
    poly = sympy.Poly(sympy.expand(expr), s)
    return sympy.Add(*(coeff * fn.diff(t, power) if power else coeff * fn
                       for (power,), coeff in poly.terms()))


def model_eom():
    """Equations of motion of the rig model (:mod:`derivations.models.rig`) under control.

    The model states Newton's law through its elements: the dynamic stiffness D(s), the
    road forcing F(s) and the controlled force's column G with D X = F Y + G U
    (:func:`derivations.linear.dynamic_stiffness`). A controller sets only the electrical
    force, so the electrical damping c is removed (c = 0: inherent damping c_f and
    inertance m' stay) and the command u, which pushes the mass and the road apart, is
    u = −F_d: F_d resists the stroke (passive: F_d = c ż).

    Returns
    -------
    eom_z, eom_x : sympy.Expr
        ``= 0`` forms in z(t), y(t) and in x(t), y(t); F_d appears as a plain symbol.
    """
    model = rig_model.MODEL
    require(model.nodes == ("body",) and len(model.controls()) == 1,
            "the rig model has one free node and one controlled force")
    D, F, G = linear.dynamic_stiffness(model)
    command = -F_d
    newton = (_to_time(D[0, 0], x) - _to_time(F[0], y) - G[0] * command)
    passive = sympy.expand(newton.subs(F_d, 0))
    eom_x = sympy.expand(newton.subs(c, 0))
    # The electrical damping c of the model is the passive law F_d = c ż of the controller.
    require(sympy.expand(passive - eom_x.subs(F_d, c * (x - y).diff(t))) == 0,
            "the model's electrical damping c is the control force F_d = c ż")
    eom_z = sympy.expand(eom_x.subs(x, z + y).doit())
    return eom_z, eom_x


def _hand_built_eom():
    """The controlled EOM built from Newton's law of Ch. 2 (:func:`damper.equations_of_motion`)
    with the electrical force c ż replaced by F_d: the independent check of :func:`model_eom`."""
    eom_z, eom_x = damper.equations_of_motion()
    zt = z.diff(t)
    passive_z = sympy.expand(c * zt)
    require(sympy.expand(eom_z - eom_z.subs(c, 0)) == passive_z)
    eom_z_ctrl = eom_z.subs(c, 0) + F_d
    passive_x = sympy.expand(c * (x.diff(t) - y.diff(t)))
    require(sympy.expand(eom_x - eom_x.subs(c, 0)) == passive_x)
    eom_x_ctrl = eom_x.subs(c, 0) + F_d
    return eom_z_ctrl, eom_x_ctrl


def controlled_eom():
    """Equations of motion with the electrical force c ż replaced by a general F_d.

    Taken from the rig model (:func:`model_eom`) and proved equal, term by term, to
    Newton's law of Ch. 2 with c ż → F_d (:func:`_hand_built_eom`).

    Returns
    -------
    eom_z, eom_x : sympy.Expr
        ``= 0`` forms in z(t), y(t) and in x(t), y(t); F_d appears as a plain symbol.
    """
    eom_z, eom_x = model_eom()
    for ours, theirs in zip((eom_z, eom_x), _hand_built_eom()):
        require(sympy.expand(ours - theirs) == 0,
                "the rig model's controlled EOM equals Newton's law of Ch. 2 with F_d",
                detail=(ours, theirs))
    return eom_z, eom_x


def model_mode_state_space():
    """z̈ = a21 z + a22 ż + b1 ẏ + b2 ÿ from the rig model's state space, one control mode.

    :func:`derivations.linear.state_space` gives ẋ_ss = A x_ss + B w with the model state
    x_ss = (x, ẋ) and input w = (y, ẏ, ÿ, u), and the stroke velocity as a response
    ż = C x_ss + D w. With c = 0, u = −F_d, F_d = α z + β ż + γ ẏ and x_ss written in
    (z, ż, y, ẏ) through the stroke and stroke-velocity rows, the derivative of the
    stroke-velocity row is z̈.

    Returns
    -------
    coefficients : tuple of sympy.Expr
        (a21 in 1/s², a22 in 1/s, b1 in 1/s, b2 dimensionless), factored.
    absolute_acceleration : sympy.Expr
        ẍ from the model's body-acceleration row, in z, ż, ÿ and F_d.
    """
    model = rig_model.MODEL
    A_ss, B_ss, outs = linear.state_space(model)
    require(linear.ROAD_INPUTS == ("y", "ydot", "yddot"), "model input order y, ẏ, ÿ, u")
    ys = sympy.Symbol("y_road", real=True)
    yddd = sympy.Symbol("y_dddot", real=True)
    u = sympy.Symbol("u", real=True)
    xs, xds = sympy.symbols("x_body xdot_body", real=True)
    state = sympy.Matrix([xs, xds])
    w = sympy.Matrix([ys, yds, ydds, u])
    w_dot = sympy.Matrix([yds, ydds, yddd, sympy.Symbol("u_dot", real=True)])
    row = lambda name, vec: (outs[name][0] * state + outs[name][1] * vec)[0]  # noqa: E731
    to_stroke = solve([Eq(zs, row(model.stroke, w)), Eq(zds, row(model.stroke_velocity, w))],
                      [xs, xds], dict=True)[0]
    state_dot = A_ss * state + B_ss * w
    sv_C, sv_D = outs[model.stroke_velocity]
    require(sv_D[0, 2] == 0 and sv_D[0, 3] == 0, "ż has no ÿ or u feedthrough")
    stroke_acc = (sv_C * state_dot + sv_D * w_dot)[0]
    mode = {c: 0, u: -(alpha * zs + beta * zds + gamma * yds)}
    zdd_mode = sympy.expand(sympy.cancel(stroke_acc.subs(mode).subs(to_stroke)))
    require(zdd_mode.coeff(ys) == 0, "the stroke acceleration does not depend on y itself")
    coefficients = tuple(sympy.factor(zdd_mode.coeff(v)) for v in (zs, zds, yds, ydds))
    require(sympy.expand(zdd_mode - sum(a * v for a, v in zip(coefficients,
                                                            (zs, zds, yds, ydds)))) == 0,
            "z̈ is linear in z, ż, ẏ, ÿ within a mode")
    accel = row("body_acceleration", w).subs({c: 0, u: -F_d}).subs(to_stroke)
    return coefficients, sympy.cancel(accel)


def derive() -> Module:
    emf_constant, force_constant, c_expr, _ = _electrical()
    eom_z, eom_x = controlled_eom()
    sub_z = {z.diff(t, 2): zdds, z.diff(t): zds, z: zs, y.diff(t, 2): ydds,
             y.diff(t): yds}
    lin_z = eom_z.subs(sub_z)
    zdd_sol = solve(Eq(lin_z, 0), zdds)[0]                       # z̈ with a general F_d
    accel = sympy.simplify(zdd_sol + ydds)                       # a = ẍ = z̈ + ÿ
    # The absolute (x) form gives the same a with x = z + y.
    lin_x = eom_x.subs(x, z + y).doit()
    require(sympy.simplify(sympy.expand(lin_x - eom_z)) == 0)
    m_eq = m + m_i
    require(sympy.simplify(zdd_sol * m_eq + c_f * zds + k * zs + F_d + m * ydds) == 0)

    # First-order form for one control mode: F_d = α z + β ż + γ ẏ.
    mode_force = alpha * zs + beta * zds + gamma * yds
    zdd_mode = sympy.expand(zdd_sol.subs(F_d, mode_force))
    (a21, a22, b_yd, b_ydd), model_accel = model_mode_state_space()
    require(sympy.simplify(zdd_mode - (a21 * zs + a22 * zds + b_yd * yds + b_ydd * ydds)) == 0,
            "the rig model's state space gives the mode form of the solved EOM")
    require(sympy.simplify(model_accel - accel) == 0,
            "the rig model's body-acceleration row is ẍ = z̈ + ÿ")

    # Electrical side for a general F_d: I = F_d / K_F, E_m = K_E ż.
    current = F_d / force_constant
    emf = emf_constant * zds
    terminal_power = sympy.factor(emf * current - current**2 * R_int)   # into the converter
    internal_loss = sympy.factor(current**2 * R_int)
    mech_power = F_d * zds
    conversion = sympy.factor(sympy.simplify(mech_power - emf * current))
    require(sympy.simplify(conversion.subs(k_e, k_t)) == 0)
    # Synthesised load resistance: the R_load for which a passive resistor gives F_d.
    r_synth = sympy.simplify(emf / current - R_int)
    # Eq. 183: c_sky realised by R_load; eq. 184: I_ref for F_d = c_sky ż.
    r_183 = solve(Eq(c_expr, c_sky), R_load)[0]
    require(sympy.simplify(r_synth.subs(F_d, c_sky * zds) - r_183) == 0)
    printed_183 = k_e * k_t * k_g**2 * eta_g**2 / (c_sky * damper.d**2 * eta_b**2) - R_int
    require(sympy.simplify(r_183 - printed_183) == 0)
    i_ref_printed = k_e * k_g * eta_g * zds / ((R_int + R_load) * damper.d * eta_b)
    require(sympy.simplify(i_ref_printed.subs(R_load, r_183)
                           - current.subs(F_d, c_sky * zds)) == 0)
    # Eq. 186: generated power of a passive load; equals Ch. 2 P_inst = I² R_load.
    p_gen = sympy.factor((emf / (R_int + R_load))**2 * R_load)
    i_passive = emf / (R_int + R_load)
    require(sympy.simplify(p_gen - terminal_power.subs(F_d, c_expr * zds)) == 0)
    require(sympy.simplify(i_passive - current.subs(F_d, c_expr * zds)) == 0)
    # Eq. 189 (printed): P_d = F_d^- ż = -c_sky ż²; the battery actually supplies
    # -(E_m I - I² R_int) for F_d^- = -c_sky ż, i.e. P_d plus the R_int loss (k_e = k_t).
    battery_draw = sympy.factor(-terminal_power.subs(F_d, -c_sky * zds))
    p_d = -c_sky * zds**2
    extra = sympy.simplify((battery_draw + p_d).subs(k_e, k_t))
    require(sympy.simplify(extra - internal_loss.subs(F_d, -c_sky * zds).subs(k_e, k_t)) == 0)

    # Power balance of the rig (Newton times ẋ).
    e_mech = (Rational(1, 2) * m * (z.diff(t) + y.diff(t))**2
              + Rational(1, 2) * m_i * z.diff(t)**2 + Rational(1, 2) * k * z**2)
    z_acc = solve(eom_z, z.diff(t, 2))[0]
    xdd = z_acc + y.diff(t, 2)
    balance = (e_mech.diff(t) - (m * xdd * y.diff(t) - c_f * z.diff(t)**2
                                 - F_d * z.diff(t)))
    require(sympy.simplify(balance.subs(z.diff(t, 2), z_acc)) == 0)
    e_mech_s = e_mech.subs({z.diff(t): zds, y.diff(t): yds, z: zs})

    mc = args(*MOTOR_CHAIN)
    chain = args("back_emf_constant", "torque_constant", "gear_ratio",
                 "gearhead_efficiency", "screw_lead", "screw_efficiency")
    rigm = args("sprung_mass", "spring_constant", "inherent_damping", "inertance")
    kernels = [
        Kernel("motor_constants", "Back-EMF constant K_E (E_m = K_E ż) and force constant "
               "K_F (F_d = K_F I) of the damper", chain,
               (Output("emf_constant", emf_constant, "K_E, V·s/m"),
                Output("force_constant", force_constant, "K_F, N/A")),
               thesis="eqs. 1-9, 27"),
        Kernel("mode_state_space", "First-order form z̈ = a21 z + a22 ż + b1 ẏ + b2 ÿ for a "
               "damper force F_d = α z + β ż + γ ẏ",
               rigm + (A["displacement_gain"], A["velocity_gain"], A["base_velocity_gain"]),
               (Output("stiffness_coefficient", a21, "a21, 1/s²"),
                Output("damping_coefficient", a22, "a22, 1/s"),
                Output("base_velocity_coefficient", b_yd, "b1, 1/s"),
                Output("base_acceleration_coefficient", b_ydd, "b2, 1")),
               thesis="eqs. 42-43 with F_d"),
        Kernel("accelerations", "Absolute acceleration ẍ and stroke acceleration z̈ for a "
               "damper force F_d",
               rigm + (A["stroke"], A["stroke_velocity"], A["base_acceleration"],
                       A["damper_force"]),
               (Output("absolute_acceleration", accel, "ẍ, m/s²"),
                Output("stroke_acceleration", zdd_sol, "z̈, m/s²")),
               thesis="eqs. 42-43"),
        Kernel("electrical_power", "Current, back-EMF and power flows of the machine for a "
               "damper force F_d at a stroke velocity ż",
               (A["damper_force"], A["stroke_velocity"]) + mc,
               (Output("current", current, "current I = I_ref, A (eq. 184)"),
                Output("back_emf", emf, "back-EMF E_m, V"),
                Output("terminal_power", terminal_power,
                       "power into the converter / load E_m I - I² R_int, W "
                       "(negative: drawn from the battery)"),
                Output("internal_loss", internal_loss, "loss in R_int, I² R_int, W"),
                Output("mechanical_power", mech_power, "power absorbed by F_d, F_d ż, W"),
                Output("conversion_loss", conversion,
                       "F_d ż - E_m I, W (zero when k_e = k_t)")),
               thesis="eqs. 27, 184, 186"),
        Kernel("synthesised_load_resistance", "Load resistance a passive resistor would need "
               "to give F_d at ż (negative: motoring)",
               (A["damper_force"], A["stroke_velocity"]) + mc,
               (Output("load_resistance", r_synth, "R_load = E_m/I - R_int, Ω"),),
               thesis="eq. 183"),
        Kernel("generated_power", "Power generated into a passive load resistance (eq. 186)",
               (ARG["load_resistance"], A["stroke_velocity"]) + mc,
               (Output("generated_power", p_gen, "P_gen = (E_m/(R_int+R_load))² R_load, W"),),
               thesis="eq. 186"),
        Kernel("mechanical_energy", "Kinetic energy of sprung and rotating mass plus spring "
               "energy", args("sprung_mass", "spring_constant", "inertance")
               + (A["stroke"], A["stroke_velocity"], A["base_velocity"]),
               (Output("mechanical_energy", e_mech_s, "½mẋ² + ½m'ż² + ½kz², J"),)),
        Kernel("base_power", "Mechanical power the road puts into the rig",
               (ARG["sprung_mass"], A["absolute_acceleration"], A["base_velocity"]),
               (Output("base_power", m * a_sym * yds, "m ẍ ẏ, W"),)),
    ]

    d_sym = sympy.Symbol("d", positive=True)
    to_d = {lead: 2 * sympy.pi * d_sym}
    KE, KF = sympy.symbols("K_E K_F", positive=True)
    eqs = [
        Equation("control:eom_z", r"m_{eq}\ddot z + c_f\dot z + k z + F_d", r"-m\ddot y",
                 "42-43",
                 "The inertance $m'$ stays in $m_{eq}$: the controller sets only the "
                 "electrical force $F_d$ (passive: $F_d = c\\dot z$)."),
        Equation("control:accel", sympy.Symbol(r"\ddot x"), accel, "",
                 "Absolute form with $x = z + y$; the same follows from the $x$-form EOM."),
        Equation("control:mode", r"\ddot z",
                 a21 * zs + a22 * zds + b_yd * yds + b_ydd * ydds, "",
                 "First-order form for a mode with $F_d = \\alpha z + \\beta\\dot z + "
                 "\\gamma\\dot y$ (every Ch. 6 law is piecewise of this form)."),
        Equation("control:KE", KE, emf_constant.subs(to_d), "1, 5",
                 "$E_m = K_E\\dot z$."),
        Equation("control:KF", KF, force_constant.subs(to_d), "4, 7, 9",
                 "$F_d = K_F I$, so $I_{ref} = F_d/K_F$."),
        Equation("control:Pterm", sympy.Symbol("P_{term}"),
                 (emf * current - current**2 * R_int).subs(to_d), "",
                 "Power into the converter; $F_d\\dot z = P_{term} + I^2R_{int} + "
                 "(1 - k_e/k_t)F_d\\dot z$."),
        Equation("control:Rload", sympy.Symbol("R_{load}"), printed_183.subs(to_d), "183",
                 "Derived as $E_m/I - R_{int}$ for $F_d = c_{sky}\\dot z$; agrees."),
        Equation("control:Iref", sympy.Symbol("I_{ref}"),
                 i_ref_printed.subs(to_d), "184",
                 "With $R_{load}$ of eq. 183 this is $c_{sky}\\dot z/K_F$; agrees."),
        Equation("control:Pgen", sympy.Symbol("P_{gen}"), p_gen.subs(to_d), "186",
                 "Equal to the Ch. 2 harvested power $I^2R_{load}$."),
        Equation("control:Pdraw", sympy.Symbol("P_{batt}^-"),
                 battery_draw.subs(to_d), "189",
                 "Printed $P_d = -c_{sky}\\dot z^2$ is the mechanical power only; the "
                 "battery also pays $I^2R_{int}$."),
        Equation("control:balance",
                 r"\frac{d}{dt}\left(\tfrac12 m\dot x^2 + \tfrac12 m'\dot z^2 + "
                 r"\tfrac12 k z^2\right)",
                 r"m\ddot x\dot y - c_f\dot z^2 - F_d\dot z", "",
                 "Power balance (Newton times $\\dot x$); the energy ledger integrates it."),
    ]
    return Module(
        name="control",
        title="Controlled damper force and energy flows (thesis Ch. 6)",
        doc="Equations of motion with a controlled electrical damper force, the first-order\n"
            "form per control mode, accelerations, and the electrical power flows.",
        kernels=kernels,
        equations=eqs,
    )
