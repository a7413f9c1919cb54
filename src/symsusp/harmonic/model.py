"""Harmonic base excitation of any model of :mod:`symsusp.models` (Ch. 3, generic).

The band indices of Ch. 3 for a model's responses: RMS of the body-acceleration
transmissibility (eq. 25), band mean of the power transmissibility
p = ½ c_h |Ż/Y|² (eq. 34), RMS and maximum of the stroke transmissibility λ = |Z/Y|
(bounce, eq. 37), and, where the model has one, the RMS dynamic-tyre-load
transmissibility. Band means are exact (partial fractions of |H(iω)|²,
:meth:`symsusp.models.Model.band_mean_square`). The band maximum of a transmissibility
is exact and vectorised in :func:`band_maximum` (the stationary points of |H|² are the
roots of a polynomial in ω²); :func:`max_transmissibility` finds it for one point on a
dense grid refined by bounded scalar optimisation (the independent check).
:func:`band_indices` gives every index of Ch. 3 over a (k, c) grid at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize as _optimize

from symsusp.core.errors import require_positive, require_range
from symsusp.core.result import Result
from symsusp.core.rig import ENVELOPE
from symsusp.generated import damper as _damper
from symsusp.harmonic.analysis import HarmonicSummary, band_rad
from symsusp.models import polynomials as P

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


def _square_in_sigma(coeffs):
    """|C(iω)|² as a polynomial in σ = ω² (ascending): E(σ)² + σ O(σ)², C(iω) = E + iω O."""
    signs = np.array([(-1.0) ** (j // 2) for j in range(coeffs.shape[-1])])
    signed = coeffs * signs
    even, odd = signed[..., 0::2], signed[..., 1::2]
    out = P.polymul(even, even)
    if odd.shape[-1]:
        odd_sq = P.polymul(odd, odd)
        size = max(out.shape[-1], odd_sq.shape[-1] + 1)
        out = np.concatenate([out, np.zeros(out.shape[:-1] + (size - out.shape[-1],))],
                             axis=-1)
        out[..., 1:odd_sq.shape[-1] + 1] += odd_sq
    return out


def _stationarity(p, q):
    """Coefficients of p′q − pq′ (ascending); the top term cancels exactly when the
    degrees agree (Σ (i − j) p_i q_j t^(i+j−1))."""
    n_p, n_q = p.shape[-1], q.shape[-1]
    out = np.zeros(np.broadcast_shapes(p.shape[:-1], q.shape[:-1]) + (n_p + n_q - 2,))
    for i in range(n_p):
        for j in range(n_q):
            if i != j and i + j >= 1:
                out[..., i + j - 1] += (i - j) * p[..., i] * q[..., j]
    return out


def band_maximum(model, response, omega_low, omega_high, **params):
    """max |H(iω)| over [ω_low, ω_high] (rad/s), exact and vectorised over the parameters.

    |H|² = R(σ)/Q(σ) in σ = ω² is smooth on the band, so its maximum is at an edge or
    at a root of R′Q − RQ′. In the scaled variable t = σ/ω_high² (coefficients of
    comparable size) all roots of that polynomial come from one batched companion
    eigenvalue solve; |H| is evaluated at both edges and at the real part of every root
    inside the band (a complex root only adds an in-band candidate, never a value above
    the maximum), so a root's rounding error δ changes the maximum by O(δ²) only.

    Parameters
    ----------
    model : symsusp.models.Model
    response : str
        A response of ``model`` (e.g. ``model.stroke`` for the bounce of eq. 37).
    omega_low, omega_high : float
        Band, rad/s (0 < ω_low < ω_high).
    **params
        The model's parameters (SI units), arrays that broadcast.

    Returns
    -------
    numpy.ndarray
        The band maximum of |H| (unit of the response per m of road), broadcast shape.
    """
    edges, inner, _, _ = _band_candidates(model, response, omega_low, omega_high, params)
    return np.maximum(np.max(edges, axis=-1), np.max(inner, axis=-1, initial=0.0))


NEAR_REAL = 1e-6
"""|Im t| (t = ω²/ω_high²) below which a stationary point of |H|² counts as real."""


def _band_candidates(model, response, omega_low, omega_high, params):
    """|H| at the band edges (..., 2) and at the real part of every root of R′Q − RQ′
    inside the band (..., n; 0 elsewhere), and which roots are real (..., n)."""
    num, den = model.transfer(response, **params)
    scale = float(omega_high) ** 2
    r = _square_in_sigma(num)
    q = _square_in_sigma(den)
    r = r * scale ** np.arange(r.shape[-1])
    q = q * scale ** np.arange(q.shape[-1])
    r = r / np.max(np.abs(r), axis=-1, keepdims=True)
    q = q / np.max(np.abs(q), axis=-1, keepdims=True)
    roots = P.roots_any_degree(_stationarity(r, q))
    t_low = (float(omega_low) / float(omega_high)) ** 2
    t = np.real(roots)
    inside = np.isfinite(t) & (t >= t_low) & (t <= 1.0)
    real = inside & (np.abs(np.imag(roots)) <= NEAR_REAL)
    t = np.concatenate([np.broadcast_to([t_low, 1.0], t.shape[:-1] + (2,)),
                        np.where(inside, t, 1.0)], axis=-1)
    s = 1j * float(omega_high) * np.sqrt(t)
    h = np.abs(P.polyval(num[..., None, :], s) / P.polyval(den[..., None, :], s))
    return h[..., :2], np.where(inside, h[..., 2:], 0.0), real, t[..., 2:]


def band_peaks(model, response, omega_low, omega_high, **params):
    """|H| at the band edges and at the stationary points inside the band, each a smooth
    function of the parameters (their maximum, :func:`band_maximum`, has kinks where two
    of them are equal).

    Returns
    -------
    numpy.ndarray, shape (..., 2 + n)
        |H(iω_low)|, |H(iω_high)|, then |H| at the real stationary points of |H|² inside
        the band in order of frequency, NaN-padded (n: the degree of R′Q − RQ′).
    """
    edges, inner, real, t = _band_candidates(model, response, omega_low, omega_high, params)
    order = np.argsort(np.where(real, t, np.inf), axis=-1)
    inner = np.take_along_axis(np.where(real, inner, np.nan), order, axis=-1)
    return np.concatenate([edges, inner], axis=-1)


@dataclass(frozen=True)
class ModelBandIndices(Result):
    """The band indices of Ch. 3 for a model over a band (arrays of the broadcast shape of
    k and c; SI units).

    Attributes
    ----------
    rms_a : numpy.ndarray
        RMS of the body-acceleration transmissibility over the band (eq. 25), 1/s².
    avg_p : numpy.ndarray
        Band mean of the power transmissibility ½ c_h |Ż/Y|² (eq. 34), W/m².
    rms_lambda : numpy.ndarray
        RMS of the stroke transmissibility λ = |Z/Y| over the band, 1.
    max_lambda : numpy.ndarray
        Band maximum of λ (bounce, eq. 37), 1.
    rms_tyre_deflection : numpy.ndarray or None
        RMS of the tyre-deflection transmissibility |(x_u − y)/Y| over the band (road
        holding), 1; None for a model without a tyre.
    max_tyre_deflection : numpy.ndarray or None
        Its band maximum, 1: the wheel keeps contact at amplitude Y while
        Y · max ≤ the static tyre deflection (m_s + m_u) g / k_t.
    spring_constant, electrical_damping : numpy.ndarray
        The broadcast k (N/m) and c (N·s/m).
    """

    rms_a: np.ndarray
    avg_p: np.ndarray
    rms_lambda: np.ndarray
    max_lambda: np.ndarray
    rms_tyre_deflection: np.ndarray | None
    max_tyre_deflection: np.ndarray | None
    spring_constant: np.ndarray
    electrical_damping: np.ndarray


TYRE_RESPONSE = "tyre_deflection"
"""The response whose band indices measure road holding."""


def design_parameters(model, rig, spring_constant, electrical_damping) -> dict:
    """The model's parameters for designs (k, c) of ``rig`` (its inertance m' included).

    Raises
    ------
    InputError
        k outside the rig envelope or c outside [0, c_max].
    """
    require_positive("spring_constant", spring_constant, "N/m")
    ENVELOPE["spring_constant"].check("spring_constant", spring_constant)
    require_range("electrical_damping", electrical_damping, 0.0, rig.maximum_damping,
                  low_open=False, unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
    k, c = np.broadcast_arrays(np.asarray(spring_constant, dtype=float),
                               np.asarray(electrical_damping, dtype=float))
    return model.parameters(rig, spring_constant=k, electrical_damping=c,
                            inertance=rig.inertance)


def band_indices(model, rig, spring_constant, electrical_damping, f_low=2.0,
                 f_high=9.0) -> ModelBandIndices:
    """Every band index of Ch. 3 for ``model`` at designs (k, c) of ``rig``, vectorised.

    Parameters
    ----------
    model : symsusp.models.Model
    rig : symsusp.core.rig.Rig
        Masses, tyre, inherent damping, inertance and the machine constants of c_h(c).
    spring_constant : array_like
        k, N/m.
    electrical_damping : array_like
        c, N·s/m, in [0, c_max]; broadcasts against k.
    f_low, f_high : float
        Band, Hz.

    Returns
    -------
    ModelBandIndices
    """
    w1, w2 = band_rad(f_low, f_high)
    params = design_parameters(model, rig, spring_constant, electrical_damping)
    k, c = params["spring_constant"], params[model.damping_name]

    def mean(response):
        return model.band_mean_square(response, w1, w2, **params)

    c_h = rig.harvesting_coefficient(c)
    tyre = TYRE_RESPONSE in model.responses
    return ModelBandIndices(
        rms_a=np.sqrt(mean("body_acceleration")),
        avg_p=0.5 * c_h * mean(model.stroke_velocity),
        rms_lambda=np.sqrt(mean(model.stroke)),
        max_lambda=band_maximum(model, model.stroke, w1, w2, **params),
        rms_tyre_deflection=np.sqrt(mean(TYRE_RESPONSE)) if tyre else None,
        max_tyre_deflection=(band_maximum(model, TYRE_RESPONSE, w1, w2, **params)
                             if tyre else None),
        spring_constant=k, electrical_damping=c)


__all__ = ["ModelBandIndices", "ModelHarmonicSummary", "TYRE_RESPONSE", "band_indices",
           "band_maximum", "band_peaks", "design_parameters", "max_transmissibility", "summary"]
