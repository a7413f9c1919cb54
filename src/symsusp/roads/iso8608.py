"""ISO 8608 random road profiles: classes, PSDs, tire and comfort filters, time histories.

Conventions (SI units): spatial frequency n in cycle/m, temporal frequency f in Hz,
angular frequency ω in rad/s, speed V in m/s, roughness G_d(n0) in m³ at
n0 = 0.1 cycle/m. All PSDs are **one-sided** (ISO 8608): the displacement variance in a
band is ∫ G_d(n) dn.

Default footprint length W = 0.1 m. The thesis gives no value. A passenger-car tire
at a nominal wheel load of about 4 kN and 220 kPa inflation pressure has a contact area
of roughly 4000/220000 ≈ 0.018 m²; over a 0.15-0.2 m tread width that is a contact length
of 0.09-0.12 m. With W = 0.1 m the -3 dB cut-off f_c = 0.4 V/W lies at 4 V Hz (33 Hz at
30 km/h, 133 Hz at 120 km/h), well above the rig's suspension mode (≈ 4 Hz), so the
filter only trims the short wavelengths it is meant to model. The footprint is a
parameter everywhere (``--footprint``).
"""

from __future__ import annotations

import math

import numpy as np

from symsusp.core.errors import InputError, require_choice, require_positive, require_range
from symsusp.core.errors import require_integer
from symsusp.core.limits import ROAD_SAMPLES, SEED, require_size

REFERENCE_SPATIAL_FREQUENCY = 0.1
"""n0 of ISO 8608, cycle/m."""

DEFAULT_WAVINESS = 2.0
"""ISO 8608 waviness w (the closed forms are derived for w = 2)."""

DEFAULT_FOOTPRINT = 0.1
"""Default tire footprint length W, m (see the module docstring)."""

ROAD_CLASSES = {name: 16e-6 * 4.0**i for i, name in enumerate("ABCDEFGH")}
"""Geometric mean of G_d(n0) for each ISO 8608 class, m³ (A: 16e-6 … H: 262144e-6)."""

CLASS_LEVELS = ("mean", "lower", "upper")
"""Which value of a class to use: geometric mean, or the lower/upper class bound."""

VALID_SPATIAL_BAND = (0.011, 2.83)
"""Spatial-frequency band of ISO 8608 (cycle/m) over which the PSD model is defined."""

THESIS_WEIGHTING = ((546.1, 86.51), (1892.0, 82.17, 1.0))
"""Thesis eq. 49 comfort filter (numerator, denominator), ascending powers of s."""


def class_roughness(road_class: str, level: str = "mean") -> float:
    """G_d(n0) of an ISO 8608 class, m³.

    Parameters
    ----------
    road_class : str
        "A" … "H" (case-insensitive).
    level : str
        "mean" (geometric mean, default), "lower" or "upper" class bound (×1/2, ×2).

    Raises
    ------
    InputError
        Unknown class or level.
    """
    name = str(road_class).upper()
    require_choice("road class", name if name in ROAD_CLASSES else road_class,
                   tuple(ROAD_CLASSES))
    require_choice("class level", level, CLASS_LEVELS)
    factor = {"mean": 1.0, "lower": 0.5, "upper": 2.0}[level]
    return ROAD_CLASSES[name] * factor


def check_road(speed=None, footprint=None, waviness=None, roughness=None) -> None:
    """Validate road parameters (speed m/s, footprint m, waviness 1, roughness m³)."""
    if speed is not None:
        require_positive("speed", speed, "m/s")
    if footprint is not None:
        require_positive("footprint", footprint, "m")
    if waviness is not None:
        require_range("waviness", waviness, 0.0, 10.0, unit="(ISO 8608 uses 2)")
    if roughness is not None:
        require_positive("road_roughness", roughness, "m³")


def spatial_psd(spatial_frequency, roughness, waviness=DEFAULT_WAVINESS):
    """G_d(n) = G_d(n0) (n/n0)^-w, m³ (eq. 45); n in cycle/m."""
    check_road(waviness=waviness, roughness=roughness)
    require_range("spatial_frequency", spatial_frequency, 0.0, math.inf, high_open=True,
                  unit="cycle/m")
    n = np.asarray(spatial_frequency, dtype=float)
    return roughness * (n / REFERENCE_SPATIAL_FREQUENCY) ** (-waviness)


def temporal_psd(frequency, speed, roughness, waviness=DEFAULT_WAVINESS):
    """One-sided displacement PSD in time at speed V, m²/Hz: G_d(f/V)/V (eq. 46)."""
    check_road(speed=speed, waviness=waviness, roughness=roughness)
    return spatial_psd(np.asarray(frequency, dtype=float) / speed, roughness, waviness) / speed


