"""The ASTM E1926 Golden Car: road-to-suspension transfer function and expected IRI.

The quarter car per unit sprung mass (sprung z_s, unsprung z_u, road y; k1 tire and k2
suspension stiffness per unit sprung mass in s⁻², c damping in s⁻¹, μ the mass ratio):

    z̈_s = −c (ż_s − ż_u) − k2 (z_s − z_u)
    μ z̈_u = c (ż_s − ż_u) + k2 (z_s − z_u) − k1 (z_u − y)

Laplace-transformed and solved by SymPy for ``H(s) = (Z_s − Z_u)/Y``; the relative
velocity is ``s H``. As an independent check the same H is computed as
``C (sI − A)⁻¹ B`` from the first-order state-space form.

Expected IRI of an ISO 8608 road with waviness 2: the road velocity is white with
one-sided PSD 2π G0 V per rad/s (G0 = G_d(n0) n0²), so the relative velocity has
variance ``σ² = π G0 V I₄`` with ``I₄ = ∫_{-∞}^{∞} |H(iω)|² dω`` (``H = sH/s``; closed form
from ``derivations.spectral``); the response is Gaussian, ``E|v| = √(2/π) σ``, and the
IRI is ``1000 E|v| / V`` in m/km:

    IRI_point = 1000 √(2 G0 I₄ / V).

This is the point-contact value (no 250 mm moving average); the moving average
multiplies the road PSD by sinc²(nB), which is not rational, and is integrated
numerically at run time (``symsusp.roads.iri.expected_iri``).
"""

from __future__ import annotations

import sympy
from sympy import Rational

from derivations import spectral
from derivations.common import require
from symsusp.codegen import Arg, Equation, Kernel, Module, Output

s = sympy.Symbol("s")
k1 = sympy.Symbol("k_1", positive=True)
k2 = sympy.Symbol("k_2", positive=True)
c = sympy.Symbol("c_s", positive=True)
mu = sympy.Symbol("mu", positive=True)
V = sympy.Symbol("V", positive=True)
G_d = sympy.Symbol("G_d", positive=True)
IRI = sympy.Symbol("IRI", positive=True)
N0 = Rational(1, 10)                           # ISO 8608 n0, cycle/m

CAR_ARGS = (
    Arg(k1, "tire stiffness per unit sprung mass k1, s⁻² (E1926: 653)", (300.0, 1000.0),
        "k1"),
    Arg(k2, "suspension stiffness per unit sprung mass k2, s⁻² (E1926: 63.3)",
        (30.0, 100.0), "k2"),
    Arg(c, "suspension damping per unit sprung mass c, s⁻¹ (E1926: 6.0)", (3.0, 10.0), "c"),
    Arg(mu, "unsprung to sprung mass ratio μ, 1 (E1926: 0.15)", (0.1, 0.3), "mu"),
)
ARG_SPEED = Arg(V, "simulated speed V, m/s (E1926: 80 km/h)", (5.0, 40.0), "speed")
ARG_ROUGH = Arg(G_d, "road roughness G_d(n0) at n0 = 0.1 cycle/m, m³", (1e-6, 1e-2),
                "road_roughness")
ARG_IRI = Arg(IRI, "International Roughness Index, m/km", (0.5, 20.0), "iri")


def transfer_function():
    """H(s) = (Z_s − Z_u)/Y from the Laplace-transformed equations of motion."""
    Zs, Zu, Y = sympy.symbols("Z_s Z_u Y")
    rel = Zs - Zu
    equations = [sympy.Eq(s**2 * Zs, -c * s * rel - k2 * rel),
                 sympy.Eq(mu * s**2 * Zu, c * s * rel + k2 * rel - k1 * (Zu - Y))]
    sol = sympy.solve(equations, [Zs, Zu], dict=True)[0]
    return sympy.factor((sol[Zs] - sol[Zu]) / Y)


