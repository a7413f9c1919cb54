"""Chapter 5.2-5.3: the synthesised nonlinear inductor and the Duffing suspension.

From the inductor law i_L = α_N φ³ (eq. 74) and the damper chain of Chapter 2, SymPy
derives the motor current, torque and damper force with the cubic term (eqs. 75-81), the
nonlinear stiffness k_N (Table 5.1), the nondimensional equation (eqs. 83-94), and then
does the method of multiple scales itself: two time scales T0, T1, the expansion
u = u0 + ε u1, the orders ε⁰ and ε¹, the secular terms of e^{iT0}, the polar form
A = a e^{iβ}/2 and the separation into real and imaginary parts. Out come the modulation
equations (110-111), the steady state, frequency response (114), phase relation (115),
Jacobian and stability discriminant (119-122) and the first-order solution (118). Section
5.3 (eqs. 123-128): current, voltage, instantaneous and average power for the physical
cubic spring and for the synthesised inductor.
"""

from __future__ import annotations

import sympy
from sympy import Function, I, Rational, cos, exp, sin, sqrt

from derivations.common import (ARG, MOTOR_CHAIN, J_b, J_g, J_m, R_int, R_load, args,
                                eta_b, eta_g, k, k_e, k_g, k_t, lead, m)
from derivations.common import c, c_f, m_i, require
from derivations.models import rig
from derivations.models._nonlinear import (DEFLECTION, NonlinearSpring, equations_of_motion,
                                           time_scaled, with_springs)
from derivations.models.base import ROAD, Spring
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

t = sympy.Symbol("t", real=True)
d = lead / (2 * sympy.pi)                                  # eq. 6, m/rad
alpha_N = sympy.Symbol("alpha_N", positive=True)           # inductor nonlinearity, A/Wb³
zs, zds = sympy.symbols("z zdot", real=True)               # stroke and its rate
eps = sympy.Symbol("epsilon", positive=True)
mu = sympy.Symbol("mu", positive=True)
f = sympy.Symbol("f", positive=True)
kstar = sympy.Symbol("k_N^*", positive=True)
sigma = sympy.Symbol("sigma", real=True)
a = sympy.Symbol("a", positive=True)
gamma = sympy.Symbol("gamma", real=True)
m_eq, c_eq, kN, Yb, om, z0 = sympy.symbols("m_eq c_eq k_N Y omega z_0", positive=True)
Amp = sympy.Symbol("A", positive=True)                     # first-harmonic stroke amplitude, m
tt = sympy.Symbol("t^*", real=True)                        # nondimensional time ω0 t

ARGS = {
    "alpha_N": Arg(alpha_N, "inductor nonlinearity α_N in i_L = α_N φ³, A/Wb³", (0.1, 10.0),
                   "inductor_nonlinearity"),
    "z": Arg(zs, "stroke z, m", (-0.02, 0.02), "stroke"),
    "zdot": Arg(zds, "stroke velocity ż, m/s", (-1.0, 1.0), "stroke_velocity"),
    "epsilon": Arg(eps, "small parameter ε, 1", (0.01, 0.5), "epsilon"),
    "mu": Arg(mu, "scaled damping μ = ζ/ε, 1", (0.1, 1.0), "mu"),
    "f": Arg(f, "scaled forcing f = F*/ε, 1", (4.0, 20.0), "forcing"),
    "kstar": Arg(kstar, "scaled cubic stiffness k_N* = k_N z0²/(k ε), 1", (0.1, 2.0),
                 "cubic_stiffness"),
    "sigma": Arg(sigma, "detuning σ (ω* = 1 + εσ), 1", (-5.0, 25.0), "sigma"),
    "a": Arg(a, "amplitude a of the first harmonic (nondimensional), 1", (0.1, 1.0),
             "amplitude"),
    "gamma": Arg(gamma, "phase γ = σT1 − β, rad", (0.1, 3.0), "gamma"),
    "kN": Arg(kN, "cubic stiffness k_N, N/m³", (1e5, 1e9), "cubic_stiffness_si"),
}


