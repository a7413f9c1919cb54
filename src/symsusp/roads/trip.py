"""Energy harvested and ride comfort over a trip at changing speed.

A trip is a speed trace (time in s, speed in m/s; CSV ``time_s,speed_kmh`` at the edge)
over a road given as an ISO 8608 class, an IRI value (converted with
:func:`symsusp.roads.iri.roughness_from_iri`, w = 2) or a measured profile (fitted with
w = 2 for the closed forms).

* **Quasi-stationary** (closed forms): at each instant the rig is taken to be in the
  stationary state of the current speed V(t): harvested energy ∫ E_P(V(t)) dt and
  mean-square weighted acceleration (1/T)∫ E[a_w²](V(t)) dt, from
  :func:`symsusp.stochastic.analysis.metrics`, with V(t) linear between the trace's
  samples (trapezoid rule on a 10 Hz grid).
* **Time domain**: the rig driven along the profile at x(t) = ∫V dt, with the road
  velocity held over each step; the model of :mod:`symsusp.stochastic.simulate` with its
  footprint cut-off ω_c = 0.8πV/W held over blocks of 0.1 s at the block's mean speed
  (:func:`simulate_varying_speed`; the term V̇·ỹ' that a spatial footprint filter would add
  at changing speed is below 10⁻³ of ÿ_f for everyday accelerations and is left out).
  A generated road is drawn for the trip's length (seeded, spacing 0.01 m,
  0.005-10 cycle/m); a measured profile shorter than the trip is repeated, its chord
  (the straight line between its end points) removed so that the repeats join.

The closed forms hold the road spectrum to n → ∞, the time domain only over the road's
spatial band (a generated road's :data:`GENERATED_BAND`; a measured profile's from
1/length to 1/(2·spacing)); with the first-order footprint filter the rig's stroke velocity
still sees road content above a few cycle/m, so the time-domain energy is lower by that
share (about 25 % at the default footprint for a generated road, at 50 km/h). The time-domain result
states its band and the closed forms restricted to it (``expected_energy_wh``,
``expected_rms_a``): what the simulation tends to, one road, one answer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from symsusp.core.errors import InputError, require_positive
from symsusp.core.limits import SPEED
from symsusp.core.names import DEFAULT_MODEL
from symsusp.core.result import Result
from symsusp.models import road_models
from symsusp.roads import iso8608
from symsusp.roads.profile import Profile

QUASI_STATIONARY_RATE = 10.0
"""Grid of the quasi-stationary integral, Hz."""

GENERATED_SPACING = 0.01
"""Spacing of a generated trip road, m."""

GENERATED_BAND = (0.005, 10.0)
"""Spatial band of a generated trip road, cycle/m: wavelengths from 200 m down to 0.1 m,
the default footprint (its low-pass is at 0.4/W = 4 cycle/m). Kept a fifth of the
profile's Nyquist frequency, so the time domain's linear reconstruction of the road costs
less than 2 % of the band's power at 50 km/h (the sinc⁴ bound of
``tests/test_roads_trip.py``; measured 0.9 %, where at 50 cycle/m it was 4.4 %)."""

STANDSTILL = 0.05
"""Below this speed (m/s) the rig is taken to be at rest."""


@dataclass(frozen=True)
class SpeedTrace:
    """A speed trace: time (s, increasing) and speed (m/s, ≥ 0)."""

    time: np.ndarray
    speed: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.time[-1] - self.time[0])

    def distance(self) -> float:
        """Distance driven, m (trapezoid)."""
        return float(np.trapezoid(self.speed, self.time))

    def at(self, time):
        """Speed at ``time`` (linear between samples), m/s."""
        return np.interp(time, self.time, self.speed)


MIN_TRACE_DURATION = 1.0
"""Shortest speed trace, s (a 1 µs trace divided its energy by a zero duration)."""


def read_speed_trace(path) -> SpeedTrace:
    """Read a CSV speed trace with the header ``time_s,speed_kmh`` (km/h converted to m/s).

    Raises
    ------
    InputError
        Missing header, a malformed or missing value, NaN, a negative speed or a time that
        does not increase (with the line number), fewer than 2 samples.
    """
    from symsusp.roads.profile import read_text
    path = Path(path)
    text = read_text(path, "speed trace")
    header = None
    times, speeds = [], []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if header is None:
            header = [f.lower() for f in fields]
            if header != ["time_s", "speed_kmh"]:
                raise InputError(f"{path.name}: line {number}: header = {line!r} is not "
                                 "time_s,speed_kmh")
            continue
        if len(fields) != 2 or not all(fields):
            raise InputError(f"{path.name}: line {number}: 2 values (time_s,speed_kmh) are "
                             "required")
        try:
            t, v = float(fields[0]), float(fields[1])
        except ValueError:
            raise InputError(f"{path.name}: line {number}: {line!r} is not two numbers") \
                from None
        if not (math.isfinite(t) and math.isfinite(v)):
            raise InputError(f"{path.name}: line {number}: {line!r} must be finite numbers")
        if not 0 <= v <= SPEED.high * 3.6:
            raise InputError(f"{path.name}: line {number}: speed_kmh = {v:g} is outside the "
                             f"allowed range [0, {SPEED.high * 3.6:g}] km/h")
        if times and t <= times[-1]:
            raise InputError(f"{path.name}: line {number}: time_s = {t:g} is outside the "
                             f"allowed range ({times[-1]:g}, ∞) s (must increase)")
        times.append(t)
        speeds.append(v / 3.6)
    if header is None:
        raise InputError(f"{path.name}: header = (none) is required: time_s,speed_kmh")
    if len(times) < 2:
        raise InputError(f"{path.name}: samples = {len(times)} is outside the allowed range "
                         "[2, ∞)")
    if times[-1] - times[0] < MIN_TRACE_DURATION:
        raise InputError(f"{path.name}: duration = {times[-1] - times[0]:g} s is outside the "
                         f"allowed range [{MIN_TRACE_DURATION:g}, ∞) s")
    return SpeedTrace(np.array(times), np.array(speeds))


MODELS = road_models()
"""The shipped models a trip can be driven with (discovered: a damper, a body acceleration
and a state space; the rig with its footprint filter, the quarter car on point contact); a
model file (``.toml``) with those is taken too."""


def _stationary_metrics(rig, roughness, speed, spring_constant, electrical_damping,
                        footprint, model, spatial_band=None):
    """E_P (W) and E[a_w²] (m²/s⁴, thesis weighting) at the speeds ``speed`` (array): the
    model's own variances (one path), with the footprint low-pass where it needs it;
    ``spatial_band`` (cycle/m) restricts the road to a band (ω = 2π n V)."""
    from symsusp.models.user import load_model
    from symsusp.stochastic.analysis import Road
    m = load_model(model)
    road = Road(roughness, speed, footprint if m.uses_footprint else 0.0)
    params = m.design_parameters(rig, spring_constant=spring_constant,
                                 electrical_damping=electrical_damping)
    if spatial_band is None:
        e_a2 = m.variance("body_acceleration", road, "thesis", **params)
        e_zdot2 = m.variance(m.stroke_velocity, road, **params)
    else:
        band = tuple(2 * math.pi * n * np.asarray(speed, dtype=float) for n in spatial_band)
        e_a2 = m.band_variance("body_acceleration", road, *band, "thesis", **params)
        e_zdot2 = m.band_variance(m.stroke_velocity, road, *band, **params)
    return float(rig.harvesting_coefficient(electrical_damping)) * e_zdot2, e_a2


@dataclass(frozen=True)
class TripEnergy(Result):
    """Harvested energy and comfort over a trip by one path (SI units).

    Attributes
    ----------
    energy : float
        Energy harvested, J.
    mean_power : float
        Energy over the duration, W.
    rms_a : float
        RMS comfort-weighted acceleration over the trip, m/s².
    """

    energy: float
    mean_power: float
    rms_a: float


@dataclass(frozen=True)
class SimulatedTripEnergy(TripEnergy):
    """:class:`TripEnergy` from the time domain (:func:`time_domain`).

    Attributes
    ----------
    notes : tuple of str
        How the road was laid along the trip (a repeated profile).
    """

    notes: tuple = ()


def quasi_stationary(rig, roughness, trace: SpeedTrace, spring_constant, electrical_damping,
                     footprint=iso8608.DEFAULT_FOOTPRINT, model: str = DEFAULT_MODEL,
                     spatial_band=None) -> TripEnergy:
    """Energy (J), mean power (W) and RMS weighted acceleration (m/s²) from the closed forms.

    ``roughness`` G_d(n0) m³, ``footprint`` m; ``spatial_band`` (n_low, n_high) in
    cycle/m restricts the road spectrum to a band (default: all frequencies).

    ``model``: a road model (:data:`MODELS`, or a model file): the rig with the footprint
    filter of width ``footprint``, a model with a tyre on point contact; body acceleration
    with the thesis weighting.
    """
    from symsusp.models.user import load_model
    load_model(model)                              # an unknown name: one line, before work
    n = max(2, int(math.ceil(trace.duration * QUASI_STATIONARY_RATE)) + 1)
    t = np.linspace(trace.time[0], trace.time[-1], n)
    v = trace.at(t)
    moving = v > STANDSTILL
    e_p = np.zeros(n)
    e_a2 = np.zeros(n)
    if moving.any():
        e_p[moving], e_a2[moving] = _stationary_metrics(
            rig, roughness, v[moving], spring_constant, electrical_damping, footprint, model,
            spatial_band)
    energy = float(np.trapezoid(e_p, t))
    return TripEnergy(energy=energy, mean_power=energy / trace.duration,
                      rms_a=float(np.sqrt(np.trapezoid(e_a2, t) / trace.duration)))


BLOCK_SECONDS = 0.1
"""The time-domain path holds the footprint cut-off ω_c(V) constant over blocks of this
length (s), at the block's mean speed rounded to :data:`SPEED_STEP`."""

