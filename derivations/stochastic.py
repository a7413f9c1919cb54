"""Chapter 4: comfort, power and rattle space on ISO 8608 random roads, optimal damping.

Chain (from the rig model's transfer functions, ``derivations.models.rig.transfer_functions``,
checked against the Laplace transform of the equation of motion):

* road: displacement PSD ``G_d(n) = G_d(n0) (n/n0)^-2`` (n0 = 0.1 cycle/m, w = 2), so the
  road velocity ẏ is white with one-sided PSD ``2π G0 V`` per rad/s (eq. 46,
  ``G0 = G_d(n0) n0²``); ``Y(s) = ẏ(s)/s``;
* tire footprint: ``H_T = ω_c/(s + ω_c)``, ``ω_c = 0.8 π V / W`` (eq. 47);
* comfort weighting: the thesis' second-order filter (eq. 49);
* responses: absolute acceleration ``H_a = s² X/Y`` (eq. 48), relative velocity
  ``H_v = s Z/Y`` (eq. 61), relative displacement ``Z/Y``.

Each response to ẏ is a rational ``B(s)/A(s)``; its variance is
``∫_0^∞ |B/A|² 2πG0V dω = π G0 V I_n`` with ``I_n = ∫_{-∞}^{∞} |B(iω)/A(iω)|² dω``
from ``derivations.spectral``. (The thesis normalises with ``1/(2π)∫_{-∞}^{∞}`` instead,
which is smaller by the factor π; see the errata of the report.)

Optimal damping: ``E_P = c_h(c) E[ż²]`` with ``c_h`` from ``derivations.damper``;
``∂E_P/∂c = 0`` is cleared of its positive denominator and of positive factors, leaving
a quartic in c whose coefficients are generated; its roots come from Ferrari's method in
complex arithmetic at run time (``symsusp.core.polyroots``). The same is done for
``∂E[a²]/∂c = 0`` (comfort), whose polynomial is solved by a batched companion-matrix
eigenvalue solve at run time.
"""

from __future__ import annotations

import functools

import sympy
from sympy import Rational
from sympy.polys.polyerrors import CoercionFailed, PolynomialError
from sympy.polys.polyutils import _sort_gens
from sympy.polys.rings import ring

from derivations import damper, spectral
from derivations.models import rig as rig_model
from derivations.common import MOTOR_CHAIN, args, c, c_f, k, m, m_i
from derivations.common import require
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

s = sympy.Symbol("s")
V = sympy.Symbol("V", positive=True)          # speed, m/s
G_d = sympy.Symbol("G_d", positive=True)      # G_d(n0), m³
W = sympy.Symbol("W", positive=True)          # footprint length, m
REFERENCE_SPATIAL_FREQUENCY = Rational(1, 10)  # n0, cycle/m
omega_c = Rational(4, 5) * sympy.pi * V / W    # eq. 47
G0 = G_d * REFERENCE_SPATIAL_FREQUENCY**2      # eq. 45 with w = 2, m

# Thesis eq. 49 (Zuo & Nayfeh 2003 fit of ISO 2631-1), kept exact.
FILTER_NUM = (Rational("546.1"), Rational("86.51"))          # ascending powers of s
FILTER_DEN = (Rational(1892), Rational("82.17"), Rational(1))
H_weight = (FILTER_NUM[0] + FILTER_NUM[1] * s) / (FILTER_DEN[0] + FILTER_DEN[1] * s + s**2)
H_tire = omega_c / (s + omega_c)

ARGS_SPEED = Arg(V, "vehicle speed V, m/s", (10 / 3.6, 150 / 3.6), "speed")
ARGS_ROUGH = Arg(G_d, "road roughness G_d(n0) at n0 = 0.1 cycle/m, m³", (4e-6, 5e-4),
                 "road_roughness")
ARGS_FOOT = Arg(W, "tire footprint length W, m", (0.05, 0.5), "footprint")
MECH = args("spring_constant", "electrical_damping", "sprung_mass", "inherent_damping",
            "inertance")