# --------------------------------------------------------------------------- circuit
def inductor_circuit():
    """Motor current and terminal voltage with R_load parallel to the nonlinear inductor.

    Kirchhoff: V = E − I R_int (eq. 124), I = V/R_load + i_L with i_L = α_N φ³ (eq. 74).
    As in the thesis the flux is taken as that of the back-EMF, φ = ∫E dt = k_e k_g η_g θ
    (the controller integrates the generator EMF; the exact ∫V dt differs by O(R_int)).

    Returns
    -------
    dict
        ``current``, ``voltage``, ``emf``, ``flux`` as functions of θ(t), and the
        inductance ``L_N`` of eq. 76 as a function of the flux symbol.
    """
    theta = Function("theta")(t)
    E = k_e * k_g * eta_g * theta.diff(t)
    phi = k_e * k_g * eta_g * theta
    Icur, V = sympy.symbols("I V")
    sol = sympy.solve([sympy.Eq(V, E - Icur * R_int),
                       sympy.Eq(Icur, V / R_load + alpha_N * phi**3)], [Icur, V], dict=True)[0]
    ph = sympy.Symbol("varphi", real=True)
    i_L = alpha_N * ph**3
    L_N = sympy.simplify(1 / i_L.diff(ph))                 # di_L/dt = (1/L_N) v_L, eq. 75-76
    return {"theta": theta, "current": sympy.expand(sol[Icur]), "voltage": sympy.expand(sol[V]),
            "emf": E, "flux": phi, "L_N": L_N, "flux_symbol": ph}


def damper_force_with_inductor():
    """Damper force F_b(z, ż, z̈) of eq. 80 via the rotor dynamics (eq. 7) and the screw."""
    circ = inductor_circuit()
    theta = circ["theta"]
    tau_i = k_t * circ["current"]                                            # eq. 78
    tau_b = k_g * eta_g * tau_i + (J_m * k_g**2 * eta_g**2 + J_g + J_b) * theta.diff(t, 2)
    zf = Function("z")(t)
    F_b = (tau_b / (d * eta_b)).subs(theta, zf / (d * eta_b)).doit()         # eqs. 5, 9
    zdd = sympy.Symbol("zddot", real=True)
    F_b = F_b.subs({zf.diff(t, 2): zdd}).subs({zf.diff(t): zds}).subs({zf: zs})
    return sympy.expand(F_b), tau_b, zdd


# --------------------------------------------------------------------- multiple scales
def multiple_scales():
    """The method of multiple scales on eq. 94, done step by step in SymPy.

    Returns
    -------
    dict
        ``order0``, ``order1`` (the equations at ε⁰, ε¹), ``secular`` (coefficient of
        e^{iT0}, eq. 105), ``a_prime``, ``gamma_prime`` (eqs. 110-111), ``u1`` (eq. 117).
    """
    T0, T1 = sympy.symbols("T_0 T_1", real=True)
    u0 = Function("u_0")(T0, T1)
    u1 = Function("u_1")(T0, T1)
    u = u0 + eps * u1

    def D(expr):          # d/dt* = D0 + ε D1
        return expr.diff(T0) + eps * expr.diff(T1)

    forcing = eps * f * (1 + eps * sigma)**2 * cos(T0 + sigma * T1)   # ω* T0 = T0 + σ T1
    lhs = D(D(u)) + 2 * eps * mu * D(u) + u + eps * kstar * u**3 - forcing
    series = sympy.expand(lhs)
    order0 = series.coeff(eps, 0)
    order1 = series.coeff(eps, 1)
    require(sympy.simplify(order0 - (u0.diff(T0, 2) + u0)) == 0)                # eq. 99
    # Order ε: D0² u1 + u1 = rhs (eq. 100)
    rhs1 = sympy.expand(-(order1 - u1.diff(T0, 2) - u1))
    # u0 = A e^{iT0} + Ā e^{-iT0} (eq. 101). A, Ā, A' as symbols; E stands for e^{iT0}.
    A = Function("A")(T1)
    Ab = Function("Abar")(T1)
    u0_sol = A * exp(I * T0) + Ab * exp(-I * T0)
    require(sympy.simplify(u0_sol.diff(T0, 2) + u0_sol) == 0)
    rhs1 = rhs1.subs(u0, u0_sol).doit()
    As, Abs_, Ap, Abp, E = sympy.symbols("A Abar Aprime Abarprime E")
    rhs1 = rhs1.subs({A.diff(T1): Ap, Ab.diff(T1): Abp}).subs({A: As, Ab: Abs_})
    rhs1 = sympy.expand(rhs1.rewrite(exp))
    rhs1 = sympy.expand(rhs1.subs(exp(I * T0), E), power_exp=True)
    rhs1 = sympy.expand(sympy.powsimp(rhs1.subs(T0, sympy.log(E) / I)))
    rhs1 = sympy.expand(sympy.powdenest(rhs1, force=True))
    poly_terms = sympy.collect(rhs1, E, evaluate=False)
    secular = sympy.expand(poly_terms[E])                                     # eq. 105 (−)
    third = sympy.expand(poly_terms.get(E**3, 0))
    # Particular solution of the non-secular e^{3iT0} part (eq. 116-117): C/(1−9) e^{3iT0}
    beta = sympy.Symbol("beta", real=True)
    polar = {As: a / 2 * exp(I * beta), Abs_: a / 2 * exp(-I * beta)}
    u1_part = (third / (1 - 9) * exp(3 * I * T0)).subs(polar)
    u1_part = sympy.simplify(2 * sympy.re(sympy.expand_complex(u1_part)))
    # Polar form: A' = (a'/2 + i a β'/2) e^{iβ}; multiply by e^{-iβ}; σT1 − β = γ.
    ap, bp = sympy.symbols("aprime betaprime", real=True)
    cond = secular.subs({Ap: (ap / 2 + I * a * bp / 2) * exp(I * beta)}).subs(polar)
    cond = sympy.expand(sympy.powsimp(sympy.expand(cond * exp(-I * beta))))
    cond = cond.subs(sigma * T1, gamma + beta)
    cond = sympy.expand(sympy.expand_complex(sympy.expand(cond, power_exp=True)))
    re_part, im_part = sympy.re(cond), sympy.im(cond)
    sol = sympy.solve([re_part, im_part], [ap, bp], dict=True)[0]
    a_prime = sympy.simplify(sol[ap])
    gamma_prime = sympy.expand(sigma - sol[bp])                               # eq. 109
    return {"order0": order0, "rhs1": rhs1, "secular": secular, "a_prime": a_prime,
            "beta_prime": sol[bp], "gamma_prime": gamma_prime, "u1": u1_part,
            "T0": T0, "beta": beta}