SPEED_STEP = 0.01
"""Speeds of the blocks are rounded to this step (m/s); each distinct speed is discretised
once (ω_c changes by less than 0.1 % between neighbouring steps above 10 m/s)."""


def _discretise(matrices, dt):
    """Modal form (λ, eigenvectors, β, CV, D) of the exact zero-order-hold discretisation.

    With A = V Λ V⁻¹ (distinct eigenvalues, all with Re < 0): Ad = V e^{ΛΔt} V⁻¹ and
    Bd = V diag((e^{λΔt} − 1)/λ) V⁻¹ B, so the modes of Ad are those of A.
    """
    A, B, C, D = matrices
    lam_c, vec = np.linalg.eig(A)
    if np.min(np.abs(lam_c)) <= 1e-12 * max(1.0, np.max(np.abs(lam_c))):
        return _discretise_expm(matrices, dt)          # an integrator (the road elevation)
    lam = np.exp(lam_c * dt)
    beta = (lam - 1.0) / lam_c * np.linalg.solve(vec, B[:, 0].astype(complex))
    return lam, vec, beta, C @ vec, D


def _propagate(modal, x0, u):
    """Outputs (4, n) and the final state of x_{j+1} = Ad x_j + Bd u_j, y_j = C x_j + D u_j."""
    from scipy.signal import lfilter
    lam, vec, beta, CV, D = modal
    n = lam.size
    xi0 = np.linalg.solve(vec, x0.astype(complex))
    modes = np.empty((n, u.size), dtype=complex)
    for i in range(n):
        modes[i] = lfilter([0.0, beta[i]], [1.0, -lam[i]], u, zi=[xi0[i]])[0]
    final = vec @ (lam * modes[:, -1] + beta * u[-1])
    return np.real(CV @ modes) + D * u[None, :], np.real(final)


