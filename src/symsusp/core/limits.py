"""Resource limits and the physical ranges of inputs that are not rig parameters.

Every size-like input (durations × rates, grid counts, point counts) is checked against a
limit defined here, once, so that no job asks for more than :data:`MEMORY_BUDGET` of
memory or runs for more than a few minutes on one core. The per-item costs below were
measured on the development machine (2 cores, CPython 3.11, NumPy 2); a limit is the
budget divided by that cost, rounded down.

The physical ranges (road speed, excitation amplitudes, frequencies, ...) are the SI
ranges in which the models are meant to be used and in which every result stays finite;
the rig's own envelope is in :mod:`symsusp.core.rig`.
"""

from __future__ import annotations

from dataclasses import dataclass

from symsusp.core.errors import InputError, format_number, require_range

MEMORY_BUDGET = 2e9
"""Largest memory one job may ask for, bytes (2 GB)."""

TIME_BUDGET = 180.0
"""Longest one job should run on one core, s (3 minutes)."""

# -- measured costs (see the module docstring) ---------------------------------------------
CONTROL_BYTES_PER_MEMBER_STEP = 600.0
"""Peak memory of one (strategy × excitation) member for one controller period, bytes."""
CONTROL_SECONDS_PER_MEMBER_STEP = 35e-6
"""Run time of one member for one controller period, s."""
ROAD_BYTES_PER_SAMPLE = 120.0
"""Peak memory of the road generator and CSV writer per sample, bytes."""

# -- limits ----------------------------------------------------------------------------------
CONTROL_MEMBER_STEPS = 3_000_000
"""Largest (members × controller periods) of one control run (≈ 1.8 GB, ≈ 105 s)."""
ROAD_SAMPLES = 10_000_000
"""Largest number of road samples (duration × sample rate) in one record (≈ 1.2 GB)."""
DUFFING_POINTS = 20_001
"""Largest number of σ points of one Duffing sweep (≈ 1 ms each: ≈ 20 s)."""
HARMONIC_K_COUNT = 500
"""Largest number of spring constants for the local harmonic optima (≈ 0.15 s each)."""

assert CONTROL_MEMBER_STEPS * CONTROL_BYTES_PER_MEMBER_STEP <= MEMORY_BUDGET
assert CONTROL_MEMBER_STEPS * CONTROL_SECONDS_PER_MEMBER_STEP <= TIME_BUDGET
assert ROAD_SAMPLES * ROAD_BYTES_PER_SAMPLE <= MEMORY_BUDGET


def require_size(name: str, value, size: float, limit: float, what: str, split: str,
                 unit: str = "") -> None:
    """Raise :class:`InputError` when a job of ``size`` items exceeds ``limit``.

    Parameters
    ----------
    name : str
        The parameter that sets the size (API name or CLI flag).
    value
        Its value (for the message).
    size : float
        Number of items the job would process (samples, member-steps, points).
    limit : float
        Largest allowed number of items.
    what : str
        What an item is, e.g. ``"samples (duration × sample_rate)"``.
    split : str
        How to split the job, e.g. ``"generate several shorter records with different
        seeds"``.
    unit : str
        Unit of ``value``.
    """
    if size > limit:
        u = f" {unit}" if unit else ""
        raise InputError(parameter=name, value=value,
                         detail=f"{u.strip() + ' ' if u else ''}asks for {size:.3g} {what}, "
                                f"above the limit {format_number(limit)} (memory budget "
                                f"{MEMORY_BUDGET / 1e9:g} GB, run time a few minutes); "
                                f"{split}",
                         unit=unit)


@dataclass(frozen=True)
class Interval:
    """A physical range of one input, SI units."""

    low: float
    high: float
    unit: str
    low_open: bool = True
    high_open: bool = False
    note: str = ""

    def check(self, name: str, value) -> None:
        """Raise :class:`InputError` unless every element of ``value`` is in range."""
        require_range(name, value, self.low, self.high, low_open=self.low_open,
                      high_open=self.high_open, unit=self.unit)


SPEED = Interval(0.01, 100.0, "m/s", low_open=False, note="0.036 to 360 km/h")
"""Vehicle speed over a road, m/s."""
FOOTPRINT = Interval(0.001, 1.0, "m", low_open=False, note="tyre contact length")
"""Tyre footprint length, m."""
FREQUENCY = Interval(0.01, 1000.0, "Hz", low_open=False,
                     note="excitation and band frequencies")
"""Excitation frequency or band edge, Hz."""
AMPLITUDE = Interval(1e-6, 0.5, "m", low_open=False, note="base excitation amplitude")
"""Base excitation amplitude, m."""
LOAD_RESISTANCE = Interval(0.0, 1e9, "Ω", low_open=False, note="R_load ≥ 0 (0: short)")
"""Load resistance, Ω."""
DURATION = Interval(0.0, 1e6, "s", note="simulated or recorded time")
"""Duration of a record or simulation, s (the size limits above usually bind first)."""
DAMPING = Interval(0.0, 1e6, "N·s/m", low_open=False,
                   note="viscous or controller damping; electrical damping is further "
                        "limited to what R_load ≥ 0 realises")
"""Damping coefficients that no load resistance has to realise (control gains), N·s/m."""
BATTERY = Interval(0.0, 3.6e9, "J", note="up to 1 MWh")
"""Battery capacity, J."""
SAMPLE_RATE = Interval(0.0, 1e6, "Hz")
"""Samples per second, Hz."""
SEED = Interval(0, 2**32 - 1, "", low_open=False)
"""Random seeds (``numpy.random.default_rng`` takes non-negative integers)."""
ENERGY = Interval(0.0, 1e12, "J", low_open=False)
"""Stored energy, J."""

__all__ = [name for name in dir() if name.isupper() or name in ("Interval", "require_size")]