def cubic_stiffness(circ, F_b, zdd):
    """k_N of Table 5.1 as the z³ coefficient of F_b (eq. 80), N/m³; checks the printed
    k_N and the motor current of eq. 77."""
    k_N = sympy.factor(F_b.coeff(zs, 3))                                      # Table 5.1
    c_el = sympy.factor(F_b.coeff(zds))
    m_in = sympy.factor(F_b.coeff(zdd))
    require(sympy.simplify(F_b - k_N * zs**3 - c_el * zds - m_in * zdd) == 0)
    printed_kN = (R_load * alpha_N * k_t * k_e**3 * k_g**4 * eta_g**4
                  / ((R_int + R_load) * d**4 * eta_b**4))
    require(sympy.simplify(k_N - printed_kN) == 0)
    theta = circ["theta"]
    printed_I = (k_e * k_g * eta_g * theta.diff(t) / (R_int + R_load)
                 + R_load * alpha_N * k_e**3 * k_g**3 * eta_g**3 * theta**3 / (R_int + R_load))
    require(sympy.simplify(circ["current"] - printed_I) == 0)                   # eq. 77

    return k_N


def cubic_spring_rig():
    """The thesis rig (:mod:`derivations.models.rig`) with its spring k replaced by the cubic
    spring f(z) = k z + k_N z³ of the stroke z (eq. 81: physical, or the synthesised
    inductor's k_N of Table 5.1 beside the mechanical k)."""
    spring = NonlinearSpring("body", ROAD, k * DEFLECTION + kN * DEFLECTION**3)
    return with_springs(rig.MODEL, spring, replacing=(Spring("body", ROAD, k),),
                        parameters=(ARGS["kN"],), name="rig_cubic_spring")


def stroke_equation():
    """The rig's equation of motion with the cubic spring, in the stroke z(t) = x(t) − y(t).

    Newton's law of the model's mass (:func:`derivations.models._nonlinear.
    equations_of_motion`) without control force, with m_eq = m + m' and c_eq = c_f + c
    (eq. 82): m_eq z̈ + c_eq ż + k z + k_N z³ + m ÿ = 0 (eq. 81), N.

    Returns
    -------
    residual : sympy.Expr
        The left-hand side, N.
    stroke, road : sympy.Expr
        z(t) and y(t), m.
    """
    eom = equations_of_motion(cubic_spring_rig())
    stroke = Function("z")(t)
    residual = eom.relative("body", ROAD, stroke)[0]
    residual = residual.subs({u: 0 for u in eom.controls.values()})
    residual = sympy.expand(residual.subs({m_i: m_eq - m, c: c_eq - c_f}))
    return residual, stroke, eom.road


