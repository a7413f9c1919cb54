"""ISO 8608 classification of a measured profile.

Method (ISO 8608 §5 and Annex C): the profile is detrended (least-squares line removed);
its one-sided spatial displacement PSD is estimated by Welch's method (Hann window,
50 % overlap, each segment linearly detrended) in m³ = m²/(cycle/m); the estimate is
averaged in third-octave bands (centres n0·2^(k/3), edges ×2^(±1/6)); a straight line

    log G_d(n) = log G_d(n0) − w log(n/n0),       n0 = 0.1 cycle/m,

is fitted by least squares to the band averages over the standard's band
0.011-2.83 cycle/m, narrowed to what the profile resolves (at least
:data:`MIN_BINS_PER_BAND` frequency bins of the segment below the lowest band centre, and
at most a quarter of the sampling frequency 1/Δx). The class is the one whose bounds
(a factor 2 either side of its geometric mean 16·4^i × 10⁻⁶ m³) contain G_d(n0); A is open
below and H above. For w = 2 the band mean of n^-w over [a, b] is exactly the value at
the geometric centre √(ab), so the band averaging adds no bias there. The regression on
logarithms does: the fitted G_d(n0) reads about 2 % low on average (measured: 0.978 of the
generating value over 800 profiles of 1 km at 0.05 m; the mean of the logarithm of a band
average lies below the logarithm of its mean), far inside a class's factor-2 bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError
from symsusp.core.output import to_jsonable
from symsusp.core.result import Result
from symsusp.roads import iso8608
from symsusp.roads.profile import Profile

MIN_BINS_PER_BAND = 4
"""The lowest band centre is at least this many frequency bins of the Welch segment."""

MIN_SEGMENT_LENGTH = 4.0 / iso8608.VALID_SPATIAL_BAND[0]
"""Welch segments are at least this long (m) when the profile allows: 4 bins at 0.011."""

BANDS_PER_OCTAVE = 3


@dataclass(frozen=True)
class Classification(Result):
    """Result of :func:`classify` (SI units).

    Attributes
    ----------
    road_class : str
        "A" … "H".
    roughness : float
        Fitted G_d(n0), m³.
    waviness : float
        Fitted w.
    band : tuple of float
        Spatial frequencies fitted, cycle/m.
    frequency, psd : numpy.ndarray
        Welch estimate (cycle/m, m³).
    band_centres, band_psd : numpy.ndarray
        Third-octave averages used in the fit (cycle/m, m³).
    """

    road_class: str
    roughness: float
    waviness: float
    band: tuple[float, float]
    frequency: np.ndarray
    psd: np.ndarray
    band_centres: np.ndarray
    band_psd: np.ndarray

    def to_dict(self) -> dict:
        """The CLI contract: class, roughness (m³), waviness, band (cycle/m), the class's
        bounds (m³) and the number of third-octave bands fitted."""
        return to_jsonable({"class": self.road_class, "roughness": self.roughness,
                            "waviness": self.waviness, "band": list(self.band),
                            "class_bounds": list(class_bounds(self.road_class)),
                            "bands_fitted": int(self.band_centres.size)})

    def plot(self, ax=None, title: str = ""):
        """The PSD against the class bands
        (:func:`symsusp.plotting.roads.classification_axes`); returns ax."""
        from symsusp.plotting.roads import classification_axes
        return classification_axes(self, ax, title)


def class_bounds(road_class: str) -> tuple[float, float]:
    """(lower, upper) G_d(n0) of a class, m³ (A open below, H open above)."""
    mean = iso8608.class_roughness(road_class)
    lower = 0.0 if road_class.upper() == "A" else mean / 2
    upper = math.inf if road_class.upper() == "H" else mean * 2
    return lower, upper


def class_of(roughness: float) -> str:
    """ISO 8608 class of a G_d(n0) value (m³), by the geometric-mean bounds."""
    names = list(iso8608.ROAD_CLASSES)
    for name in names[:-1]:
        if roughness < 2 * iso8608.ROAD_CLASSES[name]:
            return name
    return names[-1]


def spatial_psd_estimate(profile: Profile, segment_length=None):
    """Welch estimate of the one-sided spatial PSD of a detrended profile.

    Parameters
    ----------
    profile : Profile
    segment_length : float, optional
        Welch segment length, m (default: the longer of :data:`MIN_SEGMENT_LENGTH` and
        an eighth of the profile, at most the whole profile).

    Returns
    -------
    frequency : numpy.ndarray
        cycle/m.
    psd : numpy.ndarray
        m³ (m² per cycle/m).
    segment : float
        Segment length used, m.
    """
    from scipy.signal import detrend, welch
    y = detrend(np.asarray(profile.elevation, dtype=float), type="linear")
    n = y.size
    if segment_length is None:
        seg = max(int(round(MIN_SEGMENT_LENGTH / profile.spacing)), n // 8)
    else:
        seg = int(round(segment_length / profile.spacing))
    seg = max(16, min(n, seg))
    f, p = welch(y, fs=1.0 / profile.spacing, window="hann", nperseg=seg,
                 noverlap=seg // 2, detrend="linear", scaling="density")
    return f, p, seg * profile.spacing


def band_average(frequency, psd, low, high):
    """Third-octave band means of a PSD between ``low`` and ``high`` (cycle/m).

    Returns the band centres (n0·2^(k/3)) whose whole band lies in [low, high] and that
    hold at least two bins, and the mean PSD in each.
    """
    k_lo = math.ceil(BANDS_PER_OCTAVE * math.log2(low / iso8608.REFERENCE_SPATIAL_FREQUENCY)
                     + 0.5 - 1e-9)
    k_hi = math.floor(BANDS_PER_OCTAVE * math.log2(high / iso8608.REFERENCE_SPATIAL_FREQUENCY)
                      - 0.5 + 1e-9)
    centres, values = [], []
    half = 2.0 ** (1.0 / (2 * BANDS_PER_OCTAVE))
    for k in range(k_lo, k_hi + 1):
        centre = iso8608.REFERENCE_SPATIAL_FREQUENCY * 2.0 ** (k / BANDS_PER_OCTAVE)
        sel = (frequency >= centre / half) & (frequency < centre * half)
        if sel.sum() >= 2:
            centres.append(centre)
            values.append(float(np.mean(psd[sel])))
    return np.array(centres), np.array(values)


def fit_band(profile: Profile, segment_length=None):
    """The band [low, high] (cycle/m) the profile resolves inside ISO 8608's 0.011-2.83."""
    f, p, seg = spatial_psd_estimate(profile, segment_length)
    low = max(iso8608.VALID_SPATIAL_BAND[0], MIN_BINS_PER_BAND / seg)
    high = min(iso8608.VALID_SPATIAL_BAND[1], 0.25 / profile.spacing)
    return f, p, low, high


