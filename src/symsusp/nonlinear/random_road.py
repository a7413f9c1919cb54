"""The nonlinear springs of Ch. 5 on ISO 8608 random roads (thesis §7.2, future work 2).

For the thesis rig and every road model whose ``spring_constant`` is one spring across the
damper's stroke (the quarter car): the closed forms' state space is affine in k with a
rank-one term k g zᵀ, which the spring force F(z) replaces.

Two estimates of the same expectations, side by side:

* **Statistical linearisation** with Gaussian closure: the stroke is taken as Gaussian,
  z ~ N(0, σ²), and the spring force F(z) replaced by k_eq z with
  k_eq = E[z F(z)]/E[z²] (:mod:`symsusp.generated.random_nonlinear`: k + 3 k₃ σ² for the
  Duffing spring, k₁ + k₂ erfc(Δ/(σ√2)) for the piecewise one). σ² is in turn the stroke
  variance of the linear model with k_eq (the closed forms of Ch. 4,
  :meth:`symsusp.models.Model.variance`), so k_eq is the root of
  s = E[z²](k_eq(s)) (Brent's method on a bracket, to rounding). Every
  expectation (RMS acceleration, E[ż²], mean power, RMS stroke) is then the linear model's
  at k_eq.
* **Monte Carlo**: the nonlinear equation of motion driven by the same road model as the
  closed forms (white road velocity of the ISO 8608 class through the tyre-footprint
  low-pass, and the comfort filter on the body acceleration:
  :func:`symsusp.stochastic.road_state.road_state_space` with the spring taken out and
  F(z) put back), integrated by the classical Runge-Kutta method with the road velocity
  held over each sample, over ``runs`` independent roads; each estimate with its 95 %
  confidence interval (Student's t over the runs' means).

The closure is exact for a linear spring and good while the force stays near its
equivalent line over the stroke's spread; it fails where the force is far from linear
across ±2σ: a strong cubic term, or a clearance Δ near the RMS stroke, where the
stroke's distribution is far from Gaussian (``docs/guide/nonlinear.rst`` measures both).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_integer, require_positive, require_range
from symsusp.core.result import Result
from symsusp.generated import random_nonlinear as _gen

SPRINGS = ("duffing", "piecewise")
"""The nonlinear springs (Ch. 5.2 and Ch. 5.4)."""
KEYS = ("rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement")
"""The expectations, as the keys of ``symsusp stochastic``."""


@dataclass(frozen=True)
class Spring:
    """A nonlinear spring: F(z) = k z + k₃ z³ (``duffing``) or k z below the clearance Δ
    and k z + k₂ (|z| − Δ) sgn z beyond it (``piecewise``, thesis eq. 132); SI units.

    Attributes
    ----------
    kind : {"duffing", "piecewise"}
    cubic_stiffness : float
        k₃, N/m³ (≥ 0: a softening cubic has no Gaussian closure, its potential is
        unbounded below).
    gap : float
        Δ, m (> 0).
    second_stiffness : float
        k₂, N/m (≥ 0), added beyond the clearance.
    """

    kind: str
    cubic_stiffness: float = 0.0
    gap: float = math.inf
    second_stiffness: float = 0.0

    def __post_init__(self):
        if self.kind not in SPRINGS:
            raise InputError(parameter="spring", value=self.kind,
                             detail=f"is not one of {', '.join(SPRINGS)}")
        if self.kind == "duffing":
            require_range("k3", self.cubic_stiffness, 0.0, 1e15, low_open=False,
                          unit="N/m³ (hardening; a softening cubic has no Gaussian closure)")
        else:
            require_range("gap", self.gap, 0.0, math.inf, unit="m")
            require_range("k-high", self.second_stiffness, 0.0, 1e8, low_open=False,
                          unit="N/m")

    def force(self, stroke, spring_constant):
        """F(z), N, for strokes z (m) and the linear spring constant k (N/m)."""
        z = np.asarray(stroke, dtype=float)
        if self.kind == "duffing":
            return spring_constant * z + self.cubic_stiffness * z**3
        beyond = np.maximum(np.abs(z) - self.gap, 0.0)
        return spring_constant * z + self.second_stiffness * np.sign(z) * beyond

    def equivalent_stiffness(self, spring_constant, variance):
        """k_eq = E[z F(z)]/E[z²] for z ~ N(0, variance), N/m (the generated kernels)."""
        if self.kind == "duffing":
            return _gen.duffing_equivalent_stiffness(
                spring_constant=spring_constant, cubic_stiffness=self.cubic_stiffness,
                variance=variance)
        return _gen.piecewise_equivalent_stiffness(
            first_stiffness=spring_constant, second_stiffness=self.second_stiffness,
            gap=self.gap, variance=variance)

    def describe(self) -> dict:
        if self.kind == "duffing":
            return {"spring": "duffing", "k3": self.cubic_stiffness}
        return {"spring": "piecewise", "gap": self.gap, "k_high": self.second_stiffness}


@dataclass(frozen=True)
class Linearisation(Result):
    """Statistical linearisation of a nonlinear spring on a random road (SI units).

    Attributes
    ----------
    k, c : float
        The linear spring constant (N/m) and the electrical damping (N·s/m).
    k_eq : float
        Equivalent stiffness, N/m, self-consistent with the stroke variance.
    rms_a, E_a2, E_zdot2, E_P, rms_relative_displacement : float
        The linear rig's expectations at k_eq (``symsusp stochastic``'s keys): RMS
        weighted acceleration (m/s²), its mean square (m²/s⁴), E[ż²] (m²/s²), mean
        harvested power (W), RMS stroke (m).
    nonlinearity : float
        (k_eq − k)/k: how far the closure moved the spring.
    """

    k: float
    c: float
    k_eq: float
    rms_a: float
    E_a2: float
    E_zdot2: float
    E_P: float
    rms_relative_displacement: float
    nonlinearity: float


def _model(model):
    from symsusp.models import DEFAULT_MODEL, get_model
    from symsusp.stochastic.road_state import require_road_model
    model = get_model(DEFAULT_MODEL) if model is None else model
    require_road_model(model)
    if "spring_constant" not in model.parameter_names:
        raise InputError(f"the {model.title} has no spring_constant: no spring to make "
                         "nonlinear")
    return model


def _parameters(model, rig, k, c):
    return model.design_parameters(rig, spring_constant=k, electrical_damping=c)


def _linear(model, rig, road, k, c, weighting):
    """The linear model's expectations at spring constant k (the closed forms of Ch. 4,
    :meth:`symsusp.models.Model.variance`)."""
    p = _parameters(model, rig, k, c)
    e_zdot2 = float(model.variance(model.stroke_velocity, road, **p))
    e_a2 = float(model.variance("body_acceleration", road, weighting, **p))
    return {"rms_a": math.sqrt(e_a2), "E_a2": e_a2, "E_zdot2": e_zdot2,
            "E_P": float(rig.harvesting_coefficient(c)) * e_zdot2,
            "rms_relative_displacement": math.sqrt(float(model.variance(model.stroke, road,
                                                                        **p)))}


def linearise(rig, road, spring: Spring, *, spring_constant: float, electrical_damping: float,
              weighting: str = "thesis", model=None) -> Linearisation:
    """The Gaussian-closure linearisation of ``spring`` on the rig (module docstring).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    road : symsusp.stochastic.analysis.Road
        Class roughness, speed and footprint (> 0), waviness 2.
    spring : Spring
    spring_constant : float
        k (k₁ of the piecewise spring), N/m.
    electrical_damping : float
        c, N·s/m.
    weighting : str
        Comfort weighting of ``rms_a`` ("thesis", "iso2631" or "none").
    model : symsusp.models.Model, optional
        A model with a regenerative damper, a ``body_acceleration`` response and a
        ``spring_constant`` across the damper's stroke (default: the thesis rig; the
        quarter car with ``rig`` a vehicle file).

    Returns
    -------
    Linearisation

    Raises
    ------
    InputError
        The closure has no consistent stroke variance (not expected for the hardening
        springs allowed here).
    """
    from scipy.optimize import brentq
    require_positive("spring_constant", spring_constant, "N/m")
    model = _model(model)
    k, c = float(spring_constant), float(electrical_damping)

    def variance(k_eq):
        p = _parameters(model, rig, k_eq, c)
        return float(model.variance(model.stroke, road, **p))

    s_lin = variance(k)
    k_of = lambda s: float(spring.equivalent_stiffness(k, s))      # noqa: E731
    gap = lambda s: variance(k_of(s)) - s                          # noqa: E731
    if spring.kind == "duffing" and spring.cubic_stiffness == 0 or \
            spring.kind == "piecewise" and spring.second_stiffness == 0:
        s = s_lin                                                  # a linear spring
    else:
        # gap(s) > 0 at s → 0 (k_eq → k); widen the bracket until it changes sign
        low, high = 1e-12 * s_lin, s_lin
        for _ in range(60):
            if gap(high) <= 0:
                break
            low, high = high, 2.0 * high
        else:
            raise InputError(f"the Gaussian closure of the {spring.kind} spring has no "
                             "consistent stroke variance on this road")
        s = brentq(gap, low, high, xtol=1e-15 * s_lin, rtol=1e-15, maxiter=200)
    k_eq = k_of(s)
    values = _linear(model, rig, road, k_eq, c, weighting)
    return Linearisation(k=k, c=c, k_eq=k_eq, **values, nonlinearity=(k_eq - k) / k)


@dataclass(frozen=True)
class MonteCarlo(Result):
    """Monte Carlo estimates of a nonlinear spring on random roads (SI units).

    Attributes
    ----------
    estimates : dict
        ``{key: value}`` for the keys of :data:`KEYS` (pooled over the runs).
    ci95 : dict
        ``{key: (low, high)}``: 95 % confidence intervals (Student's t over the runs'
        means; for the RMS values the square roots of their mean squares' interval).
    runs : int
        Independent roads (seeds 1 … runs).
    seconds : float
        Simulated time per run after settling, s.
    sample_rate : float
        Integration and road samples per second, Hz.
    """

    estimates: dict
    ci95: dict
    runs: int
    seconds: float
    sample_rate: float


def _plant(model, rig, road, k, c, weighting):
    """(A₀, B, C, D, g, h, c_h) of the model on the road (:func:`symsusp.stochastic.
    road_state.road_state_space`, outputs a_w, ż, z, ẍ) with the spring taken out: the
    state space is affine in k with a rank-one term, k g zᵀ for the stroke z = C[2] x, so
    the spring force F(z) enters as g F (state derivative) and h F (outputs)."""
    from symsusp.stochastic.road_state import road_state_space
    filt = "thesis" if weighting == "none" else weighting       # a_w unused for "none"
    one = road_state_space(model, _parameters(model, rig, 1.0, c), road.speed, road.footprint,
                           filt)
    two = road_state_space(model, _parameters(model, rig, 2.0, c), road.speed, road.footprint,
                           filt)
    stroke = one[2][2]
    w = stroke / float(stroke @ stroke)
    dA, dC = two[0] - one[0], two[2] - one[2]
    g, h = dA @ w, dC @ w
    if np.abs(dA - np.outer(g, stroke)).max() > 1e-9 * np.abs(dA).max() or one[3][2, 0]:
        raise InputError(f"the {model.title}'s spring_constant is not one spring across the "
                         "damper's stroke: its force cannot be made nonlinear here")
    return (one[0] - dA, one[1][:, 0], one[2] - dC, one[3][:, 0], g, h,
            float(rig.harvesting_coefficient(c)), stroke)


def _rk4_python(A0, B, g, force, v, dt, stroke, out_states):
    """Classical RK4 for ẋ = A₀x + B v + g F(z), z = stroke·x, v held over each step, all
    runs at once (``force``: F(z), N, for an array of strokes); writes the state at the
    start of each step (from rest) into ``out_states`` (runs, steps, states)."""
    x = np.zeros((v.shape[0], A0.shape[0]))
    At = A0.T
    for n in range(v.shape[1]):
        out_states[:, n] = x            # the state at t_n, as symsusp.stochastic.simulate
        u = v[:, n:n + 1] * B[None, :]
        f1 = x @ At + u + force(x @ stroke)[:, None] * g
        x2 = x + 0.5 * dt * f1
        f2 = x2 @ At + u + force(x2 @ stroke)[:, None] * g
        x3 = x + 0.5 * dt * f2
        f3 = x3 @ At + u + force(x3 @ stroke)[:, None] * g
        x4 = x + dt * f3
        f4 = x4 @ At + u + force(x4 @ stroke)[:, None] * g
        x = x + dt / 6.0 * (f1 + 2 * f2 + 2 * f3 + f4)


def rk4_loops(A0, B, g, kind, k, k3, gap, k2, v, dt, stroke, out_states):
    """:func:`_rk4_python` as plain loops over runs, steps and states, for numba (the
    compiled back end, :mod:`symsusp.core.backend`): the same stages in the same order."""
    n = A0.shape[0]
    x = np.zeros(n)
    f = np.zeros((4, n))
    xs = np.zeros(n)
    for run in range(v.shape[0]):
        x[:] = 0.0
        for step in range(v.shape[1]):
            out_states[run, step, :] = x
            u = v[run, step]
            for stage in range(4):
                if stage == 0:
                    xs[:] = x
                elif stage == 3:
                    xs[:] = x + dt * f[2]
                else:
                    xs[:] = x + 0.5 * dt * f[stage - 1]
                z = 0.0
                for j in range(n):
                    z += stroke[j] * xs[j]
                if kind == 0:
                    force = k * z + k3 * z**3
                else:
                    beyond = abs(z) - gap
                    force = k * z + (k2 * beyond * np.sign(z) if beyond > 0 else 0.0)
                for i in range(n):
                    acc = B[i] * u + g[i] * force
                    for j in range(n):
                        acc += A0[i, j] * xs[j]
                    f[stage, i] = acc
            x[:] = x + dt / 6.0 * (f[0] + 2 * f[1] + 2 * f[2] + f[3])


_COMPILED = {}


def _integrate(A0, B, g, spring, k, v, dt, stroke, out_states):
    """RK4 over every run: compiled loops with numba, else the vectorised NumPy steps."""
    from symsusp.core.backend import backend
    if backend() == "numba":
        if "rk4" not in _COMPILED:
            import numba
            _COMPILED["rk4"] = numba.njit(cache=True, nogil=True)(rk4_loops)
        _COMPILED["rk4"](A0, B, g, 0 if spring.kind == "duffing" else 1, k,
                         float(spring.cubic_stiffness), float(spring.gap),
                         float(spring.second_stiffness), v, dt, stroke, out_states)
    else:
        _rk4_python(A0, B, g, lambda z: spring.force(z, k), v, dt, stroke, out_states)


def monte_carlo(rig, road, spring: Spring, *, spring_constant: float, electrical_damping: float,
                runs: int = 8, duration: float = 60.0, sample_rate: float = 4000.0,
                settle: float = 5.0, weighting: str = "thesis", model=None) -> MonteCarlo:
    """Monte Carlo estimates of the expectations of :func:`linearise` (module docstring).

    Parameters
    ----------
    rig, road, spring, spring_constant, electrical_damping, weighting, model
        As :func:`linearise`.
    runs : int
        Independent roads (≥ 2, for a confidence interval).
    duration : float
        Simulated time per road after ``settle`` s, s.
    sample_rate : float
        Samples per second of the road velocity and the integration, Hz.

    Returns
    -------
    MonteCarlo
    """
    from scipy.stats import t as student
    from symsusp.roads import iso8608 as _road
    require_integer("runs", runs, 2, 10_000)
    require_positive("duration", duration, "s")
    require_positive("sample_rate", sample_rate, "Hz")
    model = _model(model)
    k, c = float(spring_constant), float(electrical_damping)
    A0, B, C, D, g, h, c_h, stroke = _plant(model, rig, road, k, c, weighting)
    dt = 1.0 / sample_rate
    skip = int(round(settle * sample_rate))
    v = np.stack([_road.white_noise_profile(road.speed, road.roughness, duration + settle,
                                            sample_rate, seed=seed)[2]
                  for seed in range(1, runs + 1)])
    states = np.empty(v.shape + (A0.shape[0],))
    _integrate(A0, B, g, spring, k, v, dt, stroke, states)
    x = states[:, skip:]
    F = spring.force(x @ stroke, k)
    outputs = x @ C.T + v[:, skip:, None] * D + F[..., None] * h    # a_w, ż, z, ẍ
    comfort = 3 if weighting == "none" else 0                       # ẍ unweighted
    per = {"E_a2": np.mean(outputs[..., comfort] ** 2, axis=1),
           "E_zdot2": np.mean(outputs[..., 1] ** 2, axis=1),
           "E_z2": np.mean(outputs[..., 2] ** 2, axis=1)}
    per["E_P"] = c_h * per["E_zdot2"]
    t95 = float(student.ppf(0.975, runs - 1))

    def interval(values):
        mean = float(np.mean(values))
        half = t95 * float(np.std(values, ddof=1)) / math.sqrt(runs)
        return mean, (mean - half, mean + half)

    est, ci = {}, {}
    for key in ("E_a2", "E_zdot2", "E_P"):
        est[key], ci[key] = interval(per[key])
    for rms, square in (("rms_a", "E_a2"), ("rms_relative_displacement", "E_z2")):
        mean, (low, high) = interval(per[square])
        est[rms], ci[rms] = math.sqrt(mean), (math.sqrt(max(low, 0.0)), math.sqrt(high))
    return MonteCarlo({key: est[key] for key in KEYS}, {key: ci[key] for key in KEYS},
                      int(runs), float(duration), float(sample_rate))


TYRE_RESPONSE = "dynamic_tyre_load"
"""The response that rates road holding, where a model has it (the quarter car)."""


@dataclass(frozen=True)
class NonlinearDesigns(Result):
    """A grid of nonlinear springs × load resistances on one road, linearised (SI units).

    Every array has one entry per design (the grid flattened, the nonlinearity varying
    slowest).

    Attributes
    ----------
    spring : str
        "duffing" (``nonlinearity`` is k₃, N/m³) or "piecewise" (``nonlinearity`` is the
        stiffness k₂ added beyond the clearance ``gap``, N/m).
    gap : float or None
        Δ of the piecewise spring, m.
    k : float
        The linear spring constant, N/m.
    nonlinearity, R_load, c, k_eq : numpy.ndarray
        k₃ or k₂; load resistance (Ω); electrical damping (N·s/m); equivalent stiffness
        (N/m).
    rms_a, E_P, rms_relative_displacement : numpy.ndarray
        RMS (weighted) body acceleration (m/s²), mean harvested power (W), RMS stroke (m).
    rms_dynamic_tyre_load : numpy.ndarray or None
        RMS dynamic tyre load, N (None: the model has no tyre).
    pareto : numpy.ndarray of bool
        The non-dominated designs: none has lower RMS acceleration, higher power and (with
        a tyre) lower RMS tyre load, one of them strictly.
    """

    spring: str
    gap: float | None
    k: float
    nonlinearity: np.ndarray
    R_load: np.ndarray
    c: np.ndarray
    k_eq: np.ndarray
    rms_a: np.ndarray
    E_P: np.ndarray
    rms_relative_displacement: np.ndarray
    rms_dynamic_tyre_load: np.ndarray | None
    pareto: np.ndarray

    def plot(self, ax=None, path=None):
        """RMS acceleration against mean power, every design coloured by its nonlinearity,
        the Pareto set ringed (:func:`symsusp.plotting.nonlinear.designs_axes`)."""
        from symsusp.plotting.nonlinear import designs_axes, designs_figure
        if path is not None:
            return designs_figure(self, path)
        return designs_axes(self, ax=ax)


def non_dominated(minimise: list, maximise: list) -> np.ndarray:
    """Boolean mask of the designs no other design dominates (lower or equal in every
    ``minimise`` column, higher or equal in every ``maximise`` one, better in one)."""
    cost = np.column_stack([np.asarray(c, float) for c in minimise]
                           + [-np.asarray(c, float) for c in maximise])
    keep = np.ones(cost.shape[0], dtype=bool)
    for i in range(cost.shape[0]):
        no_worse = np.all(cost <= cost[i], axis=1)
        better = np.any(cost < cost[i], axis=1)
        keep[i] = not np.any(no_worse & better)
    return keep


def designs(rig, road, kind: str, values, load_resistances, *, spring_constant: float,
            gap: float | None = None, weighting: str = "thesis", model=None,
            progress=None) -> NonlinearDesigns:
    """The linearisation of :func:`linearise` over nonlinearities × load resistances, with
    the Pareto set of comfort, power and (with a tyre) road holding.

    Parameters
    ----------
    rig, road, spring_constant, weighting, model
        As :func:`linearise`.
    kind : {"duffing", "piecewise"}
    values : array_like
        k₃ (N/m³, duffing) or k₂ (N/m, piecewise) of each design row.
    load_resistances : array_like
        R_load of each design column, Ω (≥ 0).
    gap : float, optional
        Δ of the piecewise spring, m.
    progress : callable, optional
        ``progress(done, total)`` after each nonlinearity row.

    Returns
    -------
    NonlinearDesigns
    """
    model = _model(model)
    values = np.atleast_1d(np.asarray(values, dtype=float))
    loads = np.atleast_1d(np.asarray(load_resistances, dtype=float))
    if values.ndim != 1 or loads.ndim != 1 or not values.size or not loads.size:
        raise InputError("values and load_resistances must be non-empty 1-D sequences")
    tyre = TYRE_RESPONSE in model.responses
    rows = []
    for i, value in enumerate(values):
        spring = (Spring("duffing", cubic_stiffness=value) if kind == "duffing" else
                  Spring("piecewise", gap=math.inf if gap is None else gap,
                         second_stiffness=value))
        for load in loads:
            c = float(rig.electrical_damping(load))
            lin = linearise(rig, road, spring, spring_constant=spring_constant,
                            electrical_damping=c, weighting=weighting, model=model)
            tyre_load = (math.sqrt(float(model.variance(
                TYRE_RESPONSE, road, **_parameters(model, rig, lin.k_eq, c))))
                if tyre else math.nan)
            rows.append((value, load, c, lin.k_eq, lin.rms_a, lin.E_P,
                         lin.rms_relative_displacement, tyre_load))
        if progress is not None:
            progress(i + 1, values.size)
    cols = np.array(rows).T
    minimise = [cols[4]] + ([cols[7]] if tyre else [])
    return NonlinearDesigns(kind, gap, float(spring_constant), *cols[:7],
                            cols[7] if tyre else None, non_dominated(minimise, [cols[5]]))


__all__ = ["KEYS", "SPRINGS", "Linearisation", "MonteCarlo", "NonlinearDesigns", "Spring",
           "designs", "linearise", "monte_carlo", "non_dominated"]