MECH_NO_C = args("spring_constant", "sprung_mass", "inherent_damping", "inertance")
ARG_K, ARG_CF = args("spring_constant", "inherent_damping")


@functools.cache
def _damper_module():
    """``damper.derive()`` once per process: the c(R_load) and c_h(c) laws used twice here."""
    return damper.derive()


def responses():
    """Transfer functions from the road velocity ẏ to each response (rational in s)."""
    tf = rig_model.transfer_functions()
    H_a = sympy.factor(s**2 * tf["x"])          # eq. 48 (to the road displacement)
    H_v = sympy.factor(s * tf["z"])             # eq. 61
    H_z = sympy.factor(tf["z"])
    per_velocity = {
        "acceleration_weighted": H_a / s * H_tire * H_weight,
        "acceleration": H_a / s * H_tire,
        "relative_velocity": H_v / s * H_tire,
        "relative_displacement": H_z / s * H_tire,
    }
    return {"H_a": H_a, "H_v": H_v, "H_z": H_z}, per_velocity


def coefficients(H):
    """Ascending numerator and denominator coefficients of a rational function of s."""
    num, den = sympy.fraction(sympy.cancel(sympy.together(H)))
    num_p, den_p = sympy.Poly(num, s), sympy.Poly(den, s)
    lead = den_p.LC()
    den_c = [sympy.factor(den_p.coeff_monomial(s**i) / lead) for i in range(den_p.degree() + 1)]
    num_c = [sympy.factor(num_p.coeff_monomial(s**i) / lead) for i in range(num_p.degree() + 1)]
    return num_c, den_c


def variance(H, cache):
    """π G0 V ∫|H(iω)|² dω: the variance of the response to ẏ (H from ẏ), in SI units."""
    num_c, den_c = coefficients(H)
    n = len(den_c) - 1
    # Not strictly proper (e.g. the unweighted acceleration with m' > 0): infinite variance.
    require(len(num_c) <= n, "response is not strictly proper: its variance is infinite")
    if n not in cache:
        cache[n] = spectral.integral_by_partial_fractions(n)[0]
    a, b = spectral.coefficient_symbols(n)
    num_c = num_c + [0] * (n - len(num_c))
    subs = dict(zip(a, den_c)) | dict(zip(b, num_c))
    return sympy.pi * G0 * V * cache[n].xreplace(subs), num_c, den_c


def _poly_over_the_rest(expr, variable):
    """``sympy.Poly(expr, variable)``: the same polynomial over ZZ[the other symbols and
    π], converted through a sparse polynomial ring in all of them (the domain's generators
    in SymPy's own order) and those then moved into the domain. ``Poly(expr, variable)``
    expands ``expr`` in that domain itself: 8.9 s against 0.07 s on the power-optimum
    derivative, the largest step of ``make derive``. Anything the ring cannot hold
    (another constant, a non-polynomial term) takes SymPy's own construction.
    """
    rest = _sort_gens(list(expr.free_symbols - {variable})
                      + sorted(expr.atoms(sympy.NumberSymbol), key=str))
    try:
        R, *_ = ring([variable, *rest], sympy.ZZ)
        terms = R(expr).to_dict()
    except (CoercionFailed, PolynomialError, ValueError):
        return sympy.Poly(expr, variable)
    if not rest:
        return sympy.Poly.from_dict(terms, variable, domain=sympy.ZZ)
    return sympy.Poly.from_dict(terms, variable, *rest, domain=sympy.ZZ).eject(*rest)


