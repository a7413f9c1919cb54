"""The rig: parameters of the quarter-car test bench, validated once at the edge.

The default is thesis Table 2.1. A rig file is a TOML table whose keys are the field
names of :class:`Rig` (SI units); any key not given keeps its Table 2.1 value.

The rig envelope
----------------
:data:`ENVELOPE` is the physically meaningful range of every parameter, from a bench-top
lab rig to a heavy-vehicle corner; :class:`Rig` refuses anything outside it (at every
edge: the public API, rig files and the CLI all construct a :class:`Rig`). Where the
bounds come from:

=====================  ======================  =============================================
parameter              envelope                source of the bounds
=====================  ======================  =============================================
sprung_mass            [1, 4000] kg            1 kg bench-top shaker mass; 4 t: a loaded
                                               truck/bus axle end (quarter of a 16 t truck)
spring_constant(s)     [100, 1e7] N/m          soft lab spring; stiffest truck leaf spring
                                               per corner ~ 1-2 MN/m, with margin
inherent_damping       [0, 1e5] N·s/m          0: ideal bearings; heavy-vehicle dampers
                                               reach ~ 5e4 N·s/m
motor_inertia          [0, 1e-2] kg·m²         0: neglected; micro motors (0.1 g·cm²) to
                                               large servo motors (100 kg·cm²)
torque_constant,       [1e-3, 10] N·m/A, V·s   catalogue DC machines (mW to ~ 10 kW)
back_emf_constant
internal_resistance    [1e-3, 1e3] Ω           large machines (mΩ) to micro motors (kΩ)
gearhead_inertia,      [0, 1e-2] kg·m²         0: no gearhead / screw inertia neglected
screw_inertia
gear_ratio             [1, 500]                direct drive to a multi-stage planetary
gearhead_efficiency,   [0.1, 1]                below 0.1 no catalogue gearhead or ball
screw_efficiency                               screw is built; 1: lossless
screw_lead             [1e-3, 0.5] m/rev       1 mm fine-pitch to high-helix screws
rated_current          [1e-3, 1e3] A           the machine's continuous current (thermal)
rated_voltage          [1, 1e4] V              its largest terminal voltage
rated_power            [1e-3, 1e6] W           its continuous power
stroke_limit           [0, 10] m               the damper's travel either way (0: none
                                               stated)
=====================  ======================  =============================================

The ratings' defaults are assumed for the thesis' motor, a Maxon RE 40 (150 W family)
with the thesis' k_t = 0.17 N·m/A and R_int = 10.2 Ω; the thesis states no ratings:
150 W, the family's continuous torque of about 0.19 N·m over k_t (1.1 A), and the
back-EMF at its speed limit of 12 000 rpm (k_e·1257 rad/s ≈ 210 V). A rig file of
another machine should give its own (see :mod:`symsusp.core.validity`).

Derived constraints (:data:`DERIVED_ENVELOPE`): ``spring_constant_low <
spring_constant_high``, and the natural frequency √(k/(m + m'))/2π of each of the three
spring constants is in [0.05, 100] Hz (cars ~ 1-1.5 Hz, trucks ~ 2-3 Hz, lab rigs up to
~ 20 Hz; the wide margins keep rigs with a very large inertance m' -- a fine screw lead
and a high gear ratio -- inside). :data:`ENVELOPE_CORNERS` lists rigs at
the corners (light, heavy, soft, stiff, no inherent damping) for tests and the report.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from symsusp.core.errors import (InputError, did_you_mean, format_bounds, format_number,
                                 require_range)
from symsusp.core.limits import Interval
from symsusp.generated import damper as _damper

_G_CM2 = 1e-7  # 1 g·cm² in kg·m²

_SPRING = Interval(100.0, 1e7, "N/m", low_open=False, note="soft lab spring to the "
                   "stiffest heavy-vehicle corner")
_INERTIA = Interval(0.0, 1e-2, "kg·m²", low_open=False, note="0: neglected")
_EFFICIENCY = Interval(0.1, 1.0, "1", low_open=False, note="catalogue gearheads and screws")
ENVELOPE = {
    "sprung_mass": Interval(1.0, 4000.0, "kg", low_open=False,
                            note="bench-top rig to a loaded truck axle end"),
    "spring_constant": _SPRING,
    "spring_constant_low": _SPRING,
    "spring_constant_high": _SPRING,
    "inherent_damping": Interval(0.0, 1e5, "N·s/m", low_open=False,
                                 note="ideal bearings to heavy-vehicle dampers"),
    "motor_inertia": Interval(0.0, 1e-2, "kg·m²", low_open=False,
                              note="0: neglected; micro motors to large servo motors"),
    "torque_constant": Interval(1e-3, 10.0, "N·m/A", low_open=False,
                                note="catalogue DC machines"),
    "back_emf_constant": Interval(1e-3, 10.0, "V·s/rad", low_open=False,
                                  note="catalogue DC machines"),
    "internal_resistance": Interval(1e-3, 1e3, "Ω", low_open=False,
                                    note="large machines to micro motors"),
    "gearhead_inertia": _INERTIA,
    "gear_ratio": Interval(1.0, 500.0, "1", low_open=False,
                           note="direct drive to multi-stage planetary"),
    "gearhead_efficiency": _EFFICIENCY,
    "screw_inertia": _INERTIA,
    "screw_lead": Interval(1e-3, 0.5, "m/rev", low_open=False,
                           note="fine-pitch to high-helix ball screws"),
    "screw_efficiency": _EFFICIENCY,
    "unsprung_mass": Interval(0.0, 1000.0, "kg", low_open=False,
                              note="0: no wheel (the 1-DOF rig); cars 25-60 kg, trucks "
                                   "to ~ 700 kg per corner"),
    "tyre_stiffness": Interval(0.0, 1e7, "N/m", low_open=False,
                               note="0: no tyre (the 1-DOF rig); cars ~ 2e5 N/m, trucks "
                                    "to ~ 4e6 N/m"),
    "tyre_damping": Interval(0.0, 1e4, "N·s/m", low_open=False,
                             note="0: undamped tyre (the usual assumption)"),
    "rated_current": Interval(1e-3, 1e3, "A", low_open=False,
                              note="the machine's continuous current"),
    "rated_voltage": Interval(1.0, 1e4, "V", low_open=False,
                              note="the machine's largest terminal voltage"),
    "rated_power": Interval(1e-3, 1e6, "W", low_open=False,
                            note="the machine's continuous power"),
    "stroke_limit": Interval(0.0, 10.0, "m", low_open=False,
                             note="the damper's travel either way; 0: none stated"),
}
"""The rig envelope: the physically meaningful range of each :class:`Rig` field (SI)."""

DERIVED_ENVELOPE = {
    "natural_frequency": Interval(0.05, 100.0, "Hz", low_open=False,
                                  note="√(k/(m + m'))/2π for k, k_low and k_high"),
}
"""Constraints on combinations of fields (checked after :data:`ENVELOPE`)."""


def _outside(name, value, interval, context=None):
    unit = "" if interval.unit == "1" else interval.unit
    rng = format_bounds(interval.low, interval.high, interval.low_open, interval.high_open)
    suffix = f" {unit}" if unit else ""
    return InputError(parameter=name, value=value,
                      detail=f"is outside the allowed range {rng}{suffix} of the rig "
                             f"envelope ({context or interval.note})",
                      bounds=(interval.low, interval.high, interval.low_open,
                              interval.high_open), unit=unit)


def _in(value, interval) -> bool:
    lo = value > interval.low if interval.low_open else value >= interval.low
    hi = value < interval.high if interval.high_open else value <= interval.high
    return bool(lo and hi)


def _as_number(name, value, unit):
    """``value`` as a float if it is a real number (Python or NumPy), else InputError."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(parameter=name, value=value, detail=f"must be a number ({unit})")
    x = float(value)
    if not math.isfinite(x):
        raise InputError(parameter=name, value=x, detail="must be a finite number")
    return x


