"""Chapter 5.4: the piecewise-linear spring (second spring engaged beyond a clearance).

SymPy derives the least-squares fit of a cubic spring k_N x³ by the piecewise law
(eq. 130) on [0, x_max]: the normal equations for (k1, k2) at a given clearance and the
optimal clearance; the nondimensional equation of motion (eqs. 131-137); the method of
averaging (eqs. 138-152) with the integrals of the piecewise restoring force g3(φ) done
on hand-split ranges of φ with φ0 = asin(δ/a); the steady state (153-154), the
frequency-response quadratic in ω01² (155-160) with its admissibility (161-162), phase
(163), Jacobian and stability (164-167), and the harvested power (168-169).
"""

from __future__ import annotations

import sympy
from sympy import asin, cos, pi, sin, sqrt

from derivations.common import (ARG, R_int, R_load, args, c, eta_b, eta_g,
                                k_e, k_g, k_t, lead, m, omega)
from derivations.common import c_f, k, m_i, require
from derivations.models import rig
from derivations.models._nonlinear import (DEFLECTION, NonlinearSpring, equations_of_motion, t,
                                           time_scaled, with_springs)
from derivations.models.base import ROAD, Spring
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

_p = {"positive": True}
a, delta, zeta1, rho, w21, w = sympy.symbols("a delta zeta_1 rho omega_21 omega_01", **_p)
beta = sympy.Symbol("beta", real=True)
phi = sympy.Symbol("varphi", real=True)
phi0 = sympy.Symbol("varphi_0", positive=True)
k1, k2, xd, kN, xm = sympy.symbols("k_1 k_2 x_d k_N x_max", **_p)
m_eq, c_eq, Yb, Dl = sympy.symbols("m_eq c_eq Y Delta", **_p)

ARGS = {
    "a": Arg(a, "amplitude a of u = z/Y (engaged: a > δ), 1", (1.0, 3.0), "amplitude"),
    "delta": Arg(delta, "clearance ratio δ = Δ/Y, 1", (0.1, 0.9), "clearance_ratio"),
    "zeta1": Arg(zeta1, "damping ratio ζ1 = c_eq/(2√(m_eq k1)), 1", (0.02, 0.5),
                 "damping_ratio"),
    "rho": Arg(rho, "mass ratio ρ = m/m_eq, 1", (0.3, 1.0), "mass_ratio"),
    "w21": Arg(w21, "frequency ratio ω21 = ω2/ω1 = √(k2/k1), 1", (0.5, 3.0),
               "stiffness_frequency_ratio"),
    "w": Arg(w, "excitation frequency ratio ω01 = ω/ω1, 1", (0.3, 3.0), "frequency_ratio"),
    "beta": Arg(beta, "phase β of u = a sin(ω01 τ + β), rad", (-3.0, 0.0), "phase"),
    "kN": Arg(kN, "cubic stiffness k_N, N/m³", (1e5, 1e9), "cubic_stiffness"),
    "xm": Arg(xm, "largest displacement of the fit x_max, m", (0.005, 0.05),
              "maximum_displacement"),
    "xd": Arg(xd, "clearance x_d of the fit, m", (0.001, 0.004), "fit_clearance"),
    "k1": Arg(k1, "first spring stiffness k1, N/m", (5e3, 1e5), "first_stiffness"),
    "k2": Arg(k2, "second spring stiffness k2, N/m", (1e4, 5e5), "second_stiffness"),
    "m_eq": Arg(m_eq, "equivalent mass m_eq, kg", (10.0, 100.0), "equivalent_mass"),
    "c_eq": Arg(c_eq, "total damping c_eq, N·s/m", (50.0, 3000.0), "total_damping"),
    "Y": Arg(Yb, "base displacement amplitude Y, m", (0.001, 0.02), "base_amplitude"),
    "Delta": Arg(Dl, "clearance Δ of the second spring, m", (0.001, 0.01), "clearance"),
}


def piecewise_force(x, first, second, clearance):
    """g(x) of eq. 132 as a SymPy Piecewise (for integration only)."""
    return sympy.Piecewise(((first + second) * x - second * clearance, x >= clearance),
                           (first * x, x > -clearance),
                           ((first + second) * x + second * clearance, True))


