"""Chapter 3 (and 2.3.2-2.3.4): harmonic base excitation, transmissibilities, band indices.

Starting point: the Laplace-transform transfer functions X/Y and Z/Y of
:func:`derivations.models.rig.transfer_functions` (the model engine on the rig model,
checked against the Laplace transform of the equation of motion).
Substituting s = iω gives the complex frequency responses; their squared magnitudes
are rational functions of ω² with the common denominator

    D(ω²) = m_eq² ω⁴ + (c_eq² − 2 k m_eq) ω² + k².

The band indices of eqs. 25, 34 (mean of a², of p and of λ² over [ω_low, ω_high]) are
integrated EXACTLY: polynomial division in σ = ω² leaves a polynomial plus
(R₁ω² + R₀)/D; with D = m_eq²(σ − s₁)(σ − s₂) the remainder integrals are divided
differences of F(σ) = ∫ dω/(ω² − σ) = [atan(ω/√−σ)/√−σ] and of σ F(σ) over the two
characteristic roots s₁, s₂ (never on the positive real axis). Where the roots coalesce
(critical damping) the divided difference is emitted as its Taylor series about the
midpoint instead (a separate kernel; the numeric layer selects with ``numpy.where``).
"""

from __future__ import annotations

import functools

import sympy
from sympy import I, Rational, atan, integrate, pi, sqrt

from derivations.common import ARG, c, c_f, c_h, k, m, m_i, omega
from derivations.common import c_eq as c_total
from derivations.common import m_eq as m_total
from derivations.damper import s
from derivations.models.rig import transfer_functions
from derivations.common import require
from derivations import _harmonic_band as band
from derivations import damper
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

_pos = {"positive": True, "real": True}
omega_low = sympy.Symbol(r"\omega_{low}", **_pos)
omega_high = sympy.Symbol(r"\omega_{high}", **_pos)
amplitude = sympy.Symbol("Y", **_pos)
sigma = sympy.Symbol("sigma")                   # σ = ω², or a root of D(σ)
root_mean = sympy.Symbol(r"\bar{s}", real=True)
root_half = sympy.Symbol(r"\delta", real=True)
dd_F = sympy.Symbol(r"\Delta_F", real=True)
dd_H = sympy.Symbol(r"\Delta_H", real=True)
t = sympy.Symbol("t", real=True)
phase = sympy.Symbol("phi", real=True)

m_eq = m + m_i
c_eq = c_f + c

A_LOW = Arg(omega_low, "lower band edge ω_low, rad/s", (1.0, 30.0), "omega_low")
A_HIGH = Arg(omega_high, "upper band edge ω_high, rad/s", (40.0, 120.0), "omega_high")
A_AMP = Arg(amplitude, "base excitation amplitude Y, m", (1e-3, 5e-2), "amplitude")
A_DD_F = Arg(dd_F, "divided difference of F over the roots (from band_divided_differences), "
             "s³/rad³", (1e-6, 1e-3), "dd_F")
A_DD_H = Arg(dd_H, "divided difference of σF(σ) over the roots, rad/s", (1e-3, 1.0), "dd_H")
# Both roots real negative in the generic tests (the atan branch is then unambiguous);
# complex roots are covered by the quadrature tests of tests/test_harmonic.py.
A_MEAN = Arg(root_mean, "midpoint s̄ = (s₁ + s₂)/2 of the roots of D(σ), rad²/s²",
             (-2000.0, -50.0), "root_mean")
A_ROOT1 = Arg(sympy.Symbol("s_1", negative=True), "real root s₁ < 0 of D(σ), rad²/s²",
              (-2000.0, -1.0), "root_one")
A_ROOT2 = Arg(sympy.Symbol("s_2", negative=True), "real root s₂ < 0 of D(σ) (≠ s₁), rad²/s²",
              (-1e5, -3000.0), "root_two")
A_HALF_SMALL = Arg(root_half, "half-difference δ = (s₁ − s₂)/2, rad²/s² (|δ| ≪ |s̄|)",
                   (0.0, 0.05), "root_half_difference")


A_P = Arg(sympy.Symbol("p", positive=True), "real part p > 0 of r = √(−s₁), rad/s",
          (1.0, 60.0), "root_p")