def _strip_positive_factors(expr, variable):
    """Sign-preserving polynomial part of ``expr`` in ``variable``.

    Factors free of ``variable`` must be positive (checked with SymPy's assumptions);
    they, and the sign of the numeric coefficient, are removed.

    As a polynomial in ``variable`` over the polynomials in the other symbols, ``expr``
    is its content (free of ``variable``) times its primitive part (the product of the
    factors that contain ``variable``, what ``factor_list(expr)`` would give). Only the
    small content is factored to check its factors' signs; the primitive part, whose
    irreducibility does not matter here, is never factored (that was most of the
    derivation's run time).
    """
    content, primitive = _poly_over_the_rest(expr, variable).primitive()
    coeff, factors = sympy.factor_list(primitive.domain.to_sympy(content))
    for f, mult in factors:
        require(not f.has(variable), detail=f)
        require(f.is_positive or mult % 2 == 0, detail=f)
    sign = sympy.Integer(1) if coeff > 0 else sympy.Integer(-1)
    return sympy.Poly(sympy.expand(sign * primitive.as_expr()), variable)


def optimum_polynomial(objective, variable):
    """Polynomial with the sign of ∂objective/∂variable (positive denominator removed)."""
    num, den = sympy.fraction(sympy.together(sympy.diff(objective, variable)))
    coeff, factors = sympy.factor_list(den)
    require(coeff > 0)
    for f, mult in factors:   # every factor positive for positive parameters, or squared
        require(mult % 2 == 0 or f.is_positive, detail=f)
    return _strip_positive_factors(num, variable)


def rational_in(expr, variable):
    """Numerator and denominator coefficient lists (ascending) of expr as a rational
    function of ``variable``, the denominator's leading coefficient scaled to be free of
    numeric factors."""
    num, den = sympy.fraction(sympy.together(expr))
    N = sympy.Poly(sympy.expand(num), variable)
    D = sympy.Poly(sympy.expand(den), variable)
    return ([N.coeff_monomial(variable**i) for i in range(N.degree() + 1)],
            [D.coeff_monomial(variable**i) for i in range(D.degree() + 1)])


def power_optimum_monic(c_h, E_v2):
    """The power-optimum quartic in x = c/c_max, monic, in terms of k, m_eq, c_f, ω_c, c_max.

    R_int is eliminated through c_max (the damping at R_load = 0) and V through ω_c, so
    the coefficients need only five inputs; the positive factor k_e/k_t of c_h drops out.
    """
    wc, cmax, meq_s = sympy.symbols("omega_c c_max m_eq", positive=True)
    x = sympy.Symbol("x", positive=True)
    from derivations.common import R_int, R_load
    c_expr = _damper_module().kernel("electrical_damping").outputs[0].expr
    r_int_of_cmax = sympy.solve(sympy.Eq(c_expr.subs(R_load, 0), cmax), R_int)[0]
    ep = (c_h * E_v2).subs(R_int, r_int_of_cmax).subs(V, 5 * wc * W / (4 * sympy.pi))
    ep = ep.subs(m, meq_s - m_i)      # E[ż²] carries m² as a positive factor only
    poly = optimum_polynomial(ep.subs(c, x * cmax), x)
    require(poly.degree() == 4)
    lead = poly.coeff_monomial(x**4)
    require((-lead).is_positive, detail=lead)          # the maximiser is where the monic form rises
    coeffs = [sympy.factor(sympy.cancel(poly.coeff_monomial(x**i) / lead)) for i in range(4)]
    require(not any(co.has(m_i) or co.has(W) for co in coeffs), detail=coeffs)
    return coeffs, (wc, cmax, meq_s)


def power_optimum_reduced(monic, syms):
    """The monic power-optimum quartic in the dimensionless a = (c_f + k/ω_c)/c_max,
    b = m_eq ω_c/c_max and φ = c_f/c_max: a polynomial in (a, b, φ).

    The five inputs of :func:`power_optimum_monic` enter only through these three
    numbers, so a point costs a handful of multiplications before the root solve.
    """
    wc, cmax, meq_s = syms
    a, b, phi = sympy.symbols("a b phi", positive=True)
    subs = {k: (a * cmax - c_f) * wc, meq_s: b * cmax / wc}
    reduced = []
    for co in monic:
        e = sympy.expand(sympy.cancel(co.subs(subs).subs(c_f, phi * cmax)))
        require(not e.has(wc) and not e.has(cmax), detail=e)
        sympy.Poly(e, a, b, phi)   # raises PolynomialError unless polynomial in a, b, φ
        reduced.append(sympy.factor(e))
    return reduced, (a, b, phi)