# ------------------------------------------------------------------ least squares fit
def least_squares_fit():
    """Normal equations of min ∫_0^{x_max} (F_est − k_N x³)² dx (eq. 130).

    Returns
    -------
    dict
        ``k1``, ``k2`` at a given clearance x_d; ``ratio`` the optimal x_d/x_max (exact),
        ``kappa1``, ``kappa2`` the optimal k/(k_N x_max²) (exact), ``mse`` at given x_d.
    """
    x = sympy.Symbol("x", positive=True)
    err_in = (k1 * x - kN * x**3)**2
    err_out = ((k1 + k2) * x - k2 * xd - kN * x**3)**2
    mse = (sympy.integrate(err_in, (x, 0, xd)) + sympy.integrate(err_out, (x, xd, xm))) / xm
    sol = sympy.solve([mse.diff(k1), mse.diff(k2)], [k1, k2], dict=True)[0]
    sol = {key: sympy.factor(v) for key, v in sol.items()}
    # Scale-free: x = x_max s, x_d = r x_max, k = k_N x_max² κ.
    r = sympy.Symbol("r", positive=True)
    scale = {xd: r * xm}
    m_r = sympy.simplify(mse.subs(sol).subs(scale) / (kN**2 * xm**6))
    numer = sympy.numer(sympy.together(sympy.diff(m_r, r)))
    roots = [rt for rt in sympy.solve(numer, r) if rt.is_real and 0 < rt < 1]
    best = min(roots, key=lambda rt: m_r.subs(r, rt).evalf(30))
    require(sympy.diff(m_r, r, 2).subs(r, best).evalf() > 0)                  # a minimum
    kap1 = sympy.radsimp(sympy.simplify((sol[k1].subs(scale) / (kN * xm**2)).subs(r, best)))
    kap2 = sympy.radsimp(sympy.simplify((sol[k2].subs(scale) / (kN * xm**2)).subs(r, best)))
    return {"k1": sol[k1], "k2": sol[k2], "mse": mse, "ratio": sympy.radsimp(best),
            "kappa1": kap1, "kappa2": kap2, "mse_ratio": m_r, "r": r}


# ------------------------------------------------------------------------ averaging
def averaging():
    """The method of averaging on eq. 136, with g3(φ) integrated on split ranges.

    Returns
    -------
    dict
        ``a_rate``, ``beta_rate`` (averaged, eqs. 151-152, in a, β, φ0), ``raw_a``,
        ``raw_ab`` (eqs. 145-146 before averaging, with g2 as a symbol).
    """
    ap, abp, g2 = sympy.symbols("aprime abetaprime g_2")
    # u = a sin φ, u' = a ω cos φ (eqs. 138-141); u'' from differentiating u' (eq. 142)
    upp = ap * w * cos(phi) - a * w**2 * sin(phi) - abp * w * sin(phi)
    up = a * w * cos(phi)
    u = a * sin(phi)
    forcing = rho * w**2 * sin(phi - beta)                 # ρ ω01² sin(ω01 γ), ω01 γ = φ − β
    eom = sympy.Eq(upp + 2 * zeta1 * up + u + g2, forcing)                   # eq. 136/143
    constraint = sympy.Eq(ap * sin(phi) + abp * cos(phi), 0)                  # eq. 141
    sol = sympy.solve([eom, constraint], [ap, abp], dict=True)[0]
    raw_a = sympy.expand(sympy.simplify(sol[ap]))                             # eq. 145
    raw_ab = sympy.expand(sympy.simplify(sol[abp]))                           # eq. 146
    # Average over φ ∈ [0, 2π]; g2(u(φ)) = g3(φ) of eq. 149 on the ranges split by hand.
    ranges = [(0, phi0, 0),
              (phi0, pi - phi0, w21**2 * a * (sin(phi) - sin(phi0))),
              (pi - phi0, pi + phi0, 0),
              (pi + phi0, 2 * pi - phi0, w21**2 * a * (sin(phi) + sin(phi0))),
              (2 * pi - phi0, 2 * pi, 0)]

    def avg(expr):
        total = 0
        for lo, hi, g3 in ranges:
            total += sympy.integrate(sympy.expand(expr.subs(g2, g3)), (phi, lo, hi))
        return sympy.simplify(sympy.expand_trig(sympy.expand(total / (2 * pi))))
    return {"a_rate": avg(raw_a), "ab_rate": avg(raw_ab), "raw_a": raw_a, "raw_ab": raw_ab,
            "g2": g2}


