"""The harmonic and the stochastic analyses joined (thesis §7.2, future work 1).

Ch. 3 rates a design by band means of its harmonic transmissibilities |H(i2πf)|² (per
metre of road amplitude); Ch. 4 by expectations on an ISO 8608 road. The second is a
weighted integral of the first: a linear model driven by the road elevation y(t), whose
one-sided PSD in time frequency f = nV is

    G_y(f) = G_d(n0) (n/n0)^(−2) / V = G_d(n0) n0² V / f²     (w = 2, m²/Hz),

seen through the tyre footprint's low-pass F(iω) = ω_c/(iω + ω_c) and, for comfort, the
weighting W(iω), has

    E[r²] = ∫₀^∞ |H_r(i2πf)|² |F|² |W|² G_y(f) df.

So the Ch. 3 index is this integral with a flat weight over its band, and the Ch. 4
expectation weights the same transmissibility by the road's spectrum, which falls as f⁻²:
low frequencies count most. :func:`expectation` evaluates the integral by adaptive
quadrature of the model's frequency response (no closed form), and
``tests/test_road_spectrum.py`` checks it against the closed forms of Ch. 4
(:meth:`symsusp.models.Model.variance`, Åström's recursion).
"""

from __future__ import annotations

import math

import numpy as np

from symsusp.core.errors import InputError, require_choice
from symsusp.roads import iso8608 as _road


def road_displacement_psd(road, frequency):
    """G_y(f), m²/Hz: the one-sided PSD of the road elevation in time frequency (w = 2)
    times the footprint low-pass |F|², for ``frequency`` in Hz."""
    road.require_closed_form(point_contact=True)
    f = np.asarray(frequency, dtype=float)
    n0 = _road.REFERENCE_SPATIAL_FREQUENCY
    psd = road.roughness * n0**2 * road.speed / f**2
    if road.footprint > 0:
        wc = float(_road.tire_cutoff(road.speed, road.footprint))
        w = 2 * math.pi * f
        psd = psd * wc**2 / (w**2 + wc**2)
    return psd


def _weighting_squared(name, omega):
    if name == "none":
        return np.ones_like(omega)
    num, den = _road.weighting(name)
    s = 1j * omega
    return np.abs(np.polyval(num[::-1], s) / np.polyval(den[::-1], s)) ** 2


def expectation(model, road, response: str, weighting: str = "none", **params) -> float:
    """E[r²] of ``response`` on ``road`` as the road-weighted integral of the model's
    harmonic transmissibility (module docstring), in (unit of r)².

    Parameters
    ----------
    model : symsusp.models.Model
        A model on one road input.
    road : symsusp.stochastic.analysis.Road
        Roughness, speed and footprint (0: point contact), waviness 2.
    response : str
        A key of ``model.responses``.
    weighting : {"none", "thesis", "iso2631"}
        Comfort weighting of the response.
    **params
        The model's parameters, SI units (scalars).

    Returns
    -------
    float
    """
    from scipy.integrate import quad
    require_choice("weighting", weighting, ("none",) + tuple(_road.WEIGHTINGS))

    def density(f):
        w = 2 * math.pi * f
        h = model.frequency_response(response, np.array([w]), **params)[0]
        return float(abs(h) ** 2 * _weighting_squared(weighting, np.array([w]))[0]
                     * road_displacement_psd(road, f))

    # decades in ln f (df = f d(ln f)) up to 10 kHz, then the tail to infinity
    edges = np.log(np.geomspace(1e-4, 1e4, 17))
    body = sum(quad(lambda u: density(math.exp(u)) * math.exp(u), a, b, epsabs=0.0,
                    epsrel=1e-11, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]))
    tail = quad(density, 1e4, np.inf, epsabs=0.0, epsrel=1e-9, limit=400)[0]
    return float(body + tail)


def transient_response(model, response: str, excitation, times, *, oversample: int = 8,
                       **params) -> np.ndarray:
    """A response to a road displacement of finite extent (a speed hump), through the
    frequency domain: r = F⁻¹[H_r(iω) · F[y]].

    The excitation's elevation y(t) (zero before t = 0 and after it has passed) is sampled
    ``oversample`` times finer than ``times`` over a window long enough for the model to
    come to rest (30 time constants of its slowest pole beyond the last time), transformed
    by the FFT, multiplied by the model's transmissibility and transformed back.

    Parameters
    ----------
    model : symsusp.models.Model
        A model on one road input.
    response : str
        A key of ``model.responses``.
    excitation : symsusp.control.excitations.Excitation
        Its ``evaluate(t)[0]`` is the road elevation y(t), m; zero after its duration.
    times : array_like
        Uniform times from 0, s.
    oversample : int
        Samples of y per step of ``times``.
    **params
        The model's parameters, SI units (scalars).

    Returns
    -------
    numpy.ndarray
        r at ``times``, in the response's unit.
    """
    from symsusp.models import polynomials as P
    t = np.asarray(times, dtype=float)
    h = float(t[1] - t[0])
    if t[0] != 0 or np.max(np.abs(np.diff(t) - h)) > 1e-9 * h:
        raise InputError("times must be uniform and start at 0")
    slowest = min(-p.real for p in P.poles(model.denominator(**params)) if p.real < 0)
    dt = h / oversample
    n = 1 << int(math.ceil(math.log2((t[-1] + 30.0 / slowest) / dt)))
    grid = dt * np.arange(n)
    y = np.where(grid <= excitation.duration, excitation.evaluate(grid)[0], 0.0)
    omega = 2 * math.pi * np.fft.rfftfreq(n, dt)
    spectrum = np.fft.rfft(y) * model.frequency_response(response, omega, **params)
    r = np.fft.irfft(spectrum, n)
    return r[np.rint(t / dt).astype(int)]


__all__ = ["expectation", "road_displacement_psd", "transient_response"]
