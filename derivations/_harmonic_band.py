"""Band indices in one arctangent and one logarithm per point (issue 13), for harmonic.py.

All three band means share the denominator D(ω²) = m_eq²[(ω² − n)² + q ω²] with
n = k/m_eq and q = (c_eq/m_eq)², i.e. the poles −α ± iβ of m_eq s² + c_eq s + k
(α = √q/2, β² = n − q/4). With Q± = ω² ± 2βω + n (D = m_eq² Q₊Q₋) the two remainder
integrals of :func:`derivations.harmonic.derive` have the antiderivatives

    m_eq² ∫ dω/D   = (θ/α + ℓ/(2β))/(4n),     m_eq² ∫ ω² dω/D = (θ/α − ℓ/(2β))/4,

θ(ω) = atan((ω + β)/α) + atan((ω − β)/α) (the phase of n − ω² + 2iαω, in (0, π) for
ω > 0) and ℓ(ω) = log(Q₊/Q₋). Over the band [a, b] the two ends merge by the addition
formulas into ONE arctangent, T = θ(b) − θ(a) = atan2(Y, X) with
Y = 2α(b − a)(n + ab) > 0, X = (n − a²)(n − b²) + 4α²ab (no branch to choose: Y > 0 and
T ∈ (0, π)), and ONE inverse hyperbolic tangent, (ℓ(b) − ℓ(a))/(2β) = atanh(βQ)/β with
Q = 2(b − a)(n − ab)/P, P = (n + a²)(n + b²) − 4abβ². The latter is Q·G(y),
G(y) = atanh(√y)/√y at y = β²Q², an even function of β: atanh(√y)/√y for an
under-damped plant (y > 0, √y < 1), atan(√−y)/√−y for an over-damped one (y < 0), 1 at
critical damping; no root of D, no divided difference, nothing that cancels as the
roots coalesce.

The divided differences of :func:`derivations.harmonic.derive` are then
dd_F = (T/α + QG)/(4n) and dd_H = (T/α − QG)/4, and the band means follow from its
polynomial division, here as the recursion of the moments iⱼ = m_eq² (1/(b − a)) ∫ ω^2j/D:
i₂ = 1 − (q − n)U − (3n − q)V, i₃ = ⟨ω²⟩ − (q − 2n)i₂ − n²(U − V),
i₄ = ⟨ω⁴⟩ − (q − 2n)i₃ − n²i₂ with U = T/(4α(b − a)), V = QG/(4(b − a)), and
mean λ² = (m/m_eq)² i₂, AVG_p = ½ c_h (m/m_eq)² i₃,
RMS_a² = (m'/m_eq)² i₄ + (q − 2n m'/m_eq) i₃ + n² i₂.
The bounce maximum is λ at ω² = 1/x, x = (n − q/2)/n² (the stationary point 1/ω*² of
eq. 37) clipped to [1/b², 1/a²] (x ≤ 1/b², also where there is no interior maximum,
means λ rises through the band): λ = (m/m_eq)/√((1 − nx)² + qx).

The program below evaluates these with 72 ufunc calls per block (1 arctan2, 1 arctan,
1 arctanh, 4 square roots); :func:`program` proves each step symbolically where it is
an identity and the whole program numerically (50 digits, both damping regimes, near
critical damping) against the divided-difference closed form of ``band_means``, with
the divided differences computed from the complex roots of D.
"""

from __future__ import annotations

import random

import mpmath
import sympy
from sympy import atan, diff, expand_trig, log, simplify, tan

from derivations._program import Program
from derivations.common import MOTOR_CHAIN, args, c, c_f, k, m, m_i, omega, require
from symsusp.codegen import Kernel, Output

#: The floor added to |y| before its square root: G(y) = 1 to machine precision for
#: |y| < 1e-16, so the floor changes nothing but keeps G finite at y = 0 exactly.
TINY = 1e-300