def response(av):
    """Steady state (153-154), response quadratic in ω01² (155-161) and phase (163).

    Checks the averaged flow against the printed eqs. 151-152 and the quadratic's
    coefficients against the printed H1..H5 (up to a common factor).
    """
    a_rate, ab_rate = av["a_rate"], av["ab_rate"]
    printed_151 = -(zeta1 * a + rho * w * sin(beta) / 2)
    printed_152 = (-(a / w * (w**2 - 1) + rho * w * cos(beta)) / 2
                   + w21**2 * a / (2 * pi * w) * (pi - 2 * phi0 - sin(2 * phi0)))
    require(sympy.simplify(a_rate - printed_151) == 0)
    require(sympy.simplify(sympy.expand_trig(ab_rate - printed_152)) == 0)
    # φ0 = asin(δ/a): sin φ0 = δ/a, cos φ0 = √(1 − δ²/a²) (eq. 150)
    on_a = {phi0: asin(delta / a)}
    a_rate_d = a_rate.subs(on_a)
    beta_rate_d = sympy.expand((ab_rate / a).subs(on_a))
    # Steady state (153-154)
    sb, cb = sympy.symbols("s_beta c_beta", real=True)
    ss = sympy.solve([a_rate.subs(sin(beta), sb),
                      sympy.expand_trig(ab_rate).subs(cos(beta), cb)], [sb, cb], dict=True)[0]
    # Squaring and adding: a quadratic in W = ω01² (155-160)
    W = sympy.Symbol("W", positive=True)
    quad = sympy.numer(sympy.together(sympy.expand(ss[sb]**2 + ss[cb]**2 - 1)))
    quad = sympy.expand(sympy.expand_trig(quad).subs(w, sqrt(W)))
    quad = sympy.expand(quad.subs(sin(phi0), delta / a))
    poly = sympy.Poly(quad, W)
    require(poly.degree() == 2)
    C2, C1, C0 = poly.all_coeffs()
    H1 = pi * w21**2 + pi - 2 * w21**2 * phi0                                 # printed 156
    H2 = -2 * delta * w21**2 * cos(phi0)                                      # printed 157
    H3 = (a**2 - rho**2) * pi**2                                              # printed 158
    H4 = (4 * zeta1**2 * pi**2 - 2 * pi * H1) * a**2 - 2 * pi * H2 * a        # printed 159
    H5 = (a * H1 + H2)**2                                                     # printed 160
    # The quadratic is fixed up to a common factor: compare the ratios with the print.
    scale = sympy.simplify(C2 / H3)

    def same(expr, printed):
        diff = sympy.expand(expr - scale * printed).subs(cos(phi0), sqrt(1 - delta**2 / a**2))
        return sympy.simplify(diff) == 0
    require(same(C2, H3) and same(C1, H4) and same(C0, H5))
    H = {n: sympy.simplify(h.subs(on_a)) for n, h in
         (("H1", H1), ("H2", H2), ("H3", H3), ("H4", H4), ("H5", H5))}
    disc = H["H4"]**2 - 4 * H["H3"] * H["H5"]                                 # eq. 161
    # Phase (163) with the quadrant: sin β and cos β from 153-154 (sin β < 0)
    beta_ss = sympy.atan2(ss[sb], ss[cb]).subs(on_a)
    printed_tan = 2 * zeta1 * a * pi * w / (a * pi * w**2 - a * H1 - H2)
    require(sympy.simplify(sympy.expand_trig((ss[sb] / ss[cb]).subs(sin(phi0), delta / a)
                                             - printed_tan).subs(
         cos(phi0), sqrt(1 - delta**2 / a**2))) == 0)
    return {"on_a": on_a, "a_rate": a_rate_d, "beta_rate": beta_rate_d, "ss": ss, "sb": sb,
            "cb": cb, "W": W, "quad": quad, "scale": scale, "H": H, "H3": H3, "H4": H4,
            "H1": H1, "H2": H2, "disc": disc, "beta": beta_ss}