def resolvent_root_polynomial(reduced):
    """g with g² = (p/6)² + r/3 (p, r of the quartic depressed by x = y - e3/4).

    The depressed resolvent cubic of Ferrari's method, τ³ - 3g²τ - 2Q, has its linear
    coefficient an exact negative square: g is a polynomial in (a, b, φ), so the run time
    gets it from the same small matrix product as the e_i, free of the cancellation of
    p²/36 + r/3.
    """
    e0, e1, e2, e3 = reduced
    p = e2 - Rational(3, 8) * e3**2
    r = e0 - e1 * e3 / 4 + e2 * e3**2 / 16 - Rational(3, 256) * e3**4
    g_squared = sympy.factor(sympy.expand(p**2 / 36 + r / 3))
    coeff, factors = sympy.factor_list(g_squared)
    require(coeff > 0 and len(factors) == 1 and factors[0][1] == 2, detail=(coeff, factors))
    g = sympy.sqrt(coeff) * factors[0][0]
    require(sympy.expand(g**2 - g_squared) == 0)
    return g


def monomial_table(polys, variables):
    """Monomials (exponent tuples, descending) shared by ``polys`` and the table of
    coefficients [poly][monomial] (expressions in the remaining symbols)."""
    ps = [sympy.Poly(sympy.expand(e), *variables) for e in polys]
    monomials = sorted({mono for p in ps for mono in p.monoms()}, reverse=True)
    return monomials, [[p.coeff_monomial(mono) for mono in monomials] for p in ps]


def bivariate_coefficients(coeffs_in_c):
    """Coefficient table [i][j] of c^i k^j for a list of coefficients of c^i (polynomial
    in k)."""
    table = []
    for co in coeffs_in_c:
        poly = sympy.Poly(sympy.expand(co), k)     # raises PolynomialError unless polynomial
        table.append([poly.coeff_monomial(k**j) for j in range(max(poly.degree(), 0) + 1)])
    return table


def printed_coefficients():
    """Thesis eq. 55 (A_i, B_i) and eq. 66 (C_i, D_2), transcribed for comparison only."""
    wc, ceq, meq = omega_c, c_f + c, m + m_i
    A = [1892 * wc * k,
         1892 * wc * ceq + (Rational("82.17") * wc + 1892) * k,
         1892 * wc * meq + (Rational("82.17") * wc + 1892) * ceq + (wc + Rational("82.17")) * k,
         (Rational("82.17") * wc + 1892) * meq + (wc + Rational("82.17")) * ceq + k,
         (wc + Rational("82.17")) * meq + ceq,
         meq]
    B = [0, Rational("546.1") * k, Rational("546.1") * ceq + Rational("86.51") * k,
         Rational("546.1") * m_i + Rational("86.51") * ceq, Rational("86.51") * m_i]
    C = [wc * k, wc * ceq + k, wc * meq + ceq, meq]
    return A, B, C, [0, 0, m]


