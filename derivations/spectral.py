"""Spectral integrals ∫|B(iω)/A(iω)|² dω over the real line, from first principles.

For a Hurwitz denominator ``A(s) = a_0 + a_1 s + … + a_n s^n`` and a numerator
``B(s) = b_0 + … + b_{n-1} s^{n-1}``, the even function ``B(s)B(-s)/(A(s)A(-s))`` is
split into partial fractions ``Q(s)/A(s) + Q(-s)/A(-s)`` with ``deg Q ≤ n-1``. Matching
the coefficients of ``s^0, s^2, …, s^{2n-2}`` in

    B(s) B(-s) = Q(s) A(-s) + Q(-s) A(s)

gives n linear equations for the coefficients of Q. ``Q(s)/A(s)`` has all its poles in the
left half plane, and ``∫ Re[r/(iω - p)] dω = π Re r`` for ``Re p < 0``, so

    I_n = ∫_{-∞}^{∞} |B(iω)/A(iω)|² dω = 2π Σ residues of Q/A = 2π q_{n-1} / a_n.

SymPy solves the linear system by Cramer's rule for ``q_{n-1}``. As an independent
derivation, the result is compared symbolically with the Lyapunov solution
``2π C P Cᵀ`` (``A_c P + P A_cᵀ + e eᵀ = 0``, companion realisation) for n ≤ 4, and
with an exact rational Lyapunov solve at a Hurwitz point for n = 5, 6.
"""

from __future__ import annotations

import sympy

from derivations.common import require
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

s = sympy.Symbol("s")
MAX_ORDER = 6


def coefficient_symbols(n: int):
    """Symbols ``a_0 … a_n`` (denominator) and ``b_0 … b_{n-1}`` (numerator)."""
    a = sympy.symbols(f"a_0:{n + 1}", real=True)
    b = sympy.symbols(f"b_0:{n}", real=True)
    return a, b


def _mirror(poly):
    return poly.subs(s, -s)


def integral_by_partial_fractions(n: int):
    """Closed form of I_n = ∫|B/A|² dω, with the Hurwitz-type determinant it divides by.

    Returns
    -------
    value : sympy.Expr
        ``2π q_{n-1}/a_n`` as ``2π·numerator / (a_n·determinant)``.
    numerator, determinant : sympy.Expr
        Cramer's-rule determinants (expanded / factored).
    """
    a, b = coefficient_symbols(n)
    q = sympy.symbols(f"q_0:{n}")
    A = sum(a[i] * s**i for i in range(n + 1))
    B = sum(b[i] * s**i for i in range(n))
    Q = sum(q[i] * s**i for i in range(n))
    identity = sympy.Poly(sympy.expand(B * _mirror(B) - Q * _mirror(A) - _mirror(Q) * A), s)
    # Odd powers vanish identically; s^{2n} cannot occur (deg Q A = 2n - 1).
    require(all(identity.coeff_monomial(s**(2 * j + 1)) == 0 for j in range(n)))
    equations = [identity.coeff_monomial(s**(2 * j)) for j in range(n)]
    M, rhs = sympy.linear_eq_to_matrix(equations, q)
    determinant = sympy.factor(M.det(method="berkowitz"))
    M_last = M.copy()
    M_last[:, n - 1] = rhs
    numerator = sympy.expand(M_last.det(method="berkowitz"))
    # Cancel the common power of 2 and the sign so that the printed form is compact.
    value = sympy.factor(2 * sympy.pi * numerator / (a[n] * determinant))
    return value, numerator, determinant


def integral_by_lyapunov(n: int):
    """I_n from the symbolic Lyapunov equation of the controllable companion realisation."""
    a, b = coefficient_symbols(n)
    # ẋ = F x + e u, y = h x, with transfer function B/A (a_n normalised into F, e).
    F = sympy.zeros(n, n)
    for i in range(n - 1):
        F[i, i + 1] = 1
    for j in range(n):
        F[n - 1, j] = -a[j] / a[n]
    e = sympy.zeros(n, 1)
    e[n - 1] = 1 / a[n]
    h = sympy.Matrix([[b[j] for j in range(n)]])
    P = sympy.Matrix(n, n, lambda i, j: sympy.Symbol(f"p_{min(i, j)}{max(i, j)}"))
    unknowns = sorted(P.free_symbols, key=lambda x: x.name)
    L = F * P + P * F.T + e * e.T
    sol = sympy.solve([L[i, j] for i in range(n) for j in range(i, n)], unknowns, dict=True)[0]
    return 2 * sympy.pi * (h * P.subs(sol) * h.T)[0, 0]


