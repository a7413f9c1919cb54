"""derivations.models._nonlinear: the nonlinear spring element and the time-domain equations
of motion, against the Laplace-domain engine, Lagrange's equations, energy balances
integrated with solve_ivp, and the rig's Laplace-transformed Newton law."""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from scipy.integrate import solve_ivp

from derivations import damper, duffing, linear, piecewise
from derivations.common import c, c_f, k, m, m_i
from derivations.models import quarter_car, rig
from derivations.models._nonlinear import (DEFLECTION, NonlinearSpring, equations_of_motion,
                                           t, with_springs)
from derivations.models.base import ROAD, ROAD_DISPLACEMENT, ModelError, Spring, s
from symsusp.codegen import Arg

z = DEFLECTION
k_N = sympy.Symbol("k_N", positive=True, real=True)
CUBIC = Arg(k_N, "cubic stiffness k_N, N/m³", (1e5, 1e9), "cubic_stiffness")
QC_SPRING = Spring("body", "wheel", k)


def cubic_quarter_car():
    """The quarter car with its suspension spring replaced by k z + k_N z³."""
    spring = NonlinearSpring("body", "wheel", k * z + k_N * z**3)
    return with_springs(quarter_car.MODEL, spring, replacing=(QC_SPRING,),
                        parameters=(CUBIC,))


def laplace(expr, eom):
    """Zero-initial-condition Laplace transform of an expression linear in the motions."""
    symbol = {eom.road: ROAD_DISPLACEMENT}
    symbol.update({x: sympy.Symbol(f"X_{node}") for node, x in eom.positions.items()})
    symbol.update({u: sympy.Symbol("U") for u in eom.controls.values()})
    mapping = {d: s**d.derivative_count * symbol[d.expr] for d in expr.atoms(sympy.Derivative)}
    mapping.update(symbol)
    return sympy.expand(expr.xreplace(mapping))


@pytest.mark.parametrize("name", linear.model_names())
def test_linear_models_transform_to_the_engines_dynamic_stiffness(name):
    model = linear.load_model(name)
    eom = equations_of_motion(model)
    D, F, G = linear.dynamic_stiffness(model)
    X = sympy.Matrix([model.displacement(node) for node in model.nodes])
    U = sympy.Symbol("U")
    expected = (D * X - F * ROAD_DISPLACEMENT - G * U).applyfunc(sympy.expand)
    mine = eom.residuals.applyfunc(lambda e: laplace(e, eom))
    assert (mine - expected).applyfunc(sympy.expand) == sympy.zeros(len(model.nodes), 1)
    assert set(eom.controls) == {el.name for el in model.controls()}


def test_a_nonlinear_spring_with_a_linear_law_is_the_linear_spring():
    for model, spring in ((rig.MODEL, Spring("body", ROAD, k)), (quarter_car.MODEL, QC_SPRING)):
        same = with_springs(model, NonlinearSpring(spring.a, spring.b, k * z),
                            replacing=(spring,))
        diff = equations_of_motion(same).residuals - equations_of_motion(model).residuals
        assert diff.applyfunc(sympy.expand) == sympy.zeros(len(model.nodes), 1)


def test_cubic_quarter_car_equals_lagranges_equations():
    """T, V, Rayleigh's R and the control's generalised forces written by hand."""
    eom = equations_of_motion(cubic_quarter_car())
    xb, xw, y = eom.positions["body"], eom.positions["wheel"], eom.road
    u = eom.controls["damper_force_command"]
    kt, ct, mu = quarter_car.k_tyre, quarter_car.c_tyre, quarter_car.m_u
    dot = lambda f: f.diff(t)  # noqa: E731
    stroke = xb - xw
    T = (m * dot(xb)**2 + mu * dot(xw)**2 + m_i * dot(stroke)**2) / 2
    V = k * stroke**2 / 2 + k_N * stroke**4 / 4 + kt * (xw - y)**2 / 2
    R = ((c_f + c) * dot(stroke)**2 + ct * dot(xw - y)**2) / 2
    L = T - V
    for i, (q, force) in enumerate(((xb, u), (xw, -u))):
        lagrange = (L.diff(dot(q)).diff(t) - L.diff(q) + R.diff(dot(q)) - force)
        assert sympy.expand(lagrange - eom.residuals[i]) == 0


def _accelerations(eom, values):
    """ẍ(x, ẋ) of every node, solved from the residuals (road at rest, no control)."""
    n = len(eom.nodes)
    q = sympy.symbols(f"q0:{n}")
    v = sympy.symbols(f"v0:{n}")
    acc = sympy.symbols(f"a0:{n}")
    mapping = {}
    for i, node in enumerate(eom.nodes):
        x = eom.positions[node]
        mapping.update({x.diff(t, 2): acc[i], x.diff(t): v[i], x: q[i]})
    residuals = eom.residuals.subs({eom.road: 0, **{u: 0 for u in eom.controls.values()}})
    residuals = residuals.doit().xreplace(mapping).subs(values)
    solution = sympy.solve(list(residuals), acc, dict=True)[0]
    return sympy.lambdify((q, v), [solution[a] for a in acc], "numpy")