def _discretise_expm(matrices, dt):
    """As :func:`_discretise`, by the matrix exponential (A may be singular)."""
    from scipy.linalg import expm
    A, B, C, D = matrices
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n:] = A * dt, B * dt
    E = expm(M)
    lam, vec = np.linalg.eig(E[:n, :n])
    beta = np.linalg.solve(vec, E[:n, n:].astype(complex))[:, 0]
    return lam, vec, beta, C @ vec, D


def simulate_varying_speed(rig, spring_constant, electrical_damping, velocity, speed, dt,
                           footprint=iso8608.DEFAULT_FOOTPRINT, block=BLOCK_SECONDS,
                           model=DEFAULT_MODEL):
    """A model (default: the thesis rig of :func:`symsusp.stochastic.simulate.simulate`)
    at a changing speed, on its road state space
    (:func:`symsusp.stochastic.road_state.road_state_space`).

    The state-space model depends on the speed only through the footprint cut-off
    ω_c = 0.8πV/W (a model on point contact not at all); it is discretised exactly
    (zero-order hold) for each block of ``block`` seconds at the block's mean speed
    (rounded to :data:`SPEED_STEP`), and the state carries over from block to block. At
    a constant speed on the step grid this is :func:`~symsusp.stochastic.simulate.simulate`.

    Parameters
    ----------
    velocity : numpy.ndarray
        Road velocity, m/s, held over each step.
    speed : numpy.ndarray
        Vehicle speed at each step, m/s.
    dt : float
        Step, s.

    Returns
    -------
    symsusp.stochastic.simulate.Simulation
        ``weighted_acceleration`` a_w (m/s²), ``stroke_velocity`` ż (m/s), ``stroke`` z
        (m), ``acceleration`` ẍ (m/s²), ``power`` (W), one value per step ``dt``.
    """
    from symsusp.models.user import load_model
    from symsusp.stochastic.road_state import road_state_space
    from symsusp.stochastic.simulate import Simulation
    m = load_model(model)
    params = m.design_parameters(rig, spring_constant=spring_constant,
                                 electrical_damping=electrical_damping)
    contact = footprint if m.uses_footprint else 0.0
    v = np.asarray(velocity, dtype=float)
    per = max(1, int(round(block / dt)))
    outputs = np.empty((4, v.size))
    state = None
    cache = {}
    for start in range(0, v.size, per):
        sl = slice(start, min(start + per, v.size))
        key = max(1, int(round(float(np.mean(speed[sl])) / SPEED_STEP))) if contact else 1
        if key not in cache:
            cache[key] = _discretise(road_state_space(m, params, key * SPEED_STEP, contact),
                                     dt)
        if state is None:
            state = np.zeros(cache[key][0].size)
        outputs[:, sl], state = _propagate(cache[key], state, v[sl])
    c_h = float(rig.harvesting_coefficient(electrical_damping))
    return Simulation(time_step=float(dt), weighted_acceleration=outputs[0],
                      stroke_velocity=outputs[1], stroke=outputs[2], acceleration=outputs[3],
                      power=c_h * outputs[1] ** 2)