def integral_by_lyapunov_at(n: int, point: dict):
    """The Lyapunov value of :func:`integral_by_lyapunov` at exact rational coefficients."""
    a, b = coefficient_symbols(n)
    F = sympy.zeros(n, n)
    for i in range(n - 1):
        F[i, i + 1] = 1
    for j in range(n):
        F[n - 1, j] = -point[a[j]] / point[a[n]]
    e = sympy.zeros(n, 1)
    e[n - 1] = 1 / point[a[n]]
    h = sympy.Matrix([[point[b[j]] for j in range(n)]])
    P = sympy.Matrix(n, n, lambda i, j: sympy.Symbol(f"p_{min(i, j)}{max(i, j)}"))
    unknowns = sorted(P.free_symbols, key=lambda x: x.name)
    L = F * P + P * F.T + e * e.T
    sol = sympy.solve([L[i, j] for i in range(n) for j in range(i, n)], unknowns, dict=True)[0]
    return 2 * sympy.pi * (h * P.subs(sol) * h.T)[0, 0]


def sample_ranges(n: int):
    """Sample ranges for the tests: coefficients of (s+1)(s+2)…(s+n) within ±10 %.

    Random coefficients are rarely Hurwitz for n ≥ 3; near this well-separated root set
    every sampled polynomial is (checked by the tests of the numeric layer).
    """
    poly = sympy.Poly(sympy.prod([s + i for i in range(1, n + 1)]), s)
    coeffs = [float(poly.coeff_monomial(s**i)) for i in range(n + 1)]
    return [(0.9 * x, 1.1 * x) for x in coeffs]


def kernels_and_equations():
    kernels, equations = [], []
    for n in range(1, MAX_ORDER + 1):
        value, _num, det = integral_by_partial_fractions(n)
        a, b = coefficient_symbols(n)
        if n <= 4:
            require(sympy.simplify(integral_by_lyapunov(n) - value) == 0, detail=n)
        else:  # exact rational Lyapunov solve at a Hurwitz point ((s+1)…(s+n), b = 1…n)
            point = dict(zip(a, sympy.Poly(sympy.prod([s + i for i in range(1, n + 1)]),
                                           s).all_coeffs()[::-1]))
            point.update({b[i]: sympy.Integer(i + 1) for i in range(n)})
            lyap = integral_by_lyapunov_at(n, point)
            require(sympy.simplify(lyap - value.xreplace(point)) == 0, detail=n)
        ranges = sample_ranges(n)
        args = tuple(Arg(a[i], f"denominator coefficient of s^{i}, any consistent unit",
                         ranges[i], f"a{i}") for i in range(n + 1))
        args += tuple(Arg(b[i], f"numerator coefficient of s^{i}, any consistent unit",
                          (0.5, 2.0), f"b{i}") for i in range(n))
        kernels.append(Kernel(
            f"spectral_integral_{n}",
            f"∫_{{-∞}}^{{∞}} |B(iω)/A(iω)|² dω for a Hurwitz denominator of degree {n}",
            args,
            (Output("integral", value, "∫|B(iω)/A(iω)|² dω over the real line "
                    "(unit of (b/a)² · rad/s)"),),
            thesis="eqs. 52-53, 56, 65" if n in (3, 5) else "eqs. 52-53",
            notes="The denominator must be Hurwitz (check with "
                  "symsusp.stochastic.spectral.hurwitz_margin); otherwise the value is "
                  "meaningless.",
        ))
        equations.append(Equation(
            f"spectral:I{n}", sympy.Symbol(f"I_{n}"), value, "53" if n in (3, 5) else "",
            "Derived from $B(s)B(-s) = Q(s)A(-s) + Q(-s)A(s)$, $I = 2\\pi q_{n-1}/a_n$."))
    return kernels, equations


def derive() -> Module:
    kernels, equations = kernels_and_equations()
    return Module(
        name="spectral",
        title="Spectral integrals of rational spectra (thesis eqs. 52-53)",
        doc="Closed forms of the integral over the real line of |B(iω)/A(iω)|² for Hurwitz\n"
            "denominators of degree 1 to 6, derived by partial fractions and checked\n"
            "against a symbolic Lyapunov solution.",
        kernels=kernels,
        equations=equations,
        constants={"MAX_ORDER": (MAX_ORDER, "Highest denominator degree with a closed form")},
    )