A_Q = Arg(sympy.Symbol("q", positive=True), "imaginary part q of r = √(−s₁) (|q| > 0), rad/s",
          (1.0, 60.0), "root_q")

PLANT = ("sprung_mass", "spring_constant", "inherent_damping", "electrical_damping",
         "inertance")


def plant_args():
    return tuple(ARG[n] for n in PLANT)


@functools.cache
def frequency_responses():
    """Complex frequency responses at s = iω from the Laplace transfer functions.

    Returns
    -------
    dict
        ``displacement`` X/Y, ``stroke`` Z/Y, ``acceleration`` Ẍ/Y (1/s²),
        ``stroke_velocity`` Ż/Y (1/s), as expressions in ω and the plant symbols.
    """
    tf = transfer_functions()
    resp = {"displacement": tf["x"], "stroke": tf["z"], "acceleration": s**2 * tf["x"],
            "stroke_velocity": s * tf["z"]}
    return {name: sympy.factor(h.subs(s, I * omega)) for name, h in resp.items()}


def squared_magnitude(h):
    """|h(iω)|² = h(iω)·h(−iω) (all parameters real), as a rational function of ω."""
    return sympy.factor(sympy.expand(h * h.subs(omega, -omega)))


def derive_transmissibilities():
    """a², v², λ² and p as rational functions of ω (eqs. 24, 32, 33, 37)."""
    fr = frequency_responses()
    a2 = squared_magnitude(fr["acceleration"])
    v2 = squared_magnitude(fr["stroke_velocity"])
    lam2 = squared_magnitude(fr["stroke"])
    p = Rational(1, 2) * c_h * v2                         # eq. 31/33: P_avg = ½ c_h |Ż|²
    return {"a2": a2, "v2": v2, "lambda2": lam2, "p": p}


def in_sigma(expr):
    """Numerator and denominator of an even rational function of ω as polynomials in σ = ω²."""
    num, den = sympy.fraction(sympy.together(expr))
    to_sigma = {omega: sqrt(sympy.Symbol("S", positive=True))}
    S = sympy.Symbol("S", positive=True)
    num_s = sympy.expand(num.subs(to_sigma)).subs(S, sigma)
    den_s = sympy.expand(den.subs(to_sigma)).subs(S, sigma)
    require(not sympy.expand(num_s).has(sqrt(sigma)) and num_s.is_polynomial(sigma))
    return sympy.Poly(num_s, sigma), sympy.Poly(den_s, sigma)


def antiderivative_F(root):
    """F(σ) = ∫_{ω_low}^{ω_high} dω/(ω² − σ) in closed form, with one arctangent.

    SymPy integrates the indefinite integral for σ = −r² (r > 0): atan(ω/r)/r. It
    continues analytically to every σ off the positive real axis with r = √(−σ)
    (principal root, Re r > 0). The two end values are merged with
    atan(b/r) − atan(a/r) = atan((b − a) r/(r² + ab)): for Re r > 0 neither side's
    argument meets an arctangent branch cut (both have positive real part when b > a,
    because Re(r + ab/r) > 0), so their difference is an analytic function with values
    in πℤ on the connected half-plane, zero for real r: the identity holds everywhere.
    It is also checked numerically below.
    """
    r = sympy.Symbol("r", positive=True)
    anti = integrate(1 / (omega**2 + r**2), omega)
    require(sympy.simplify(anti - atan(omega / r) / r) == 0)
    two_ends = anti.subs(omega, omega_high) - anti.subs(omega, omega_low)
    merged = atan((omega_high - omega_low) * r / (r**2 + omega_high * omega_low)) / r
    require(sympy.simplify(sympy.expand_trig(sympy.tan(two_ends * r))
                           - sympy.tan(merged * r)) == 0)
    rng_points = [(3 + 2j, 5.0, 40.0), (-200 + 1e-3j, 2.0, 90.0), (-1e4 - 5j, 1.0, 30.0),
                  (500 + 900j, 10.0, 11.0), (-0.5 - 40j, 0.5, 200.0)]
    for sig, lo, hi in rng_points:
        lo, hi = sympy.nsimplify(lo), sympy.nsimplify(hi)
        rr_n = sympy.sqrt(-sympy.nsimplify(sig))
        lhs = (sympy.atan(hi / rr_n) - sympy.atan(lo / rr_n)).evalf(30)
        rhs = sympy.atan((hi - lo) * rr_n / (-sympy.nsimplify(sig) + hi * lo)).evalf(30)
        require(abs(complex(lhs - rhs)) < 1e-25, detail=(sig, lhs, rhs))
    rr = sqrt(-root)
    return merged.subs(r, rr).subs(rr**2, -root)