@dataclass(frozen=True)
class Rig:
    """Parameters of the regenerative quarter-car rig (SI units; default: Table 2.1).

    Attributes
    ----------
    sprung_mass : float
        Sprung mass m, kg.
    spring_constant : float
        Total spring constant k, N/m.
    spring_constant_low, spring_constant_high : float
        Softest and hardest spring constant used for optimisation, N/m.
    inherent_damping : float
        Inherent viscous damping c_f, N·s/m.
    motor_inertia : float
        Rotor inertia of the DC motor J_m, kg·m².
    torque_constant : float
        Torque constant k_t, N·m/A.
    back_emf_constant : float
        Back-EMF coefficient k_e, V·s/rad.
    internal_resistance : float
        Internal resistance of the DC motor R_int, Ω.
    gearhead_inertia : float
        Rotor inertia of the gearhead J_g, kg·m².
    gear_ratio : float
        Gear ratio of the gearhead k_g, 1.
    gearhead_efficiency : float
        Efficiency of the gearhead η_g, in (0, 1].
    screw_inertia : float
        Rotor inertia of the ball screw J_b, kg·m².
    screw_lead : float
        Lead of the ball screw l, m/rev.
    screw_efficiency : float
        Efficiency of the ball screw η_b, in (0, 1].
    unsprung_mass : float
        Unsprung (wheel) mass m_u of the quarter car, kg; 0 for the 1-DOF rig.
    tyre_stiffness : float
        Tyre stiffness k_t of the quarter car, N/m; 0 for the 1-DOF rig.
    tyre_damping : float
        Tyre damping c_t of the quarter car, N·s/m (default 0).
    rated_current, rated_voltage, rated_power : float
        The machine's continuous current (A), largest terminal voltage (V) and continuous
        power (W): results beyond them are flagged (:mod:`symsusp.core.validity`).
    stroke_limit : float
        The damper's travel either way, m (0: none stated).
    """

    sprung_mass: float = 20.0
    spring_constant: float = 25220.0
    spring_constant_low: float = 10795.0
    spring_constant_high: float = 73320.0
    inherent_damping: float = 234.42
    motor_inertia: float = 120 * _G_CM2
    torque_constant: float = 0.170
    back_emf_constant: float = 0.170
    internal_resistance: float = 10.2
    gearhead_inertia: float = 17.6 * _G_CM2
    gear_ratio: float = 12.0
    gearhead_efficiency: float = 0.83
    screw_inertia: float = 1248 * _G_CM2
    screw_lead: float = 0.060
    screw_efficiency: float = 0.95
    unsprung_mass: float = 0.0
    tyre_stiffness: float = 0.0
    tyre_damping: float = 0.0
    rated_current: float = 1.1
    rated_voltage: float = 210.0
    rated_power: float = 150.0
    stroke_limit: float = 0.0

    _UNITS = {
        "sprung_mass": "kg", "spring_constant": "N/m", "spring_constant_low": "N/m",
        "spring_constant_high": "N/m", "inherent_damping": "N·s/m",
        "motor_inertia": "kg·m²", "torque_constant": "N·m/A",
        "back_emf_constant": "V·s/rad", "internal_resistance": "Ω",
        "gearhead_inertia": "kg·m²", "gear_ratio": "1", "gearhead_efficiency": "1",
        "screw_inertia": "kg·m²", "screw_lead": "m/rev", "screw_efficiency": "1",
        "unsprung_mass": "kg", "tyre_stiffness": "N/m", "tyre_damping": "N·s/m",
        "rated_current": "A", "rated_voltage": "V", "rated_power": "W", "stroke_limit": "m",
    }

    def __post_init__(self):
        """Validate against :data:`ENVELOPE` and :data:`DERIVED_ENVELOPE` (floats kept)."""
        for f in fields(self):
            value = _as_number(f.name, getattr(self, f.name), self._UNITS[f.name])
            object.__setattr__(self, f.name, value)
            if not _in(value, ENVELOPE[f.name]):
                raise _outside(f.name, value, ENVELOPE[f.name])
        if self.spring_constant_low >= self.spring_constant_high:
            raise InputError(
                parameter="spring_constant_low", value=self.spring_constant_low,
                detail=f"N/m must be below spring_constant_high = "
                       f"{format_number(self.spring_constant_high)} N/m",
                bounds=(0.0, self.spring_constant_high, True, True), unit="N/m")
        for name in ("spring_constant", "spring_constant_low", "spring_constant_high"):
            k = getattr(self, name)
            f_n = math.sqrt(k / self.equivalent_mass) / (2 * math.pi)
            if not _in(f_n, DERIVED_ENVELOPE["natural_frequency"]):
                raise _outside(f"natural frequency with {name} = {format_number(k)} N/m",
                               float(f"{f_n:.6g}"), DERIVED_ENVELOPE["natural_frequency"],
                               f"m + m' = {self.equivalent_mass:.6g} kg")

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_toml(cls, path) -> "Rig":
        """Read a rig file: a TOML table of :class:`Rig` field names (SI units).

        Raises
        ------
        InputError
            The file is missing or malformed, a key is unknown, or a value is invalid.
        """
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(f"rig file {str(path)!r} does not exist") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise InputError(f"rig file {str(path)!r} is not valid TOML: "
                             f"{' '.join(str(exc).split())}") from None
        except OSError as exc:
            raise InputError(f"rig file {str(path)!r} cannot be read: "
                             f"{exc.strerror or exc}") from None
        try:
            return cls.from_mapping(data, source=None)
        except InputError as exc:
            raise InputError(f"rig file {str(path)!r}: {exc}", parameter=exc.parameter,
                             value=exc.value, detail=exc.detail, bounds=exc.bounds,
                             unit=exc.unit) from None

    @classmethod
    def from_mapping(cls, data: dict, source: str | None = "rig") -> "Rig":
        """Build a rig from a mapping of field names to values (others keep defaults);
        ``source`` starts the message of an unknown key (None: nothing)."""
        cls._refuse_unknown(data, source)
        return cls(**data)

    @classmethod
    def _refuse_unknown(cls, data, source: str | None) -> None:
        """Raise :class:`InputError` naming the first key of ``data`` that is no field."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            where = "" if source is None else f"{source}: "
            raise InputError(f"{where}unknown key {unknown[0]!r}"
                             f"{did_you_mean(unknown[0], known)}; allowed keys: "
                             f"{', '.join(sorted(known))}")

    def replace(self, **changes) -> "Rig":
        """A copy with some fields changed (validated again; an unknown field is named)."""
        self._refuse_unknown(changes, "Rig.replace")
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def to_toml(self, title: str = "") -> str:
        """The rig as a rig file (every field, SI units, with its unit as a comment), read
        back by :meth:`from_toml` to the same floats (``repr`` round-trips)."""
        lines = [f"# {line}" for line in title.splitlines()]
        width = max(len(f.name) for f in fields(self))
        for f in fields(self):
            unit = self._UNITS[f.name]
            lines.append(f"{f.name:<{width}} = {float(getattr(self, f.name))!r}"
                         + (f"  # {unit}" if unit != "1" else ""))
        return "\n".join(lines) + "\n"

    # -- kernel arguments ---------------------------------------------------------------
    def kernel_args(self, kernel, **overrides) -> dict:
        """The keyword arguments of a generated kernel (``{name: value}`` in
        ``kernel.arg_names`` order), taken from this rig unless overridden."""
        unknown = sorted(set(overrides) - set(kernel.arg_names))
        if unknown:
            raise InputError(f"{unknown[0]} is not an argument of {kernel.__name__}"
                             f"{did_you_mean(unknown[0], kernel.arg_names)} (arguments: "
                             f"{', '.join(kernel.arg_names)})")
        values = {}
        for name in kernel.arg_names:
            if name in overrides:
                values[name] = overrides[name]
            elif hasattr(self, name):
                values[name] = getattr(self, name)
            else:
                raise TypeError(f"{kernel.__name__} needs {name!r}, which the rig does not have")
        return values

    def call(self, kernel, **overrides):
        """Call a generated kernel with this rig's parameters (plus ``overrides``)."""
        return kernel(**self.kernel_args(kernel, **overrides))

    # -- derived quantities (generated kernels) -----------------------------------------
    @property
    def inertance(self) -> float:
        """Inertance m' of motor, gearhead and screw, kg (eq. 16/44)."""
        return float(self.call(_damper.inertance))

    @property
    def equivalent_mass(self) -> float:
        """Equivalent mass m_eq = m + m', kg."""
        return self.sprung_mass + self.inertance

    @property
    def maximum_damping(self) -> float:
        """Largest electrical damping c_max (R_load = 0), N·s/m."""
        return float(self.call(_damper.maximum_damping))

    def electrical_damping(self, load_resistance):
        """Electrical damping c(R_load), N·s/m (eq. 14). ``load_resistance`` in Ω, ≥ 0."""
        require_range("load_resistance", load_resistance, 0.0, math.inf, low_open=False,
                      high_open=True, unit="Ω")
        return self.call(_damper.electrical_damping, load_resistance=load_resistance)

    def load_resistance(self, electrical_damping):
        """Load resistance realising an electrical damping c, Ω (eq. 29).

        Raises
        ------
        InputError
            If ``c`` is not in (0, c_max]: no load resistance realises it.
        """
        require_range("electrical_damping", electrical_damping, 0.0, self.maximum_damping,
                      unit="N·s/m (what R_load ≥ 0 realises)")
        return self.call(_damper.load_resistance, electrical_damping=electrical_damping)

    def harvesting_coefficient(self, electrical_damping):
        """c_h with P_inst = c_h ż², N·s/m (eq. 30)."""
        return self.call(_damper.harvesting_coefficient, electrical_damping=electrical_damping)

    def equivalent(self, electrical_damping, spring_constant=None):
        """Equivalent mass, total damping, damping ratio and natural frequency.

        Returns the named tuple of :func:`symsusp.generated.damper.equivalent_parameters`.
        """
        k = self.spring_constant if spring_constant is None else spring_constant
        return self.call(_damper.equivalent_parameters, electrical_damping=electrical_damping,
                         spring_constant=k, inertance=self.inertance)