def nondimensional_motion():
    """ω0 (rad/s), ζ, μ, k_N*, f of eqs. 84, 89-91 from the rig model's equation of motion
    with the cubic spring (81-82), and the check that it is eq. 94 in those parameters."""
    tstar = sympy.Symbol("t^*", positive=True)
    omega0 = sqrt(k / m_eq)
    uf = Function("u")(tstar)
    residual, stroke, road = stroke_equation()
    # y = Y cos ωt, and z(t) = z0 u(ω0 t): d/dt = ω0 d/dt*
    eom = time_scaled(residual.subs(road, Yb * cos(om * t)).doit(), stroke, z0, omega0,
                      Function("u"), tstar)
    zt = z0 * uf
    by_hand = (m_eq * omega0**2 * zt.diff(tstar, 2) + c_eq * omega0 * zt.diff(tstar) + k * zt
               + kN * zt**3 - m * Yb * om**2 * cos(om / omega0 * tstar))
    require(sympy.expand(eom - by_hand) == 0,
            "the rig model with the cubic spring gives the equation of motion 81-82")
    nd = sympy.expand(eom / (m_eq * omega0**2 * z0))
    zeta = sympy.simplify(nd.coeff(uf.diff(tstar)) / 2)                       # eq. 84
    cubic = sympy.simplify(nd.coeff(uf**3))
    forcing_amp = sympy.simplify(-nd.coeff(cos(om / omega0 * tstar)) / (om / omega0)**2)
    require(sympy.simplify(nd.coeff(uf.diff(tstar, 2)) - 1) == 0)
    mu_expr = zeta / eps                                                      # eq. 91
    kstar_expr = cubic / eps                                                  # eq. 89
    f_expr = forcing_amp / eps                                                # F* = ε f
    require(sympy.simplify(zeta - c_eq / (2 * sqrt(m_eq * k))) == 0)
    require(sympy.simplify(kstar_expr - kN / k * z0**2 / eps) == 0)
    require(sympy.simplify(forcing_amp - m * Yb / (m_eq * z0)) == 0)
    # In ζ = εμ, k_N z0²/k = ε k_N*, F* = ε f and ω* = ω/ω0 it is eq. 94, the equation the
    # multiple scales start from (with ω* = 1 + εσ there).
    w_star = sympy.Symbol("omega^*", positive=True)
    scaled = {c_eq: 2 * eps * mu * sqrt(m_eq * k), kN: eps * kstar * k / z0**2,
              Yb: eps * f * m_eq * z0 / m, om: w_star * omega0}
    eq94 = (uf.diff(tstar, 2) + 2 * eps * mu * uf.diff(tstar) + uf + eps * kstar * uf**3
            - eps * f * w_star**2 * cos(w_star * tstar))
    require(sympy.simplify(nd.subs(scaled) - eq94) == 0, "eq. 94 is the rig's equation")
    return {"omega0": omega0, "zeta": zeta, "mu": mu_expr, "kstar": kstar_expr,
            "f": f_expr}


