"""The Ch. 3 design optimisation (eq. 36, eqs. 38-39) for any model of :mod:`symsusp.models`.

The same searches as the rig's :mod:`symsusp.harmonic.optimize` (a dense (k, c) grid
zoomed in 10× per step for the global optima, a dense c grid and a bounded Brent search
for the local optima), over the model's band indices of
:func:`symsusp.harmonic.model.band_indices`. Besides the bounce limit
max |Z/Y| ≤ limit, a model with a tyre may take a road-holding limit on the band
maximum of the tyre-deflection transmissibility |(x_u − y)/Y|.

Units: k in N/m, c in N·s/m, R_load in Ω, frequencies in Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_positive
from symsusp.harmonic import model as HM
from symsusp.harmonic.analysis import band_rad
from symsusp.harmonic.optimize import (HarmonicOptimization, HarmonicOptimum, LocalChoice,
                                       DesignRanges, LocalOptimum, bracketed_minimum,
                                       harmonic_ranges, harmonic_spring_constants,
                                       optimum_bounds, zoom_search)

GOALS = ("comfort", "power")
MACHINE_FLOOR = 1e-3
"""Lowest electrical damping of a vehicle's default box, as a fraction of c_max: R_load
≈ 1000 R_int, all but the open circuit (c = 0, where an undamped wheel or body mode
makes the band indices infinite)."""


def model_ranges(model, rig, k_range=None, c_range=None, R_range=None, f_low=None,
                 f_high=None) -> DesignRanges:
    """The design box and band of a vehicle model, from the vehicle and its machine.

    A model may register its own (:data:`symsusp.models.FAST_PATHS`, ``harmonic_ranges``:
    the thesis rig keeps the bench's R_load 10-490 Ω and 2-9 Hz). Otherwise the defaults
    are k ∈ [k_low, k_high] of the vehicle file; c over what the machine realises,
    from :data:`MACHINE_FLOOR` · c_max (R_load ≈ 1000 R_int) to c_max (R_load = 0, a
    short circuit), not the thesis bench's 10-490 Ω; the band from the model's modes:
    half the lowest pole frequency at (k_low, c_low) to twice the highest at
    (k_high, c_low) (:func:`symsusp.harmonic.model_metrics.pole_band`), so that every
    mode of every design in the box lies inside (a car's 1.2 Hz body bounce too, which
    the thesis' 2-9 Hz leaves out).

    Parameters
    ----------
    model : symsusp.models.Model
    rig : symsusp.core.rig.Rig
        The vehicle and its machine.
    k_range, c_range, R_range : (float, float), optional
        As :func:`symsusp.harmonic.optimize.harmonic_ranges` (N/m, N·s/m, Ω).
    f_low, f_high : float, optional
        The band, Hz: both or neither.

    Returns
    -------
    symsusp.harmonic.optimize.DesignRanges
        ``band`` is ``"poles"`` or ``"given"``, ``box`` ``"machine"`` or ``"given"``.
    """
    from symsusp.harmonic.model_metrics import pole_band, pole_frequencies
    own = model.fast_path("harmonic_ranges")
    if own is not None:                 # a model's own box (the thesis bench's)
        return own(model, rig, k_range, c_range, R_range, f_low, f_high)
    if (f_low is None) != (f_high is None):
        raise InputError("give both f_low and f_high, or neither (the band from the "
                         "model's modes)")
    box = "given"
    if c_range is None and R_range is None:
        c_range, box = (MACHINE_FLOOR * rig.maximum_damping, rig.maximum_damping), "machine"
    band = "given"
    if f_low is None:
        k_lo, k_hi = k_range or (rig.spring_constant_low, rig.spring_constant_high)
        c_lo = c_range[0] if c_range is not None else float(
            rig.electrical_damping(max(R_range)))
        poles = []
        for k in (k_lo, k_hi):
            poles += pole_frequencies(model, **HM.design_parameters(model, rig, k, c_lo))
        f_low, f_high = pole_band(poles)
        band = "poles"
    ranges = harmonic_ranges(rig, k_range, c_range, R_range, f_low, f_high)
    return DesignRanges(ranges.k_range, ranges.c_range, ranges.f_low, ranges.f_high,
                        band=band, box=ranges.box if box == "given" else box)


@dataclass(frozen=True)
class ModelHarmonicOptimum(HarmonicOptimum):
    """A global optimum of eq. 36 for a model: the fields of
    :class:`symsusp.harmonic.optimize.HarmonicOptimum` (``rms_a`` of the body
    acceleration) and

    Attributes
    ----------
    rms_tyre_deflection, max_tyre_deflection : float or None
        RMS and band maximum of the tyre-deflection transmissibility there, 1 (None: the
        model has no tyre).
    """

    rms_tyre_deflection: float | None
    max_tyre_deflection: float | None


@dataclass(frozen=True)
class ModelGoalOptimum(ModelHarmonicOptimum):
    """:class:`ModelHarmonicOptimum` of one goal with ``local``: a
    :class:`symsusp.harmonic.optimize.LocalChoice` per spring constant."""

    local: tuple[LocalChoice, ...] = ()


@dataclass(frozen=True)
class ModelHarmonicOptimization(HarmonicOptimization):
    """The ``symsusp optimize harmonic --model`` contract: the fields of
    :class:`symsusp.harmonic.optimize.HarmonicOptimization` (``comfort`` and ``power``
    are :class:`ModelGoalOptimum`) and

    Attributes
    ----------
    model : str
        Model name.
    tyre_deflection_limit : float or None
        Largest admitted band maximum of |(x_u − y)/Y|, 1 (None: not imposed).
    band, box : str
        Where the band and the damping range came from (see
        :class:`symsusp.harmonic.optimize.DesignRanges`).
    """

    model: str
    tyre_deflection_limit: float | None
    band: str = "given"
    box: str = "given"


def _check_limits(model, bounce_limit, tyre_limit):
    require_positive("bounce-limit", bounce_limit)
    if tyre_limit is None:
        return
    if HM.TYRE_RESPONSE not in model.responses:
        raise InputError(parameter="tyre-limit", value=tyre_limit,
                         detail=f"needs a model with a tyre; the {model.title} has none")
    require_positive("tyre-limit", tyre_limit)


def feasible(indices, bounce_limit, tyre_limit=None):
    """Where the designs meet the bounce limit (and the road-holding limit, if given)."""
    ok = indices.max_lambda <= bounce_limit
    if tyre_limit is not None:
        ok = ok & (indices.max_tyre_deflection <= tyre_limit)
    return ok


class _Scores:
    """The objectives and limits of eq. 36 over (k, c) grids, each computed only when a
    search needs it and remembered for the grids already seen (both goals start on the
    same dense grid)."""

    def __init__(self, model, rig, ranges, bounce_limit, tyre_limit):
        self.model, self.rig = model, rig
        self.band = band_rad(ranges.f_low, ranges.f_high)
        self.bounce_limit, self.tyre_limit = bounce_limit, tyre_limit
        self._cache = {}

    def _get(self, what, k, c, compute):
        key = (what, k.shape, k.tobytes(), c.shape, c.tobytes())
        if key not in self._cache:
            if len(self._cache) > 16:
                self._cache.clear()
            self._cache[key] = compute()
        return self._cache[key]

    def feasible(self, k, c):
        """Designs within the bounce (and road-holding) limit over a grid (remembered)."""
        return self._get("feasible", k, c, lambda: self.feasible_at(k, c))

    def feasible_at(self, k, c):
        """Designs within the bounce (and road-holding) limit, bool, not remembered."""
        p = HM.design_parameters(self.model, self.rig, k, c)
        ok = HM.band_maximum(self.model, self.model.stroke, *self.band,
                             **p) <= self.bounce_limit
        if self.tyre_limit is not None:
            ok &= HM.band_maximum(self.model, HM.TYRE_RESPONSE, *self.band,
                                  **p) <= self.tyre_limit
        return ok

    def objective(self, goal, k, c):
        """RMS_a (comfort, 1/s²) or −AVG_p (power, W/m²) over a grid (remembered)."""
        return self._get(goal, k, c, lambda: self.objective_at(goal, k, c))

    def objective_at(self, goal, k, c):
        """RMS_a (comfort, 1/s²) or −AVG_p (power, W/m²), not remembered."""
        p = HM.design_parameters(self.model, self.rig, k, c)
        return _objective(self.model, self.rig, goal, self.band, p)

    def margins(self, k, c):
        """1 − |H|/limit at the band edges and at each stationary point of the bounce (and
        road-holding) transmissibility inside the band, at one design, 1: all ≥ 0 where
        the limits are met (smooth pieces of 1 − max/limit; 1 where there is no point)."""
        p = HM.design_parameters(self.model, self.rig, k, c)
        limits = [(self.model.stroke, self.bounce_limit)]
        if self.tyre_limit is not None:
            limits.append((HM.TYRE_RESPONSE, self.tyre_limit))
        out = [1 - HM.band_peaks(self.model, response, *self.band, **p) / limit
               for response, limit in limits]
        return np.nan_to_num(np.concatenate(out), nan=1.0)

    def score(self, goal):
        """``score(k, c)`` for :func:`symsusp.harmonic.optimize.zoom_search`."""
        def score(k, c):
            k, c = np.broadcast_arrays(np.asarray(k, dtype=float), np.asarray(c, dtype=float))
            return np.where(self.feasible(k, c), self.objective(goal, k, c), np.inf)
        return score


POLISH_STEPS = 60
"""Bisection steps back to the feasible side after the constrained polish."""


def polish(scores, goal, ranges, start):
    """Refine a zoom-search optimum with SLSQP under the limits (eq. 36, smooth form).

    Where the optimum lies on a limit along which the objective is nearly flat (the
    quarter car's power optimum on the road-holding limit), the best grid point of the
    first search grid can sit far from the constrained optimum, outside the zoom window.
    From the zoom result, SLSQP (``scipy.optimize.minimize``; the box scaled to the unit
    square, the objective to its start value, the limits as 1 − max/limit ≥ 0) follows
    the limit to the optimum (the limits given as their smooth pieces: the transmissibility
    at the band edges and at each stationary point, :func:`symsusp.harmonic.model.band_peaks`,
    so that a corner where two of them meet is a regular constrained optimum); a result
    that breaks a limit (by rounding) is moved up the gradient of the broken margins to
    the nearest design that meets them (bisection). The polished design is kept only if
    it is better than the start.

    Returns
    -------
    (float, float)
        k (N/m) and c (N·s/m).
    """
    from scipy.optimize import minimize

    (k_lo, k_hi), (c_lo, c_hi) = ranges.k_range, ranges.c_range
    span = np.array([k_hi - k_lo, c_hi - c_lo])
    low = np.array([k_lo, c_lo])
    x0 = (np.asarray(start, dtype=float) - low) / np.where(span > 0, span, 1.0)
    cache = {}

    def at(x):
        x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
        key = x.tobytes()
        if key not in cache:
            k, c = low + x * span
            cache[key] = (float(scores.objective_at(goal, k, c)), scores.margins(k, c))
        return cache[key]

    f0 = at(x0)[0]
    norm = abs(f0) if f0 != 0 else 1.0
    res = minimize(lambda x: at(x)[0] / norm, x0, method="SLSQP", bounds=[(0, 1), (0, 1)],
                   constraints=[{"type": "ineq", "fun": lambda x: at(x)[1]}],
                   options={"ftol": 1e-13, "maxiter": 200})
    x = np.clip(res.x, 0.0, 1.0)

    def meets(y):
        k, c = low + np.clip(y, 0.0, 1.0) * span
        return bool(np.all(at(y)[1] >= 0)) and bool(scores.feasible_at(k, c))

    if not meets(x):
        # SLSQP stops on the limit, up to rounding: step up the gradient of the broken
        # margins to the first design that meets them, then bisect back towards x
        broken = at(x)[1] < 0
        grad = np.array([(np.sum(at(x + h)[1][broken]) - np.sum(at(x)[1][broken])) / 1e-7
                         for h in (np.array([1e-7, 0.0]), np.array([0.0, 1e-7]))])
        size = np.linalg.norm(grad)
        steps = (np.clip(x + tau * grad / size, 0.0, 1.0) for tau in 10.0 ** np.arange(-15, -2))
        good = next((y for y in steps if meets(y)), None) if size > 0 else None
        if good is None:
            x = x0
        else:
            bad = x
            for _ in range(POLISH_STEPS):
                mid = 0.5 * (good + bad)
                good, bad = (mid, bad) if meets(mid) else (good, mid)
            x = good
    if not at(x)[0] < f0:
        x = x0
    k, c = low + x * span
    return float(np.clip(k, k_lo, k_hi)), float(np.clip(c, c_lo, c_hi))


def _objective(model, rig, goal, band, params):
    """RMS_a (1/s²) for comfort, −AVG_p (W/m²) for power, at the model's ``params``."""
    if goal == "comfort":
        return np.sqrt(model.band_mean_square("body_acceleration", *band, **params))
    c_h = rig.harvesting_coefficient(params[model.damping_name])
    return -0.5 * c_h * model.band_mean_square(model.stroke_velocity, *band, **params)


def _optimum(model, rig, ranges, k, c, bounce_limit, tyre_limit):
    ind = HM.band_indices(model, rig, k, c, ranges.f_low, ranges.f_high)
    tyre = ind.rms_tyre_deflection is not None
    limits = ({} if tyre_limit is None else
              {"tyre_limit": (float(ind.max_tyre_deflection), tyre_limit)})
    return ModelHarmonicOptimum(
        k=float(k), c=float(c), R_load=float(rig.load_resistance(c)), rms_a=float(ind.rms_a),
        avg_p=float(ind.avg_p), max_lambda=float(ind.max_lambda),
        on_bounds=optimum_bounds(ranges, float(k), float(c), float(ind.max_lambda),
                                 bounce_limit, limits),
        rms_tyre_deflection=float(ind.rms_tyre_deflection) if tyre else None,
        max_tyre_deflection=float(ind.max_tyre_deflection) if tyre else None)


def model_global_optimum(model, rig, goal, ranges=None, bounce_limit=2.0, tyre_limit=None,
                         grid=201, refinements=8, scores=None) -> ModelHarmonicOptimum:
    """Global optimum of eq. 36 for ``goal`` "comfort" (min RMS_a) or "power" (max AVG_p).

    The search of :func:`symsusp.harmonic.optimize.zoom_search` over the designs with
    max λ ≤ ``bounce_limit`` and, if given, max |(x_u − y)/Y| ≤ ``tyre_limit``, then
    :func:`polish` (a constrained local refinement, kept only where it improves).

    Parameters
    ----------
    model : symsusp.models.Model
    rig : symsusp.core.rig.Rig
        The vehicle (masses, tyre, machine constants).
    goal : {"comfort", "power"}
    ranges : symsusp.harmonic.optimize.DesignRanges, optional
        Design box and band (default :func:`model_ranges`).
    bounce_limit : float
        Largest admitted max |Z/Y| over the band, 1.
    tyre_limit : float, optional
        Largest admitted max |(x_u − y)/Y| over the band, 1.
    grid, refinements : int
        Points per axis of the first search grid; zoom steps.
    scores : optional
        Internal: the evaluated grids of another goal's search (same ranges and limits).

    Returns
    -------
    ModelHarmonicOptimum

    Raises
    ------
    InputError
        If no design of the box meets the limits.
    """
    if goal not in GOALS:
        raise InputError(f"goal = {goal!r} is not one of comfort, power")
    _check_limits(model, bounce_limit, tyre_limit)
    ranges = ranges or model_ranges(model, rig)
    scores = scores or _Scores(model, rig, ranges, bounce_limit, tyre_limit)
    best = zoom_search(scores.score(goal), ranges.k_range, ranges.c_range, grid, refinements)
    if best is None:
        (k_lo, k_hi), (c_lo, c_hi) = ranges.k_range, ranges.c_range
        limits = (f"bounce-limit = {bounce_limit:g}" if tyre_limit is None else
                  f"tyre-limit = {tyre_limit:g} (with bounce-limit = {bounce_limit:g})")
        raise InputError(f"{limits}: no (k, c) in k ∈ [{k_lo:g}, {k_hi:g}] N/m, "
                         f"c ∈ [{c_lo:g}, {c_hi:g}] N·s/m meets it")
    return _optimum(model, rig, ranges, *polish(scores, goal, ranges, best), bounce_limit,
                    tyre_limit)


def model_local_optimum(model, rig, spring_constant, ranges=None, grid=401) -> LocalOptimum:
    """Comfort- and power-optimal damping for one spring constant (eqs. 38-39).

    The search of :func:`symsusp.harmonic.optimize.bracketed_minimum` on the band means
    of the model's body acceleration and harvested power (no limits, as for the rig).

    Returns
    -------
    symsusp.harmonic.optimize.LocalOptimum
    """
    ranges = ranges or model_ranges(model, rig)
    require_positive("spring_constant", spring_constant, "N/m")
    k = float(spring_constant)
    band = band_rad(ranges.f_low, ranges.f_high)
    out = {"k": k}
    for goal in GOALS:
        def objective(c, goal=goal):
            return _objective(model, rig, goal, band,
                              HM.design_parameters(model, rig, k, c))

        c_best, on_edge = bracketed_minimum(objective, ranges.c_range, grid)
        p = HM.design_parameters(model, rig, k, c_best)
        max_lambda = float(HM.band_maximum(model, model.stroke, *band, **p))
        if goal == "comfort":
            out.update(comfort_c=c_best, comfort_rms_a=float(objective(c_best)),
                       comfort_max_lambda=max_lambda, comfort_on_boundary=on_edge)
        else:
            out.update(power_c=c_best, power_avg_p=-float(objective(c_best)),
                       power_max_lambda=max_lambda, power_on_boundary=on_edge)
    return LocalOptimum(**out)


def model_optimize(model, rig, ranges=None, bounce_limit=2.0, k_count=8, tyre_limit=None,
                   grid=201) -> ModelHarmonicOptimization:
    """The ``symsusp optimize harmonic --model`` contract.

    Returns
    -------
    ModelHarmonicOptimization
        ``comfort`` and ``power``: the global optima (:func:`model_global_optimum`), each
        with ``local``: the comfort- and power-optimal c per spring constant
        (:func:`model_local_optimum`, ``k_count`` values over the k range); plus the
        ranges and limits used. ``.to_dict()`` gives the CLI's JSON (the keys of the
        rig's ``optimize harmonic`` and the tyre's).
    """
    _check_limits(model, bounce_limit, tyre_limit)
    ranges = ranges or model_ranges(model, rig)
    local = [model_local_optimum(model, rig, k, ranges)
             for k in harmonic_spring_constants(ranges, k_count)]
    scores = _Scores(model, rig, ranges, bounce_limit, tyre_limit)
    goals = {}
    for goal in GOALS:
        best = model_global_optimum(model, rig, goal, ranges, bounce_limit, tyre_limit, grid,
                                    scores=scores)
        choices = tuple(LocalChoice.of(e, goal) for e in local)
        goals[goal] = ModelGoalOptimum(**{f: getattr(best, f) for f in
                                          best.__dataclass_fields__}, local=choices)
    return ModelHarmonicOptimization(
        comfort=goals["comfort"], power=goals["power"], bounce_limit=float(bounce_limit),
        k_range=tuple(ranges.k_range), c_range=tuple(ranges.c_range), f_low=ranges.f_low,
        f_high=ranges.f_high, model=model.name,
        tyre_deflection_limit=None if tyre_limit is None else float(tyre_limit),
        band=ranges.band, box=ranges.box)


__all__ = ["GOALS", "ModelGoalOptimum", "ModelHarmonicOptimization", "ModelHarmonicOptimum",
           "feasible", "model_global_optimum", "model_local_optimum", "model_optimize",
           "model_ranges", "polish"]