DELTA = sympy.Symbol(r"\Delta")


def delta_display():
    """Δ(ω) = (k − m_eq ω²)² + c_eq² ω² in display symbols (the squared |denominator|)."""
    return (k - m_total * omega**2)**2 + c_total**2 * omega**2


def display(expr):
    """An expression rewritten for typesetting in m_eq, c_eq and Δ (value unchanged)."""
    e = sympy.sympify(expr).subs(c, c_total - c_f)
    cands = [sympy.factor(e.subs(m_i, m_total - m)), sympy.factor(e.subs(m, m_total - m_i))]
    e = min(cands, key=sympy.count_ops)
    e = e.subs(sympy.expand(delta_display()), DELTA)
    back = {m_total: m + m_i, c_total: c_f + c, DELTA: sympy.expand((k - m_eq * omega**2)**2
                                                                      + c_eq**2 * omega**2)}
    require(sympy.simplify(e.subs(back) - sympy.sympify(expr).subs(c_total, c_f + c)) == 0)
    return e


def conjugate_divided_differences():
    """Divided differences over a conjugate root pair in real arithmetic.

    With r = p + iq = √(−s₁) (p > 0) and w = (b − a) r/(ab + r²), F(s₁) = atan(w)/r and
    s₁F(s₁) = −r atan(w). Over s₁, s̄₁ the divided differences are Im g(s₁)/Im s₁ with
    Im s₁ = −2pq. The complex arctangent is split into real functions: for Re w > 0
    (always, see :func:`antiderivative_F`) Re atan w = ½ atan2(2 Re w, 1 − |w|²) and
    Im atan w = ¼ log(((1 + Im w)² + (Re w)²)/((1 − Im w)² + (Re w)²))
    = ½ atanh(2 Im w/(1 + |w|²)) (the atanh form keeps its accuracy when Im w is small).

    Returns
    -------
    dd_F, dd_H, reference
        The real forms and the complex forms they must equal (checked numerically).
    """
    p, q = A_P.symbol, A_Q.symbol
    r = p + I * q
    w = (omega_high - omega_low) * r / (omega_high * omega_low + r**2)
    w_re, w_im = (sympy.simplify(part) for part in sympy.expand_complex(w).as_real_imag())
    atan_re = sympy.atan2(2 * w_re, 1 - w_re**2 - w_im**2) / 2
    atan_im = sympy.atanh(2 * w_im / (1 + w_re**2 + w_im**2)) / 2
    im_s1 = -2 * p * q
    # Im(atan(w)/r) = (B p − A q)/(p² + q²);  Im(−r atan w) = −(p B + q A)
    dd_F = (atan_im * p - atan_re * q) / ((p**2 + q**2) * im_s1)
    dd_H = -(p * atan_im + q * atan_re) / im_s1
    ref_F = sympy.im(sympy.atan(w) / r) / im_s1
    ref_H = sympy.im(-r * sympy.atan(w)) / im_s1
    for vals in ((3.0, 40.0, 7.0, 2.0), (12.0, 56.0, 30.0, 25.0), (1.0, 100.0, 0.5, 45.0),
                 (20.0, 21.0, 50.0, 0.1)):
        sub = dict(zip((omega_low, omega_high, p, q), map(sympy.nsimplify, vals)))
        for mine, ref in ((dd_F, ref_F), (dd_H, ref_H)):
            a, b = complex(mine.subs(sub).evalf(30)), complex(ref.subs(sub).evalf(30))
            require(abs(a - b) <= 1e-25 * abs(b), detail=(vals, a, b))
    return dd_F, dd_H


