"""The design chart of Ch. 3 (Fig. 3.2) for any model of :mod:`symsusp.models`.

Over a (k, c) grid: RMS of the body-acceleration transmissibility (eq. 25), band mean of
the harvested-power transmissibility (eq. 34), the bounce max |Z/Y| (eq. 37) and, for a
model with a tyre, the road-holding indices (RMS and band maximum of the tyre-deflection
transmissibility |(x_u − y)/Y|), each normalised to [0, 1] over the grid as in eqs. 26
and 35; with the global optima of eq. 36 under the bounce (and road-holding) limit and
the local optima of eqs. 38-39 per spring constant
(:mod:`symsusp.harmonic.model_optimize`).

Units: k in N/m, c in N·s/m, frequencies in Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError
from symsusp.core.result import Result
from symsusp.harmonic import model as HM
from symsusp.harmonic.analysis import normalise
from symsusp.harmonic.model_optimize import (ModelHarmonicOptimization, feasible, model_optimize,
                                             model_ranges)

INDICES = ("rms_a", "avg_p", "max_lambda", "rms_tyre_deflection", "max_tyre_deflection")
"""The chart's fields over the grid."""


@dataclass(frozen=True)
class ModelDesignChart(Result):
    """The Ch. 3 design chart of one model (arrays of shape (n_k, n_c), SI units).

    Attributes
    ----------
    model : str
        Model name.
    k : numpy.ndarray, shape (n_k,)
        Spring constants, N/m (evenly spaced; every ``line_step``-th is a chart line).
    c : numpy.ndarray, shape (n_c,)
        Electrical damping, N·s/m (evenly spaced; every ``line_step``-th is a chart line).
    line_step : int
        Grid steps between the chart's lines of constant k and constant c.
    f_low, f_high : float
        Band, Hz.
    rms_a : numpy.ndarray
        RMS body-acceleration transmissibility (eq. 25), 1/s².
    avg_p : numpy.ndarray
        Average harvested-power transmissibility (eq. 34), W/m².
    max_lambda : numpy.ndarray
        Bounce: band maximum of |Z/Y| (eq. 37), 1.
    rms_tyre_deflection, max_tyre_deflection : numpy.ndarray or None
        RMS and band maximum of |(x_u − y)/Y|, 1 (None: no tyre).
    bounce_limit : float
        Largest admitted ``max_lambda``, 1.
    tyre_deflection_limit : float or None
        Largest admitted ``max_tyre_deflection``, 1 (None: not imposed).
    optimum : ModelHarmonicOptimization
        Global optima (comfort, power) and the local optima per chart line of constant k.
    local_comfort, local_power : symsusp.harmonic.model.ModelBandIndices
        Every index at the comfort- and the power-optimal c of each line of constant k
        (eqs. 38-39), arrays of shape (lines,): where the chart marks them.
    """

    model: str
    k: np.ndarray
    c: np.ndarray
    line_step: int
    f_low: float
    f_high: float
    rms_a: np.ndarray
    avg_p: np.ndarray
    max_lambda: np.ndarray
    rms_tyre_deflection: np.ndarray | None
    max_tyre_deflection: np.ndarray | None
    bounce_limit: float
    tyre_deflection_limit: float | None
    optimum: ModelHarmonicOptimization
    local_comfort: HM.ModelBandIndices
    local_power: HM.ModelBandIndices

    def normalised(self, name: str) -> np.ndarray:
        """Field ``name`` normalised to [0, 1] over the grid (eqs. 26, 35), 1."""
        if name not in INDICES or getattr(self, name) is None:
            raise InputError(f"index = {name!r} is not one of this chart's "
                             f"{', '.join(i for i in INDICES if getattr(self, i) is not None)}")
        return normalise(getattr(self, name))

    def scale(self, name: str, value):
        """``value`` of index ``name`` on the chart's normalised scale (the grid's min and
        max map to 0 and 1; an optimum between grid points may fall just outside), 1."""
        field = np.asarray(getattr(self, name))
        lo, hi = np.nanmin(field), np.nanmax(field)
        return (np.asarray(value, dtype=float) - lo) / (hi - lo) if hi > lo else 0.0 * value

    @property
    def feasible(self) -> np.ndarray:
        """Where the grid's designs meet the bounce (and road-holding) limit, bool."""
        return feasible(self, self.bounce_limit, self.tyre_deflection_limit)

    @property
    def k_lines(self) -> np.ndarray:
        """Indices into ``k`` of the chart's lines of constant k."""
        return np.arange(0, self.k.size, self.line_step)

    @property
    def c_lines(self) -> np.ndarray:
        """Indices into ``c`` of the chart's lines of constant c."""
        return np.arange(0, self.c.size, self.line_step)

    def plot(self, axes=None, path=None):
        """The chart (see :func:`symsusp.plotting.harmonic_model.design_chart`)."""
        from symsusp.plotting.harmonic_model import design_chart
        return design_chart(self, axes=axes, path=path)


