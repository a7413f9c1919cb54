"""Design optimisation over (k, c) (thesis eq. 36, Figs. 3.2-3.6).

Harmonic part (functions ``harmonic_*``): global optimum for ride comfort (min RMS_a)
and for power (max AVG_p) subject to the bounce limit max λ ≤ limit, and the local
optimum damping per spring constant (eqs. 38-39). Indices come from the exact,
vectorised :func:`symsusp.harmonic.analysis.band_indices`.

Units: k in N/m, c in N·s/m, R_load in Ω, frequencies in Hz.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.core.result import Result
from symsusp.harmonic.analysis import DEFAULT_BAND_HZ, band_indices, band_rad

DEFAULT_LOAD_RANGE = (10.0, 490.0)
"""Load resistances of the rig that set the default damping range, Ω."""


@dataclass(frozen=True)
class DesignRanges:
    """The design box: spring constants (N/m), electrical damping (N·s/m), band (Hz).

    ``band`` says where the band came from: ``"given"`` (by the caller or the thesis'
    2-9 Hz of the rig) or ``"poles"`` (from a vehicle model's poles, see
    :func:`symsusp.harmonic.model_optimize.model_ranges`); ``box`` where the damping
    range came from: ``"given"``, ``"load_range"`` (the load resistances of
    :data:`DEFAULT_LOAD_RANGE`) or ``"machine"`` (what the machine realises).
    """

    k_range: tuple[float, float]
    c_range: tuple[float, float]
    f_low: float
    f_high: float
    band: str = "given"
    box: str = "given"


def _pair(name, pair, unit, low=0.0, high=math.inf):
    lo, hi = (float(v) for v in pair)
    require_range(f"{name} low", lo, low, high, unit=unit)
    require_range(f"{name} high", hi, lo, high, unit=f"{unit} (above the low end)")
    return lo, hi


def harmonic_ranges(rig, k_range=None, c_range=None, R_range=None, f_low=2.0, f_high=9.0):
    """Validated design box; defaults: k ∈ [k_low, k_high] (Table 2.1), c from R_load 10-490 Ω.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    k_range : (float, float), optional
        Spring constants, N/m.
    c_range : (float, float), optional
        Electrical damping, N·s/m, within (0, c_max].
    R_range : (float, float), optional
        Load resistances, Ω (alternative to ``c_range``).
    f_low, f_high : float
        Band, Hz.

    Returns
    -------
    DesignRanges
    """
    band_rad(f_low, f_high)
    if c_range is not None and R_range is not None:
        raise InputError("give either a damping range or a load-resistance range, not both")
    k_range = _pair("k-range", k_range or (rig.spring_constant_low, rig.spring_constant_high),
                    "N/m")
    box = "given"
    if c_range is None:
        box = "given" if R_range else "load_range"
        r_lo, r_hi = _pair("R-range", R_range or DEFAULT_LOAD_RANGE, "Ω")
        c_range = (float(rig.electrical_damping(r_hi)), float(rig.electrical_damping(r_lo)))
    c_range = _pair("c-range", c_range, "N·s/m (what a load resistance R_load ≥ 0 realises)",
                    high=rig.maximum_damping)
    return DesignRanges(k_range, c_range, float(f_low), float(f_high), box=box)


def bench_ranges(model, rig, k_range=None, c_range=None, R_range=None, f_low=None,
                 f_high=None) -> DesignRanges:
    """:func:`harmonic_ranges` with the signature of
    :func:`symsusp.harmonic.model_optimize.model_ranges`: the thesis rig's own box and
    band (R_load 10-490 Ω, 2-9 Hz, thesis Ch. 3), registered on its model."""
    return harmonic_ranges(rig, k_range, c_range, R_range,
                           DEFAULT_BAND_HZ[0] if f_low is None else f_low,
                           DEFAULT_BAND_HZ[1] if f_high is None else f_high)


def optimum_bounds(ranges, k, c, max_lambda, bounce_limit, limits=None) -> tuple[str, ...]:
    """The box edges and limits an optimum (k, c) lies on (:func:`symsusp.core.bounds.
    on_bounds`): ``k_low``, ``k_high``, ``c_low``, ``c_high``, ``bounce_limit`` and any
    of ``limits`` ({name: (value, limit)})."""
    from symsusp.core.bounds import on_bounds
    return on_bounds({"k": k, "c": c}, {"k": ranges.k_range, "c": ranges.c_range},
                     {"bounce_limit": (max_lambda, bounce_limit), **(limits or {})})


def _objective(ind, goal):
    return ind.rms_a if goal == "comfort" else -ind.avg_p


def _best_on_grid(score, k, c):
    """(i, j) of the least finite ``score(k[:, None], c[None, :])``; None if none is."""
    values = score(k[:, None], c[None, :])
    if not np.isfinite(values).any():
        return None
    i, j = np.unravel_index(np.argmin(values), values.shape)
    return i, j


def zoom_search(score, k_range, c_range, grid=201, refinements=8):
    """The (k, c) of least ``score`` in the box: the search of eq. 36, for any model.

    A dense ``grid`` × ``grid`` (k, c) grid locates the best feasible point; zooming
    41 × 41 grids around it (shrinking 10× per step) then pin it down to about 1e-8 of
    the box, also where the optimum lies on a constraint.

    Parameters
    ----------
    score : callable
        ``score(k, c)`` for k (N/m) and c (N·s/m) arrays that broadcast: the objective
        to minimise, ``inf`` where a constraint is broken.
    k_range, c_range : (float, float)
        The box, N/m and N·s/m.

    Returns
    -------
    (float, float) or None
        k (N/m) and c (N·s/m); None if ``score`` is infinite on the whole first grid.
    """
    (k_lo, k_hi), (c_lo, c_hi) = k_range, c_range
    k = np.linspace(k_lo, k_hi, grid)
    c = np.linspace(c_lo, c_hi, grid)
    best = _best_on_grid(score, k, c)
    if best is None:
        return None
    i, j = best
    dk, dc = k[1] - k[0], c[1] - c[0]
    k0, c0 = k[i], c[j]
    for _ in range(refinements):
        k = np.clip(np.linspace(k0 - 2 * dk, k0 + 2 * dk, 41), k_lo, k_hi)
        c = np.clip(np.linspace(c0 - 2 * dc, c0 + 2 * dc, 41), c_lo, c_hi)
        found = _best_on_grid(score, k, c)
        if found is None:
            break
        i, j = found
        k0, c0 = k[i], c[j]
        dk, dc = dk / 10, dc / 10
    return float(k0), float(c0)


def bracketed_minimum(objective, c_range, grid=401):
    """The c of least ``objective(c)`` on [c_low, c_high]: the local search of eqs. 38-39.

    A dense grid brackets the minimum, a bounded Brent search
    (``scipy.optimize.minimize_scalar``) refines it. On a boundary the optimum is the
    boundary (∂/∂c ≠ 0 there) unless Brent finds a lower value next to it.

    Parameters
    ----------
    objective : callable
        ``objective(c)`` for an array (or float) c in N·s/m, vectorised.
    c_range : (float, float)
        Damping range, N·s/m.

    Returns
    -------
    c_best : float
        N·s/m.
    on_boundary : bool
        ``c_best`` lies on the boundary of the range (within 1e-6 of its width).
    """
    from scipy.optimize import minimize_scalar

    c_lo, c_hi = c_range
    c = np.linspace(c_lo, c_hi, grid)
    j = int(np.argmin(objective(c)))

    def f(cc):
        return float(objective(cc))

    if j in (0, grid - 1):
        # Monotone near the edge: is the boundary itself the optimum?
        c_best = c[j]
        lo, hi = (c[0], c[1]) if j == 0 else (c[-2], c[-1])
        res = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10 * (c_hi - c_lo)})
        if res.fun < f(c_best):
            c_best = float(res.x)
    else:
        res = minimize_scalar(f, bounds=(c[j - 1], c[j + 1]), method="bounded",
                              options={"xatol": 1e-10 * (c_hi - c_lo)})
        c_best = float(res.x)
    on_edge = bool(min(c_best - c_lo, c_hi - c_best) < 1e-6 * (c_hi - c_lo))
    return float(c_best), on_edge


@dataclass(frozen=True)
class HarmonicOptimum(Result):
    """A global optimum of eq. 36 (SI units).

    Attributes
    ----------
    k : float
        Spring constant, N/m.
    c : float
        Electrical damping, N·s/m.
    R_load : float
        Load resistance realising ``c``, Ω.
    rms_a : float
        RMS_a there (eq. 25), 1/s².
    avg_p : float
        AVG_p there (eq. 34), W/m².
    max_lambda : float
        Largest stroke transmissibility over the band (eq. 37), 1.
    on_bounds : tuple of str
        The edges of the design box and the limits the optimum lies on (``k_low``,
        ``k_high``, ``c_low``, ``c_high``, ``bounce_limit``, ``tyre_limit``); empty for
        an interior optimum. On an edge, a wider box would do better.
    """

    k: float
    c: float
    R_load: float
    rms_a: float
    avg_p: float
    max_lambda: float
    on_bounds: tuple[str, ...]


@dataclass(frozen=True)
class LocalOptimum(Result):
    """The comfort- and power-optimal damping for one spring constant (eqs. 38-39).

    Attributes
    ----------
    k : float
        Spring constant, N/m.
    comfort_c, power_c : float
        Optimal electrical damping for comfort (min RMS_a) and for power (max AVG_p),
        N·s/m.
    comfort_rms_a : float
        RMS_a at ``comfort_c``, 1/s².
    power_avg_p : float
        AVG_p at ``power_c``, W/m².
    comfort_max_lambda, power_max_lambda : float
        Largest stroke transmissibility at each optimum, 1.
    comfort_on_boundary, power_on_boundary : bool
        The optimum lies on the boundary of the damping range.
    """

    k: float
    comfort_c: float
    comfort_rms_a: float
    comfort_max_lambda: float
    comfort_on_boundary: bool
    power_c: float
    power_avg_p: float
    power_max_lambda: float
    power_on_boundary: bool


@dataclass(frozen=True)
class LocalChoice(Result):
    """One spring constant's local optimum as listed under a goal of
    :class:`HarmonicOptimization` (SI units; ``rms_a`` or ``avg_p`` is None for the
    other goal)."""

    k: float
    c: float
    comfort_c: float
    power_c: float
    rms_a: float | None
    avg_p: float | None
    max_lambda: float
    on_boundary: bool

    @classmethod
    def of(cls, local, goal: str) -> LocalChoice:
        """The entry of a local optimum (a :class:`LocalOptimum` or the model's) under
        ``goal`` ("comfort" or "power")."""
        return cls(k=local.k, c=getattr(local, f"{goal}_c"), comfort_c=local.comfort_c,
                   power_c=local.power_c,
                   rms_a=local.comfort_rms_a if goal == "comfort" else None,
                   avg_p=local.power_avg_p if goal == "power" else None,
                   max_lambda=getattr(local, f"{goal}_max_lambda"),
                   on_boundary=getattr(local, f"{goal}_on_boundary"))


@dataclass(frozen=True)
class GoalOptimum(HarmonicOptimum):
    """:class:`HarmonicOptimum` of one goal with ``local``: a :class:`LocalChoice` per
    spring constant."""

    local: tuple[LocalChoice, ...] = ()


@dataclass(frozen=True)
class HarmonicOptimization(Result):
    """The ``symsusp optimize harmonic`` contract.

    Attributes
    ----------
    comfort, power : GoalOptimum
        The global optimum of each goal with the local optima per spring constant.
    bounce_limit : float
        Largest admitted max λ, 1.
    k_range, c_range : tuple of float
        The design box, N/m and N·s/m.
    f_low, f_high : float
        Frequency band, Hz.
    """

    comfort: GoalOptimum
    power: GoalOptimum
    bounce_limit: float
    k_range: tuple[float, float]
    c_range: tuple[float, float]
    f_low: float
    f_high: float


def harmonic_global_optimum(rig, goal, ranges=None, bounce_limit=2.0, grid=201,
                            refinements=8):
    """Global optimum of eq. 36 for ``goal`` "comfort" (min RMS_a) or "power" (max AVG_p).

    A dense (k, c) grid locates the best feasible point (max λ ≤ ``bounce_limit``);
    zooming grids around it (shrinking 10× per step) then pin it down to about
    1e-8 of the box, also where the optimum lies on the bounce constraint
    (:func:`zoom_search`).

    Returns
    -------
    HarmonicOptimum

    Raises
    ------
    InputError
        If no point of the box meets the bounce limit.
    """
    if goal not in ("comfort", "power"):
        raise InputError(f"goal = {goal!r} is not one of comfort, power")
    require_positive("bounce-limit", bounce_limit)
    ranges = ranges or harmonic_ranges(rig)
    (k_lo, k_hi), (c_lo, c_hi) = ranges.k_range, ranges.c_range

    def score(k, c):
        ind = band_indices(rig, k, c, ranges.f_low, ranges.f_high)
        return np.where(ind.max_lambda <= bounce_limit, _objective(ind, goal), np.inf)

    best = zoom_search(score, ranges.k_range, ranges.c_range, grid, refinements)
    if best is None:
        raise InputError(f"bounce-limit = {bounce_limit:g}: no (k, c) in k ∈ [{k_lo:g}, "
                         f"{k_hi:g}] N/m, c ∈ [{c_lo:g}, {c_hi:g}] N·s/m meets it")
    k0, c0 = best
    ind = band_indices(rig, k0, c0, ranges.f_low, ranges.f_high)
    return HarmonicOptimum(k=float(k0), c=float(c0), R_load=float(rig.load_resistance(c0)),
                           rms_a=float(ind.rms_a), avg_p=float(ind.avg_p),
                           max_lambda=float(ind.max_lambda),
                           on_bounds=optimum_bounds(ranges, k0, c0, float(ind.max_lambda),
                                                    bounce_limit))


def harmonic_local_optimum(rig, spring_constant, ranges=None, grid=401):
    """Local optimum damping for one spring constant (eqs. 38-39).

    The comfort optimum minimises RMS_a(k, c) and the power optimum maximises
    AVG_p(k, c) over c in the damping range: a dense grid brackets each, a bounded
    Brent search refines it (:func:`bracketed_minimum`). On a boundary the optimum is
    the boundary (∂/∂c ≠ 0 there; ``*_on_boundary`` says so).

    Returns
    -------
    LocalOptimum
    """
    ranges = ranges or harmonic_ranges(rig)
    require_positive("spring_constant", spring_constant, "N/m")
    k = float(spring_constant)
    out = {"k": k}
    for goal in ("comfort", "power"):
        def objective(cc, goal=goal):
            return _objective(band_indices(rig, k, cc, ranges.f_low, ranges.f_high), goal)

        c_best, on_edge = bracketed_minimum(objective, ranges.c_range, grid)
        best = band_indices(rig, k, c_best, ranges.f_low, ranges.f_high)
        if goal == "comfort":
            out.update(comfort_c=float(c_best), comfort_rms_a=float(best.rms_a),
                       comfort_max_lambda=float(best.max_lambda), comfort_on_boundary=on_edge)
        else:
            out.update(power_c=float(c_best), power_avg_p=float(best.avg_p),
                       power_max_lambda=float(best.max_lambda), power_on_boundary=on_edge)
    return LocalOptimum(**out)


def harmonic_spring_constants(ranges, count=8):
    """``count`` spring constants evenly spread over the k range (thesis k₁..k₈), N/m."""
    if not isinstance(count, int) or count < 2:
        raise InputError(f"k-count = {count!r} must be an integer ≥ 2")
    return np.linspace(*ranges.k_range, count)


def harmonic_optimize(rig, ranges=None, bounce_limit=2.0, k_count=8):
    """The ``symsusp optimize harmonic`` contract.

    Returns
    -------
    HarmonicOptimization
        ``comfort`` and ``power``: the global optima (see
        :func:`harmonic_global_optimum`), each with ``local``: the comfort- and
        power-optimal c per spring constant (:func:`harmonic_local_optimum`); plus the
        ranges used. ``.to_dict()`` gives the CLI's JSON.
    """
    ranges = ranges or harmonic_ranges(rig)
    local = [harmonic_local_optimum(rig, k, ranges)
             for k in harmonic_spring_constants(ranges, k_count)]
    goals = {}
    for goal in ("comfort", "power"):
        best = harmonic_global_optimum(rig, goal, ranges, bounce_limit)
        choices = tuple(LocalChoice.of(e, goal) for e in local)
        goals[goal] = GoalOptimum(**dataclasses.asdict(best), local=choices)
    return HarmonicOptimization(comfort=goals["comfort"], power=goals["power"],
                                bounce_limit=float(bounce_limit),
                                k_range=tuple(ranges.k_range), c_range=tuple(ranges.c_range),
                                f_low=ranges.f_low, f_high=ranges.f_high)


__all__ = ["DEFAULT_LOAD_RANGE", "DesignRanges", "GoalOptimum", "HarmonicOptimization",
           "HarmonicOptimum", "LocalChoice", "LocalOptimum", "bench_ranges", "bracketed_minimum",
           "harmonic_global_optimum", "harmonic_local_optimum", "harmonic_optimize",
           "harmonic_ranges", "harmonic_spring_constants", "optimum_bounds", "zoom_search"]
