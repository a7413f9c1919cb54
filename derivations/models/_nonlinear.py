"""Nonlinear force elements for the model engine, and the equations of motion with them.

Ch. 5's springs (the cubic spring k z + k_N z³, physical or synthesised by the inductor,
and the piecewise-linear spring) are force elements of a model like the linear ones of
:mod:`derivations.models.base`: a :class:`NonlinearSpring` between two nodes whose force
is a SymPy expression of its deflection z = x_a − x_b. A nonlinear spring has no
impedance, so a model with one is assembled in the time domain:
:func:`equations_of_motion` writes Newton's law for every free node with the displacements
x_<node>(t), the road y(t) and each controlled force u(t) as functions of t, from the same
elements (masses, the impedances k, c s, b s² read as d/dt, control forces) that
:mod:`derivations.linear` assembles in the Laplace domain. For a model without nonlinear
springs the Laplace transform of these equations is that engine's D(s) X = F Y + G U
(``tests/test_model_nonlinear.py``).

Sign convention (the one of :mod:`derivations.models.base`): a spring between ``a`` and
``b`` with force f(z), z = x_a − x_b, pulls on ``a`` with −f(z) and on ``b`` with +f(z);
f(z) = k z is the linear :class:`~derivations.models.base.Spring`.

The module name starts with an underscore because :func:`derivations.linear.model_names`
derives every other module of :mod:`derivations.models` as a model; this one defines
elements, not a model.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from derivations.models.base import (GROUND, ROAD, ControlForce, LinearModel, Mass,
                                     ModelError, RegenerativeDamper, s)
from symsusp.codegen import Arg

t = sympy.Symbol("t", real=True)
"""Time, s."""

DEFLECTION = sympy.Symbol("z", real=True)
"""The deflection z = x_a − x_b a nonlinear spring's force is written in, m."""

ROAD_POSITION = sympy.Function("y")(t)
"""The road displacement y(t), m."""


@dataclass(frozen=True)
class NonlinearSpring:
    """A spring between nodes ``a`` and ``b`` with a nonlinear force law.

    Parameters
    ----------
    a, b : str
        The nodes (``"road"`` and ``"ground"`` allowed); the deflection is z = x_a − x_b, m.
    force : sympy.Expr
        The spring force f(z) in N as an expression of ``deflection`` and parameters:
        ``k * z + k_N * z**3`` (the cubic spring of Ch. 5.2), or a ``sympy.Piecewise``
        (the piecewise-linear spring of Ch. 5.4). It pulls ``a`` with −f(z) and ``b``
        with +f(z).
    deflection : sympy.Symbol
        The symbol z that ``force`` is written in (default :data:`DEFLECTION`).
    """

    a: str
    b: str
    force: sympy.Expr
    deflection: sympy.Symbol = DEFLECTION

    def force_at(self, z) -> sympy.Expr:
        """The force f(z) with the deflection ``z`` (an expression), N."""
        return self.force.xreplace({self.deflection: z})


@dataclass(frozen=True)
class NonlinearModel:
    """A linear model with nonlinear springs added to it or put in place of some elements.

    Parameters
    ----------
    linear : LinearModel
        The model the springs are added to (its masses, dampers, inerters, regenerative
        damper, control forces and remaining springs are kept).
    springs : tuple of NonlinearSpring
        The nonlinear springs.
    replaces : tuple
        Elements of ``linear.elements`` that the springs take the place of (for example the
        rig's linear spring, when the nonlinear spring's force contains its k z).
    parameters : tuple of Arg
        The symbols the springs use beyond ``linear.parameters`` (k_N, k1, k2, Δ ...).
    name : str
        Name of the model, e.g. ``"rig_cubic_spring"``.

    Raises
    ------
    ModelError
        A spring names an unknown node, a replaced element is not in the linear model, or a
        spring's force uses a symbol that is neither its deflection nor a parameter.
    """

    linear: LinearModel
    springs: tuple[NonlinearSpring, ...]
    replaces: tuple = ()
    parameters: tuple[Arg, ...] = ()
    name: str = ""

    def __post_init__(self):
        known = set(self.linear.nodes) | {ROAD, GROUND}
        for spring in self.springs:
            for node in (spring.a, spring.b):
                if node not in known:
                    raise ModelError(f"model {self.name}: {spring} names unknown node "
                                     f"{node!r}; nodes are {sorted(known)}")
        for element in self.replaces:
            if element not in self.linear.elements:
                raise ModelError(f"model {self.name}: {element} to be replaced is not an "
                                 f"element of {self.linear.name}")
        symbols = {arg.symbol for arg in self.linear.parameters + self.parameters}
        for spring in self.springs:
            missing = spring.force.free_symbols - symbols - {spring.deflection}
            if missing:
                raise ModelError(f"model {self.name}: the force of {spring} uses "
                                 f"{sorted(map(str, missing))}, which are not parameters")

    @property
    def nodes(self) -> tuple[str, ...]:
        """The free coordinates (those of the linear model)."""
        return self.linear.nodes

    def linear_elements(self) -> tuple:
        """The linear model's elements without the replaced ones (the regenerative damper
        split into its viscous and inerter parts)."""
        out = []
        for el in self.linear.elements:
            if el in self.replaces:
                continue
            out.extend(el.parts() if isinstance(el, RegenerativeDamper) else (el,))
        return tuple(out)


