"""derivations.stochastic helpers that are fast enough to test on their own."""

from __future__ import annotations

import random

import sympy

from derivations import stochastic as S
from derivations.common import c, c_f, k, m


def _random_nested(rng, depth=3):
    """A product/sum/power of small polynomials in c, k, m, c_f and π (unexpanded)."""
    atoms = [c, k, m, c_f, sympy.pi, sympy.Integer(rng.randint(1, 9))]
    if depth == 0:
        return rng.choice(atoms) * rng.randint(-5, 5) + rng.choice(atoms)
    a, b = _random_nested(rng, depth - 1), _random_nested(rng, depth - 1)
    return rng.choice([a * b, a + b, a**2 * b - b, (a + 3) * (b - c)])


def test_poly_over_the_rest_is_sympys_poly():
    """The fast conversion gives the Poly SymPy builds itself (same domain, same
    representation), and SymPy's own where the ring cannot hold the expression."""
    rng = random.Random(7)
    cases = [_random_nested(rng) for _ in range(25)]
    cases += [c**2 / 3 + k * c, sympy.sqrt(k) * c + 1, sympy.Integer(4) * c, c * sympy.E + 1]
    for expr in cases:
        want = sympy.Poly(expr, c)
        got = S._poly_over_the_rest(expr, c)
        assert got == want and got.domain == want.domain and got.rep == want.rep, expr
