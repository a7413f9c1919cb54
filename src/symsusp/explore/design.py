"""What the design explorer shows, computed without a page (NumPy only, no Bokeh).

An :class:`Explorer` holds a model (shipped or a model file) and the vehicle it was opened
with; a :class:`Setting` is one position of the page's controls (SI units, but the speed
in km/h and the load resistance in Ω, as on the command line). For a setting it gives

* :meth:`Explorer.chart`: comfort, suspension travel, road holding and harvested power
  over a grid of spring constants k and electrical dampings c, from the model's closed
  forms (:meth:`symsusp.models.Model.variance`, vectorised over the grid), the designs
  inside the travel and road-holding limits and their Pareto set (least RMS comfort
  acceleration, most power);
* :meth:`Explorer.numbers`: the design's metrics, by running ``symsusp stochastic`` itself
  in-process on the command of :meth:`Explorer.command`: the page's numbers are the command
  line's, by construction;
* :meth:`Explorer.responses`: |H(i2πf)| of the model's responses per metre of road;
* :meth:`Explorer.vehicle_file`: the setting's vehicle as a rig file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from symsusp.core import limits
from symsusp.core.errors import InputError, require_choice, require_range
from symsusp.core.names import DEFAULT_MODEL
from symsusp.core.rig import ENVELOPE, Rig, load_rig
from symsusp.core.units import KMH_PER_MS
from symsusp.roads import iso8608

CLASSES = tuple(iso8608.ROAD_CLASSES)
"""ISO 8608 road classes, "A" (very good) to "H" (very poor)."""

WEIGHTINGS = ("thesis", "iso2631", "none")
"""Comfort weightings of the acceleration responses (``symsusp stochastic --weighting``)."""

ACCELERATION_UNIT = "m/s²"
STANDARD_GRAVITY = 9.80665
"""m/s², for the static tyre load of a model file (the quarter car's own uses the same)."""

CHART_POINTS = 200
"""Grid points along each axis of the design chart (200 × 200 designs)."""

VEHICLE_FILE = "vehicle.toml"
"""The name the page offers the exported vehicle under (the command refers to it)."""


@dataclass(frozen=True)
class Control:
    """One numeric control of the page: a :class:`Setting` key, its label, unit and range
    (``low``, ``high``), and ``step``, the resolution of its slider or spinner."""

    name: str
    label: str
    unit: str
    low: float
    high: float
    step: float


@dataclass(frozen=True)
class Setting:
    """One position of the page's controls.

    Attributes
    ----------
    road_class : str
        ISO 8608 class "A"..."H" (geometric mean roughness).
    speed_kmh : float
        Vehicle speed, km/h.
    footprint : float
        Tyre footprint length of the road's low-pass, m (0: point contact).
    weighting : str
        Comfort weighting of the acceleration responses: "thesis", "iso2631" or "none".
    load_resistance : float
        The machine's load resistance R_load, Ω (≥ 0).
    values : dict of str -> float
        The model's design parameters (SI units), the spring constant k among them.
    travel_limit : float
        RMS suspension travel limit of the chart, m.
    tyre_load_limit : float
        RMS dynamic / static tyre load limit of the chart, 1 (models with a tyre).
    """

    road_class: str
    speed_kmh: float
    footprint: float
    weighting: str
    load_resistance: float
    values: dict = field(default_factory=dict)
    travel_limit: float = 0.05
    tyre_load_limit: float = 1 / 3

    def changed(self, name: str, value) -> "Setting":
        """This setting with one control moved (a :class:`Setting` field or a key of
        ``values``)."""
        if name in self.values:
            return dataclasses.replace(self, values={**self.values, name: float(value)})
        if name not in {f.name for f in dataclasses.fields(self)} or name == "values":
            raise InputError(f"{name} is not a control of the explorer")
        return dataclasses.replace(self, **{name: value})


@dataclass(frozen=True)
class Chart:
    """The design chart of one setting over a (k, c) grid (SI units).

    ``comfort``, ``travel``, ``power`` and ``tyre_load`` (None without a tyre) have shape
    (n_c, n_k): rows are dampings, columns spring constants (an image's layout).
    """

    spring_constants: np.ndarray
    dampings: np.ndarray
    comfort: np.ndarray
    travel: np.ndarray
    power: np.ndarray
    tyre_load: np.ndarray | None
    feasible: np.ndarray
    pareto_k: np.ndarray
    pareto_c: np.ndarray
    comfort_label: str


class Explorer:
    """The model and vehicle of one explorer page.

    Parameters
    ----------
    model : str
        A shipped model (``rig``, ``quarter-car``) or a model file (``.toml``).
    rig : str or Path, optional
        The vehicle and machine (a rig file); default: thesis Table 2.1.
    cache : str, optional
        Kernel cache of model files.

    Raises
    ------
    InputError
        An unknown model, a bad rig file, a model without a regenerative damper or a
        spring constant to chart over, or a quarter car on a rig without a wheel.
    """

    def __init__(self, model: str = DEFAULT_MODEL, rig=None, cache=None):
        from symsusp.models import MACHINE_PARAMETERS
        from symsusp.models.user import load_model
        self.model_arg = str(model)
        self.cache = cache
        self.model = load_model(model, cache)
        self.rig_path = None if rig is None else str(rig)
        self.rig: Rig = load_rig(rig)
        m = self.model
        if not m.damping_names:
            raise InputError(parameter="--model", value=self.model_arg,
                             detail="has no regenerative damper: nothing to harvest")
        if "spring_constant" not in m.parameter_names:
            raise InputError(parameter="--model", value=self.model_arg,
                             detail="has no parameter spring_constant: the design chart "
                                    "is over the spring constant k and the damping c")
        self.is_file = m.spec is not None
        if "dynamic_tyre_load" in m.responses and not self.is_file:
            if self.rig.unsprung_mass <= 0 or self.rig.tyre_stiffness <= 0:
                raise InputError(parameter="--rig", value=self.rig_path or "(thesis Table 2.1)",
                                 detail=f"has no wheel: --model {self.model_arg} needs "
                                        "unsprung_mass > 0 and tyre_stiffness > 0 (see "
                                        "examples/rigs/passenger_car.toml)")
        self.parameters = tuple(
            n for n in m.parameter_names
            if n not in m.damping_names and n not in MACHINE_PARAMETERS
            and (self.is_file or hasattr(self.rig, n)))
        declared = m.declared_responses
        accelerations = [r for r in declared if m.responses[r]["unit"] == ACCELERATION_UNIT]
        self.comfort = "body_acceleration" if "body_acceleration" in declared else (
            accelerations[0] if accelerations else None)
        if self.comfort is None:
            raise InputError(parameter="--model", value=self.model_arg,
                             detail="declares no acceleration response for comfort")
        self.travel = m.stroke
        self.weighted = tuple(accelerations)
        self._parser = None                   # the command line's, built on first use

    # -- controls -------------------------------------------------------------------------
    def spring_range(self) -> tuple[float, float]:
        """(k_low, k_high) of the chart, N/m: a model file's range of spring_constant,
        else the rig's spring_constant_low..high."""
        if self.is_file:
            return tuple(float(x) for x in self.model.spec.parameters["spring_constant"].range)
        return float(self.rig.spring_constant_low), float(self.rig.spring_constant_high)

    def load_range(self) -> tuple[float, float]:
        """(0, R_high) Ω: R_high gives the chart's smallest damping, c_max/200."""
        c = self.rig.maximum_damping / CHART_POINTS
        return 0.0, float(self.rig.load_resistance(c))

    def controls(self) -> list[Control]:
        """The numeric controls: road, machine and the model's design parameters."""
        out = [Control("speed_kmh", "speed", "km/h", 10.0, 150.0, 1.0)]
        if self.model.uses_footprint:
            out.append(Control("footprint", "tyre footprint", "m", 0.01, 0.5, 0.01))
        lo, hi = self.load_range()
        out.append(Control("load_resistance", "load resistance R_load", "Ω", lo,
                           float(f"{hi:.3g}"), float(f"{(hi - lo) / 1000:.2g}")))
        k_lo, k_hi = self.spring_range()
        out.append(Control("spring_constant", "spring constant k", "N/m", k_lo, k_hi,
                           float(f"{(k_hi - k_lo) / 1000:.2g}")))
        for name in self.parameters:
            if name == "spring_constant":
                continue
            low, high, unit = self._parameter_range(name)
            out.append(Control(name, name.replace("_", " "), unit, low, high,
                               float(f"{(high - low) / 1000:.2g}")))
        out.append(Control("travel_limit", "RMS travel limit", "m", 0.001, 0.2, 0.001))
        if self.has_tyre:
            out.append(Control("tyre_load_limit", "RMS tyre load limit (of static)", "1",
                               0.05, 1.0, 0.01))
        return out

    def _parameter_range(self, name):
        if self.is_file:
            p = self.model.spec.parameters[name]
            return float(p.range[0]), float(p.range[1]), "" if p.unit == "SI" else p.unit
        interval = ENVELOPE[name]
        return float(interval.low), float(interval.high), interval.unit

    @property
    def has_tyre(self) -> bool:
        """Whether the model has a tyre whose dynamic load the chart can limit."""
        m = self.model
        return "dynamic_tyre_load" in m.responses or (
            "tyre_deflection" in m.responses and "tyre_stiffness" in m.parameter_names)

    def default_setting(self) -> Setting:
        """The opened vehicle on class C at 80 km/h, R_load 40 Ω, the thesis weighting."""
        values = {n: float(self.model.defaults[n] if self.is_file else getattr(self.rig, n))
                  for n in self.parameters}
        footprint = iso8608.DEFAULT_FOOTPRINT if self.model.uses_footprint else 0.0
        return Setting("C", 80.0, footprint, "thesis", 40.0, values)

    def check(self, setting: Setting) -> None:
        """Raise :class:`InputError` for a setting outside its controls' ranges (the
        message names the control, its value and the allowed range)."""
        require_choice("road class", setting.road_class, CLASSES)
        require_choice("weighting", setting.weighting, WEIGHTINGS)
        low, high = (float(f"{v * KMH_PER_MS:.12g}") for v in (limits.SPEED.low,
                                                              limits.SPEED.high))
        require_range("speed", setting.speed_kmh, low, high, low_open=False, unit="km/h")
        if self.model.uses_footprint:
            require_range("tyre footprint", setting.footprint, limits.FOOTPRINT.low,
                          limits.FOOTPRINT.high, low_open=False, unit="m")
        require_range("load resistance R_load", setting.load_resistance, 0.0,
                      limits.LOAD_RESISTANCE.high, low_open=False, unit="Ω")
        for name in self.parameters:
            low, high, unit = self._parameter_range(name)
            if name == "spring_constant":
                low, high = ENVELOPE["spring_constant"].low, ENVELOPE["spring_constant"].high
            require_range(name.replace("_", " "), setting.values.get(name, math.nan), low,
                          high, low_open=False, unit=unit)
        require_range("RMS travel limit", setting.travel_limit, 0.0, 10.0, unit="m")
        require_range("RMS tyre load limit", setting.tyre_load_limit, 0.0, 10.0)
        self.rig_for(setting)                 # the vehicle envelope (natural frequency ...)

    # -- the design -----------------------------------------------------------------------
    def rig_for(self, setting: Setting) -> Rig:
        """The rig with the setting's vehicle parameters (a shipped model's come from
        the rig; a model file's are its own, the rig is its machine)."""
        if self.is_file:
            return self.rig
        changes = {n: v for n, v in setting.values.items() if v != getattr(self.rig, n)}
        return self.rig.replace(**changes) if changes else self.rig

    def road(self, setting: Setting):
        from symsusp.stochastic.analysis import Road
        footprint = setting.footprint if self.model.uses_footprint else 0.0
        return Road.from_class(setting.road_class, setting.speed_kmh / KMH_PER_MS, footprint)

    def _params(self, setting, rig, **design):
        values = dict(setting.values) if self.is_file else {}   # else: in the rig
        values.update(design)
        return self.model.design_parameters(rig, **values)

    def damping(self, setting: Setting) -> float:
        """c(R_load) of the setting, N·s/m."""
        return float(self.rig_for(setting).electrical_damping(setting.load_resistance))

    def static_tyre_load(self, rig) -> float:
        """The static tyre load, N: the shipped model's own, or g × the model file's
        masses."""
        if not self.is_file:
            return float(self.model.fast_path("static_tyre_load")(rig))
        masses = [e.value for e in self.model.spec.elements if e.type == "mass"]
        return STANDARD_GRAVITY * sum(self.model.defaults[n] for n in masses)

    def chart_key(self, setting: Setting) -> tuple:
        """What :meth:`chart` depends on: everything but the chosen design (k, R_load),
        which only moves the star. Equal keys, equal charts."""
        values = tuple(sorted((n, v) for n, v in setting.values.items()
                              if n != "spring_constant"))
        footprint = setting.footprint if self.model.uses_footprint else 0.0
        return (setting.road_class, setting.speed_kmh, footprint, setting.weighting,
                setting.travel_limit, setting.tyre_load_limit, values)

    def chart(self, setting: Setting, points: int = CHART_POINTS) -> Chart:
        """The design chart of ``setting`` over ``points`` × ``points`` designs: k linear
        over :meth:`spring_range`, c linear over (c_max/points, c_max]."""
        self.check(setting)
        rig = self.rig_for(setting)
        road = self.road(setting)
        k = np.linspace(*self.spring_range(), points)
        c = np.linspace(rig.maximum_damping / points, rig.maximum_damping, points)
        params = self._params(setting, rig, spring_constant=k[None, :],
                              electrical_damping=c[:, None])
        m = self.model
        weighting = setting.weighting if self.comfort in self.weighted else "none"
        comfort = np.sqrt(m.variance(self.comfort, road, weighting, **params))
        travel = np.sqrt(m.variance(self.travel, road, **params))
        power = np.asarray(m.harvested_power(road, rig, **params), dtype=float)
        feasible = travel <= setting.travel_limit
        tyre = None
        if self.has_tyre:
            static = self.static_tyre_load(rig)
            if "dynamic_tyre_load" in m.responses:
                tyre = np.sqrt(m.variance("dynamic_tyre_load", road, **params)) / static
            else:
                tyre = params["tyre_stiffness"] * np.sqrt(
                    m.variance("tyre_deflection", road, **params)) / static
            feasible &= tyre <= setting.tyre_load_limit
        from symsusp.stochastic.analysis import pareto_front
        rows, cols = np.nonzero(feasible)
        front = pareto_front(comfort[rows, cols], power[rows, cols]) if rows.size else []
        label = f"RMS {m.responses[self.comfort]['doc']}"
        if weighting != "none":
            label += f" ({weighting} weighting)"
        return Chart(k, c, comfort, travel, power, tyre, feasible, k[cols[front]],
                     c[rows[front]], label)

    def responses(self, setting: Setting, frequency) -> dict:
        """{response: |H(i2πf)|} of the setting's design per metre of road displacement
        (unit of the response per m), ``frequency`` in Hz."""
        rig = self.rig_for(setting)
        params = self._params(setting, rig, spring_constant=setting.values["spring_constant"],
                              electrical_damping=self.damping(setting))
        omega = 2 * np.pi * np.asarray(frequency, dtype=float)
        speed = setting.speed_kmh / KMH_PER_MS
        return {r: np.abs(self.model.frequency_response(r, omega, speed=speed, **params))
                for r in self.model.declared_responses}

    # -- export ---------------------------------------------------------------------------
    def vehicle_changed(self, setting: Setting) -> bool:
        """Whether the setting's vehicle differs from the opened one (a shipped model)."""
        return not self.is_file and self.rig_for(setting) != self.rig

    def vehicle_file(self, setting: Setting) -> str:
        """The setting's vehicle and machine as a rig file (TOML)."""
        return self.rig_for(setting).to_toml(
            f"symsusp explore: the vehicle of the chosen design ({self.model_arg})")

    def command(self, setting: Setting, rig_file: str | None = None) -> list[str]:
        """The ``symsusp stochastic`` command that prints this design's numbers.

        ``rig_file``: the path of the exported vehicle file, where the setting changed
        the vehicle (default :data:`VEHICLE_FILE`)."""
        argv = ["stochastic", "--model", self.model_arg]
        if self.vehicle_changed(setting):
            argv += ["--rig", rig_file or VEHICLE_FILE]
        elif self.rig_path is not None:
            argv += ["--rig", self.rig_path]
        argv += ["--class", setting.road_class, "--speed-kmh", _text(setting.speed_kmh)]
        if self.model.uses_footprint:
            argv += ["--footprint", _text(setting.footprint)]
        argv += ["--weighting", setting.weighting,
                 "--k", _text(setting.values["spring_constant"]),
                 "--R-load", _text(setting.load_resistance)]
        if self.is_file:
            for name, value in setting.values.items():
                if name != "spring_constant" and value != self.model.defaults[name]:
                    argv += ["--param", f"{name}={_text(value)}"]
        return argv

    def numbers(self, setting: Setting) -> tuple[dict, list[str]]:
        """(JSON result, table lines) of ``symsusp stochastic`` on :meth:`command`, run
        in-process (the vehicle file written to a temporary folder where needed).

        Raises
        ------
        InputError
            The command's own one-line error.
        """
        from symsusp.cli import build_parser, main
        if self._parser is None:
            self._parser = build_parser()
        with tempfile.TemporaryDirectory(prefix="symsusp-explore-") as folder:
            path = Path(folder) / VEHICLE_FILE
            if self.vehicle_changed(setting):
                path.write_text(self.vehicle_file(setting), encoding="utf-8")
            argv = self.command(setting, rig_file=str(path))
            if self.cache is not None and self.is_file:
                argv += ["--cache", str(self.cache)]
            outputs = []
            for extra in (["--json", "--quiet"], ["--quiet"]):
                out, err = io.StringIO(), io.StringIO()
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                    code = main(argv + extra, self._parser)
                if code != 0:
                    message = err.getvalue().strip().splitlines()
                    raise InputError((message[-1] if message else f"exit status {code}")
                                     .removeprefix("symsusp: error: "))
                outputs.append(out.getvalue())
        return json.loads(outputs[0]), outputs[1].rstrip("\n").splitlines()


def _text(value: float) -> str:
    """A number for the command line: the shortest text that reads back as ``value``."""
    from symsusp.core.errors import format_number
    return format_number(value)


def shell_command(argv) -> str:
    """``argv`` as one line for a POSIX shell, ``symsusp`` first."""
    import shlex
    return " ".join(shlex.quote(a) for a in ["symsusp", *argv])


__all__ = ["CHART_POINTS", "CLASSES", "Chart", "Control", "Explorer", "Setting",
           "VEHICLE_FILE", "WEIGHTINGS", "shell_command"]