def with_springs(model: LinearModel, *springs: NonlinearSpring, replacing=(), parameters=(),
                 name: str = "") -> NonlinearModel:
    """``model`` with the nonlinear ``springs`` (in place of the elements ``replacing``).

    Parameters
    ----------
    model : LinearModel
        E.g. :data:`derivations.models.rig.MODEL`.
    *springs : NonlinearSpring
        The nonlinear springs.
    replacing : tuple, optional
        Elements of ``model`` the springs replace.
    parameters : tuple of Arg, optional
        The springs' own parameters.
    name : str, optional
        Name of the new model (default ``<model>_nonlinear``).

    Returns
    -------
    NonlinearModel
    """
    return NonlinearModel(model, tuple(springs), tuple(replacing), tuple(parameters),
                          name or f"{model.name}_nonlinear")


@dataclass(frozen=True)
class MotionEquations:
    """Newton's law of every free node of a model, in the time domain.

    Attributes
    ----------
    residuals : sympy.Matrix
        One row per node (in ``nodes`` order): m ẍ plus the forces the elements exert on
        the node, with the sign that makes ``residuals = 0`` the equation of motion, N.
    nodes : tuple of str
        The free nodes.
    positions : dict
        ``{node: x_<node>(t)}``, m.
    road : sympy.Expr
        The road displacement y(t), m.
    controls : dict
        ``{name: u_<name>(t)}`` for every controlled force, N.
    """

    residuals: sympy.Matrix
    nodes: tuple[str, ...]
    positions: dict
    road: sympy.Expr
    controls: dict

    def relative(self, node: str, reference: str, coordinate) -> sympy.Matrix:
        """The residuals with x_node = coordinate + x_reference (e.g. the stroke z(t) of a
        body over the road: ``relative("body", "road", z)``), derivatives evaluated."""
        base = self.road if reference == ROAD else self.positions.get(reference, 0)
        if node not in self.positions:
            raise ModelError(f"{node!r} is not a free node ({self.nodes})")
        return self.residuals.subs(self.positions[node], coordinate + base).doit()


def _position(model, positions, node):
    if node == ROAD:
        return ROAD_POSITION
    if node == GROUND:
        return sympy.Integer(0)
    return positions[node]


def _time_domain(impedance, deflection) -> sympy.Expr:
    """Z(s) applied to a deflection: Σ z_k s^k → Σ z_k d^k(deflection)/dt^k."""
    poly = sympy.Poly(impedance, s)
    return sum((coeff * deflection.diff(t, power) if power else coeff * deflection)
               for (power,), coeff in poly.terms())


def equations_of_motion(model: LinearModel | NonlinearModel) -> MotionEquations:
    """Newton's law for every free node of ``model``, with displacements as functions of t.

    Parameters
    ----------
    model : LinearModel or NonlinearModel
        The model (a linear one gives the time-domain form of the engine's equations).

    Returns
    -------
    MotionEquations
        Residuals ``Σ m ẍ + Σ Z(d/dt)(x_a − x_b) + Σ f(x_a − x_b) − Σ u = 0`` per node
        (signs per end as in the module docstring).
    """
    if isinstance(model, NonlinearModel):
        elements, springs = model.linear_elements(), model.springs
    else:
        elements, springs = model.flat_elements(), ()
    nodes = model.nodes
    index = {node: i for i, node in enumerate(nodes)}
    positions = {node: sympy.Function(f"x_{node}")(t) for node in nodes}
    controls = {}
    residuals = sympy.zeros(len(nodes), 1)

    def push(node, value):                      # add to the residual of a free node
        if node in index:
            residuals[index[node]] += value

    for el in elements:
        if isinstance(el, Mass):
            push(el.node, el.mass * positions[el.node].diff(t, 2))
            continue
        if isinstance(el, ControlForce):
            u = controls.setdefault(el.name, sympy.Function(el.name)(t))
            push(el.a, -u)
            push(el.b, u)
            continue
        deflection = _position(model, positions, el.a) - _position(model, positions, el.b)
        force = _time_domain(el.impedance(), deflection)
        push(el.a, force)
        push(el.b, -force)
    for spring in springs:
        deflection = _position(model, positions, spring.a) - _position(model, positions,
                                                                       spring.b)
        force = spring.force_at(deflection)
        push(spring.a, force)
        push(spring.b, -force)
    return MotionEquations(residuals, nodes, positions, ROAD_POSITION, controls)


def time_scaled(expr, coordinate, scale, rate, new_function, new_time) -> sympy.Expr:
    """``expr`` with coordinate(t) = scale · u(rate · t), written in τ = rate · t.

    Each derivative dⁿ coordinate/dtⁿ becomes scale · rateⁿ · dⁿu/dτⁿ and every remaining
    t becomes τ/rate (a nondimensional time, e.g. z(t) = z0 u(ω0 t)).

    Parameters
    ----------
    expr : sympy.Expr
        An expression in ``coordinate`` = f(t), its derivatives and t.
    coordinate : sympy.Expr
        The function of t to replace, e.g. ``z(t)``.
    scale : sympy.Expr
        Its scale (m for a displacement).
    rate : sympy.Expr
        dτ/dt, 1/s.
    new_function : sympy.FunctionClass
        u.
    new_time : sympy.Symbol
        τ.
    """
    u = new_function(new_time)
    orders = sorted({d.derivative_count for d in expr.atoms(sympy.Derivative)
                     if d.expr == coordinate} | {0}, reverse=True)
    replace = {}
    for order in orders:
        old = coordinate.diff(t, order) if order else coordinate
        replace[old] = scale * rate**order * (u.diff(new_time, order) if order else u)
    out = expr.xreplace(replace)
    return out.xreplace({t: new_time / rate})


__all__ = ["DEFLECTION", "MotionEquations", "NonlinearModel", "NonlinearSpring",
           "ROAD_POSITION", "equations_of_motion", "t", "time_scaled", "with_springs"]
