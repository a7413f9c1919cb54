"""Thesis §7.2, future work 2: the nonlinear springs of Ch. 5 on random roads.

Statistical linearisation with Gaussian closure: the stroke z of a suspension driven by a
Gaussian road is taken as Gaussian, z ~ N(0, σ²), and the spring force F(z) is replaced by
the linear spring k_eq z that minimises the mean-square error E[(F(z) − k_eq z)²], which
gives k_eq = E[z F(z)] / E[z²]. SymPy integrates E[z F(z)] against the normal density for

* the Duffing spring of Ch. 5.2, F(z) = k z + k₃ z³;
* the piecewise-linear spring of Ch. 5.4 (eq. 132), F(z) = k₁ z below the clearance Δ and
  k₁ z + k₂ (|z| − Δ) sgn z beyond it (the second spring k₂ engaged).

The run-time layer iterates k_eq with the linear closed forms of Ch. 4 (σ² = E[z²] of the
linear rig with k_eq) to self-consistency.
"""

from __future__ import annotations

import sympy
from sympy import exp, integrate, oo, pi, sqrt

from derivations.common import require
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

z = sympy.Symbol("z", real=True)
sigma = sympy.Symbol("sigma", positive=True)
k, k3, k1, k2, gap = sympy.symbols("k k_3 k_1 k_2 Delta", positive=True)
variance = sympy.Symbol("sigma2", positive=True)

ARGS = {
    "spring_constant": Arg(k, "linear spring constant k, N/m", (5e3, 1e5), "spring_constant"),
    "cubic_stiffness": Arg(k3, "cubic stiffness k₃ of F = k z + k₃ z³, N/m³", (1e5, 1e9),
                           "cubic_stiffness"),
    "first_stiffness": Arg(k1, "stiffness k₁ inside the clearance, N/m", (5e3, 1e5),
                           "first_stiffness"),
    "second_stiffness": Arg(k2, "stiffness k₂ added beyond the clearance, N/m", (0.0, 2e5),
                            "second_stiffness"),
    "gap": Arg(gap, "clearance Δ of the second spring, m", (1e-3, 2e-2), "gap"),
    "variance": Arg(variance, "variance σ² = E[z²] of the stroke, m²", (1e-6, 1e-3),
                    "variance"),
}


def gaussian_expectation(expr, lower=-oo, upper=oo):
    """∫ expr φ_σ(z) dz over [lower, upper], φ_σ the N(0, σ²) density."""
    density = exp(-z**2 / (2 * sigma**2)) / (sigma * sqrt(2 * pi))
    return integrate(expr * density, (z, lower, upper))


def duffing_stiffness():
    """k_eq of F = k z + k₃ z³, in σ² (E[z F]/E[z²])."""
    force = k * z + k3 * z**3
    k_eq = sympy.simplify(gaussian_expectation(z * force) / sigma**2)
    return sympy.expand(k_eq.subs(sigma, sqrt(variance)))


def piecewise_stiffness():
    """k_eq of the piecewise spring, in σ²: the force is odd, so E[z F] is twice the
    integral over z > 0; beyond Δ the second spring adds k₂ (z − Δ)."""
    inside = gaussian_expectation(z * k1 * z, 0, oo)
    beyond = gaussian_expectation(z * k2 * (z - gap), gap, oo)
    k_eq = sympy.simplify(2 * (inside + beyond) / sigma**2)
    return sympy.simplify(k_eq.subs(sigma, sqrt(variance)))


def derive() -> Module:
    duffing = duffing_stiffness()
    require(sympy.simplify(duffing - (k + 3 * k3 * variance)) == 0)
    piecewise = piecewise_stiffness()
    # checks: k₂ = 0 is the linear spring; Δ → 0 engages k₂ everywhere; Δ → ∞ never
    require(sympy.simplify(piecewise.subs(k2, 0) - k1) == 0)
    require(sympy.simplify(sympy.limit(piecewise, gap, 0) - (k1 + k2)) == 0)
    require(sympy.limit(piecewise, gap, oo) == k1)
    # the same in the complementary error function (the form printed in the docs)
    erfc_form = k1 + k2 * sympy.erfc(gap / sqrt(2 * variance))
    require(sympy.simplify((piecewise - erfc_form).rewrite(sympy.erf)) == 0)
    kernels = [
        Kernel("duffing_equivalent_stiffness",
               "Equivalent stiffness of the Duffing spring under Gaussian closure",
               (ARGS["spring_constant"], ARGS["cubic_stiffness"], ARGS["variance"]),
               (Output("equivalent_stiffness", duffing,
                       "k_eq = E[z F(z)]/E[z²], N/m"),),
               notes="F(z) = k z + k₃ z³ and z ~ N(0, σ²)."),
        Kernel("piecewise_equivalent_stiffness",
               "Equivalent stiffness of the piecewise-linear spring under Gaussian closure",
               (ARGS["first_stiffness"], ARGS["second_stiffness"], ARGS["gap"],
                ARGS["variance"]),
               (Output("equivalent_stiffness", erfc_form,
                       "k_eq = E[z F(z)]/E[z²], N/m"),),
               notes="F(z) = k₁ z inside the clearance Δ, k₁ z + k₂ (|z| − Δ) sgn z beyond it "
                     "(thesis eq. 132), and z ~ N(0, σ²)."),
    ]
    eqs = [
        Equation("random_nonlinear:duffing", sympy.Symbol("k_{eq}"), duffing,
                 note="Duffing spring, Gaussian closure: k_eq = E[z F]/E[z²]."),
        Equation("random_nonlinear:piecewise", sympy.Symbol("k_{eq}"), erfc_form,
                 note="Piecewise-linear spring (eq. 132), Gaussian closure."),
    ]
    return Module(
        name="random_nonlinear",
        title="Nonlinear springs on random roads (thesis §7.2, future work 2)",
        doc="Equivalent stiffness of the Duffing and the piecewise-linear spring under\n"
            "statistical linearisation with Gaussian closure, k_eq = E[z F(z)]/E[z²].",
        kernels=kernels,
        equations=eqs,
    )