def prove_antiderivatives():
    """The antiderivatives and the merged end terms (symbolic identities)."""
    al, be = sympy.symbols("alpha beta", positive=True)
    a, b = sympy.symbols("a b", positive=True)
    n = al**2 + be**2
    q = 4 * al**2
    D = (omega**2 - n)**2 + q * omega**2
    Qp = omega**2 + 2 * be * omega + n
    Qm = omega**2 - 2 * be * omega + n
    require(sympy.expand(Qp * Qm - D) == 0)
    theta = atan((omega + be) / al) + atan((omega - be) / al)
    ell = log(Qp / Qm)
    F0 = (theta / al + ell / (2 * be)) / (4 * n)
    F1 = (theta / al - ell / (2 * be)) / 4
    require(simplify(diff(F0, omega) - 1 / D) == 0)
    require(simplify(diff(F1, omega) - omega**2 / D) == 0)
    # tan θ = 2αω/(n − ω²); the band difference: tan T = Y/X
    tan_theta = lambda w: 2 * al * w / (n - w**2)
    require(simplify(expand_trig(tan(theta)) - tan_theta(omega)) == 0)
    Y = 2 * al * (b - a) * (n + a * b)
    X = (n - a**2) * (n - b**2) + 4 * al**2 * a * b
    tb, ta = tan_theta(b), tan_theta(a)
    require(simplify((tb - ta) / (1 + ta * tb) - Y / X) == 0)
    # Im[(n − b² + 2iαb)·conj(n − a² + 2iαa)] = Y and Re[...] = X: T = atan2(Y, X) exactly
    zb, za = n - b**2 + 2 * sympy.I * al * b, n - a**2 + 2 * sympy.I * al * a
    prod = sympy.expand(zb * sympy.conjugate(za))
    require(simplify(sympy.im(prod) - Y) == 0 and simplify(sympy.re(prod) - X) == 0)
    # tanh(ℓ/2) = (Q₊ − Q₋)/(Q₊ + Q₋) = 2βω/(ω² + n); the band difference: tanh = βQ
    th = lambda w: 2 * be * w / (w**2 + n)
    require(simplify((Qp - Qm) / (Qp + Qm) - th(omega)) == 0)
    P = (n + a**2) * (n + b**2) - 4 * a * b * be**2
    Qc = 2 * (b - a) * (n - a * b) / P
    require(simplify((th(b) - th(a)) / (1 - th(a) * th(b)) - be * Qc) == 0)
    require(simplify(P - (X + 2 * (b - a)**2 * n)) == 0)


def coefficient_terms(c_h_of_c):
    """c_h = h₁c − h₂c² from the damper derivation (eq. 30): (h₁, h₂)."""
    poly = sympy.Poly(c_h_of_c, c)
    require(poly.degree() == 2 and poly.coeff_monomial(1) == 0, detail=c_h_of_c)
    return poly.coeff_monomial(c), -poly.coeff_monomial(c**2)