DEFAULT_RIG = Rig()
"""Thesis Table 2.1."""

ENVELOPE_CORNERS = {
    "light": {"sprung_mass": 2.0},
    "heavy": {"sprung_mass": 2000.0, "spring_constant": 5e5, "spring_constant_low": 2.5e5,
              "spring_constant_high": 1e6, "inherent_damping": 2500.0},
    "soft": {"spring_constant": 2000.0, "spring_constant_low": 1000.0,
             "spring_constant_high": 5000.0},
    "stiff": {"spring_constant": 1e6, "spring_constant_low": 5e5,
              "spring_constant_high": 2e6},
    "undamped": {"inherent_damping": 0.0},
}
"""Rigs near the corners of the envelope, as changes to Table 2.1 (``Rig(**changes)``).

Each keeps a factor of two from the bounds it approaches, so that an analysis that
perturbs a parameter (a sensitivity table, a scaled mass) stays inside the envelope.
"""


def load_rig(path=None) -> Rig:
    """The rig from ``path`` (a TOML file), or Table 2.1 when ``path`` is None."""
    return DEFAULT_RIG if path is None else Rig.from_toml(path)


__all__ = ["DEFAULT_RIG", "DERIVED_ENVELOPE", "ENVELOPE", "ENVELOPE_CORNERS", "Rig",
           "load_rig"]