def _sample(arg, rng):
    lo, hi = arg.sample
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def test_cubic_quarter_car_energy_balance_by_integration(rng):
    """E(t) + ∫ P_dissipated dt = E(0) along a solve_ivp trajectory (road at rest)."""
    model = cubic_quarter_car()
    eom = equations_of_motion(model)
    for _ in range(3):
        p = {a.symbol: _sample(a, rng) for a in model.linear.parameters + model.parameters}
        accel = _accelerations(eom, p)
        ms, mu, mi = p[m], p[quarter_car.m_u], p[m_i]
        kk, kn, kt = p[k], p[k_N], p[quarter_car.k_tyre]
        cs, ct = p[c_f] + p[c], p[quarter_car.c_tyre]

        def energy(q, v):
            zz = q[0] - q[1]
            return (ms * v[0]**2 + mu * v[1]**2 + mi * (v[0] - v[1])**2 + kk * zz**2
                    + kn * zz**4 / 2 + kt * q[1]**2) / 2

        def rhs(_, state):
            q, v = state[:2], state[2:4]
            a = accel(q, v)
            power = cs * (v[0] - v[1])**2 + ct * v[1]**2
            return [v[0], v[1], a[0], a[1], power]

        start = [0.03, -0.01, 0.2, -0.5, 0.0]
        sol = solve_ivp(rhs, (0.0, 2.0), start, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=False)
        assert sol.success
        e0 = energy(start[:2], start[2:4])
        balance = [energy(x[:2], x[2:4]) + x[4] for x in sol.y.T]
        assert np.max(np.abs(np.array(balance) - e0)) < 1e-9 * e0
        assert sol.y[4, -1] > 1e-3 * e0          # the dampers took a share: not a trivial run


def test_piecewise_rig_conserves_energy_by_integration(rng):
    """The rig with the piecewise-linear spring, undamped, base at rest: ½ m_eq ż² + V(z)
    with V = ½ k1 z² + ½ k2 (|z| − Δ)² beyond the clearance stays constant."""
    model = piecewise.piecewise_spring_rig()
    eom = equations_of_motion(model)
    for _ in range(3):
        p = {a.symbol: _sample(a, rng) for a in model.linear.parameters + model.parameters}
        p[c_f] = p[c] = 0.0
        accel = _accelerations(eom, p)
        m_eq, k1, k2, gap = (p[m] + p[m_i], p[piecewise.k1], p[piecewise.k2],
                             p[piecewise.Dl])

        def energy(x, v):
            over = max(abs(x) - gap, 0.0)
            return m_eq * v**2 / 2 + k1 * x**2 / 2 + k2 * over**2 / 2

        x0, v0 = 3.0 * gap, 0.0
        sol = solve_ivp(lambda _, y: [y[1], accel([y[0]], [y[1]])[0]], (0.0, 1.0), [x0, v0],
                        method="DOP853", rtol=1e-12, atol=1e-15, max_step=2e-3)
        assert sol.success
        e0 = energy(x0, v0)
        drift = max(abs(energy(x, v) - e0) for x, v in sol.y.T)
        assert drift < 1e-8 * e0
        assert np.min(sol.y[0]) < -gap               # it crossed both clearances


def test_piecewise_spring_force_is_eq_132(rng):
    spring = piecewise.piecewise_spring_rig().springs[0]
    force = sympy.lambdify((z, piecewise.k1, piecewise.k2, piecewise.Dl), spring.force, "numpy")
    for _ in range(200):
        k1, k2 = rng.uniform(5e3, 1e5), rng.uniform(1e4, 5e5)
        gap = rng.uniform(1e-3, 1e-2)
        x = rng.uniform(-3 * gap, 3 * gap)
        expected = k1 * x + k2 * (x - np.clip(x, -gap, gap))
        assert float(force(x, k1, k2, gap)) == pytest.approx(expected, rel=1e-13, abs=1e-12)


def test_duffing_stroke_equation_is_the_rigs_laplace_newton_law_without_k_N():
    """k_N = 0: Z/Y from the model's stroke equation equals damper.transfer_functions()."""
    residual, stroke, road = duffing.stroke_equation()
    Zs, Ys = sympy.symbols("Z Y")
    mapping = {d: s**d.derivative_count * (Zs if d.expr == stroke else Ys)
               for d in residual.atoms(sympy.Derivative)}
    mapping.update({stroke: Zs, road: Ys})
    lt = sympy.expand(residual.subs(duffing.kN, 0).xreplace(mapping))
    lt = lt.subs({duffing.m_eq: m + m_i, duffing.c_eq: c_f + c})
    Z_over_Y = sympy.solve(lt, Zs)[0] / Ys
    assert sympy.simplify(Z_over_Y - damper.transfer_functions()["z"]) == 0


def test_stroke_equations_carry_the_element_forces():
    residual, stroke, _ = duffing.stroke_equation()
    assert sympy.expand(residual).coeff(stroke, 3) == duffing.kN
    assert sympy.expand(residual).coeff(stroke, 1) == k
    residual, stroke, _, spring = piecewise.stroke_equation()
    pieces = sympy.expand(residual).atoms(sympy.Piecewise)
    assert pieces == {sympy.expand(spring.force_at(stroke))}


def test_bad_models_are_refused():
    cubic = NonlinearSpring("body", ROAD, k * z + k_N * z**3)
    with pytest.raises(ModelError, match="k_N"):
        with_springs(rig.MODEL, cubic)                         # k_N is not a parameter
    with pytest.raises(ModelError, match="unknown node 'axle'"):
        with_springs(rig.MODEL, NonlinearSpring("axle", ROAD, k * z))
    with pytest.raises(ModelError, match="not an element"):
        with_springs(rig.MODEL, cubic, replacing=(QC_SPRING,), parameters=(CUBIC,))
    eom = equations_of_motion(cubic_quarter_car())
    with pytest.raises(ModelError, match="not a free node"):
        eom.relative("road", "body", sympy.Function("z")(t))