def record(omega_low, omega_high, c_h_of_c) -> Program:
    """The band-index program: inputs k (N/m) and c (N·s/m), outputs the four indices.

    In the notation of the module docstring, with U₂ = 2U = T/(w c_eq/m_eq) and
    V₂ = 2V = Q_f G, Q_f = (n − ab)/P (so Q = 2wQ_f, w = b − a): j₂ = 2i₂ and j₃ = 2i₃,
    and RMS_a² = (m'/m_eq)²⟨ω⁴⟩ + ((1 − (m'/m_eq)²)/2)((q − gn)j₃ + n²j₂),
    g = 2m'/(m_eq + m') (i₄ eliminated).
    """
    a, b = omega_low, omega_high
    M = m + m_i
    w = b - a
    h1, h2 = coefficient_terms(c_h_of_c)
    mu, mup = m / M, m_i / M
    p = Program(("spring_constant", "electrical_damping"))
    K, op = p.coefficient, p.op
    kk, cc = p.input("spring_constant"), p.input("electrical_damping")
    inv_m = K("inverse_equivalent_mass", 1 / M, "1/m_eq, 1/kg")
    n = op("multiply", kk, inv_m)                                     # n = k/m_eq
    cm = op("add", op("multiply", cc, inv_m),
            K("inherent_rate", c_f / M, "c_f/m_eq, 1/s"))             # c_eq/m_eq = 2α
    q = op("multiply", cm, cm)                                        # q = 4α²
    ab = K("band_product", a * b, "ω_low ω_high, rad²/s²")
    lo2 = K("band_low_squared", a**2, "ω_low², rad²/s²")
    hi2 = K("band_high_squared", b**2, "ω_high², rad²/s²")
    X = op("add", op("multiply", op("subtract", n, lo2), op("subtract", n, hi2)),
           op("multiply", q, ab))
    cmw = op("multiply", cm, K("band_width", w, "ω_high − ω_low, rad/s"))
    Y = op("multiply", op("add", n, ab), cmw)
    T = op("arctan2", Y, X)                                           # θ(b) − θ(a) ∈ (0, π)
    U2 = op("divide", T, cmw)
    P = op("add", X, op("multiply", n, K("width_shift", 2 * w**2,
                                         "2(ω_high − ω_low)², rad²/s²")))
    Qf = op("divide", op("subtract", n, ab), P)
    # y = β²Q² = 4w²(n − q/4)·Q_f²
    beta2 = op("subtract", op("multiply", n, K("root_scale_n", 4 * w**2,
                                               "4(ω_high − ω_low)², rad²/s²")),
               op("multiply", q, K("root_scale_q", w**2, "(ω_high − ω_low)², rad²/s²")))
    y = op("multiply", op("multiply", beta2, Qf), Qf)
    r = op("sqrt", op("add", op("absolute", y), TINY))
    s = op("copysign", r, y)
    r_under = op("maximum", s, 0.0)                                   # √y where y ≥ 0, else 0
    r_over = op("subtract", r_under, s)                               # √−y where y < 0, else 0
    G = op("divide", op("add", op("arctanh", r_under), op("arctan", r_over)), r)
    V2 = op("multiply", Qf, G)
    # the moments j₂ = 2i₂, j₃ = 2i₃
    A = op("subtract", q, n)
    Bv = op("subtract", op("multiply", n, 3.0), q)
    j2 = op("subtract", 2.0, op("add", op("multiply", A, U2), op("multiply", Bv, V2)))
    E = op("subtract", A, n)                                          # q − 2n
    n2 = op("multiply", n, n)
    j3 = op("subtract", K("mean_omega_squared_twice", 2 * (b**3 - a**3) / (3 * w),
                          "twice the band mean of ω², rad²/s²"),
            op("add", op("multiply", E, j2), op("multiply", n2, op("subtract", U2, V2))))
    p.output("rms_lambda", op("sqrt", op("multiply", j2, K("stroke_scale", mu**2 / 2,
                                                           "(m/m_eq)²/2, 1"))))
    ch = op("multiply", op("add", op("multiply", cc, K("power_quadratic", -h2 * mu**2 / 4,
                                                       "−h₂(m/m_eq)²/4 with c_h = h₁c − h₂c², "
                                                       "m/(N·s)")),
                           K("power_linear", h1 * mu**2 / 4, "h₁(m/m_eq)²/4, 1")), cc)
    p.output("avg_p", op("multiply", ch, j3))
    Fq = op("subtract", q, op("multiply", n, K("inertance_shift", 2 * mup / (1 + mup),
                                              "2m'/(m_eq + m'), 1")))
    inner = op("add", op("multiply", Fq, j3), op("multiply", n2, j2))
    a2 = op("add", op("multiply", inner, K("acceleration_scale", (1 - mup**2) / 2,
                                           "(1 − (m'/m_eq)²)/2, 1")),
            K("acceleration_offset", mup**2 * (b**5 - a**5) / (5 * w),
              "(m'/m_eq)² times the band mean of ω⁴, rad⁴/s⁴"))
    p.output("rms_a", op("sqrt", a2))
    # bounce: x = 1/ω*² = (n − q/2)/n² = E/(−2n²), clipped; λ² = μ²/((1 − nx)² + qx)
    # (not 1 + x(n²x + E), which cancels to O(ζ²) near a light-damping peak)
    x = op("divide", E, op("multiply", n2, -2.0))
    x = op("clip", x, K("band_high_inverse_squared", 1 / b**2, "1/ω_high², s²/rad²"),
           K("band_low_inverse_squared", 1 / a**2, "1/ω_low², s²/rad²"))
    one_nx = op("subtract", 1.0, op("multiply", n, x))
    f = op("add", op("multiply", one_nx, one_nx), op("multiply", q, x))
    p.output("max_lambda", op("divide", K("mass_ratio", mu, "m/m_eq, 1"), op("sqrt", f)))
    return p