def derive() -> Module:
    fr = frequency_responses()
    tr = derive_transmissibilities()
    a2, v2, lam2, p = tr["a2"], tr["v2"], tr["lambda2"], tr["p"]

    # Check: the magnitudes are the eq.-40/43 forms the thesis should have printed.
    den = (k - m_eq * omega**2)**2 + c_eq**2 * omega**2
    require(sympy.simplify(a2 - omega**4 * ((k - m_i * omega**2)**2 + c_eq**2 * omega**2)
                           / den) == 0)
    require(sympy.simplify(lam2 - m**2 * omega**4 / den) == 0)
    require(sympy.simplify(v2 - m**2 * omega**6 / den) == 0)

    # -- band integrals ------------------------------------------------------------------
    D = in_sigma(sympy.factor(lam2.subs(c, c_total - c_f)))[1]
    D_lead = D.LC()
    roots = sympy.solve(D_of_plant := sympy.expand(D.as_expr().subs(c_total, c_f + c)), sigma)
    require(len(roots) == 2)
    s1, s2 = roots
    mean_root = sympy.factor(sympy.simplify((s1 + s2) / 2))
    half_diff = sympy.simplify((s1 - s2) / 2)
    # δ² in a form that is exact in complex arithmetic: δ = √(δ²) (principal branch).
    half_sq = sympy.factor(sympy.expand(half_diff**2))
    half_diff = sqrt(half_sq)
    require(sympy.simplify(sympy.expand(D_lead * (sigma - mean_root - half_diff)
                                        * (sigma - mean_root + half_diff)) - D_of_plant) == 0)

    F = antiderivative_F
    dd_conj = conjugate_divided_differences()
    Hfun = lambda root: root * F(root)                    # ∫ σ'... : σ F(σ)
    # divided differences [g(s̄+δ) − g(s̄−δ)]/(2δ)
    # over two distinct real (negative) roots, passed as computed stably by the caller
    s_one, s_two = A_ROOT1.symbol, A_ROOT2.symbol
    dd_exact = {name: (g(s_one) - g(s_two)) / (s_one - s_two)
                for name, g in (("F", F), ("H", Hfun))}
    product = sympy.factor(sympy.simplify(s1 * s2))
    require(sympy.simplify(product - (k / m_eq)**2) == 0)
    # Taylor form about the midpoint for coalescing roots: g' + δ² g'''/6 + δ⁴ g⁽⁵⁾/120
    x = sympy.Symbol("x")
    dd_taylor = {}
    for name, g in (("F", F), ("H", Hfun)):
        gx = g(x)
        terms = [sympy.diff(gx, x, n).subs(x, root_mean) for n in (1, 3, 5)]
        dd_taylor[name] = (terms[0] + root_half**2 * terms[1] / 6
                           + root_half**4 * terms[2] / 120)

    to_total = {c: c_total - c_f}

    M = sympy.Symbol("M", positive=True)                 # m_eq, restored at the end
    D_M = sympy.Poly(sympy.expand(D.as_expr().subs(m, M - m_i)), sigma)
    require(not D_M.as_expr().has(m) and not D_M.as_expr().has(m_i))

    def band_mean(expr):
        """Mean of an even rational function of ω over the band, from dd_F, dd_H.

        Written in c_eq = c_f + c (c_f then drops out) and in m_eq and whichever of m, m'
        the numerator needs, which keeps the kernel short.
        """
        expr = sympy.factor(expr.subs(to_total))
        require(not expr.has(c_f))
        candidates = [sympy.factor(expr.subs(m, M - m_i)), sympy.factor(expr.subs(m_i, M - m))]
        expr = min(candidates, key=sympy.count_ops)
        num, den_p = in_sigma(expr)
        kappa = sympy.cancel(den_p.as_expr() / D_M.as_expr())   # e.g. the ½ of p
        require(not kappa.has(sigma))
        num = sympy.Poly(sympy.expand(num.as_expr() / kappa), sigma, field=True)
        quotient, remainder = sympy.div(num, sympy.Poly(D_M.as_expr(), sigma, field=True))
        poly_part = sum(sympy.factor(coef) * (omega_high**(2 * n + 1) - omega_low**(2 * n + 1))
                        / (2 * n + 1) for (n,), coef in quotient.terms())
        require(sympy.simplify(poly_part - integrate(quotient.as_expr().subs(sigma, omega**2),
                                                     (omega, omega_low, omega_high))) == 0)
        r1 = sympy.factor(remainder.coeff_monomial(sigma))
        r0 = sympy.factor(remainder.coeff_monomial(1))
        # ∫ (r1 σ + r0)/D dω = (r1 J1 + r0 J0),  J0 = dd_F/m_eq², J1 = dd_H/m_eq²
        total = poly_part + (r1 * dd_H + r0 * dd_F) / D_M.LC()
        result = (total / (omega_high - omega_low)).xreplace({M: m + m_i})
        parts[0] = tuple(sympy.factor(x.xreplace({M: m_total}))
                         for x in (quotient.as_expr(), r1, r0))
        require(sympy.cancel(quotient.as_expr() * D_M.as_expr() + remainder.as_expr()
                             - num.as_expr()) == 0)
        return result

    parts = [None]
    mean_a2 = band_mean(a2)
    parts_a2 = parts[0]
    mean_p = band_mean(p)
    parts_p = parts[0]
    mean_lam2 = band_mean(lam2)
    parts_lam2 = parts[0]

    # -- bounce maximum (eq. 37): d(λ²)/dω = 0 ---------------------------------------------
    stationary = sympy.solve(sympy.numer(sympy.together(sympy.diff(lam2, omega))), omega)
    interior = [w for w in stationary if w != 0]
    w_star_sq = sympy.factor(sympy.simplify(interior[0]**2))
    require(all(sympy.simplify(w**2 - w_star_sq) == 0 for w in interior))
    require(sympy.simplify(w_star_sq - 2 * k**2 / (2 * k * m_eq - c_eq**2)) == 0)
    lam_peak_sq = sympy.factor(sympy.simplify(lam2.subs(omega, sqrt(w_star_sq))))

    # -- energies per steady-state cycle (eqs. 19-23) --------------------------------------
    # Steady state z = Z₀ sin(ωt + φ) with Z₀ = λY.  Energies over one period T = 2π/ω.
    Z0 = sympy.Symbol("Z_0", positive=True)
    z_ss = Z0 * sympy.sin(omega * t + phase)
    period = 2 * pi / omega
    per_cycle = lambda power: sympy.simplify(integrate(sympy.expand(power), (t, 0, period)))
    E_c = per_cycle(c * z_ss.diff(t)**2)
    E_f = per_cycle(c_f * z_ss.diff(t)**2)
    # Oscillation energy: peak kinetic + peak potential energy of the z oscillator
    # (½ m_eq ż² and ½ k z², the energy form of the z equation of motion).
    E_k = Rational(1, 2) * m_eq * (omega * Z0)**2 + Rational(1, 2) * k * Z0**2
    # Work of the inertial excitation m ω² Y sin ωt on the stroke over a cycle (the
    # energy balance: must equal E_c + E_f in steady state).
    stroke = fr["stroke"] * amplitude                     # complex amplitude of z for y = Y e^{iωt}
    zc_re, zc_im = sympy.re(stroke), sympy.im(stroke)
    # y = Y sin ωt = Im(Y e^{iωt}); z = Im(Zc e^{iωt}) = Re(Zc) sin ωt + Im(Zc) cos ωt
    z_t = zc_re * sympy.sin(omega * t) + zc_im * sympy.cos(omega * t)
    W_in = per_cycle(m * omega**2 * amplitude * sympy.sin(omega * t) * z_t.diff(t))
    W_in = sympy.factor(sympy.simplify(W_in))
    Z0_sq = lam2 * amplitude**2
    balance = sympy.simplify(W_in - (E_c + E_f).subs(Z0, sqrt(Z0_sq)))
    require(balance == 0, detail=balance)
    energies = {name: sympy.factor(sympy.simplify(e.subs(Z0, sqrt(Z0_sq))))
                for name, e in (("E_c", E_c), ("E_f", E_f), ("E_k", E_k))}
    E_all = energies["E_c"] + energies["E_f"] + energies["E_k"]
    eta_mech = sympy.factor(sympy.simplify(energies["E_c"] / E_all))

    # -- band indices in one arctangent and one logarithm per point (issue 13) ---------------
    band.prove_antiderivatives()
    c_h_of_c = damper.derive().kernel("harvesting_coefficient").outputs[0].expr
    program = band.record(omega_low, omega_high, c_h_of_c)
    band.prove_program(program, (mean_a2, mean_p, mean_lam2), lam2, w_star_sq, c_h_of_c,
                       (omega_low, omega_high, c_total, dd_F, dd_H, c_h))
    program_steps, program_registers = program.emit()

    plant = plant_args()
    args_total = (ARG["sprung_mass"], ARG["spring_constant"], ARG["total_damping"],
                  ARG["inertance"])
    w_arg = (ARG["omega"],)
    kernels = [
        Kernel("frequency_response", "Complex frequency responses per unit base displacement",
               w_arg + plant,
               (Output("displacement", fr["displacement"], "X/Y, 1"),
                Output("stroke", fr["stroke"], "Z/Y, 1"),
                Output("acceleration", fr["acceleration"], "Ẍ/Y, 1/s²"),
                Output("stroke_velocity", fr["stroke_velocity"], "Ż/Y, 1/s")),
               thesis="eqs. 24, 32, 37 (before |·|)", complex=True,
               notes="Laplace transfer functions of the equations of motion at s = iω. For "
                     "y = Y sin ωt the steady response is Im(H·Y e^{iωt})."),
        Kernel("transmissibilities", "Transmissibilities a, v, λ and p at a frequency",
               w_arg + plant + (ARG["harvesting_coefficient"],),
               (Output("acceleration", sqrt(a2), "a = |Ẍ/Y|, 1/s²"),
                Output("stroke_velocity", sqrt(v2), "v = |Ż/Y|, 1/s"),
                Output("stroke", sqrt(lam2), "λ = |Z/Y|, 1"),
                Output("power", p, "p = P_avg/Y² = ½ c_h v², W/m²")),
               thesis="eqs. 24, 32, 33, 37"),
        Kernel("characteristic_roots", "Midpoint and squared half-difference of the roots of D(σ)",
               plant,
               (Output("root_mean", mean_root, "s̄ = (s₁ + s₂)/2, rad²/s²"),
                Output("root_half_difference_squared", half_sq,
                       "δ² = ((s₁ − s₂)/2)², negative when under-damped, rad⁴/s⁴"),
                Output("root_product", product, "s₁ s₂ = k²/m_eq², rad⁴/s⁴")),
               notes="D(σ) = m_eq² σ² + (c_eq² − 2 k m_eq) σ + k², σ = ω²; the roots "
                     "coalesce at critical damping c_eq² = 4 k m_eq."),
        Kernel("band_divided_differences",
               "Divided differences of F(σ) and σF(σ) over two distinct real roots",
               (A_LOW, A_HIGH, A_ROOT1, A_ROOT2),
               (Output("dd_F", dd_exact["F"], "[F(s₁) − F(s₂)]/(s₁ − s₂), s³/rad³"),
                Output("dd_H", dd_exact["H"], "[s₁F(s₁) − s₂F(s₂)]/(s₁ − s₂), s/rad")),
               notes="For an over-damped plant: both roots real and negative (pass the "
                     "smaller one as root_product/larger, not as s̄ + δ, which cancels). "
                     "F(σ) = atan((b − a)√−σ/(ab − σ))/√−σ. Ill-conditioned where the roots "
                     "coalesce: use band_divided_differences_coalesced there."),
        Kernel("band_divided_differences_conjugate",
               "Divided differences of F(σ) and σF(σ) over a conjugate root pair (real arithmetic)",
               (A_LOW, A_HIGH, A_P, A_Q),
               (Output("dd_F", dd_conj[0], "Im F(s₁)/Im s₁, s³/rad³"),
                Output("dd_H", dd_conj[1], "Im(s₁F(s₁))/Im s₁, s/rad")),
               notes="For an under-damped plant (s₂ = conj s₁) with r = p + iq = √(−s₁). "
                     "One atan2 and one atanh per point."),
        Kernel("band_divided_differences_coalesced",
               "Divided differences of F(σ) and σF(σ) as a Taylor series (near-equal roots)",
               (A_LOW, A_HIGH, A_MEAN, A_HALF_SMALL),
               (Output("dd_F", dd_taylor["F"], "F'(s̄) + δ²F'''(s̄)/6 + δ⁴F⁽⁵⁾(s̄)/120, s³/rad³"),
                Output("dd_H", dd_taylor["H"], "same for σF(σ), s/rad")),
               complex=True,
               notes="Truncation error O((δ/|s̄|)⁶): below 1e-18 relative for |δ| < 1e-3 |s̄|."),
        Kernel("band_means", "Band means of a², p and λ² from the divided differences",
               (A_LOW, A_HIGH) + args_total + (ARG["harvesting_coefficient"], A_DD_F, A_DD_H),
               (Output("mean_acceleration_squared", mean_a2,
                       "(1/(ω_high − ω_low)) ∫ a² dω = RMS_a², 1/s⁴"),
                Output("mean_power", mean_p, "(1/(ω_high − ω_low)) ∫ p dω = AVG_p, W/m²"),
                Output("mean_stroke_squared", mean_lam2,
                       "(1/(ω_high − ω_low)) ∫ λ² dω, 1")),
               thesis="eqs. 25, 34",
               notes="Exact: polynomial part integrated term by term, remainder "
                     "(R₁σ + R₀)/D through J₀ = dd_F/m_eq², J₁ = dd_H/m_eq². Pass the real "
                     "part of the divided differences (they are real in exact arithmetic)."),
        Kernel("stroke_transmissibility", "Relative-displacement transmissibility λ alone",
               w_arg + plant, (Output("stroke", sqrt(lam2), "λ = |Z/Y|, 1"),),
               thesis="eq. 37"),
        Kernel("bounce_peak_frequency", "Squared frequency of the interior maximum of λ(ω)",
               plant,
               (Output("omega_squared", w_star_sq,
                       "ω*² = 2k²/(2k m_eq − c_eq²), rad²/s²; no interior maximum unless > 0"),
                Output("peak_stroke_squared", lam_peak_sq, "λ(ω*)², 1 (valid where ω*² > 0)")),
               thesis="eq. 37"),
        Kernel("cycle_energies", "Energies per steady-state cycle of harmonic excitation",
               w_arg + (A_AMP,) + plant,
               (Output("electrical", energies["E_c"], "E_c = ∮ c ż² dt, J"),
                Output("viscous", energies["E_f"], "E_f = ∮ c_f ż² dt, J"),
                Output("oscillation", energies["E_k"],
                       "E_k = ½ m_eq ω² Z₀² + ½ k Z₀² (peak kinetic + peak potential), J"),
                Output("total", E_all, "E_all = E_c + E_f + E_k, J"),
                Output("mechanical_efficiency", eta_mech, "η_mech = E_c / E_all, 1"),
                Output("input_work", W_in, "∮ m ω² Y sin(ωt) ż dt (= E_c + E_f), J")),
               thesis="eq. 19"),
        band.program_kernel(program, A_LOW, A_HIGH),
    ]

    eqs = [
        Equation("harmonic:Delta", DELTA, delta_display(), "",
                 "Squared modulus of the characteristic polynomial $m_{eq}s^2+c_{eq}s+k$ at "
                 "$s=i\\omega$; $m_{eq}=m+m'$, $c_{eq}=c_f+c$."),
        Equation("harmonic:Xa", r"a = \left|\ddot X/Y\right|", display(sqrt(a2)), "24",
                 "Derived from $X/Y$ (eq. 42): numerator $\\omega^2\\sqrt{(k-m'\\omega^2)^2"
                 "+c_{eq}^2\\omega^2}$, not the printed $(m/m_{eq})\\omega^2\\sqrt{k^2+"
                 "c_{eq}^2\\omega^2}$."),
        Equation("harmonic:RMSa", r"RMS_a^2", r"\frac{1}{\omega_{high}-\omega_{low}}"
                 r"\int_{\omega_{low}}^{\omega_{high}} a^2\,d\omega", "25"),
        Equation("harmonic:v", r"\nu = \left|\dot Z/Y\right|", display(sqrt(v2)), "32"),
        Equation("harmonic:p", r"p = \left|P_{avg}/Y^2\right|", display(p), "33",
                 "$c_h = P_{inst}/\\dot z^2$ from the damper derivation (eq. 30)."),
        Equation("harmonic:lambda", r"\lambda = \left|Z/Y\right|", display(sqrt(lam2)), "37"),
        Equation("harmonic:D", sympy.Symbol("D(\\sigma)"), display(D.as_expr()), "",
                 "Common denominator of $a^2$, $\\nu^2$, $\\lambda^2$, $p$ with "
                 "$\\sigma=\\omega^2$: $\\Delta = D(\\omega^2)$."),
        Equation("harmonic:roots", r"s_{1,2}", display(mean_root) + sympy.Symbol(r"\pm")
                 * display(half_diff), ""),
        Equation("harmonic:F", r"F(\sigma)", r"\int_{\omega_{low}}^{\omega_{high}}"
                 r"\frac{d\omega}{\omega^2-\sigma} = " + sympy.latex(F(sigma)), ""),
        Equation("harmonic:bandmean", r"\overline{g}",
                 r"\frac{1}{\omega_{high}-\omega_{low}}\left[\int_{\omega_{low}}^{\omega_{high}}"
                 r"Q_g(\omega^2)\,d\omega + R_{g,1}J_1 + R_{g,0}J_0\right]", "25, 34",
                 "For $g = N_g(\\omega^2)/D(\\omega^2)$: $N_g = Q_g D + R_{g,1}\\sigma + R_{g,0}$; "
                 "$J_0 = [F(s_1)-F(s_2)]/(m_{eq}^2(s_1-s_2))$, "
                 "$J_1 = [s_1F(s_1)-s_2F(s_2)]/(m_{eq}^2(s_1-s_2))$."),
    ]
    for tag, name, (quot, rem1, rem0) in (("a", "a^2", parts_a2), ("p", "p", parts_p),
                                          ("lambda", "\\lambda^2", parts_lam2)):
        eqs += [
            Equation(f"harmonic:Q{tag}", f"Q_{{{name}}}(\\sigma)", quot,
                     "25, 34" if tag != "lambda" else ""),
            Equation(f"harmonic:R1{tag}", f"R_{{{name},1}}", rem1, ""),
            Equation(f"harmonic:R0{tag}", f"R_{{{name},0}}", rem0, ""),
        ]
    eqs += [
        Equation("harmonic:wstar", r"\omega^{*2}", display(w_star_sq), "37",
                 "Interior maximum of $\\lambda$ where positive; otherwise $\\lambda$ rises "
                 "monotonically and the band maximum is at $\\omega_{high}$."),
        Equation("harmonic:lampeak", r"\lambda(\omega^*)^2", display(lam_peak_sq), "37"),
        Equation("harmonic:Ec", r"E_c", display(energies["E_c"]), "19"),
        Equation("harmonic:Ef", r"E_f", display(energies["E_f"]), "19"),
        Equation("harmonic:Ek", r"E_k", display(energies["E_k"]), "19",
                 "Counted as the peak kinetic plus peak potential energy of the stroke "
                 "oscillation (the thesis does not define it)."),
        Equation("harmonic:Win", r"\oint m\omega^2 Y\sin\omega t\,\dot z\,dt",
                 display(W_in), "",
                 "Energy balance: equals $E_c + E_f$ (checked symbolically)."),
    ]
    return Module(
        name="harmonic",
        title="Harmonic excitation: transmissibilities and band indices (thesis Ch. 2.3, 3)",
        doc="Frequency responses from the Laplace transfer functions, transmissibilities\n"
            "a, v, lambda, p, exact band means (eqs. 25, 34), bounce maximum (eq. 37) and\n"
            "the energy per cycle (eq. 19).",
        kernels=kernels,
        equations=eqs,
        constants={
            "BAND_INDEX_PROGRAM": (
                program_steps,
                "Band indices RMS_a (1/s²), AVG_p (W/m²), RMS λ and max λ (1) at points "
                "(spring_constant N/m, electrical_damping N·s/m): steps (ufunc, out, "
                "operands...) on work registers r<i>, the inputs, the coefficients of "
                "band_index_coefficients and float literals (derivations/_harmonic_band.py; "
                "run by symsusp.harmonic.program.BlockRunner). Valid where the band is not far "
                "below resonance (see symsusp.harmonic.analysis.LOW_BAND)."),
            "BAND_INDEX_REGISTERS": (program_registers,
                                     "Work registers BAND_INDEX_PROGRAM uses."),
            "BAND_INDEX_OUTPUTS": (tuple(program.outputs),
                                   "Outputs BAND_INDEX_PROGRAM writes, in the order computed."),
        },
    )