def steady_state(ms):
    """Steady states of the modulation equations (110-113): σ(a) (114), the cubic in a²,
    the phase relation (115) and γ(a, σ); checked against the printed forms."""
    a_prime, gamma_prime = ms["a_prime"], ms["gamma_prime"]
    printed_ap = -mu * a + f / 2 * sin(gamma)
    printed_gp = (sigma * a - Rational(3, 8) * kstar * a**3 + f / 2 * cos(gamma)) / a
    require(sympy.simplify(a_prime - printed_ap) == 0)                          # eq. 110
    require(sympy.simplify(gamma_prime - printed_gp) == 0)                      # eq. 111
    # Steady state (112-113): a' = γ' = 0 → sin γ, cos γ; sin² + cos² = 1 → σ(a) (114)
    sg, cg = sympy.symbols("s_gamma c_gamma", real=True)
    ss = sympy.solve([a_prime.subs(sin(gamma), sg),
                      sympy.numer(sympy.together(gamma_prime)).subs(cos(gamma), cg)],
                     [sg, cg], dict=True)[0]
    sig_roots = sympy.solve(sympy.Eq(ss[sg]**2 + ss[cg]**2, 1), sigma)
    sig_roots = sorted(sig_roots, key=lambda r: sympy.default_sort_key(r))
    backbone = Rational(3, 8) * kstar * a**2
    width = sqrt(f**2 / (4 * a**2) - mu**2)
    plus = [r for r in sig_roots if sympy.simplify(r - (backbone + width)) == 0]
    minus = [r for r in sig_roots if sympy.simplify(r - (backbone - width)) == 0]
    require(len(plus) == 1 and len(minus) == 1)                                 # eq. 114
    sigma_plus, sigma_minus = backbone + width, backbone - width
    # The same relation as a cubic in a² (all steady amplitudes at a given σ)
    A2 = sympy.Symbol("A2", positive=True)
    cubic_a2 = sympy.Poly(sympy.expand((ss[sg]**2 + ss[cg]**2 - 1) * f**2 / 4)
                          .subs(a, sqrt(A2)), A2)
    require(cubic_a2.degree() == 3)
    cubic_coeffs = cubic_a2.all_coeffs()
    # Phase relation (115): a from 112 into 113
    a_of_gamma = sympy.solve(a_prime, a)[0]
    sigma_of_gamma = sympy.solve(gamma_prime.subs(a, a_of_gamma), sigma)[0]
    printed_115 = 3 * kstar * f**2 / (32 * mu**2) * sin(gamma)**2 - mu * sympy.cot(gamma)
    require(sympy.simplify(sympy.expand_trig(sigma_of_gamma - printed_115)) == 0)
    gamma_ss = sympy.atan2(ss[sg], ss[cg])
    return {"a_prime": a_prime, "gamma_prime": gamma_prime, "ss": ss, "sg": sg, "cg": cg,
            "sigma_plus": sigma_plus, "sigma_minus": sigma_minus,
            "cubic_coeffs": cubic_coeffs, "a_of_gamma": a_of_gamma,
            "sigma_of_gamma": sigma_of_gamma, "gamma": gamma_ss}


def stability(st):
    """det J at a steady state (119-122), checked against the printed Jacobian and eq. 122."""
    a_prime, gamma_prime = st["a_prime"], st["gamma_prime"]
    ss, sg, cg = st["ss"], st["sg"], st["cg"]
    # Jacobian (119), eigenvalue equation (121), discriminant (122)
    Jac = sympy.Matrix([[a_prime.diff(a), a_prime.diff(gamma)],
                        [gamma_prime.diff(a), gamma_prime.diff(gamma)]])
    Jss = Jac.subs({sin(gamma): ss[sg], cos(gamma): ss[cg]}).applyfunc(sympy.simplify)
    printed_J = sympy.Matrix([[-mu, -a * (sigma - Rational(3, 8) * kstar * a**2)],
                              [(sigma - Rational(9, 8) * kstar * a**2) / a, -mu]])
    require((Jss - printed_J).applyfunc(sympy.simplify) == sympy.zeros(2, 2))
    lam = sympy.Symbol("lambda")
    char = sympy.expand((Jss - lam * sympy.eye(2)).det())
    discriminant = sympy.expand(char.subs(lam, 0) - mu**2) + mu**2            # det J
    printed_122 = mu**2 + (sigma - Rational(3, 8) * kstar * a**2) * (
        sigma - Rational(9, 8) * kstar * a**2)
    require(sympy.simplify(discriminant - printed_122) == 0)
    return discriminant


def first_order_solution(ms):
    """u(t*) to first order (118), with β = σT1 − γ so T0 + β = ω* t* − γ."""
    u1 = ms["u1"]
    w = 1 + eps * sigma
    u1_t = u1.subs(ms["beta"], sigma * eps * tt - gamma).subs(ms["T0"], tt)
    u1_t = sympy.simplify(u1_t)
    require(sympy.simplify(u1_t - kstar * a**3 / 32 * cos(3 * w * tt - 3 * gamma)) == 0)
    u_first = a * cos(w * tt - gamma) + eps * u1_t

    return u_first