def derive() -> Module:
    tfs, per_velocity = responses()
    cache = {}
    E_a2, num_aw, den_aw = variance(per_velocity["acceleration_weighted"], cache)
    E_v2, num_v, den_v = variance(per_velocity["relative_velocity"], cache)
    E_z2, _, _ = variance(per_velocity["relative_displacement"], cache)
    num_a, den_a = coefficients(per_velocity["acceleration"])
    E_v2 = sympy.factor(E_v2)
    E_z2 = sympy.factor(E_z2)

    # Checks against the printed transfer functions and coefficients (eqs. 48, 55, 61, 66).
    meq, ceq = m + m_i, c_f + c
    require(sympy.simplify(tfs["H_a"] - (m_i * s**4 + ceq * s**3 + k * s**2) /
                           (meq * s**2 + ceq * s + k)) == 0)
    require(sympy.simplify(tfs["H_v"] - (-m * s**3) / (meq * s**2 + ceq * s + k)) == 0)
    A_pr, B_pr, C_pr, D_pr = printed_coefficients()
    # Printed coefficients are those of ω_c⁻¹ × (B/A) with A scaled by m_eq's coefficient:
    # compare the rational functions themselves.
    H_pr_a = omega_c * sum(B_pr[i] * s**i for i in range(5)) / sum(A_pr[i] * s**i for i in range(6))
    H_der_a = sum(num_aw[i] * s**i for i in range(len(num_aw))) / \
        sum(den_aw[i] * s**i for i in range(len(den_aw)))
    acceleration_coefficients_agree = sympy.simplify(H_pr_a - H_der_a) == 0
    H_pr_v = omega_c * m * s**2 / sum(C_pr[i] * s**i for i in range(4))
    H_der_v = sum(num_v[i] * s**i for i in range(len(num_v))) / \
        sum(den_v[i] * s**i for i in range(len(den_v)))
    velocity_coefficients_agree = sympy.simplify(sympy.factor(H_pr_v + H_der_v)) == 0 or \
        sympy.simplify(H_pr_v - H_der_v) == 0

    c_h = _damper_module().kernel("harvesting_coefficient").outputs[0].expr
    E_P = c_h * E_v2
    a_num, a_den = rational_in(E_a2, c)
    p_num, p_den = rational_in(E_P, c)
    power_poly = optimum_polynomial(E_P, c)
    require(power_poly.degree() == 4)
    monic, monic_syms = power_optimum_monic(c_h, E_v2)
    reduced, reduced_syms = power_optimum_reduced(monic, monic_syms)
    lam, sig = sympy.symbols("lambda sigma", positive=True)
    wc_s, cmax_s, meq_s = monic_syms
    # k = λσ and ω_c = 0.8π V/W with V = σW
    to_lambda_sigma = {reduced_syms[0]: (c_f + lam * sig / omega_c) / cmax_s,
                       reduced_syms[1]: meq_s * omega_c / cmax_s,
                       reduced_syms[2]: c_f / cmax_s}
    in_lambda_sigma = [sympy.expand(e.xreplace(to_lambda_sigma).subs(V, sig * W))
                       for e in reduced + [resolvent_root_polynomial(reduced)]]
    require(not any(e.has(V) or e.has(W) for e in in_lambda_sigma))
    monomials_lambda_sigma, table_lambda_sigma = monomial_table(in_lambda_sigma, (lam, sig))
    bivariate = {name: bivariate_coefficients(co) for name, co in
                 (("a_num", a_num), ("a_den", a_den), ("p_num", p_num), ("p_den", p_den))}
    comfort_poly = optimum_polynomial(E_a2, c)

    mc = args(*MOTOR_CHAIN)
    road = (ARGS_SPEED, ARGS_ROUGH, ARGS_FOOT)
    geometry = (ARGS_SPEED, ARGS_FOOT)
    power_coeffs = [sympy.factor(power_poly.coeff_monomial(c**i)) for i in range(5)]
    comfort_coeffs = [comfort_poly.coeff_monomial(c**i) for i in range(comfort_poly.degree() + 1)]
    kernels = [
        Kernel("tire_cutoff", "Cut-off angular frequency of the tire-footprint low-pass",
               geometry, (Output("omega_c", omega_c + 0 * V, "ω_c = 0.8πV/W, rad/s"),),
               thesis="eq. 47"),
        Kernel("acceleration_spectrum_coefficients",
               "Coefficients of the weighted-acceleration response to the road velocity",
               MECH + geometry,
               tuple(Output(f"A_{i}", den_aw[i] + 0 * V,
                            f"denominator coefficient of s^{i} (monic), s^{i - 5}")
                     for i in range(len(den_aw))) +
               tuple(Output(f"B_{i}", num_aw[i] + 0 * V,
                            f"numerator coefficient of s^{i}, s^{i - 4}·(m/s²)/(m/s)")
                     for i in range(len(num_aw))),
               thesis="eqs. 54-55",
               notes="B(s)/A(s) maps the road velocity ẏ (m/s) to the comfort-weighted "
                     "sprung-mass acceleration (m/s²); A is scaled to be monic."),
        Kernel("acceleration_raw_coefficients",
               "Coefficients of the unweighted acceleration response to the road velocity",
               MECH + geometry,
               tuple(Output(f"A_{i}", den_a[i] + 0 * V, f"denominator coefficient of s^{i}")
                     for i in range(len(den_a))) +
               tuple(Output(f"B_{i}", num_a[i] + 0 * V, f"numerator coefficient of s^{i}")
                     for i in range(len(num_a))),
               notes="Not strictly proper when m' > 0 (the unweighted E[a²] is infinite on a "
                     "white road velocity); multiply by a comfort weighting (e.g. ISO 2631-1 "
                     "W_k) at run time."),
        Kernel("velocity_spectrum_coefficients",
               "Coefficients of the relative-velocity response to the road velocity",
               MECH + geometry,
               tuple(Output(f"C_{i}", den_v[i] + 0 * V, f"denominator coefficient of s^{i}")
                     for i in range(len(den_v))) +
               tuple(Output(f"D_{i}", num_v[i] + 0 * V, f"numerator coefficient of s^{i}")
                     for i in range(len(num_v))),
               thesis="eqs. 64, 66"),
        Kernel("stochastic_response",
               "Variances of weighted acceleration, relative velocity and displacement on an "
               "ISO 8608 road (w = 2)",
               MECH + road,
               (Output("E_a2", E_a2, "E[a²], comfort-weighted (thesis filter), m²/s⁴"),
                Output("E_zdot2", E_v2, "E[ż²], m²/s²"),
                Output("E_z2", E_z2, "E[z²] (rattle space squared), m²")),
               thesis="eqs. 56, 65",
               notes="Variance = ∫_0^∞ S dω with the one-sided ISO 8608 PSD (π times the "
                     "thesis' (1/2π)∫_{-∞}^{∞} normalisation)."),
        Kernel("expected_power", "Expected harvested power E_P = c_h E[ż²] on an ISO 8608 road",
               MECH + road + mc,
               (Output("E_P", E_P, "E_P, W"),), thesis="eqs. 60, 67"),
        Kernel("comfort_power_rational_coefficients",
               "E[a²] and E_P as rational functions of the electrical damping c",
               MECH_NO_C + road + mc,
               tuple(Output(f"a_num_{i}", a_num[i] + 0 * V, f"E[a²] numerator, c^{i} coefficient")
                     for i in range(len(a_num))) +
               tuple(Output(f"a_den_{i}", a_den[i] + 0 * V, f"E[a²] denominator, c^{i} coefficient")
                     for i in range(len(a_den))) +
               tuple(Output(f"p_num_{i}", p_num[i] + 0 * V, f"E_P numerator, c^{i} coefficient")
                     for i in range(len(p_num))) +
               tuple(Output(f"p_den_{i}", p_den[i] + 0 * V, f"E_P denominator, c^{i} coefficient")
                     for i in range(len(p_den))),
               notes="E[a²] = Σ a_num_i c^i / Σ a_den_i c^i (m²/s⁴), E_P = Σ p_num_i c^i / "
                     "Σ p_den_i c^i (W): a design grid over (k, c) is then a matrix product "
                     "with the powers of c."),
        Kernel("comfort_power_bivariate_coefficients",
               "E[a²] and E_P as rational functions of c with coefficients polynomial in k",
               args("sprung_mass", "inherent_damping", "inertance") + road + mc,
               tuple(Output(f"{name}_{i}_{j}", table[i][j] + 0 * V,
                            f"{name.replace('_', ' ')}: coefficient of c^{i} k^{j}")
                     for name, table in bivariate.items()
                     for i in range(len(table)) for j in range(len(table[i]))),
               notes="The coefficients of comfort_power_rational_coefficients expanded in "
                     "powers of k (BIVARIATE_DEGREES gives the k-degree of each c^i "
                     "coefficient): a (k, c) grid is then powers(k) · table · powers(c)."),
        Kernel("power_optimum_polynomial",
               "Coefficients of the quartic in c with the sign of ∂E_P/∂c",
               MECH_NO_C + geometry + mc,
               tuple(Output(f"p_{i}", power_coeffs[i] + 0 * V,
                            f"coefficient of c^{i}, (N·s/m)^-{i} × common unit")
                     for i in range(5)),
               thesis="eqs. 69-71"),
        Kernel("power_optimum_monic",
               "Monic quartic in x = c/c_max whose root where it rises is the power optimum",
               (ARG_K, Arg(monic_syms[2], "equivalent mass m_eq = m + m', kg", (10.0, 100.0),
                           "equivalent_mass"),
                ARG_CF, Arg(monic_syms[0], "tire cut-off ω_c, rad/s", (10.0, 3000.0),
                            "omega_c"),
                Arg(monic_syms[1], "largest electrical damping c_max, N·s/m", (500.0, 2e4),
                    "maximum_damping")),
               tuple(Output(f"e_{i}", monic[i] + 0 * monic_syms[0], f"coefficient of x^{i}, 1")
                     for i in range(4)),
               thesis="eqs. 69-71",
               notes="x⁴ + e_3 x³ + e_2 x² + e_1 x + e_0 has the sign of -∂E_P/∂c; the power "
                     "optimum is its real root in (0, 1) where it changes sign from - to +."),
        Kernel("power_optimum_reduced",
               "The power-optimum monic quartic in x = c/c_max from three dimensionless numbers",
               (Arg(reduced_syms[0], "a = (c_f + k/ω_c)/c_max, 1", (0.01, 20.0),
                    "stiffness_number"),
                Arg(reduced_syms[1], "b = m_eq ω_c/c_max, 1", (0.01, 500.0), "mass_number"),
                Arg(reduced_syms[2], "φ = c_f/c_max, 1", (1e-4, 0.5), "damping_ratio")),
               tuple(Output(f"e_{i}", reduced[i] + 0 * reduced_syms[0],
                            f"coefficient of x^{i}, 1") for i in range(4)),
               thesis="eqs. 69-71",
               notes="Same quartic as power_optimum_monic with k = (a c_max - c_f) ω_c, "
                     "m_eq = b c_max/ω_c, c_f = φ c_max."),
        Kernel("power_optimum_table",
               "Coefficients of the power-optimum monic quartic on monomials of σ = V/W and "
               "λ = k W/V",
               (Arg(monic_syms[2], "equivalent mass m_eq = m + m', kg", (10.0, 100.0),
                    "equivalent_mass"),
                ARG_CF, Arg(monic_syms[1], "largest electrical damping c_max, N·s/m",
                            (500.0, 2e4), "maximum_damping")),
               tuple(Output(f"t_{i}_{j}", table_lambda_sigma[i][j] + 0 * c_f,
                            f"coefficient of λ^{mono[0]} σ^{mono[1]} in "
                            f"{f'e_{i}' if i < 4 else 'g'}, (N·s/m)^-{mono[0]} s^{mono[1]}")
                     for i in range(5) for j, mono in enumerate(monomials_lambda_sigma)),
               thesis="eqs. 69-71",
               notes="e_i of power_optimum_reduced = Σ_j t_i_j λ^m_j σ^n_j (i = 0…3) with "
                     "(m_j, n_j) = POWER_OPTIMUM_MONOMIALS[j], σ = V/W (1/s), λ = k W/V "
                     "(N·s/m; λσ = k); row i = 4 is g, g² = (p/6)² + r/3 of the quartic "
                     "depressed by x = y - e_3/4 (an exact square, see the derivation): "
                     "a = (c_f + λ/(0.8π))/c_max, b = 0.8π m_eq σ/c_max. The coefficients for "
                     "a whole array of (k, V, W) are then one small matrix product."),
        Kernel("comfort_optimum_polynomial",
               "Coefficients of the polynomial in c with the sign of ∂E[a²]/∂c",
               MECH_NO_C + geometry,
               tuple(Output(f"q_{i}", comfort_coeffs[i] + 0 * V,
                            f"coefficient of c^{i}, (N·s/m)^-{i} × common unit")
                     for i in range(len(comfort_coeffs))),
               notes="The weighted E[a²] (thesis filter); interior minima are real positive "
                     "roots where the polynomial changes sign from - to +."),
    ]

    eqs = [
        Equation("stochastic:omegac", r"\omega_c", omega_c, "47"),
        Equation("stochastic:Ha", "H_a(s)", tfs["H_a"], "48"),
        Equation("stochastic:Hv", "H_v(s)", tfs["H_v"], "61"),
        Equation("stochastic:Ez2dot", r"E[\dot z^2]", E_v2, "65",
                 "One-sided ISO PSD: π times the thesis' normalisation."),
        Equation("stochastic:Ez2", r"E[z^2]", E_z2, "", "Rattle space (not printed)."),
        Equation("stochastic:EP", "E_P", sympy.factor(E_P), "67"),
        Equation("stochastic:dEP", r"\mathrm{sign}\,\partial E_P/\partial c",
                 sympy.Poly(power_poly.as_expr(), c).as_expr(), "69-71",
                 "A quartic in c; the thesis' τ must not contain c² (see errata)."),
    ]
    return Module(
        name="stochastic",
        title="ISO 8608 random roads: comfort, power, rattle space, optimal damping (thesis Ch. 4)",
        doc="Closed-form variances of the quarter-car responses on ISO 8608 roads with the\n"
            "tire-footprint filter and the thesis comfort weighting, the expected power, and\n"
            "the polynomials whose roots are the power- and comfort-optimal damping.",
        kernels=kernels,
        equations=eqs,
        constants={
            "REFERENCE_SPATIAL_FREQUENCY": (0.1, "n0 of ISO 8608, cycle/m"),
            "ACCELERATION_COEFFICIENTS_AGREE_WITH_EQ55": (
                bool(acceleration_coefficients_agree),
                "Whether B/A of eq. 54-55 equals the derived weighted-acceleration response"),
            "VELOCITY_COEFFICIENTS_AGREE_WITH_EQ66": (
                bool(velocity_coefficients_agree),
                "Whether eq. 64/66 equals the derived relative-velocity response up to sign"),
            "RATIONAL_DEGREES": ({"a_num": len(a_num) - 1, "a_den": len(a_den) - 1,
                                  "p_num": len(p_num) - 1, "p_den": len(p_den) - 1},
                                 "Degrees in c of the rational forms of E[a²] and E_P"),
            "BIVARIATE_DEGREES": ({name: [len(row) - 1 for row in table]
                                   for name, table in bivariate.items()},
                                  "k-degree of each c^i coefficient of the rational forms"),
            "POWER_OPTIMUM_MONOMIALS": ([list(mono) for mono in monomials_lambda_sigma],
                                        "Exponents (m, n) of the monomials λ^m σ^n of "
                                        "power_optimum_table"),
            "COMFORT_POLYNOMIAL_DEGREE": (comfort_poly.degree(),
                                          "Degree in c of the comfort-optimum polynomial"),
            "COMFORT_FILTER_NUMERATOR": ([float(x) for x in FILTER_NUM],
                                         "eq. 49 numerator, ascending powers of s"),
            "COMFORT_FILTER_DENOMINATOR": ([float(x) for x in FILTER_DEN],
                                           "eq. 49 denominator, ascending powers of s"),
        },
    )