def time_domain(rig, profile: Profile, trace: SpeedTrace, spring_constant, electrical_damping,
                footprint=iso8608.DEFAULT_FOOTPRINT, sample_rate=None,
                model: str = DEFAULT_MODEL) -> SimulatedTripEnergy:
    """Energy (J), mean power (W), RMS weighted acceleration (m/s²) from a simulation.

    The road velocity is v_j = (y(x_{j+1}) − y(x_j))/Δt with y linear between the
    profile's samples and x(t) = ∫V dt (trapezoid), held over each step.

    Parameters
    ----------
    sample_rate : float, optional
        Hz; default: fine enough that one step covers at most half a profile sample at
        the trace's top speed, and at least 2 kHz.
    model : str
        A model with a regenerative damper and a body acceleration ("rig", "quarter-car"),
        driven on its road state space by :func:`simulate_varying_speed` (a model on
        point contact does not depend on the speed: one exact discretisation).
    """
    top = float(np.max(trace.speed))
    if sample_rate is None:
        sample_rate = max(2000.0, 2.0 * top / profile.spacing)
    require_positive("sample_rate", sample_rate, "Hz")
    n = int(math.floor(trace.duration * sample_rate)) + 1
    if n > 50_000_000:
        raise InputError(f"trip samples = {n} is outside the allowed range [2, 5e7]; "
                         "a shorter trace or a lower sample_rate")
    t = trace.time[0] + np.arange(n) / sample_rate
    v = trace.at(t)
    x = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) / sample_rate)])
    y = np.asarray(profile.elevation, dtype=float)
    length = profile.length
    notes = []
    if x[-1] > length:
        y = y - (y[0] + (y[-1] - y[0]) * np.arange(y.size) / (y.size - 1))
        notes.append(f"profile of {length:g} m repeated {x[-1] / length:.2f} times "
                     "(chord removed so the repeats join)")
    road = np.interp(np.mod(x, length) if x[-1] > length else x,
                     profile.distance - profile.start, y)
    dt = 1.0 / sample_rate
    velocity = np.diff(road) / dt
    sim = simulate_varying_speed(rig, spring_constant, electrical_damping, velocity,
                                 v[:-1], dt, footprint, model=model)
    a_w, power = sim.weighted_acceleration, sim.power
    energy = float(np.sum(power) * dt)
    duration = velocity.size * dt
    return SimulatedTripEnergy(energy=energy, mean_power=energy / duration,
                               rms_a=float(np.sqrt(np.mean(a_w ** 2))), notes=tuple(notes))