def classify(profile: Profile, segment_length=None, waviness=None) -> Classification:
    """ISO 8608 class, G_d(n0) and w of a profile (method in the module docstring).

    Parameters
    ----------
    profile : Profile
    segment_length : float, optional
        Welch segment length, m.
    waviness : float, optional
        Fix w (e.g. 2) and fit only G_d(n0); default: fit both.

    Raises
    ------
    InputError
        If the profile resolves fewer than three third-octave bands of the ISO band
        (too short or too coarsely sampled).
    """
    f, p, low, high = fit_band(profile, segment_length)
    centres, values = band_average(f, p, low, high)
    if centres.size < 3 or np.any(values <= 0):
        raise InputError(f"profile length = {profile.length:g} m with spacing "
                         f"{profile.spacing:g} m resolves {centres.size} third-octave "
                         "band(s) of 0.011-2.83 cycle/m; at least 3 are needed "
                         "(a longer or finer profile)")
    x = np.log10(centres / iso8608.REFERENCE_SPATIAL_FREQUENCY)
    y = np.log10(values)
    if waviness is None:
        slope, intercept = np.polyfit(x, y, 1)
        w = -float(slope)
    else:
        w = float(waviness)
        intercept = float(np.mean(y + w * x))
    roughness = float(10.0 ** intercept)
    band = (float(centres[0] / 2 ** (1 / 6)), float(centres[-1] * 2 ** (1 / 6)))
    return Classification(class_of(roughness), roughness, w, band, f, p, centres, values)


__all__ = ["BANDS_PER_OCTAVE", "Classification", "MIN_BINS_PER_BAND", "MIN_SEGMENT_LENGTH",
           "band_average", "class_bounds", "class_of", "classify", "fit_band",
           "spatial_psd_estimate"]