def stability(r):
    """Jacobian of the averaged flow at an engaged steady state (164-166), det J (167)."""
    a_rate_d, beta_rate_d, ss, sb, cb, on_a = (r["a_rate"], r["beta_rate"], r["ss"], r["sb"],
                                               r["cb"], r["on_a"])
    # differentiate the averaged flow with φ0(a) = asin(δ/a)
    Jac = sympy.Matrix([[a_rate_d.diff(a), a_rate_d.diff(beta)],
                        [beta_rate_d.diff(a), beta_rate_d.diff(beta)]])
    at_ss = {sin(beta): ss[sb].subs(on_a), cos(beta): ss[cb].subs(on_a)}
    Jss = Jac.subs(at_ss).applyfunc(lambda e: sympy.simplify(e))
    s_ = delta / a
    p_pr = (-(w21**2 + 1) / (2 * w) + w / 2
            + w21**2 / (pi * w) * (asin(s_) + s_ * sqrt(1 - s_**2)))         # printed 165
    q_pr = w21**2 / (pi * w) * (-s_ / sqrt(1 - s_**2) - s_ * sqrt(1 - s_**2)
                               + s_**3 / sqrt(1 - s_**2))                     # printed 166
    printed_J = sympy.Matrix([[-zeta1, a * p_pr], [-(p_pr + q_pr) / a, -zeta1]])
    jdiff = (Jss - printed_J).applyfunc(sympy.simplify)
    require(jdiff == sympy.zeros(2, 2))
    det_J = sympy.simplify(Jss.det())
    require(sympy.simplify(det_J - (zeta1**2 + p_pr * (p_pr + q_pr))) == 0)     # eq. 167
    trace_J = sympy.simplify(Jss.trace())
    return {"p": p_pr, "q": q_pr, "det": det_J, "trace": trace_J}


def free_response(r):
    """Amplitude and phase of the free (linear) response a < δ: g3 ≡ 0 (φ0 = π/2)."""
    ss, sb, cb = r["ss"], r["sb"], r["cb"]
    lin_sin = ss[sb]
    a_lin = rho * w**2 / sqrt((1 - w**2)**2 + (2 * zeta1 * w)**2)
    require(sympy.simplify(sympy.expand_trig(
         (ss[sb]**2 + ss[cb]**2 - 1).subs(phi0, pi / 2).subs(a, a_lin))) == 0)
    beta_lin = sympy.atan2(lin_sin, ss[cb].subs(phi0, pi / 2))

    return {"amplitude": a_lin, "phase": beta_lin.subs(a, a_lin)}


def piecewise_spring_rig():
    """The thesis rig (:mod:`derivations.models.rig`) with its spring k replaced by the
    piecewise-linear spring g(z) of eq. 132 (k1, and k2 beyond the clearance ±Δ)."""
    spring = NonlinearSpring("body", ROAD, piecewise_force(DEFLECTION, k1, k2, Dl))
    return with_springs(rig.MODEL, spring, replacing=(Spring("body", ROAD, k),),
                        parameters=(ARGS["k1"], ARGS["k2"], ARGS["Delta"]),
                        name="rig_piecewise_spring")


def _branch(force, deflection, at):
    """The branch of the Piecewise ``force`` that holds at the deflection ``at``."""
    for expr, cond in force.args:
        if cond.subs(deflection, at) == sympy.true:
            return expr
    raise ValueError(f"no branch of {force} holds at {at}")


def stroke_equation():
    """The rig's equation of motion with the piecewise spring, in the stroke z(t) = x − y.

    Newton's law of the model's mass without control force, with m_eq = m + m' and
    c_eq = c_f + c: m_eq z̈ + c_eq ż + g(z) + m ÿ = 0 (eq. 131), N.

    Returns
    -------
    residual : sympy.Expr
        The left-hand side, N.
    stroke, road : sympy.Expr
        z(t) and y(t), m.
    spring : NonlinearSpring
        The model's piecewise spring (force g(z), N).
    """
    model = piecewise_spring_rig()
    eom = equations_of_motion(model)
    stroke = sympy.Function("z")(t)
    residual = eom.relative("body", ROAD, stroke)[0]
    residual = residual.subs({u: 0 for u in eom.controls.values()})
    residual = sympy.expand(residual.subs({m_i: m_eq - m, c: c_eq - c_f}))
    return residual, stroke, eom.road, model.springs[0]