def road_for_trip(road_class=None, iri_value=None, profile=None, length=None, seed=1):
    """(roughness m³, profile) for a trip: from a class, an IRI value or a profile."""
    from symsusp.roads import iri as _iri
    from symsusp.roads import measured
    from symsusp.roads.profile import generate
    given = [x is not None for x in (road_class, iri_value, profile)]
    if sum(given) != 1:
        raise InputError("road = one of a class, an IRI value or a profile is required")
    if profile is not None:
        return measured.fitted_roughness(profile), profile
    roughness = (iso8608.class_roughness(road_class) if road_class is not None
                 else _iri.roughness_from_iri(iri_value))
    require_positive("length", length, "m")
    return roughness, generate(roughness, length + 1.0, GENERATED_SPACING, seed,
                               spatial_band=GENERATED_BAND)


@dataclass(frozen=True)
class TripTimeDomain(Result):
    """The time-domain path of :func:`trip`.

    Attributes
    ----------
    energy_wh : float
        Energy harvested, W·h.
    energy_wh_per_km : float
        Energy over the distance driven, W·h/km.
    rms_a : float
        RMS comfort-weighted acceleration, m/s².
    mean_power : float
        Energy over the duration, W.
    notes : tuple of str
        How the road was laid along the trip.
    spatial_band : tuple of float
        The road's spatial band (n_low, n_high), cycle/m: a generated road's
        :data:`GENERATED_BAND`, a measured profile's 1/length to 1/(2·spacing).
    expected_energy_wh, expected_rms_a : float
        The closed forms (quasi-stationary) with the road spectrum restricted to
        ``spatial_band``: what ``energy_wh`` and ``rms_a`` tend to on a long trip, W·h and
        m/s² (for a measured profile: its fitted ISO 8608 spectrum over the band).
    """

    energy_wh: float
    energy_wh_per_km: float
    rms_a: float
    mean_power: float
    notes: tuple
    spatial_band: tuple
    expected_energy_wh: float
    expected_rms_a: float