def _reference(means, lam2, w_star_sq, symbols):
    """The divided-difference closed form of ``band_means`` at one point, in mpmath: the
    divided differences from the complex roots of D(σ) (independent of T and G)."""
    om_lo, om_hi, c_eq, dd_F, dd_H, c_h = symbols
    plant = (m, m_i, k, c_f, c)
    fs = [sympy.lambdify((om_lo, om_hi, m, m_i, k, c_eq, c_h, dd_F, dd_H), e, "mpmath")
          for e in means]
    lam = sympy.lambdify((omega,) + plant, sympy.sqrt(lam2), "mpmath")
    wss = sympy.lambdify(plant, w_star_sq, "mpmath")

    def F(sig, lo, hi):
        r = mpmath.sqrt(-sig)
        return mpmath.atan((hi - lo) * r / (r**2 + hi * lo)) / r

    def evaluate(lo, hi, mm, mi, kk, cf, cc, ch):
        M, C = mm + mi, cf + cc
        disc = mpmath.sqrt(mpmath.mpc((C**2 - 2 * kk * M)**2 - 4 * M**2 * kk**2))
        s1 = (-(C**2 - 2 * kk * M) + disc) / (2 * M**2)
        s2 = (-(C**2 - 2 * kk * M) - disc) / (2 * M**2)
        if abs(s1 - s2) > mpmath.mpf(10)**-20 * abs(s1):
            ddF = (F(s1, lo, hi) - F(s2, lo, hi)) / (s1 - s2)
            ddH = (s1 * F(s1, lo, hi) - s2 * F(s2, lo, hi)) / (s1 - s2)
        else:                                  # coalesced roots: the derivatives at s̄
            sb = (s1 + s2) / 2
            ddF = mpmath.diff(lambda x: F(x, lo, hi), sb)
            ddH = mpmath.diff(lambda x: x * F(x, lo, hi), sb)
        vals = [mpmath.re(f(lo, hi, mm, mi, kk, C, ch, ddF, ddH)) for f in fs]
        w2 = wss(mm, mi, kk, cf, cc)
        w = mpmath.sqrt(w2) if w2 > 0 else mpmath.inf
        w = min(max(w, lo), hi)
        return {"rms_a": mpmath.sqrt(vals[0]), "avg_p": vals[1],
                "rms_lambda": mpmath.sqrt(vals[2]), "max_lambda": lam(w, mm, mi, kk, cf, cc)}

    return evaluate


def prove_program(p: Program, means, lam2, w_star_sq, c_h_of_c, symbols, points=40):
    """The program equals the divided-difference closed form to 1e-30 (50 digits) at
    random points: under- and over-damped plants, within 1e-9 of critical damping and at
    it, bands below, across and above resonance."""
    om_lo, om_hi = symbols[0], symbols[1]
    reference = _reference(means, lam2, w_star_sq, symbols)
    chain = args(*MOTOR_CHAIN)
    coef = {name: sympy.lambdify((om_lo, om_hi, m, m_i, c_f) + tuple(a.symbol for a in chain),
                                 expr, "mpmath") for name, (expr, _) in p.coefficients.items()}
    c_h_fn = sympy.lambdify((c,) + tuple(a.symbol for a in chain), c_h_of_c, "mpmath")
    rng = random.Random(20261216)
    regimes = ("under", "over", "near", "critical")
    with mpmath.workdps(50):
        for i in range(points):
            regime = regimes[i % len(regimes)]
            lo = mpmath.mpf(rng.uniform(1.0, 40.0))
            hi = lo + mpmath.mpf(rng.uniform(1.0, 120.0))
            mm, mi = mpmath.mpf(rng.uniform(5, 60)), mpmath.mpf(rng.uniform(1, 40))
            kk = mpmath.mpf(10 ** rng.uniform(3.5, 5.5))
            cf = mpmath.mpf(rng.uniform(10, 300))
            crit = 2 * mpmath.sqrt(kk * (mm + mi))
            ceq = {"under": crit * rng.uniform(0.02, 0.9), "over": crit * rng.uniform(1.1, 6),
                   "near": crit * (1 + rng.choice((-1, 1)) * 10 ** rng.uniform(-12, -9)),
                   "critical": crit}[regime]
            cc = ceq - cf
            if cc <= 0:
                cc = ceq = cf + 1
            chain_vals = [mpmath.mpf(rng.uniform(*a.sample)) for a in chain]
            cvals = {name: f(lo, hi, mm, mi, cf, *chain_vals) for name, f in coef.items()}
            got = p.evaluate({"spring_constant": kk, "electrical_damping": cc}, cvals)
            want = reference(lo, hi, mm, mi, kk, cf, cc, c_h_fn(cc, *chain_vals))
            for name, value in want.items():
                err = abs(got[name] / value - 1)
                require(err < mpmath.mpf(10)**-30, detail=(regime, name, got[name], value))


def program_kernel(p: Program, omega_low_arg, omega_high_arg) -> Kernel:
    """The scalar coefficients of the program as one generated kernel."""
    return Kernel(
        "band_index_coefficients",
        "Scalar coefficients of the band-index program (evaluated once per call)",
        (omega_low_arg, omega_high_arg) + args("sprung_mass", "inertance", "inherent_damping")
        + args(*MOTOR_CHAIN),
        tuple(Output(name, expr, doc) for name, (expr, doc) in p.coefficients.items()),
        thesis="eqs. 25, 34, 37",
        notes="Everything of the band indices that depends on scalar parameters only; "
              "the per-point work is the program BAND_INDEX_PROGRAM.")
