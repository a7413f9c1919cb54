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
:func:`band_indices` gives every index of Ch. 3 over a (k, c) grid or scattered points at
once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize as _optimize

from symsusp.core import polyroots as _polyroots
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
    at a real root of R′Q − RQ′ inside the band. In the scaled variable t = σ/ω_high²
    (coefficients of comparable size) those roots are found by
    :func:`symsusp.core.polyroots.interval_real_roots` (monotone pieces between the roots
    of the derivatives, safeguarded Newton iteration to rounding level); a root's
    rounding error δ changes the maximum by O(δ²) only.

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
    edges, inner, _, _ = _band_candidates(model, response, omega_low, omega_high, params,
                                          falling_only=True)
    return _maximum(edges, inner)


def _maximum(edges, inner):
    """The largest of the candidates (..., 2) and (..., n) (columns folded: faster than a
    reduction along a short last axis)."""
    out = np.maximum(edges[..., 0], edges[..., 1])
    for j in range(inner.shape[-1]):
        out = np.maximum(out, inner[..., j])
    return out


def _band_candidates(model, response, omega_low, omega_high, params, falling_only=False):
    """|H| at the band edges (..., 2) and at every real root of R′Q − RQ′ inside the band
    (..., n; 0 elsewhere), which of the n slots hold a root, and the roots t = ω²/ω_high²
    (..., n; 1 in the empty slots)."""
    num, den = model.transfer(response, **params)
    shape = np.broadcast_shapes(num.shape[:-1], den.shape[:-1])

    def rows(c):
        return [np.broadcast_to(c[..., k], shape).ravel() for k in range(c.shape[-1])]

    edges, inner, real, t = _candidates(rows(num), rows(den), omega_low, omega_high,
                                        falling_only)
    return tuple(v.reshape(shape + v.shape[1:]) for v in (edges, inner, real, t))


def _candidates(num, den, omega_low, omega_high, falling_only=False, q=None):
    """:func:`_band_candidates` on coefficient rows (``num[k]``, ``den[k]``: the
    coefficients of s^k, 1-D arrays of N points); results (N, 2), (N, n), (N, n), (N, n).
    ``falling_only``: the local maxima of |H| only (enough for the band maximum), n then
    the most any point has. ``q``: :func:`_scaled_square` of ``den``, if known."""
    n_points = den[-1].shape[0]
    r = _scaled_square(num, omega_high)
    if q is None:
        q = _scaled_square(den, omega_high)
    # R′Q − RQ′ = Σ (i − j) r_i q_j t^(i+j−1): the top power cancels when the degrees agree
    stationary = [None] * (len(r) + len(q) - 2)
    for i, ri in enumerate(r):
        for j, qj in enumerate(q):
            if i != j and i + j >= 1 and ri is not None and qj is not None:
                term = (i - j) * ri * qj
                k = i + j - 1
                stationary[k] = term if stationary[k] is None else stationary[k] + term
    # powers that vanish at every point: the top one when deg R = deg Q, the lowest ones
    # when R has a multiple zero at σ = 0 (roots t = 0, outside the band)
    stationary = [None if c is None or not np.any(c) else c for c in stationary]
    while len(stationary) > 1 and stationary[-1] is None:
        stationary.pop()
    while len(stationary) > 1 and stationary[0] is None:
        stationary.pop(0)
    t_low = (float(omega_low) / float(omega_high)) ** 2
    roots = _polyroots.interval_real_roots_rows(
        [np.zeros(n_points) if c is None else c for c in stationary], t_low, 1.0, falling_only)
    real = np.isfinite(roots)
    if falling_only:                       # sorted, NaN last: drop the slots none uses
        used = 0
        while used < roots.shape[1] and np.any(real[:, used]):
            used += 1
        roots = roots[:, :used]
        real = real[:, :roots.shape[1]]
    t = np.empty((n_points, 2 + roots.shape[1]))
    t[:, 0], t[:, 1] = t_low, 1.0
    t[:, 2:] = np.where(real, roots, 1.0)
    h = _magnitude(num, den, float(omega_high) ** 2 * t)
    return h[:, :2], np.where(real, h[:, 2:], 0.0), real, t[:, 2:]