def spring_vs_inductor(circ):
    """Current, voltage, instantaneous and average power (z = A cos(ωt − γ)) of the
    physical cubic spring and the synthesised inductor (Section 5.3, eqs. 123-128)."""
    E_z = k_e * k_g * eta_g * zds / (d * eta_b)                # back-EMF in terms of ż
    to_z = {circ["theta"].diff(t): zds / (d * eta_b), circ["theta"]: zs / (d * eta_b)}
    I_ind = sympy.expand(circ["current"].subs(to_z))
    V_ind = sympy.expand(circ["voltage"].subs(to_z))
    I_spr = sympy.expand(E_z / (R_int + R_load))               # R_load only (Ch. 2)
    V_spr = sympy.expand(I_spr * R_load)
    require(sympy.simplify(V_ind - (E_z - I_ind * R_int)) == 0)                 # eq. 124
    P_spr = sympy.expand(V_spr * I_spr)                                       # eq. 125
    P_ind = sympy.expand(V_ind * I_ind)
    # Average over one period of z = A cos(ωt − γ) (eqs. 126-127)
    tp = sympy.Symbol("t", real=True)
    z_t = Amp * cos(om * tp - gamma)
    per = {zs: z_t, zds: z_t.diff(tp)}

    def average(expr):
        integrand = sympy.expand(expr.subs(per))
        val = sympy.integrate(integrand.subs(tp, (sympy.Symbol("s") + gamma) / om),
                              (sympy.Symbol("s"), 0, 2 * sympy.pi)) / (2 * sympy.pi)
        return sympy.simplify(val)
    Pavg_spr = average(P_spr)
    Pavg_ind = average(P_ind)
    K = k_e * k_g * eta_g
    printed_avg_spr = R_load * K**2 * om**2 * Amp**2 / (2 * (R_int + R_load)**2 * d**2 * eta_b**2)
    printed_avg_ind = printed_avg_spr - 5 * R_int * R_load**2 * alpha_N**2 * K**6 * Amp**6 / (
        16 * (R_int + R_load)**2 * d**6 * eta_b**6)
    require(sympy.simplify(Pavg_spr - printed_avg_spr) == 0)
    require(sympy.simplify(Pavg_ind - printed_avg_ind) == 0)
    printed_Pind = (R_load * K**2 * zds**2 / ((R_int + R_load)**2 * d**2 * eta_b**2)
                    + alpha_N * R_load * (R_load - R_int) * K**4 * zs**3 * zds
                    / ((R_int + R_load)**2 * d**4 * eta_b**4)
                    - R_int * R_load**2 * alpha_N**2 * K**6 * zs**6
                    / ((R_int + R_load)**2 * d**6 * eta_b**6))
    require(sympy.simplify(P_ind - printed_Pind) == 0)
    # The power the inductor costs: P_spr − P_ind = R_int R_load² α² φ⁶/(…)² − α R_load
    # (R_load − R_int) E φ³/(…)²; the second term is d(φ⁴)/dt: zero mean on any periodic z.
    deficit = sympy.factor(sympy.expand(P_spr - P_ind))
    return {"E": E_z, "I_spr": I_spr, "V_spr": V_spr, "P_spr": P_spr, "I_ind": I_ind,
            "V_ind": V_ind, "P_ind": P_ind, "Pavg_spr": Pavg_spr, "Pavg_ind": Pavg_ind,
            "deficit": deficit}


