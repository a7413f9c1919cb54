"""International Roughness Index per ASTM E1926 (the Golden Car quarter car).

The Golden Car, per unit sprung mass, with sprung displacement z_s, unsprung z_u and road
elevation y:

    z̈_s = −c (ż_s − ż_u) − k2 (z_s − z_u)
    μ z̈_u = c (ż_s − ż_u) + k2 (z_s − z_u) − k1 (z_u − y)

with k1 = 653 s⁻², k2 = 63.3 s⁻², c = 6.0 s⁻¹, μ = 0.15, driven at V = 80 km/h. As in
E1926 the model is driven by the road **slope** (its states are then the displacement
states divided by V), the slope is the 250 mm moving average of the profile,
``(y[i+k] − y[i]) / (k Δx)`` with ``k = max(1, round(0.25 m / Δx))``, held constant over
each step Δt = Δx/V, and the state-space model is discretised exactly over that step
(``ST = exp(A Δt)``, ``PR = A⁻¹(ST − I) B``). The states start at
``z_s' = z_u' = (y(11 m) − y(0))/11 m`` and zero velocities. The rectified slope
``RS_i = |z_s' − z_u'|`` after step i is averaged: IRI = mean RS in m/m, reported in
m/km (= mm/m). Each RS_i is placed at the middle of its moving-average base; a segment
average uses the RS_i placed inside it (the filter runs continuously over the whole
profile).

The recursion is run mode by mode with ``scipy.signal.lfilter`` (the transition matrix
diagonalised), so a profile of 10⁶ samples takes milliseconds.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.core.output import to_jsonable
from symsusp.core.result import Result
from symsusp.roads.profile import Profile

GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}
"""ASTM E1926 Golden Car per unit sprung mass: k1, k2 in s⁻², c in s⁻¹, μ in 1."""

SPEED = 80.0 / 3.6
"""Simulated speed, m/s (80 km/h)."""

BASE_LENGTH = 0.25
"""Moving-average base length, m."""

LEAD_IN = 11.0
"""Distance over which the initial slope is taken, m."""

MAX_SPACING = 0.305
"""Largest sample spacing accepted, m (ASTM E1926 asks for at most about 0.3 m)."""

DEFAULT_SEGMENT = 100.0
"""Default segment length for segment IRI values, m."""
MAX_SEGMENTS = 1_000_000
"""Most segments of one IRI evaluation."""


def state_space(k1=GOLDEN_CAR["k1"], k2=GOLDEN_CAR["k2"], c=GOLDEN_CAR["c"],
                mu=GOLDEN_CAR["mu"]):
    """Continuous (A, B) of the Golden Car, states (z_s, ż_s, z_u, ż_u), input y.

    Written from the equations of motion in the module docstring (per unit sprung mass).
    Driven by the slope y' instead of y, the same (A, B) gives states divided by V.

    Raises
    ------
    InputError
        A parameter that is not a finite positive number (a negative one gave IRI 3e78).
    """
    for name, value in (("k1", k1), ("k2", k2), ("c", c), ("mu", mu)):
        require_positive(name, value, "per unit sprung mass")
    A = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-k2, -c, k2, c],
                  [0.0, 0.0, 0.0, 1.0],
                  [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    B = np.array([0.0, 0.0, 0.0, k1 / mu])
    return A, B


def discretise(dt, **car):
    """ST = exp(A Δt) and PR = A⁻¹(ST − I) B for a step Δt (s), as in ASTM E1926."""
    from scipy.linalg import expm
    A, B = state_space(**car)
    ST = expm(A * dt)
    PR = np.linalg.solve(A, (ST - np.eye(4)) @ B)
    return ST, PR


def smoothed_slope(elevation, spacing):
    """The 250 mm moving-average slope ``(y[i+k] − y[i])/(kΔx)`` and k."""
    y = np.asarray(elevation, dtype=float)
    k = max(1, int(round(BASE_LENGTH / spacing)))
    return (y[k:] - y[:-k]) / (k * spacing), k


def initial_state(elevation, spacing):
    """E1926 initial states: z_s' = z_u' = slope over the first 11 m, velocities 0."""
    y = np.asarray(elevation, dtype=float)
    i = min(y.size - 1, int(round(LEAD_IN / spacing)))
    slope = (y[i] - y[0]) / (i * spacing)
    return np.array([slope, 0.0, slope, 0.0])


def run(slope, dt, x0, **car):
    """States after each step of Z_i = ST Z_{i-1} + PR s_i (modal form, lfilter).

    Parameters
    ----------
    slope : numpy.ndarray
        Input s_i, held over each step.
    dt : float
        Step Δt, s.
    x0 : numpy.ndarray, shape (4,)
        State before the first step.

    Returns
    -------
    numpy.ndarray, shape (n, 4)
    """
    from scipy.signal import lfilter
    ST, PR = discretise(dt, **car)
    lam, vec = np.linalg.eig(ST)
    beta = np.linalg.solve(vec, PR.astype(complex))
    xi0 = np.linalg.solve(vec, np.asarray(x0, dtype=complex))
    s = np.asarray(slope, dtype=float)
    states = np.zeros((s.size, 4))
    for i in range(4):
        xi, _ = lfilter([beta[i]], [1.0, -lam[i]], s, zi=[lam[i] * xi0[i]])
        states += np.real(np.outer(xi, vec[:, i]))
    return states


@dataclass(frozen=True)
class IRIResult(Result):
    """IRI of a profile.

    Attributes
    ----------
    iri : float
        Whole-profile IRI, m/km.
    segments : list of dict
        ``start_m``, ``end_m``, ``iri`` (m/km) per segment.
    position : numpy.ndarray
        Distance of each rectified slope value, m.
    rectified_slope : numpy.ndarray
        RS_i, m/m.
    """

    iri: float
    segments: list
    position: np.ndarray
    rectified_slope: np.ndarray

    def to_dict(self) -> dict:
        """The CLI contract: ``iri`` (m/km) and ``segments``."""
        return to_jsonable({"iri": self.iri, "segments": self.segments})

    def plot(self, ax=None, title: str = ""):
        """IRI along the distance (:func:`symsusp.plotting.roads.iri_axes`); returns ax."""
        from symsusp.plotting.roads import iri_axes
        return iri_axes(self, ax, title)


def check_profile(profile: Profile):
    require_range("profile spacing", profile.spacing, 0.0, MAX_SPACING, unit="m")
    if profile.length < LEAD_IN:
        raise InputError(f"profile length = {profile.length:g} m is outside the allowed "
                         f"range [{LEAD_IN:g}, ∞) m (ASTM E1926 initialises over 11 m)")


def rectified_slope(profile: Profile, speed=SPEED, **car):
    """(position in m, RS in m/m) of a profile through the Golden Car."""
    check_profile(profile)
    require_positive("speed", speed, "m/s")
    s, k = smoothed_slope(profile.elevation, profile.spacing)
    states = run(s, profile.spacing / speed, initial_state(profile.elevation, profile.spacing),
                 **car)
    rs = np.abs(states[:, 0] - states[:, 2])
    position = profile.start + profile.spacing * (np.arange(s.size) + 0.5 * k)
    return position, rs


def segments(position, rs, start, end, segment_length=DEFAULT_SEGMENT):
    """Segment averages of RS as [{start_m, end_m, iri}] (m/km), from ``start`` to ``end``.

    The last segment ends at ``end`` (it may be shorter than ``segment_length``); a
    segment holding no RS value is omitted.
    """
    require_positive("segment_m", segment_length, "m")
    count = math.ceil((end - start) / segment_length) if end > start else 0
    if count > MAX_SEGMENTS:
        raise InputError(parameter="segment_m", value=segment_length,
                         detail=f"gives {count} segments over {end - start:g} m, more than "
                                f"{MAX_SEGMENTS}: choose at least "
                                f"{(end - start) / MAX_SEGMENTS:g} m", unit="m")
    edges = np.arange(start, end, segment_length)
    ends = np.minimum(edges + segment_length, end)
    position, rs = np.asarray(position, dtype=float), np.asarray(rs, dtype=float)
    order = np.argsort(position, kind="stable")
    position, rs = position[order], rs[order]
    # [a, b) for each segment, the last one closed at ``end``: index ranges by bisection
    lo = np.searchsorted(position, edges, side="left")
    hi = np.searchsorted(position, ends, side="left")
    last = ends == end
    hi[last] = np.searchsorted(position, ends[last], side="right")
    out = []
    for a, b, i, j in zip(edges, ends, lo, hi):
        if j > i:
            out.append({"start_m": float(a), "end_m": float(b),
                        "iri": float(1000.0 * rs[i:j].mean())})
    return out


def iri(profile: Profile, segment_length=DEFAULT_SEGMENT, speed=SPEED, **car) -> IRIResult:
    """ASTM E1926 IRI of a profile, whole and per segment (m/km).

    Parameters
    ----------
    profile : Profile
        Uniform profile, spacing at most 0.305 m, at least 11 m long.
    segment_length : float
        Segment length, m (default 100).
    speed : float
        Simulated speed, m/s (E1926: 80 km/h; other values give a non-standard index).
    **car
        Golden Car parameters k1, k2, c, mu (defaults: E1926).
    """
    position, rs = rectified_slope(profile, speed, **car)
    segs = segments(position, rs, profile.start, profile.start + profile.length,
                    segment_length)
    return IRIResult(float(1000.0 * rs.mean()), segs, position, rs)


def transfer_coefficients(k1=GOLDEN_CAR["k1"], k2=GOLDEN_CAR["k2"], c=GOLDEN_CAR["c"],
                          mu=GOLDEN_CAR["mu"]):
    """(numerator, denominator) of (Z_s − Z_u)/Y, ascending powers of s (generated).

    From ``derivations/golden_car.py`` (SymPy, Laplace transform of the equations of
    motion); the relative velocity is s times this.
    """
    from symsusp.generated import golden_car as _gen
    co = _gen.relative_displacement_coefficients(k1=k1, k2=k2, c=c, mu=mu)
    num = np.array([co.b_0, co.b_1, co.b_2, co.b_3], dtype=float)
    den = np.array([co.a_0, co.a_1, co.a_2, co.a_3, co.a_4], dtype=float)
    return num, den


def sinc_filter(spatial_frequency, base=BASE_LENGTH):
    """|H|² of a moving average of base B at spatial frequency n: sinc²(nB) (1)."""
    return np.sinc(np.asarray(spatial_frequency, dtype=float) * base) ** 2


def check_roughness(roughness):
    require_positive("roughness", roughness, "m³")


def expected_iri_point(roughness, speed=SPEED):
    """Expected IRI (m/km) of an ISO 8608 road (w = 2) without the moving average.

    Closed form (generated): E|ż_s − ż_u| = √(2/π) σ for a Gaussian response, σ² =
    π G0 V ∫|(Z_s − Z_u)/Y|² dω (G0 = G_d(n0) n0²), so IRI = 1000 √(2 G0 I₄ / V).
    """
    from symsusp.generated import golden_car as _gen
    check_roughness(roughness)
    require_positive("speed", speed, "m/s")
    car = GOLDEN_CAR
    return float(_gen.expected_iri_point(road_roughness=roughness, speed=speed, **car))


def relative_velocity_psd_factor(omega, speed=SPEED, base=BASE_LENGTH):
    """|(Z_s − Z_u)/Y (iω)|² · sinc²(ωB/(2πV)): the response per unit road PSD (1)."""
    from symsusp.roads.iso8608 import frequency_response
    num, den = transfer_coefficients()
    h = np.abs(frequency_response(num, den, omega)) ** 2
    if base:
        h = h * sinc_filter(np.asarray(omega) / (2 * np.pi * speed), base)
    return h


@functools.lru_cache(maxsize=32)
def _unit_variance(speed, base, waviness):
    """∫_0^∞ ω²|H(iω)|² sinc²(ωB/2πV) S_y(ω) dω for G_d(n0) = 1 m³ (m²/s²)."""
    from scipy.integrate import quad

    from symsusp.roads.iso8608 import frequency_response, temporal_psd_angular
    num, den = transfer_coefficients()

    def integrand(w):
        h = abs(frequency_response(num, den, w)) ** 2 * w * w
        if base:
            h *= float(np.sinc(w * base / (2 * np.pi * speed))) ** 2
        return h * float(temporal_psd_angular(w, speed, 1.0, waviness))

    lobe = 2 * np.pi * speed / (base if base else BASE_LENGTH)
    lobes = 40 if base else 400
    edges = np.union1d(np.linspace(0.0, 200.0, 41), lobe * np.arange(1, lobes + 1))
    edges[0] = 1e-9 * edges[1]
    return sum(quad(integrand, a, b, epsabs=0.0, epsrel=1e-11, limit=200)[0]
               for a, b in zip(edges[:-1], edges[1:]))


def expected_iri(roughness, speed=SPEED, base=BASE_LENGTH, waviness=2.0):
    """Expected IRI (m/km) of an ISO 8608 road with the moving average (numerical).

    σ² = ∫_0^∞ ω² |(Z_s − Z_u)/Y (iω)|² sinc²(ωB/2πV) S_y(ω) dω with the one-sided road
    PSD S_y(ω) = G_d(ω/2πV)/(2πV) per rad/s; the |sinc|² filter is not rational, so the
    integral is taken by adaptive quadrature: the modes below 200 rad/s in 5 rad/s
    pieces, then one piece per sinc lobe (2πV/B wide) up to 40 lobes (the integrand
    decays as ω⁻⁶; everything beyond 20 lobes is 2·10⁻¹² of the total at 80 km/h). With
    ``base = 0`` (point contact, ω⁻⁴) the pieces run to 400 lobe widths.
    IRI = 1000 √(2/π) σ / V.

    Parameters
    ----------
    roughness : float
        G_d(n0), m³.
    speed : float
        m/s.
    base : float
        Moving-average base B, m (0: point contact, numerically).
    waviness : float
        ISO 8608 w.
    """
    check_roughness(roughness)
    require_positive("speed", speed, "m/s")
    variance = roughness * _unit_variance(float(speed), float(base), float(waviness))
    return 1000.0 * math.sqrt(2.0 / math.pi) * math.sqrt(variance) / speed


def roughness_from_iri(value, speed=SPEED, base=BASE_LENGTH):
    """G_d(n0) (m³, w = 2) whose expected IRI (with the moving average) is ``value`` m/km.

    IRI ∝ √G_d(n0) for a fixed spectrum shape, so G_d(n0) = (IRI / IRI(1 m³))².
    """
    require_positive("iri", value, "m/km")
    unit = expected_iri(1.0, speed, base) if base else float(expected_iri_point(1.0, speed))
    return float((value / unit) ** 2)


__all__ = ["BASE_LENGTH", "DEFAULT_SEGMENT", "GOLDEN_CAR", "IRIResult", "LEAD_IN",
           "MAX_SPACING", "SPEED", "discretise", "expected_iri", "expected_iri_point",
           "initial_state", "iri", "rectified_slope", "relative_velocity_psd_factor",
           "roughness_from_iri", "run", "segments", "smoothed_slope", "sinc_filter",
           "state_space", "transfer_coefficients"]