def transfer_function_state_space():
    """The same H as C (sI − A)⁻¹ B of the state form (z_s, ż_s, z_u, ż_u)."""
    A = sympy.Matrix([[0, 1, 0, 0],
                      [-k2, -c, k2, c],
                      [0, 0, 0, 1],
                      [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    B = sympy.Matrix([0, 0, 0, k1 / mu])
    C = sympy.Matrix([[1, 0, -1, 0]])
    return sympy.factor((C * (s * sympy.eye(4) - A).inv() * B)[0, 0])


def coefficients(H):
    """Ascending numerator (4) and denominator (5) coefficients, denominator as solved."""
    num, den = sympy.fraction(sympy.cancel(H))
    num_p, den_p = sympy.Poly(num, s), sympy.Poly(den, s)
    require(den_p.degree() == 4 and num_p.degree() <= 3, "H is strictly proper of degree 4",
            detail=(num_p.degree(), den_p.degree()))
    sign = 1 if den_p.LC().is_positive else -1
    b = [sympy.factor(sign * num_p.coeff_monomial(s**i)) for i in range(4)]
    a = [sympy.factor(sign * den_p.coeff_monomial(s**i)) for i in range(5)]
    return b, a


def spectral_integral(b, a):
    """I₄ = ∫|H(iω)|² dω from the closed form of ``derivations.spectral``."""
    value = spectral.integral_by_partial_fractions(4)[0]
    sa, sb = spectral.coefficient_symbols(4)
    return sympy.factor(value.xreplace(dict(zip(sa, a)) | dict(zip(sb, b))))


def derive() -> Module:
    H = transfer_function()
    require(sympy.simplify(H - transfer_function_state_space()) == 0,
            "the transfer function equals C (sI - A)^-1 B of the state form")
    b, a = coefficients(H)
    I4 = spectral_integral(b, a)
    g0 = G_d * N0**2
    iri_point = 1000 * sympy.sqrt(2 * g0 * I4 / V)
    roughness = sympy.factor(sympy.solve(sympy.Eq(IRI, iri_point), G_d)[0])
    require(sympy.simplify(iri_point.subs(G_d, roughness) - IRI) == 0,
            "the inverse gives back the IRI")
    kernels = [
        Kernel("relative_displacement_coefficients",
               "Coefficients of (Z_s − Z_u)/Y of the Golden Car, ascending powers of s",
               CAR_ARGS,
               tuple(Output(f"b_{i}", b[i], f"numerator coefficient of s^{i}, s^{i - 2}")
                     for i in range(4))
               + tuple(Output(f"a_{i}", a[i], f"denominator coefficient of s^{i}, s^{i - 4}")
                       for i in range(5)),
               notes="Derived from the Laplace-transformed equations of motion; the "
                     "relative velocity ż_s − ż_u is s times this transfer function."),
        Kernel("relative_velocity_variance_integral",
               "I₄ = ∫|(Z_s − Z_u)/Y (iω)|² dω over the real line, rad/s",
               CAR_ARGS, (Output("I_4", I4, "spectral integral I₄, rad/s"),)),
        Kernel("expected_iri_point",
               "Expected IRI of an ISO 8608 road (w = 2), point contact, m/km",
               (ARG_ROUGH, ARG_SPEED) + CAR_ARGS,
               (Output("iri_point", iri_point,
                       "1000·√(2/π)·σ/V with σ² = πG0V·I₄, m/km"),),
               notes="Without the 250 mm moving average of ASTM E1926 (see "
                     "symsusp.roads.iri.expected_iri for the filtered value)."),
        Kernel("roughness_for_iri_point",
               "G_d(n0) of the ISO 8608 road (w = 2) whose point-contact IRI is given, m³",
               (ARG_IRI, ARG_SPEED) + CAR_ARGS,
               (Output("road_roughness", roughness, "G_d(n0), m³"),)),
    ]
    H_sym = sympy.Symbol("H_{GC}(s)")
    equations = [
        Equation("golden_car:H", H_sym, H, "",
                 "Golden Car (ASTM E1926), road elevation to suspension stroke, per unit "
                 "sprung mass."),
        Equation("golden_car:iri", sympy.Symbol("IRI_{point}"), iri_point, "",
                 "Expected IRI of an ISO 8608 road (w = 2) in m/km, "
                 "$E|v| = \\sqrt{2/\\pi}\\,\\sigma$."),
    ]
    return Module(
        name="golden_car",
        title="The ASTM E1926 Golden Car and the expected IRI of an ISO 8608 road",
        doc="Transfer function of the Golden Car from road elevation to suspension stroke,\n"
            "the spectral integral of its relative velocity on a w = 2 road, and the\n"
            "expected point-contact IRI with its inverse.",
        kernels=kernels,
        equations=equations,
        constants={"GOLDEN_CAR": ({"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15},
                                  "ASTM E1926 parameters per unit sprung mass"),
                   "REFERENCE_SPATIAL_FREQUENCY": (0.1, "ISO 8608 n0, cycle/m")},
    )