def nondimensional_motion():
    """ω1, ζ1, ρ of eqs. 131-137 from the rig model's equation of motion with the piecewise
    spring, and the middle branch of g1."""
    om = sympy.Symbol("omega", positive=True)
    tau = sympy.Symbol("tau", positive=True)
    uf = sympy.Function("u")(tau)
    w1 = sqrt(k1 / m_eq)
    residual, stroke, road, spring = stroke_equation()
    g = sympy.expand(spring.force_at(stroke))
    require(not sympy.expand(residual - g).has(sympy.Piecewise),
            "the spring force enters the equation of motion once, additively")
    # The free range |z| < Δ (the middle branch of g), y = Y sin ωt and z = Y u(ω1 t)
    free = residual - g + _branch(g, stroke, 0)
    eom_free = time_scaled(free.subs(road, Yb * sin(om * t)).doit(), stroke, Yb, w1,
                           sympy.Function("u"), tau)
    zt = Yb * uf
    by_hand = (m_eq * w1**2 * zt.diff(tau, 2) + c_eq * w1 * zt.diff(tau) + k1 * zt
               - m * Yb * om**2 * sin(om / w1 * tau))      # −m ÿ with y = Y sin ωt
    require(sympy.expand(eom_free - by_hand) == 0,
            "the rig model with the piecewise spring gives eq. 131 in the free range")
    nd = sympy.expand(eom_free / (m_eq * w1**2 * Yb))
    zeta1_expr = sympy.simplify(nd.coeff(uf.diff(tau)) / 2)
    rho_expr = sympy.simplify(nd.coeff(sin(om / w1 * tau)) / -(om / w1)**2)
    require(sympy.simplify(zeta1_expr - c_eq / (2 * sqrt(m_eq * k1))) == 0)
    require(sympy.simplify(rho_expr - m / m_eq) == 0)
    # Second spring (engaged branch minus the free one): k2 (z − Δ)/(m_eq ω1² Y) = ω21² (u − δ)
    z = spring.deflection
    g2 = _branch(spring.force, z, 2 * Dl) - _branch(spring.force, z, 0)
    g2_nd = sympy.simplify(g2.subs(z, Yb * uf) / (m_eq * w1**2 * Yb))
    require(sympy.simplify(g2_nd - (k2 / k1) * (uf - Dl / Yb)) == 0)                # eq. 137
    # middle branch of g1 (eq. 134): g(z)/m_eq for |z| < Δ is k1 z/m_eq = ω1² z
    g1_mid = sympy.simplify(_branch(spring.force, z, 0) / m_eq)
    return {"w1": w1, "zeta1": zeta1_expr, "rho": rho_expr, "g1_mid": g1_mid}


def harvested_power():
    """P = I² R_load averaged over z = Y a sin(ωt + β) (168) and P̂ = P/(ωY)² (169), W and
    N·s/m; checked against the printed eq. 168 (equal times k_e/k_t)."""
    d = lead / (2 * pi)
    zdot = sympy.Symbol("zdot", real=True)
    current = k_e * k_g * eta_g * zdot / ((R_int + R_load) * d * eta_b)
    c_of_R = k_e * k_t * k_g**2 * eta_g**2 / ((R_int + R_load) * d**2 * eta_b**2)
    R_of_c = sympy.solve(sympy.Eq(c, c_of_R), R_load)[0]
    p_inst = (current**2 * R_load).subs(R_load, R_of_c)
    ts = sympy.Symbol("s", real=True)
    zdot_t = Yb * a * omega * cos(ts)
    p_avg = sympy.simplify(sympy.integrate(p_inst.subs(zdot, zdot_t), (ts, 0, 2 * pi))
                           / (2 * pi))
    printed_168 = (c - c**2 * d**2 * eta_b**2 * R_int / (k_e * k_t * k_g**2 * eta_g**2)) / 2 \
        * omega**2 * Yb**2 * a**2
    ratio_168 = sympy.simplify(p_avg / printed_168)
    require(sympy.simplify(ratio_168 - k_e / k_t) == 0)      # agrees when k_e = k_t
    p_hat = sympy.simplify(p_avg / (omega * Yb)**2)         # eq. 169
    return {"power": p_avg, "normalised": p_hat}


