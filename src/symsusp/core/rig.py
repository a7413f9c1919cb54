"""The rig: parameters of the quarter-car test bench, validated once at the edge.

The default is thesis Table 2.1. A rig file is a TOML table whose keys are the field
names of :class:`Rig` (SI units); any key not given keeps its Table 2.1 value.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from symsusp.core.errors import InputError, require_positive, require_range
from symsusp.generated import damper as _damper

_G_CM2 = 1e-7  # 1 g·cm² in kg·m²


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

    _UNITS = {
        "sprung_mass": "kg", "spring_constant": "N/m", "spring_constant_low": "N/m",
        "spring_constant_high": "N/m", "inherent_damping": "N·s/m",
        "motor_inertia": "kg·m²", "torque_constant": "N·m/A",
        "back_emf_constant": "V·s/rad", "internal_resistance": "Ω",
        "gearhead_inertia": "kg·m²", "gear_ratio": "1", "gearhead_efficiency": "1",
        "screw_inertia": "kg·m²", "screw_lead": "m/rev", "screw_efficiency": "1",
    }

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"{f.name} = {value!r} must be a number "
                                 f"({self._UNITS[f.name]})")
            object.__setattr__(self, f.name, float(value))
        for name in ("sprung_mass", "spring_constant", "spring_constant_low",
                     "spring_constant_high", "motor_inertia", "torque_constant",
                     "back_emf_constant", "internal_resistance", "gear_ratio", "screw_lead"):
            require_positive(name, getattr(self, name), self._UNITS[name])
        for name in ("inherent_damping", "gearhead_inertia", "screw_inertia"):
            require_range(name, getattr(self, name), 0.0, math.inf, low_open=False,
                          high_open=True, unit=self._UNITS[name])
        for name in ("gearhead_efficiency", "screw_efficiency"):
            require_range(name, getattr(self, name), 0.0, 1.0)
        if self.spring_constant_low >= self.spring_constant_high:
            raise InputError(
                f"spring_constant_low = {self.spring_constant_low:g} must be below "
                f"spring_constant_high = {self.spring_constant_high:g} N/m")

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
            raise InputError(f"rig file {str(path)!r} is not valid TOML: {exc}") from None
        return cls.from_mapping(data, source=str(path))

    @classmethod
    def from_mapping(cls, data: dict, source: str = "rig") -> "Rig":
        """Build a rig from a mapping of field names to values (others keep defaults)."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"{source}: unknown key {unknown[0]!r}; allowed keys: "
                             f"{', '.join(sorted(known))}")
        return cls(**data)

    def replace(self, **changes) -> "Rig":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    # -- kernel arguments ---------------------------------------------------------------
    def kernel_args(self, kernel, **overrides) -> dict:
        """The keyword arguments of a generated kernel (``{name: value}`` in
        ``kernel.arg_names`` order), taken from this rig unless overridden."""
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


def load_rig(path=None) -> Rig:
    """The rig from ``path`` (a TOML file), or Table 2.1 when ``path`` is None."""
    return DEFAULT_RIG if path is None else Rig.from_toml(path)


__all__ = ["DEFAULT_RIG", "Rig", "load_rig"]
