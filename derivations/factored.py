"""Closed forms as products of few polynomials in the design variables (k, c_eq).

A design study evaluates the same closed forms at many scattered (k, c) points with the
rest of the model fixed. Written out, a variance is a large rational function of every
parameter; but as a function of the spring constant k and the total damping
c_eq = c_f + c alone it factors into a handful of small polynomials whose coefficients
depend only on the fixed parameters, and the variances of one model share most of their
denominator factors. :func:`factor_in_design_variables` finds those factors; the run time
(:mod:`symsusp.core.factored`) evaluates the coefficient table once per call and each
polynomial once per point by Horner's rule, in place, in cache-sized blocks.
"""

from __future__ import annotations

import random

import sympy

from derivations.common import require


def _canonical(poly: sympy.Poly) -> tuple[sympy.Poly, int]:
    """``poly`` with a positive leading coefficient sign, and the sign taken out."""
    lead = poly.coeffs()[0]
    sign = -1 if sympy.sign(lead) == -1 or (lead.could_extract_minus_sign()) else 1
    return (poly * sign, sign)


def factor_in_design_variables(named: dict, variables: tuple, check_symbols=()):
    """Each expression as gain × Π P_j(x, y)^e_j with polynomial factors P_j shared.

    Parameters
    ----------
    named : dict of str -> sympy.Expr
        Expressions rational in ``variables`` (coefficients may contain other symbols).
    variables : tuple of sympy.Symbol
        The design variables (x, y), e.g. (k, c_eq).
    check_symbols : iterable of sympy.Symbol
        Every other free symbol, for the exact identity check at random rational points.

    Returns
    -------
    plans : dict of str -> (sympy.Expr, list of (str, int))
        For each expression its gain (free of ``variables``) and the factors with their
        exponents (positive in the numerator, negative in the denominator).
    polys : dict of str -> sympy.Poly
        The distinct factors ``"f<i>"``, polynomials in ``variables`` with a leading
        coefficient of positive sign, shared by every expression that has them.
    """
    polys: dict = {}
    plans: dict = {}
    for name, expr in named.items():
        top, bottom = sympy.fraction(sympy.factor(expr))
        gain = sympy.Integer(1)
        plan = []
        for f, mult in _factors(top) + [(f, -mult) for f, mult in _factors(bottom)]:
            if not f.has(*variables):
                gain *= f**mult
                continue
            p, sign = _canonical(sympy.Poly(f, *variables))
            gain *= sympy.Integer(sign) ** mult
            for key, q in polys.items():
                if q == p:
                    break
            else:
                key = f"f{len(polys)}"
                polys[key] = p
            plan.append((key, mult))
        plans[name] = (gain, sorted(plan, key=lambda item: (-item[1], item[0])))
        # exact identity at random rational points (Schwartz-Zippel): the factors
        # multiply back to the expression
        rng = random.Random(name)
        for _ in range(2):
            point = {s: sympy.Rational(rng.randint(1, 97), rng.randint(1, 97))
                     for s in (*variables, *check_symbols)}
            product = gain.xreplace(point)
            for key, exponent in plans[name][1]:
                product *= polys[key].as_expr().xreplace(point) ** exponent
            require(sympy.cancel(expr.xreplace(point) - product) == 0,
                    "factored form differs from the expression", detail=name)
    return plans, polys


def _factors(product) -> list[tuple]:
    """(base, multiplicity) of each factor of a product that ``sympy.factor`` returned
    (its numeric coefficient included as a base of multiplicity 1)."""
    out = []
    for arg in sympy.Mul.make_args(product):
        base, exp = arg.as_base_exp()
        if exp.is_Integer and exp > 0:
            out.append((base, int(exp)))
        else:
            out.append((arg, 1))
    return out


def coefficient_table(poly: sympy.Poly) -> list[list]:
    """table[i][j]: the coefficient of x^i y^j (rows over the powers of x, each as long
    as its highest power of y plus one)."""
    degree = {}
    for (i, j), _ in poly.terms():
        degree[i] = max(degree.get(i, 0), j)
    rows = [[sympy.Integer(0)] * (degree.get(i, 0) + 1) for i in range(max(degree) + 1)]
    for (i, j), value in poly.terms():
        rows[i][j] = value
    return rows