def _kernels(fit, av, r, st, free, motion, pw):
    """The generated kernels of the module (eqs. 130-169)."""
    a_rate, ab_rate = av["a_rate"], av["ab_rate"]
    quad, W, scale, H, disc = r["quad"], r["W"], r["scale"], r["H"], r["disc"]
    A_ = ARGS
    nd_args = (A_["zeta1"], A_["rho"], A_["w21"])
    return [
        Kernel("least_squares_fit", "Piecewise fit (k1, k2, x_d) of k_N x³ on [0, x_max]",
               (A_["kN"], A_["xm"]),
               (Output("first_stiffness", fit["kappa1"] * kN * xm**2, "k1, N/m"),
                Output("second_stiffness", fit["kappa2"] * kN * xm**2, "k2, N/m"),
                Output("clearance", fit["ratio"] * xm, "x_d, m")),
               thesis="eq. 130",
               notes="Minimises the mean-square force error on [0, x_max] over k1, k2, x_d."),
        Kernel("fit_at_clearance", "Least-squares (k1, k2) of k_N x³ at a fixed clearance",
               (A_["kN"], A_["xm"], A_["xd"]),
               (Output("first_stiffness", fit["k1"], "k1, N/m"),
                Output("second_stiffness", fit["k2"], "k2, N/m"),
                Output("mean_square_error", fit["mse"].subs({k1: fit["k1"], k2: fit["k2"]}),
                       "mean of (F_est − k_N x³)² over [0, x_max], N²")),
               thesis="eq. 130"),
        Kernel("nondimensional_parameters", "ζ1, ρ, ω1, ω21, δ of eqs. 134-137",
               (ARG["sprung_mass"], A_["m_eq"], A_["c_eq"], A_["k1"], A_["k2"], A_["Y"],
                A_["Delta"]),
               (Output("natural_frequency", motion["w1"], "ω1 = √(k1/m_eq), rad/s"),
                Output("damping_ratio", motion["zeta1"], "ζ1, 1"),
                Output("mass_ratio", motion["rho"], "ρ = m/m_eq, 1"),
                Output("stiffness_frequency_ratio", sqrt(k2 / k1), "ω21 = √(k2/k1), 1"),
                Output("clearance_ratio", Dl / Yb, "δ = Δ/Y, 1")),
               thesis="eqs. 134-137"),
        Kernel("averaged_flow", "Averaged slow flow a', β' with the spring engaged (a > δ)",
               (A_["a"], A_["beta"], A_["w"], A_["delta"]) + nd_args,
               (Output("a_rate", r["a_rate"], "da/dτ, 1"),
                Output("beta_rate", r["beta_rate"], "dβ/dτ, rad")),
               thesis="eqs. 151-152"),
        Kernel("linear_flow", "Averaged slow flow a', β' in the free range (a ≤ δ)",
               (A_["a"], A_["beta"], A_["w"]) + nd_args,
               (Output("a_rate", a_rate.subs(phi0, pi / 2), "da/dτ, 1"),
                Output("beta_rate", sympy.expand(ab_rate.subs(phi0, pi / 2) / a),
                       "dβ/dτ, rad")),
               thesis="eqs. 151-152 with φ0 = π/2"),
        Kernel("response_coefficients", "H1..H5 and the discriminant of the response quadratic",
               (A_["a"], A_["delta"]) + nd_args,
               tuple(Output(n, H[n] + 0 * a, f"{n} (eq. {156 + i}), 1")
                     for i, n in enumerate(("H1", "H2", "H3", "H4", "H5")))
               + (Output("discriminant", disc, "H4² − 4 H3 H5 (≥ 0: real roots), 1"),),
               thesis="eqs. 155-161",
               notes="ω01² = (−H4 ± √(H4² − 4H3H5))/(2H3); admissible when positive."),
        Kernel("amplitude_residual", "Squared-sum residual of eqs. 153-154 at (a, ω01)",
               (A_["a"], A_["w"], A_["delta"]) + nd_args,
               (Output("residual", sympy.expand(quad.subs(W, w**2)).subs(
                   cos(phi0), sqrt(1 - delta**2 / a**2)).subs(phi0, asin(delta / a)) / scale,
                       "H3 ω01⁴ + H4 ω01² + H5, 1"),),
               thesis="eq. 155"),
        Kernel("linear_amplitude", "Amplitude and phase of the free (linear) response",
               (A_["w"], A_["zeta1"], A_["rho"]),
               (Output("amplitude", free["amplitude"], "a = ρω01²/√((1−ω01²)² + (2ζ1ω01)²), 1"),
                Output("phase", free["phase"], "β, rad")),
               thesis="eq. 155 with φ0 = π/2"),
        Kernel("steady_phase", "Phase β of an engaged steady state (quadrant-correct)",
               (A_["a"], A_["w"], A_["delta"]) + nd_args,
               (Output("phase", r["beta"], "β in (−π, 0), rad"),), thesis="eq. 163"),
        Kernel("stability", "Jacobian p, q, determinant and trace at an engaged steady state",
               (A_["a"], A_["w"], A_["delta"], A_["zeta1"], A_["w21"]),
               (Output("p", st["p"], "p (eq. 165), 1"), Output("q", st["q"], "q (eq. 166), 1"),
                Output("determinant", st["det"], "det J = ζ1² + p(p + q); < 0 unstable, 1"),
                Output("trace", st["trace"] + 0 * a, "tr J = −2ζ1, 1")),
               thesis="eqs. 164-167"),
        Kernel("average_power", "Average harvested power and its normalisation by (ωY)²",
               (ARG["electrical_damping"],) + args("internal_resistance", "back_emf_constant",
                                                    "torque_constant", "gear_ratio",
                                                    "gearhead_efficiency", "screw_lead",
                                                    "screw_efficiency", "omega")
               + (A_["Y"], Arg(a, "amplitude a = |z|/Y, 1", (0.1, 3.0), "amplitude")),
               (Output("power", pw["power"], "P_avg, W"),
                Output("normalised_power", pw["normalised"], "P̂_avg = P_avg/(ωY)², N·s/m")),
               thesis="eqs. 168-169"),
    ]