@dataclass(frozen=True)
class Trip(Result):
    """Harvested energy and comfort over a trip (:func:`trip`), quasi-stationary.

    Attributes
    ----------
    energy_wh : float
        Energy harvested, W·h (the CLI's unit; :class:`TripEnergy` holds J).
    energy_wh_per_km : float
        Energy over the distance driven, W·h/km.
    distance_km : float
        Distance driven, km.
    rms_a : float
        RMS comfort-weighted acceleration over the trip, m/s².
    mean_power : float
        Energy over the duration, W.
    duration_s : float
        Duration of the trace, s.
    roughness : float
        G_d(n0) of the road (w = 2), m³.
    model : str
        "rig" or "quarter-car".
    time_domain : TripTimeDomain or None
        The same from the simulation (None without it).
    """

    energy_wh: float
    energy_wh_per_km: float
    distance_km: float
    rms_a: float
    mean_power: float
    duration_s: float
    roughness: float
    model: str
    time_domain: TripTimeDomain | None


def trip(rig, trace: SpeedTrace, spring_constant, electrical_damping, road_class=None,
         iri_value=None, profile=None, footprint=iso8608.DEFAULT_FOOTPRINT, seed=1,
         time_domain_path=True, model: str = DEFAULT_MODEL) -> Trip:
    """Harvested energy and comfort over a trip (both paths).

    The road: one of ``road_class`` (ISO 8608 letter), ``iri_value`` (m/km) or
    ``profile``; ``footprint`` m; ``seed`` of a generated road.

    Returns
    -------
    Trip
        ``energy_wh``, ``energy_wh_per_km``, ``distance_km``, ``rms_a`` (m/s², weighted)
        and ``mean_power`` (W), quasi-stationary; ``roughness`` (m³); ``time_domain``:
        the same from the simulation (or None).
    """
    distance = trace.distance()
    if distance <= 0:
        raise InputError("speed trace distance = 0 m is outside the allowed range (0, ∞) m")
    roughness, road = road_for_trip(road_class, iri_value, profile, distance, seed)
    qs = quasi_stationary(rig, roughness, trace, spring_constant, electrical_damping,
                          footprint, model)
    km = distance / 1000.0
    simulated = None
    if time_domain_path:
        td = time_domain(rig, road, trace, spring_constant, electrical_damping, footprint,
                         model=model)
        band = (GENERATED_BAND if profile is None
                else (1.0 / road.length, 0.5 / road.spacing))
        in_band = quasi_stationary(rig, roughness, trace, spring_constant, electrical_damping,
                                   footprint, model, spatial_band=band)
        simulated = TripTimeDomain(energy_wh=td.energy / 3600.0,
                                   energy_wh_per_km=td.energy / 3600.0 / km,
                                   rms_a=td.rms_a, mean_power=td.mean_power, notes=td.notes,
                                   spatial_band=tuple(float(n) for n in band),
                                   expected_energy_wh=in_band.energy / 3600.0,
                                   expected_rms_a=in_band.rms_a)
    return Trip(energy_wh=qs.energy / 3600.0, energy_wh_per_km=qs.energy / 3600.0 / km,
                distance_km=km, rms_a=qs.rms_a, mean_power=qs.mean_power,
                duration_s=trace.duration, roughness=float(roughness), model=model,
                time_domain=simulated)


__all__ = ["MODELS", "GENERATED_BAND", "GENERATED_SPACING", "QUASI_STATIONARY_RATE", "STANDSTILL",
           "BLOCK_SECONDS", "SPEED_STEP", "SimulatedTripEnergy", "SpeedTrace", "Trip",
           "TripEnergy", "TripTimeDomain", "quasi_stationary", "read_speed_trace",
           "road_for_trip", "simulate_varying_speed", "time_domain",
           "trip"]