def temporal_psd_angular(omega, speed, roughness, waviness=DEFAULT_WAVINESS):
    """One-sided displacement PSD per rad/s, m²·s/rad; for w = 2 it is 2πG0V/ω² (eq. 46)."""
    return temporal_psd(np.asarray(omega, dtype=float) / (2 * np.pi), speed, roughness,
                        waviness) / (2 * np.pi)


def tire_cutoff(speed, footprint=DEFAULT_FOOTPRINT):
    """ω_c = 0.8 π V / W, rad/s (eq. 47): the -3 dB point f_c = 0.4 V/W of the footprint."""
    check_road(speed=speed, footprint=footprint)
    return 0.8 * np.pi * np.asarray(speed, dtype=float) / footprint


def _quadratic(omega, q):
    return np.array([omega * omega, omega / q, 1.0])


def iso2631_wk():
    """ISO 2631-1 W_k weighting as (numerator, denominator), ascending powers of s.

    Band limiting (f1 = 0.4 Hz high-pass, f2 = 100 Hz low-pass, Q = 1/√2), a-v transition
    (f3 = f4 = 12.5 Hz, Q4 = 0.63) and upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
    Q6 = 0.91); the step has gain (f5/f6)² ≈ 0.5 below f5 and 1 above f6. Numerator
    degree 5, denominator degree 8 (dimensionless gain).
    """
    w = {i: 2 * np.pi * f for i, f in
         {1: 0.4, 2: 100.0, 3: 12.5, 4: 12.5, 5: 2.37, 6: 3.35}.items()}
    q12 = 1 / math.sqrt(2)
    P = np.polynomial.polynomial
    num = np.array([0.0, 0.0, 1.0])                                  # high-pass: s²
    den = _quadratic(w[1], q12)
    num = P.polymul(num, [w[2] ** 2])                                # low-pass
    den = P.polymul(den, _quadratic(w[2], q12))
    num = P.polymul(num, np.array([1.0, 1 / w[3]]) * w[4] ** 2)      # a-v transition
    den = P.polymul(den, _quadratic(w[4], 0.63))
    num = P.polymul(num, _quadratic(w[5], 0.91))                      # upward step
    den = P.polymul(den, _quadratic(w[6], 0.91))
    return num, den


WEIGHTINGS = ("thesis", "iso2631")


def weighting(name: str = "thesis"):
    """Comfort weighting (numerator, denominator) in ascending powers of s."""
    require_choice("weighting", name, WEIGHTINGS)
    if name == "thesis":
        return tuple(np.array(p) for p in THESIS_WEIGHTING)
    return iso2631_wk()


def frequency_response(num, den, omega):
    """B(iω)/A(iω) for ascending coefficient arrays (complex)."""
    s = 1j * np.asarray(omega, dtype=float)
    P = np.polynomial.polynomial
    return P.polyval(s, num) / P.polyval(s, den)


# -- road profiles in time --------------------------------------------------------------

def _check_generation(speed, roughness, duration, sample_rate):
    check_road(speed=speed, roughness=roughness)
    require_positive("duration", duration, "s")
    require_positive("sample_rate", sample_rate, "Hz")
    n = int(round(duration * sample_rate))
    if n < 16:
        raise InputError(f"duration × sample_rate = {n} samples is outside the allowed "
                         "range [16, ∞)")
    require_size("duration", duration, n, ROAD_SAMPLES,
                 f"samples (duration × sample_rate {sample_rate!r} Hz)",
                 "generate several shorter records with different seeds", unit="s")
    return n


def white_noise_profile(speed, roughness, duration, sample_rate=1000.0, seed=0):
    """Road by white noise through √(2πG0V)/s (eq. 72), with the one-sided ISO scaling.

    The road velocity ẏ is white with one-sided PSD 4π²G0V per Hz (G0 = G_d(n0)·n0²,
    w = 2), held constant over each sample (zero-order hold); the displacement is its
    exact integral. The thesis' amplitude √(2πG0V) on unit-intensity noise gives a PSD
    smaller by π (see the errata).

    Parameters
    ----------
    speed : float
        Vehicle speed V, m/s.
    roughness : float
        G_d(n0), m³.
    duration : float
        Length of the record, s.
    sample_rate : float
        Samples per second, Hz.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    time, displacement, velocity : numpy.ndarray
        s, m, m/s. ``velocity[i]`` holds on [time[i], time[i+1]).
    """
    n = _check_generation(speed, roughness, duration, sample_rate)
    require_integer("seed", seed, SEED.low, SEED.high)
    dt = 1.0 / sample_rate
    g0 = roughness * REFERENCE_SPATIAL_FREQUENCY**2
    sigma = math.sqrt(2 * math.pi**2 * g0 * speed / dt)   # two-sided PSD 2π²G0V per Hz
    velocity = sigma * np.random.default_rng(seed).standard_normal(n)
    displacement = np.concatenate([[0.0], np.cumsum(velocity[:-1]) * dt])
    return np.arange(n) * dt, displacement, velocity