def design_chart(model, rig, ranges=None, bounce_limit=2.0, tyre_limit=None, lines=8,
                 line_step=8, grid=201) -> ModelDesignChart:
    """The Ch. 3 design chart of ``model`` for the vehicle ``rig``.

    Parameters
    ----------
    model : symsusp.models.Model
    rig : symsusp.core.rig.Rig
    ranges : symsusp.harmonic.optimize.DesignRanges, optional
        Design box and band (default
        :func:`symsusp.harmonic.model_optimize.model_ranges`: the vehicle's k_low..k_high,
        c over what the machine realises, the band from the model's modes).
    bounce_limit : float
        Largest admitted max |Z/Y|, 1.
    tyre_limit : float, optional
        Largest admitted max |(x_u − y)/Y|, 1 (models with a tyre).
    lines : int
        Chart lines of constant k and of constant c (the thesis' k₁..k₈, c₁..c₈); the
        local optima are found on the lines of constant k.
    line_step : int
        Grid steps between two chart lines (the chart's grid has
        (lines − 1)·line_step + 1 points per axis).
    grid : int
        Points per axis of the global optimum's first search grid.

    Returns
    -------
    ModelDesignChart

    Raises
    ------
    InputError
        No design of the box meets the limits.
    """
    ranges = ranges or model_ranges(model, rig)
    for name, value in (("lines", lines), ("line_step", line_step)):
        if not isinstance(value, (int, np.integer)) or not 2 <= value <= 64:
            raise InputError(f"{name} = {value!r} must be an integer in [2, 64]")
    n = (lines - 1) * line_step + 1
    k = np.linspace(*ranges.k_range, n)
    c = np.linspace(*ranges.c_range, n)
    optimum = model_optimize(model, rig, ranges, bounce_limit, lines, tyre_limit, grid)
    ind = HM.band_indices(model, rig, k[:, None], c[None, :], ranges.f_low, ranges.f_high)
    local = {}
    for goal in ("comfort", "power"):
        choices = getattr(optimum, goal).local
        local[goal] = HM.band_indices(model, rig, [e.k for e in choices],
                                      [e.c for e in choices], ranges.f_low, ranges.f_high)
    return ModelDesignChart(
        model=model.name, k=k, c=c, line_step=int(line_step), f_low=ranges.f_low,
        f_high=ranges.f_high, rms_a=ind.rms_a, avg_p=ind.avg_p, max_lambda=ind.max_lambda,
        rms_tyre_deflection=ind.rms_tyre_deflection,
        max_tyre_deflection=ind.max_tyre_deflection, bounce_limit=float(bounce_limit),
        tyre_deflection_limit=None if tyre_limit is None else float(tyre_limit),
        optimum=optimum, local_comfort=local["comfort"], local_power=local["power"])


__all__ = ["INDICES", "ModelDesignChart", "design_chart"]