def _scaled_square(rows, omega_high):
    """|C(iω)|² in t = ω²/ω_high² as coefficient rows, each point divided by its largest
    coefficient (None: a power that vanishes everywhere)."""
    scale = float(omega_high) ** 2
    rows = [None if c is None else c * scale**k
            for k, c in enumerate(P.square_rows(P.nonzero_rows(rows)))]
    size = None
    for c in rows:
        if c is not None:
            size = np.abs(c) if size is None else np.maximum(size, np.abs(c))
    return [None if c is None else c / size for c in rows]


def _magnitude(num, den, sigma):
    """|N(iω)/A(iω)| at σ = ω² (shape (N, j)) for coefficient rows (N,), in real
    arithmetic: C(iω) = E(σ) + iω O(σ) with E, O the even and odd parts, signs folded in."""
    def horner(rows):
        out = np.zeros_like(sigma)
        for c in reversed(rows):
            out *= sigma
            if c is not None:
                out += c[:, None]
        return out

    def square(rows):
        even, odd = (horner(part) for part in P.even_odd_rows(rows))
        return even * even + sigma * odd * odd

    return np.sqrt(square(num) / square(den))


def band_peaks(model, response, omega_low, omega_high, **params):
    """|H| at the band edges and at the stationary points inside the band, each a smooth
    function of the parameters (their maximum, :func:`band_maximum`, has kinks where two
    of them are equal).

    Returns
    -------
    numpy.ndarray, shape (..., 2 + n)
        |H(iω_low)|, |H(iω_high)|, then |H| at the real stationary points of |H|² inside
        the band in order of frequency, NaN-padded (n: the degree of R′Q − RQ′ less the
        powers whose coefficients vanish at every point).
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

    Works through the broadcast points in blocks of :data:`BLOCK_POINTS` (temporaries
    stay in cache): per block one denominator, one set of poles and band moments for all
    four band means (:func:`symsusp.models.polynomials.band_mean_squares_rows`) and the
    local maxima of λ and of the tyre deflection from the falling real roots of
    R′Q − RQ′ on the band; no eigenvalue solve unless the closed-form roots are not
    trusted. The results do not depend on the block size.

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
    shape = k.shape
    tyre = TYRE_RESPONSE in model.responses
    fields = ("rms_a", "avg_p", "rms_lambda", "max_lambda") + (
        ("rms_tyre_deflection", "max_tyre_deflection") if tyre else ())
    out = {name: np.empty(k.size) for name in fields}
    # the parameters that vary, flattened (the machine and vehicle constants stay scalars)
    flat = {name: (np.broadcast_to(value, shape).ravel() if np.ndim(value) else value)
            for name, value in params.items()}
    c_h = np.broadcast_to(rig.harvesting_coefficient(c), shape).ravel()
    for start in range(0, k.size, BLOCK_POINTS):
        block = slice(start, start + BLOCK_POINTS)
        size = min(BLOCK_POINTS, k.size - start)
        values = _block_indices(model, {name: (v[block] if np.ndim(v) else v)
                                        for name, v in flat.items()}, w1, w2, tyre, size)
        values["avg_p"] *= 0.5 * c_h[block]
        for name in fields:
            out[name][block] = values[name]
    out = {name: v.reshape(shape) for name, v in out.items()}
    _undamped_resonances(model, params, w1, w2, out)
    return ModelBandIndices(
        rms_a=out["rms_a"], avg_p=out["avg_p"], rms_lambda=out["rms_lambda"],
        max_lambda=out["max_lambda"], rms_tyre_deflection=out.get("rms_tyre_deflection"),
        max_tyre_deflection=out.get("max_tyre_deflection"), spring_constant=k,
        electrical_damping=c)


BLOCK_POINTS = 4096
"""Points per block of :func:`band_indices` (its temporaries stay in cache)."""

CANCELLED = 1e-9
"""|N(iω₀)| relative to Σ|n_j|ω₀^j below which a response's numerator counts as
vanishing at an undamped natural frequency ω₀ (the mode is not seen in that response)."""


def _undamped_resonances(model, params, w1, w2, out):
    """Set the band indices of designs with no damping at all and a natural frequency
    ω₀ in [w1, w2] (rad/s) to their exact values: the band mean and maximum of every
    response that sees the mode are infinite (|H|² ~ 1/(ω − ω₀)² is not integrable), and
    AVG_p is 0 (no damping: c = 0, so c_h = 0 and the harvested power vanishes at every
    frequency). The partial fractions and the stationary points would return a large but
    finite number there. ``out`` (field -> array of the designs' shape) is overwritten.

    A(s) has no odd coefficient exactly when the plant has no damping; its roots are then
    ±iω_j with ω_j² the real roots of A(iω) = Σ a_2j (−ω²)^j.
    """
    shape = np.shape(params[model.damping_name])
    where = np.flatnonzero(np.reshape(params[model.damping_name], -1) == 0.0)
    if not where.size:                       # no damping at all needs c = 0
        return
    flat_params = {name: (np.broadcast_to(v, shape).reshape(-1)[where]
                          if isinstance(v, np.ndarray) else v) for name, v in params.items()}
    den = model.denominator(**flat_params)
    undamped = np.all(den[:, 1::2] == 0.0, axis=-1)
    even = den[undamped][:, 0::2] * (-1.0) ** np.arange(den[:, 0::2].shape[-1])
    sigma = _polyroots.interval_real_roots(even, float(w1)**2, float(w2)**2)
    resonant = np.isfinite(sigma).any(axis=-1)
    if not np.any(resonant):
        return
    keep = np.flatnonzero(undamped)[resonant]
    where = where[keep]
    flat_params = {name: (v[keep] if np.ndim(v) else v) for name, v in flat_params.items()}
    omega0 = np.sqrt(sigma[resonant])                       # (points, roots), NaN-padded
    responses = {"rms_a": "body_acceleration", "rms_lambda": model.stroke,
                 "max_lambda": model.stroke}
    if TYRE_RESPONSE in model.responses:
        responses.update(rms_tyre_deflection=TYRE_RESPONSE, max_tyre_deflection=TYRE_RESPONSE)
    for field, response in responses.items():
        num = model.transfer(response, **flat_params)[0]
        num = np.broadcast_to(num, (len(where), num.shape[-1]))[:, None, :]
        j = np.arange(num.shape[-1])
        powers = np.nan_to_num(omega0)[..., None] ** j                # ω₀^j
        value = np.abs(np.sum(num * 1j**j * powers, axis=-1))          # |N(iω₀)|
        size = np.sum(np.abs(num) * powers, axis=-1)
        sees = np.any(np.isfinite(omega0) & (value > CANCELLED * size), axis=-1)
        out[field].reshape(-1)[where[sees]] = np.inf
    out["avg_p"].reshape(-1)[where] = 0.0


def _rows(values, size):
    """Coefficient rows of one block as contiguous arrays of ``size`` points."""
    return [np.ascontiguousarray(np.broadcast_to(v, (size,)), dtype=float) for v in values]


def _block_indices(model, params, w1, w2, tyre, size):
    """The band indices of one block of ``size`` points (1-D parameter arrays or scalars):
    one denominator, one set of poles and moments for every band mean
    (:func:`P.band_mean_squares_rows`), the band maxima from the falling roots of
    R′Q − RQ′ only."""
    den = _rows(model.coefficient_rows(None, **params), size)
    responses = ["body_acceleration", model.stroke_velocity, model.stroke]
    if tyre:
        responses.append(TYRE_RESPONSE)
    nums = {name: _rows(model.coefficient_rows(name, **params), size)
            for name in responses}
    a, b = np.full(size, float(w1)), np.full(size, float(w2))
    means = P.band_mean_squares_rows([nums[name] for name in responses], den, a, b)
    q = _scaled_square(den, w2)
    values = {"rms_a": np.sqrt(means[0]), "avg_p": means[1], "rms_lambda": np.sqrt(means[2]),
              "max_lambda": _maximum(*_candidates(nums[model.stroke], den, w1, w2, True,
                                                  q)[:2])}
    if tyre:
        values["rms_tyre_deflection"] = np.sqrt(means[3])
        values["max_tyre_deflection"] = _maximum(
            *_candidates(nums[TYRE_RESPONSE], den, w1, w2, True, q)[:2])
    return values


__all__ = ["BLOCK_POINTS", "ModelBandIndices", "ModelHarmonicSummary", "TYRE_RESPONSE",
           "band_indices", "band_maximum", "band_peaks", "design_parameters",
           "max_transmissibility", "summary"]
