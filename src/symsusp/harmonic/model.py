"""Harmonic base excitation of any model of :mod:`symsusp.models` (Ch. 3, generic).

The band indices of Ch. 3 for a model's responses: RMS of the body-acceleration
transmissibility (eq. 25), band mean of the power transmissibility
p = ½ c_h |Ż/Y|² (eq. 34), RMS and maximum of the stroke transmissibility λ = |Z/Y|
(bounce, eq. 37), and, where the model has one, the RMS dynamic-tyre-load
transmissibility. Band means are exact (partial fractions of |H(iω)|²,
:meth:`symsusp.models.Model.band_mean_square`); the maximum of λ is found on a dense
grid and refined by bounded scalar optimisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize as _optimize

from symsusp.core.errors import require_positive
from symsusp.generated import damper as _damper
from symsusp.harmonic.analysis import HarmonicSummary, band_rad

_GRID = 801
"""Points of the dense search for the band maximum of λ."""


@dataclass(frozen=True)
class ModelHarmonicSummary(HarmonicSummary):
    """Band indices of one design of a model (the ``symsusp harmonic --model`` contract):
    the fields of :class:`symsusp.harmonic.analysis.HarmonicSummary`, with ``rms_a`` the
    body-acceleration transmissibility, and

    Attributes
    ----------
    model : str
        Model name.
    rms_dynamic_tyre_load : float or None
        RMS dynamic tyre load amplitude over the band for amplitude Y, N (None: the model
        has no tyre).
    """

    model: str
    rms_dynamic_tyre_load: float | None


def max_transmissibility(model, response, omega_low, omega_high, **params) -> float:
    """max |H(iω)| over [ω_low, ω_high] (rad/s) for one parameter point."""
    grid = np.linspace(omega_low, omega_high, _GRID)
    mag = np.abs(model.frequency_response(response, grid, **params))
    i = int(np.argmax(mag))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = _optimize.minimize_scalar(
        lambda w: -abs(complex(model.frequency_response(response, w, **params))),
        bounds=(lo, hi), method="bounded", options={"xatol": 1e-10 * hi})
    return float(max(mag[i], -res.fun))


def summary(model, rig, params, f_low=2.0, f_high=9.0, amplitude=0.01) -> ModelHarmonicSummary:
    """Band indices of one design (``params``: the model's parameters, SI units).

    ``rig`` supplies the machine constants of c_h(c) (eq. 30) and R_load(c) (eq. 29).
    """
    require_positive("amplitude", amplitude, "m")
    w1, w2 = band_rad(f_low, f_high)
    c = float(params[model.damping_name])
    mean = lambda response: float(model.band_mean_square(response, w1, w2, **params))  # noqa: E731
    rms_a = math.sqrt(mean("body_acceleration"))
    c_h = float(rig.call(_damper.harvesting_coefficient, electrical_damping=c))
    avg_p = 0.5 * c_h * mean(model.stroke_velocity)
    rms_lambda = math.sqrt(mean(model.stroke))
    tyre = (math.sqrt(mean("dynamic_tyre_load")) * amplitude
            if "dynamic_tyre_load" in model.responses else None)
    return ModelHarmonicSummary(
        model=model.name, k=float(params["spring_constant"]), c=c,
        R_load=float(rig.load_resistance(c)), f_low=float(f_low), f_high=float(f_high),
        amplitude=float(amplitude), rms_a=rms_a, avg_p=avg_p,
        rms_acceleration=rms_a * amplitude, avg_power=avg_p * amplitude**2,
        rms_relative_displacement=rms_lambda * amplitude,
        max_lambda=max_transmissibility(model, model.stroke, w1, w2, **params),
        rms_dynamic_tyre_load=tyre)


__all__ = ["ModelHarmonicSummary", "max_transmissibility", "summary"]