def harmonic_profile(speed, roughness, duration, sample_rate=1000.0, seed=0,
                     waviness=DEFAULT_WAVINESS, spatial_band=VALID_SPATIAL_BAND):
    """Road by random-phase harmonic superposition (inverse FFT), any waviness.

    y(t) = Σ_j √(2 G(f_j) Δf) cos(2π f_j t + φ_j) with f_j = j/T, Δf = 1/T, φ_j uniform,
    over the temporal band V·spatial_band (clipped to (0, Nyquist)). The record is
    periodic with period T = duration.

    Parameters
    ----------
    speed, roughness, duration, sample_rate, seed
        As for :func:`white_noise_profile`.
    waviness : float
        ISO 8608 exponent w (> 0).
    spatial_band : (float, float)
        Spatial frequencies kept, cycle/m.

    Returns
    -------
    time, displacement, velocity : numpy.ndarray
        s, m, m/s (the velocity is the exact derivative of the displacement).
    """
    n = _check_generation(speed, roughness, duration, sample_rate)
    require_integer("seed", seed, SEED.low, SEED.high)
    check_road(waviness=waviness)
    lo, hi = spatial_band
    require_positive("spatial_band low", lo, "cycle/m")
    require_range("spatial_band high", hi, lo, math.inf, unit="cycle/m")
    T = n / sample_rate
    freqs = np.fft.rfftfreq(n, 1.0 / sample_rate)
    keep = (freqs >= lo * speed) & (freqs <= hi * speed) & (freqs > 0)
    amplitude = np.zeros_like(freqs)
    amplitude[keep] = np.sqrt(2 * temporal_psd(freqs[keep], speed, roughness, waviness) / T)
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, freqs.size)
    spectrum = 0.5 * n * amplitude * np.exp(1j * phase)
    displacement = np.fft.irfft(spectrum, n)
    velocity = np.fft.irfft(spectrum * (2j * np.pi * freqs), n)
    return np.arange(n) / sample_rate, displacement, velocity


def welch_psd(signal, sample_rate, segment_seconds=20.0):
    """One-sided Welch PSD of a record (Hann, 50 % overlap): (f in Hz, PSD in unit²/Hz)."""
    from scipy.signal import welch
    nperseg = min(len(signal), int(segment_seconds * sample_rate))
    return welch(signal, fs=sample_rate, nperseg=nperseg)


def psd_band_error(time, displacement, speed, roughness, waviness=DEFAULT_WAVINESS,
                   spatial_band=(0.05, 2.0), segment_seconds=20.0, bands_per_decade=3):
    """Worst relative error of the Welch PSD against the ISO target, band-averaged.

    The Welch estimate and the target are averaged over log-spaced bands (3 per decade)
    inside ``spatial_band × V`` (and above 3 frequency bins of the segment); the worst
    |estimate/target - 1| over the bands is returned.
    """
    fs = 1.0 / (time[1] - time[0])
    f, p = welch_psd(displacement, fs, segment_seconds)
    lo = max(spatial_band[0] * speed, 3.0 / segment_seconds)
    hi = min(spatial_band[1] * speed, 0.4 * fs)
    edges = np.geomspace(lo, hi, max(2, int(np.log10(hi / lo) * bands_per_decade) + 1))
    target = temporal_psd(np.maximum(f, 1e-12), speed, roughness, waviness)
    worst = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (f >= a) & (f < b)
        if sel.sum() < 2:
            continue
        worst = max(worst, abs(p[sel].mean() / target[sel].mean() - 1))
    return worst


__all__ = ["CLASS_LEVELS", "DEFAULT_FOOTPRINT", "DEFAULT_WAVINESS", "REFERENCE_SPATIAL_FREQUENCY",
           "ROAD_CLASSES", "THESIS_WEIGHTING", "VALID_SPATIAL_BAND", "WEIGHTINGS",
           "check_road", "class_roughness", "frequency_response", "harmonic_profile",
           "iso2631_wk", "psd_band_error", "spatial_psd", "temporal_psd",
           "temporal_psd_angular", "tire_cutoff", "weighting", "welch_psd",
           "white_noise_profile"]