def _kernels(k_N, nd, st, discriminant, u_first, pw):
    """The generated kernels of the module (Table 5.1, eqs. 84-128)."""
    omega0, zeta, mu_expr, kstar_expr, f_expr = (nd[key] for key in
                                                 ("omega0", "zeta", "mu", "kstar", "f"))
    a_prime, gamma_prime, gamma_ss = st["a_prime"], st["gamma_prime"], st["gamma"]
    sigma_plus, sigma_minus, cubic_coeffs = (st["sigma_plus"], st["sigma_minus"],
                                             st["cubic_coeffs"])
    a_of_gamma, sigma_of_gamma = st["a_of_gamma"], st["sigma_of_gamma"]
    E_z, I_spr, V_spr, P_spr, I_ind, V_ind, P_ind, Pavg_spr, Pavg_ind = (
        pw[key] for key in ("E", "I_spr", "V_spr", "P_spr", "I_ind", "V_ind", "P_ind",
                            "Pavg_spr", "Pavg_ind"))
    mc = args(*MOTOR_CHAIN)
    amp_arg = Arg(Amp, "amplitude A of the first harmonic of the stroke, m", (0.001, 0.02),
                  "stroke_amplitude")
    m_eq_a = Arg(m_eq, "equivalent mass m_eq, kg", (10.0, 100.0), "equivalent_mass")
    c_eq_a = Arg(c_eq, "total damping c_eq, N·s/m", (50.0, 3000.0), "total_damping")
    kN_a = ARGS["kN"]
    Y_a = Arg(Yb, "base displacement amplitude Y, m", (0.001, 0.02), "base_amplitude")
    z0_a = Arg(z0, "displacement scale z0, m", (0.001, 0.05), "displacement_scale")
    A_ = ARGS
    common_ms = (A_["mu"], A_["f"], A_["kstar"])
    return [
        Kernel("cubic_stiffness", "Cubic stiffness k_N realised by the inductor (Table 5.1)",
               (A_["alpha_N"], ARG["load_resistance"]) + mc,
               (Output("cubic_stiffness", k_N, "k_N, N/m³"),), thesis="Table 5.1, eq. 123"),
        Kernel("nondimensional_parameters", "ω0, ζ and the scaled μ, k_N*, f (eqs. 84, 89-91)",
               (m_eq_a, c_eq_a, ARG["spring_constant"], kN_a, ARG["sprung_mass"], Y_a, z0_a,
                A_["epsilon"]),
               (Output("natural_frequency", omega0, "ω0 = √(k/m_eq), rad/s"),
                Output("damping_ratio", zeta, "ζ = c_eq/(2√(m_eq k)), 1"),
                Output("mu", mu_expr, "μ = ζ/ε, 1"),
                Output("cubic_stiffness", kstar_expr, "k_N* = k_N z0²/(k ε), 1"),
                Output("forcing", f_expr, "f = m Y/(m_eq z0 ε), 1")),
               thesis="eqs. 84, 89-91"),
        Kernel("modulation", "Right-hand sides of the slow flow a', γ' (multiple scales)",
               (A_["a"], A_["gamma"], A_["sigma"]) + common_ms,
               (Output("a_rate", a_prime, "da/dT1, 1"),
                Output("gamma_rate", gamma_prime, "dγ/dT1, rad")),
               thesis="eqs. 110-111"),
        Kernel("frequency_response", "The two detunings σ(a) of a steady amplitude a",
               (A_["a"],) + common_ms,
               (Output("sigma_plus", sigma_plus, "σ on the right branch, 1"),
                Output("sigma_minus", sigma_minus, "σ on the left branch, 1")),
               thesis="eq. 114",
               notes="Real only for a ≤ f/(2μ) (the peak amplitude)."),
        Kernel("amplitude_cubic", "Coefficients of the cubic in a² whose roots are the steady "
               "amplitudes at σ", (A_["sigma"],) + common_ms,
               tuple(Output(f"c{3 - i}", cf + 0 * sigma, f"coefficient of (a²)^{3 - i}, 1")
                     for i, cf in enumerate(cubic_coeffs)),
               thesis="eq. 114 squared"),
        Kernel("phase_response", "Detuning σ of a steady state with phase γ",
               (A_["gamma"],) + common_ms,
               (Output("sigma", sigma_of_gamma, "σ, 1"),
                Output("amplitude", a_of_gamma, "a = f sin γ/(2μ), 1")),
               thesis="eqs. 112, 115"),
        Kernel("steady_phase", "Phase γ of a steady state (a, σ) from eqs. 112-113",
               (A_["a"], A_["sigma"]) + common_ms,
               (Output("gamma", gamma_ss, "γ in (0, π), rad"),), thesis="eqs. 112-113"),
        Kernel("stability", "Jacobian determinant and trace at a steady state",
               (A_["a"], A_["sigma"], A_["mu"], A_["kstar"]),
               (Output("determinant", discriminant,
                       "det J = μ² + (σ − 3k a²/8)(σ − 9k a²/8); < 0: saddle (unstable)"),
                Output("trace", -2 * mu + 0 * a, "tr J = −2μ, 1")),
               thesis="eqs. 119-122"),
        Kernel("first_order_solution", "First-order multiple-scales solution u(t*)",
               (Arg(tt, "nondimensional time t* = ω0 t, 1", (0.0, 50.0), "time"),
                A_["a"], A_["gamma"], A_["epsilon"], A_["sigma"], A_["kstar"]),
               (Output("u", u_first, "u = z/z0, 1"),), thesis="eq. 118"),
        Kernel("electrical_response", "Current, voltage and power: physical spring vs inductor",
               (A_["z"], A_["zdot"], A_["alpha_N"], ARG["load_resistance"]) + mc,
               (Output("back_emf", E_z, "E_M, V"),
                Output("current_spring", I_spr, "I (physical spring), A"),
                Output("voltage_spring", V_spr, "V_load (physical spring), V"),
                Output("power_spring", P_spr, "P_inst (physical spring), W"),
                Output("current_inductor", I_ind, "I (synthesised inductor), A"),
                Output("voltage_inductor", V_ind, "V_load (synthesised inductor), V"),
                Output("power_inductor", P_ind, "P_inst (synthesised inductor), W")),
               thesis="Section 5.3 tables, eqs. 124-125"),
        Kernel("average_power", "Average power per cycle for z = A cos(ωt − γ)",
               (amp_arg, ARG["omega"], A_["alpha_N"], ARG["load_resistance"]) + mc,
               (Output("spring", Pavg_spr, "P_avg (physical spring), W"),
                Output("inductor", Pavg_ind, "P_avg (synthesised inductor), W")),
               thesis="eqs. 126-128"),
    ]


