"""Base (road) excitations for the control simulations of thesis Ch. 6.

Every excitation gives the base displacement y (m), velocity ẏ (m/s) and acceleration
ÿ (m/s²) in closed form at any array of times (s), so the integrator can evaluate the
input exactly at its quadrature nodes. ``breakpoints`` lists the times where ÿ jumps;
the integrator puts a step boundary on each, and ``side=-1`` evaluates left limits there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.roads import iso8608 as _road

KMH = 1 / 3.6  # m/s per km/h

ISO_8608_CLASSES = dict(_road.ROAD_CLASSES)
"""Geometric-mean displacement PSD G_d(n0) of each ISO 8608 class at n0 = 0.1 cycle/m, m³
(from :mod:`symsusp.roads.iso8608`)."""


class Excitation:
    """Base class: ``duration`` (s), ``breakpoints`` (s) and :meth:`evaluate`."""

    name = "excitation"
    duration: float
    breakpoints: tuple = ()

    def evaluate(self, t, side: int = 1):
        """Base displacement, velocity and acceleration at times ``t`` (s).

        Returns
        -------
        y, ydot, yddot : numpy.ndarray
            m, m/s, m/s² (arrays of the shape of ``t``).
        """
        raise NotImplementedError

    def describe(self) -> dict:
        return {"excitation": self.name}


def _scalars(*values, kind=np.asarray):
    """``values`` as the types the array path returns for a scalar time: 0-d float64
    arrays (``kind=np.asarray``) or float64 scalars (``kind=np.float64``)."""
    return tuple(kind(v) for v in values)


def _require_duration(duration):
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise InputError(f"duration = {duration!r} s is an excitation of zero length; "
                         "allowed range (0, inf) s")


GRID_MIN = 4096
"""Fewest times for which :class:`RandomRoad` looks for a grid (below it the direct cosine
sum is as fast)."""
GRID_BLOCK_ELEMENTS = 1 << 18
"""Complex products per block of :meth:`RandomRoad._evaluate_grid` (4 MB)."""
GRID_RTOL = 1e-9
"""Largest departure of a time from its progression, as a fraction of the step, that
:func:`_progression` accepts (the first-order correction then leaves (ω δ)²/2 < 1e-14)."""


def _progression(t):
    """(start, step) if t[n, ...] = start[...] + n·step to :data:`GRID_RTOL` of one step
    along the first axis (the periods of a simulation), else None."""
    if t.ndim < 1 or t.shape[0] < 3:
        return None
    cols = t.reshape(t.shape[0], -1)
    start = cols[0]
    step = float(np.mean((cols[-1] - start) / (t.shape[0] - 1)))
    if not step > 0:
        return None
    n = np.arange(t.shape[0])[:, None]
    if np.max(np.abs(cols - (start[None, :] + step * n))) > GRID_RTOL * step:
        return None
    return start, step


@dataclass(frozen=True)
class SpeedHump(Excitation):
    """Speed hump y = h sin²(π V t / w) for 0 ≤ t ≤ w/V, else 0 (eq. 185 generalised).

    Parameters
    ----------
    width : float
        Hump width w along the road, m (thesis 0.35).
    height : float
        Hump height h, m (thesis 0.05).
    speed : float
        Vehicle speed V, m/s (thesis 12.6 km/h = 3.5 m/s).
    duration : float
        Simulated time, s (≥ the crossing time w/V; default 0.5 s).
    """

    width: float = 0.35
    height: float = 0.05
    speed: float = 12.6 * KMH
    duration: float = 0.5
    name = "bump"

    def __post_init__(self):
        for p, u in (("width", "m"), ("height", "m"), ("speed", "m/s")):
            v = getattr(self, p)
            if isinstance(v, (int, float)) and v == 0:
                raise InputError(f"bump {p} = 0 {u} gives an excitation of zero length; "
                                 f"allowed range (0, inf) {u}")
            require_positive(f"bump {p}", v, u)
        _require_duration(self.duration)
        require_range("duration", self.duration, self.crossing_time, math.inf, low_open=False,
                      high_open=True, unit=f"s (the wheel crosses the hump in width/speed "
                                           f"= {self.crossing_time:.6g} s)")

    @property
    def crossing_time(self) -> float:
        """Time the wheel needs to cross the hump, w/V, s."""
        return self.width / self.speed

    @property
    def breakpoints(self):
        tc = self.crossing_time
        return (0.0, tc) if tc < self.duration else (0.0,)

    def evaluate(self, t, side: int = 1):
        scalar = isinstance(t, float)   # one time (an integrator's call): no array set-up
        if not scalar:
            t = np.asarray(t, dtype=float)
        tc = self.crossing_time
        eps = 1e-9 * tc     # grid times carry rounding; breakpoints are matched within eps
        inside = (t >= -eps) & (t < tc - eps) if side > 0 else (t > eps) & (t <= tc + eps)
        w = math.pi * self.speed / self.width
        s, c = np.sin(w * t), np.cos(w * t)
        h = self.height
        if scalar:
            return _scalars(*((h * s * s, h * w * 2 * s * c, 2 * h * w * w * (c * c - s * s))
                              if inside else (0.0, 0.0, 0.0)))
        y = np.where(inside, h * s * s, 0.0)
        yd = np.where(inside, h * w * 2 * s * c, 0.0)
        ydd = np.where(inside, 2 * h * w * w * (c * c - s * s), 0.0)
        return y, yd, ydd

    def describe(self):
        return {"excitation": "bump", "width": self.width, "height": self.height,
                "speed": self.speed, "duration": self.duration}


@dataclass(frozen=True)
class Harmonic(Excitation):
    """Harmonic base motion y = Y sin(2π f t).

    Parameters
    ----------
    frequency : float
        Excitation frequency f, Hz.
    amplitude : float
        Displacement amplitude Y, m (thesis 0.02).
    duration : float
        Simulated time, s.
    """

    frequency: float = 5.0
    amplitude: float = 0.02
    duration: float = 6.0
    name = "harmonic"

    def __post_init__(self):
        require_positive("frequency", self.frequency, "Hz")
        require_positive("amplitude", self.amplitude, "m")
        _require_duration(self.duration)

    def evaluate(self, t, side: int = 1):
        scalar = isinstance(t, float)   # one time (an integrator's call): no array set-up
        if not scalar:
            t = np.asarray(t, dtype=float)
        w = 2 * math.pi * self.frequency
        s, c = np.sin(w * t), np.cos(w * t)
        out = self.amplitude * s, self.amplitude * w * c, -self.amplitude * w * w * s
        return _scalars(*out, kind=np.float64) if scalar else out

    def describe(self):
        return {"excitation": "harmonic", "frequency": self.frequency,
                "amplitude": self.amplitude, "duration": self.duration}


@dataclass(frozen=True)
class Chirp(Excitation):
    """Linear sweep y = Y sin(2π(f0 t + ½ r t²)), instantaneous frequency f0 + r t.

    Parameters
    ----------
    start_frequency : float
        f0, Hz (thesis 2).
    sweep_rate : float
        r, Hz/s (thesis 0.1; 2 → 9 Hz in 70 s).
    amplitude : float
        Y, m (thesis 0.02).
    duration : float
        s (thesis 70).
    """

    start_frequency: float = 2.0
    sweep_rate: float = 0.1
    amplitude: float = 0.02
    duration: float = 70.0
    name = "chirp"

    def __post_init__(self):
        require_positive("start_frequency", self.start_frequency, "Hz")
        require_range("sweep_rate", self.sweep_rate, 0.0, math.inf, low_open=False,
                      high_open=True, unit="Hz/s")
        require_positive("amplitude", self.amplitude, "m")
        _require_duration(self.duration)

    def evaluate(self, t, side: int = 1):
        scalar = isinstance(t, float)   # one time (an integrator's call): no array set-up
        if not scalar:
            t = np.asarray(t, dtype=float)
        two_pi = 2 * math.pi
        phase = two_pi * (self.start_frequency * t + 0.5 * self.sweep_rate * t * t)
        dphase = two_pi * (self.start_frequency + self.sweep_rate * t)
        ddphase = two_pi * self.sweep_rate
        s, c = np.sin(phase), np.cos(phase)
        Y = self.amplitude
        out = Y * s, Y * dphase * c, Y * (ddphase * c - dphase * dphase * s)
        return _scalars(*out, kind=np.float64) if scalar else out

    def frequency_at(self, t):
        """Instantaneous frequency f0 + r t, Hz."""
        return self.start_frequency + self.sweep_rate * np.asarray(t, dtype=float)

    def describe(self):
        return {"excitation": "chirp", "start_frequency": self.start_frequency,
                "sweep_rate": self.sweep_rate, "amplitude": self.amplitude,
                "duration": self.duration}


@dataclass(frozen=True)
class RandomRoad(Excitation):
    """ISO 8608 random road as a seeded sum of cosines with random phases.

    The displacement PSD is :func:`symsusp.roads.iso8608.spatial_psd`, G_d(n) = G_d(n0) (n/n0)^-w
    with n0 = 0.1 cycle/m (one-sided); the band is set in temporal frequency (f = n V).
    Component i has amplitude √(2 G_d(n_i) Δn) and a uniform random phase. The road
    module's own profiles are sampled records; the integrator needs y, ẏ, ÿ in closed
    form at its quadrature nodes, hence this cosine sum.

    Parameters
    ----------
    road_class : str
        ISO 8608 class "A" … "H" (geometric-mean G_d(n0)).
    speed : float
        Vehicle speed V, m/s.
    duration : float
        s.
    seed : int
        Seed of the random phases.
    low_frequency, high_frequency : float
        Temporal band, Hz.
    components : int
        Number of cosines.
    """

    road_class: str = "C"
    speed: float = 10.0
    duration: float = 10.0
    seed: int = 8608
    low_frequency: float = 0.5
    high_frequency: float = 20.0
    components: int = 128
    waviness: float = 2.0
    name = "road"
    _table: tuple = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if self.road_class not in ISO_8608_CLASSES:
            raise InputError(f"road class = {self.road_class!r} is not one of "
                             f"{', '.join(ISO_8608_CLASSES)}")
        require_positive("speed", self.speed, "m/s")
        _require_duration(self.duration)
        require_positive("low_frequency", self.low_frequency, "Hz")
        require_range("high_frequency", self.high_frequency, self.low_frequency, math.inf,
                      high_open=True, unit="Hz")
        g0 = _road.class_roughness(self.road_class)
        n_lo, n_hi = self.low_frequency / self.speed, self.high_frequency / self.speed
        dn = (n_hi - n_lo) / self.components
        n = n_lo + dn * (np.arange(self.components) + 0.5)
        amp = np.sqrt(2 * _road.spatial_psd(n, g0, self.waviness) * dn)
        phase = np.random.default_rng(self.seed).uniform(0, 2 * math.pi, self.components)
        object.__setattr__(self, "_table", (2 * math.pi * n * self.speed, amp, phase))

    def evaluate(self, t, side: int = 1):
        scalar = isinstance(t, float)   # one time (an integrator's call): no array set-up
        if not scalar:
            t = np.asarray(t, dtype=float)
            grid = _progression(t) if t.size >= GRID_MIN else None
            if grid is not None:
                return self._evaluate_grid(t, *grid)
        omega, amp, phase = self._table
        if scalar:
            y = yd = ydd = 0.0
        else:
            y = np.zeros(t.shape)
            yd = np.zeros(t.shape)
            ydd = np.zeros(t.shape)
        for w, a, p in zip(omega, amp, phase):   # loop over components, vectorised in t
            arg = w * t + p
            c, s = np.cos(arg), np.sin(arg)
            y += a * c
            yd -= a * w * s
            ydd -= a * w * w * c
        return _scalars(y, yd, ydd) if scalar else (y, yd, ydd)

    def _evaluate_grid(self, t, start, step):
        """:meth:`evaluate` at times t[n, ...] = start[...] + n step + δ (|δ| rounding-small).

        By angle addition: with n = i B + j, e^{iω t} = e^{iω i B h} e^{iω j h} e^{iω t₀}, so
        the cosine sum of every derivative is a matrix product per block of rows
        (K (N/B + B + R) trigonometric evaluations instead of K N R), plus the first-order
        term δ · (next derivative) for the rounding of the given times."""
        omega, amp, phase = self._table
        n_rows = t.shape[0]
        cols = t.reshape(n_rows, -1)
        width = cols.shape[1]
        B = max(1, math.isqrt(n_rows))
        powers = (1j * omega) ** np.arange(4)[:, None]                       # (4, K)
        inner = np.exp(1j * np.outer(step * np.arange(B), omega))            # (B, K)
        # Re(L Eᵀ) = Re L Re Eᵀ − Im L Im Eᵀ: two real products, half a complex one's work
        inner_re, inner_im = np.ascontiguousarray(inner.real.T), np.ascontiguousarray(
            -inner.imag.T)
        lead = amp * np.exp(1j * (np.outer(start, omega) + phase))           # (R, K)
        left = lead[:, None, :] * powers[None, :, :]                         # (R, 4, K)
        out = np.empty((n_rows, width, 4))
        per_block = max(1, GRID_BLOCK_ELEMENTS // (width * 4 * B))
        for i0 in range(0, -(-n_rows // B), per_block):
            i = np.arange(i0, min(i0 + per_block, -(-n_rows // B)))
            outer = np.exp(1j * np.outer(step * B * i, omega))              # (I, K)
            rows = (outer[:, None, None, :] * left[None]).reshape(-1, omega.size)
            sums = (rows.real @ inner_re + rows.imag @ inner_im).reshape(i.size, width, 4, B)
            first, last = i[0] * B, min((i[-1] + 1) * B, n_rows)
            block = np.moveaxis(sums, 3, 1).reshape(i.size * B, width, 4)
            out[first:last] = block[:last - first]
        delta = cols - (start[None, :] + step * np.arange(n_rows)[:, None])
        y = out[..., 0] + delta * out[..., 1]
        yd = out[..., 1] + delta * out[..., 2]
        ydd = out[..., 2] + delta * out[..., 3]
        return y.reshape(t.shape), yd.reshape(t.shape), ydd.reshape(t.shape)

    def describe(self):
        return {"excitation": "road", "road_class": self.road_class, "speed": self.speed,
                "duration": self.duration, "seed": self.seed,
                "low_frequency": self.low_frequency, "high_frequency": self.high_frequency,
                "components": self.components, "waviness": self.waviness, "footprint": 0.0}