def _equations(fit, av, r, st, motion, pw):
    """The equations printed in the LaTeX appendix, with thesis numbers."""
    ss, sb, cb = r["ss"], r["sb"], r["cb"]
    return [
        Equation("piecewise:fit_k1", "k_1", fit["k1"], "130", "Least squares at clearance x_d."),
        Equation("piecewise:fit_k2", "k_2", fit["k2"], "130"),
        Equation("piecewise:fit_ratio", "x_d/x_{max}", fit["ratio"], "130",
                 "Optimal clearance ratio (root of dMSE/dx_d = 0)."),
        Equation("piecewise:g1mid", "g_1(z),\\ |z|<\\Delta", motion["g1_mid"] * 1, "134",
                 "Printed as $\\omega_{12}^2 z$; the middle branch is $\\omega_1^2 z$."),
        Equation("piecewise:zeta1", "\\zeta_1", motion["zeta1"], "134"),
        Equation("piecewise:aprime_raw", "a'", av["raw_a"], "145"),
        Equation("piecewise:aprime", "a'", av["a_rate"], "151"),
        Equation("piecewise:abetaprime", "a\\beta'", av["ab_rate"], "152"),
        Equation("piecewise:H3", "H_3", r["H3"], "158"),
        Equation("piecewise:H4", "H_4", r["H4"], "159"),
        Equation("piecewise:phase", "\\beta", sympy.atan2(ss[sb], ss[cb]), "163",
                 "atan2 keeps the quadrant; sin β < 0."),
        Equation("piecewise:det", "\\det J", st["det"], "167"),
        Equation("piecewise:power", "P_{avg}", pw["power"], "168",
                 "Equals the printed form times $k_e/k_t$ (identical when $k_e = k_t$)."),
    ]


def derive() -> Module:
    """The ``piecewise`` module: fit, averaging, response, stability and power kernels."""
    fit = least_squares_fit()
    av = averaging()
    r = response(av)
    st = stability(r)
    free = free_response(r)
    motion = nondimensional_motion()
    pw = harvested_power()
    kernels = _kernels(fit, av, r, st, free, motion, pw)
    eqs = _equations(fit, av, r, st, motion, pw)
    return Module(
        name="piecewise",
        title="Piecewise-linear spring: fit, averaging, response, stability, power (Ch. 5.4)",
        doc="Least-squares piecewise fit of a cubic spring, method of averaging on the\n"
            "piecewise-linear oscillator, frequency response, phase, stability and power.",
        kernels=kernels,
        equations=eqs,
        constants={"OPTIMAL_CLEARANCE_RATIO": (float(fit["ratio"]),
                                               "x_d/x_max of the least-squares fit, 1")},
    )