def _equations(circ, F_b, k_N, nd, ms, st, discriminant, u_first, pw):
    """The equations printed in the LaTeX appendix, with thesis numbers."""
    zeta, kstar_expr = nd["zeta"], nd["kstar"]
    a_prime, gamma_prime = st["a_prime"], st["gamma_prime"]
    sigma_plus, sigma_of_gamma = st["sigma_plus"], st["sigma_of_gamma"]
    P_ind, Pavg_ind, deficit = pw["P_ind"], pw["Pavg_ind"], pw["deficit"]
    Dm = sympy.Symbol("d", positive=True)
    to_d = {lead: 2 * sympy.pi * Dm}
    return [
        Equation("duffing:LN", "L_N(\\varphi)", circ["L_N"].subs(circ["flux_symbol"],
                 sympy.Symbol("varphi")), "76"),
        Equation("duffing:I", "I", circ["current"], "77",
                 "Flux taken as that of the back-EMF, as in the thesis."),
        Equation("duffing:Fb", "F_b", F_b.subs(to_d), "80"),
        Equation("duffing:kN", "k_N", k_N.subs(to_d), "Table 5.1"),
        Equation("duffing:zeta", "\\zeta", zeta, "84"),
        Equation("duffing:kstar", "k_N^*", kstar_expr, "89"),
        Equation("duffing:secular", "0", ms["secular"], "105",
                 "Coefficient of $e^{iT_0}$ at order $\\epsilon$ (A' written Aprime)."),
        Equation("duffing:aprime", "a'", a_prime, "110"),
        Equation("duffing:gammaprime", "\\gamma'", gamma_prime, "111"),
        Equation("duffing:sigma_a", "\\sigma", sigma_plus, "114", "and the − branch."),
        Equation("duffing:sigma_gamma", "\\sigma", sigma_of_gamma, "115"),
        Equation("duffing:det", "\\det J", discriminant, "122"),
        Equation("duffing:u", "u", u_first, "118"),
        Equation("duffing:Pind", "P_{inst}", P_ind.subs(to_d), "125"),
        Equation("duffing:Pavg", "P_{avg}", Pavg_ind.subs(to_d), "127-128"),
        Equation("duffing:deficit", "P_{spring} - P_{inductor}", deficit.subs(to_d), "128",
                 "The $z^3\\dot z$ term has zero mean over any periodic motion."),
    ]


def derive() -> Module:
    """The ``duffing`` module: inductor stiffness, multiple scales, Section 5.3 powers."""
    circ = inductor_circuit()
    F_b, _, zdd = damper_force_with_inductor()
    k_N = cubic_stiffness(circ, F_b, zdd)
    nd = nondimensional_motion()
    ms = multiple_scales()
    st = steady_state(ms)
    discriminant = stability(st)
    u_first = first_order_solution(ms)
    pw = spring_vs_inductor(circ)
    kernels = _kernels(k_N, nd, st, discriminant, u_first, pw)
    eqs = _equations(circ, F_b, k_N, nd, ms, st, discriminant, u_first, pw)
    return Module(
        name="duffing",
        title="Synthesised nonlinear inductor and Duffing suspension (thesis Ch. 5.2-5.3)",
        doc="Cubic stiffness from i_L = α_N φ³, multiple-scales analysis of primary resonance\n"
            "(modulation equations, frequency response, stability, first-order solution) and\n"
            "the power of a physical cubic spring vs the synthesised inductor.",
        kernels=kernels,
        equations=eqs,
    )
