"""One task of a campaign: the runs of one batch computed by an analysis, as a table.

Each analysis maps a run (grid coordinates and seed) to metric values through the
public functions of its package:

``control``
    :func:`symsusp.control.runs.simulate_strategies` on a seeded ISO 8608
    :class:`~symsusp.control.excitations.RandomRoad` (the runs of a batch that share a
    strategy and load resistance integrate in one vectorised call). The road is the
    ISO 8608 spectrum over 0.5-20 Hz (128 cosines, point contact); the column
    ``expected_passive_power`` is the passive design's closed-form mean power over that
    band (:func:`symsusp.control.expectation.road_expectation`), what a passive run's
    mean power tends to.
``stochastic``
    :func:`symsusp.stochastic.simulate.simulate` on a seeded white-noise road
    (:func:`symsusp.roads.iso8608.white_noise_profile`, all frequencies), beside the
    closed-form expectations of :func:`symsusp.stochastic.analysis.metrics` (the same
    spectrum; the sample means agree within sampling error, tested).
``harmonic``
    :func:`symsusp.harmonic.analysis.harmonic_summary` (closed-form band indices).
a shipped vehicle model (``quarter-car``: :func:`symsusp.models.vehicle_models`)
    its registered ``vehicle_metrics`` (:func:`symsusp.stochastic.quarter_car.metrics`):
    the model on an ISO 8608 road, point contact (closed form; the rig must have a wheel,
    e.g. ``examples/rigs/passenger_car.toml``).

:data:`METRICS` lists each analysis' metric columns with their units.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from symsusp.campaign.grid import batch_runs
from symsusp.campaign.spec import ANALYSES, MODEL_ANALYSIS, model_of, rig_of
from symsusp.core.errors import InputError
from symsusp.models import get_model, vehicle_models

KMH = 1 / 3.6   # m/s per km/h

METRICS = {
    "control": {
        "rms_acceleration": "m/s²", "peak_acceleration": "m/s²",
        "harvested_energy": "J", "consumed_energy": "J", "peak_stroke": "m",
        "rms_stroke": "m", "min_stored_energy": "J", "energy_balance_error": "1",
        "expected_passive_power": "W"},
    "stochastic": {
        "rms_weighted_acceleration": "m/s²", "rms_acceleration": "m/s²",
        "peak_acceleration": "m/s²", "harvested_energy": "J", "mean_power": "W",
        "peak_stroke": "m", "rms_stroke": "m",
        "expected_rms_weighted_acceleration": "m/s²", "expected_power": "W",
        "expected_rms_stroke": "m"},
    "harmonic": {
        "electrical_damping": "N·s/m", "rms_a": "1/s²", "avg_p": "W/m²",
        "rms_acceleration": "m/s²", "avg_power": "W", "rms_relative_displacement": "m",
        "max_lambda": "1"},
    **{name: {
        "electrical_damping": "N·s/m", "rms_body_acceleration": "m/s²",
        "rms_suspension_travel": "m", "rms_tyre_deflection": "m",
        "rms_dynamic_tyre_load": "N", "tyre_load_ratio": "1", "E_P": "W",
        "P_damper": "W", "c_opt": "N·s/m", "E_P_max": "W"} for name in vehicle_models()},
}
"""Metric columns of each analysis and their units (SI); a ``model`` campaign's follow
from its model file (:func:`metric_units`)."""


def metric_units(spec: dict) -> dict:
    """{metric column: unit} of the campaign's analysis: :data:`METRICS`, or for a model
    file ``electrical_damping``, ``rms_<response>`` of each declared response, ``E_zdot2``,
    ``E_P``, ``P_damper``, ``c_opt``, ``E_P_max`` and ``E_P_<damper>`` per damper of a
    model with several."""
    if spec["analysis"] != MODEL_ANALYSIS:
        return METRICS[spec["analysis"]]
    model = model_of(spec)
    units = {"electrical_damping": "N·s/m"}
    units.update({f"rms_{r}": model.responses[r]["unit"] for r in model.declared_responses})
    units.update({"E_zdot2": "m²/s²", "E_P": "W", "P_damper": "W", "c_opt": "N·s/m",
                  "E_P_max": "W"})
    if len(model.dampers) > 1:
        units.update({f"E_P_{d.name}": "W" for d in model.dampers})
    return units


def field(result, name):
    """``result[name]`` for a mapping, else the attribute (or ``to_dict()[name]``).

    The analyses return dicts or result dataclasses; the campaign reads both.
    """
    if isinstance(result, Mapping):
        return result[name]
    if hasattr(result, name):
        return getattr(result, name)
    if hasattr(result, "to_dict"):
        return result.to_dict()[name]
    raise KeyError(name)


def _wrap(key, value, call):
    """Run ``call``; an InputError it raises is reported against ``grid.key = value``."""
    try:
        return call()
    except InputError as exc:
        raise InputError(f"grid.{key} = {value!r}: {exc}") from None


# -- validation before any work ----------------------------------------------------------
def check(spec: dict) -> None:
    """Raise :class:`InputError` for grid values the analysis itself refuses."""
    rig = rig_of(spec)
    grid, settings = spec["grid"], spec["settings"]
    if spec["analysis"] == "control":
        from symsusp.control import runs
        from symsusp.control.excitations import RandomRoad
        for r in grid["R_load"]:
            _wrap("R_load", r, lambda: runs.control_parameters(rig, load_resistance=r))
        for v in grid["speed_kmh"]:
            for c in grid["road_class"]:
                _wrap("speed_kmh", v, lambda: RandomRoad(
                    road_class=c, speed=v * KMH, duration=settings["duration"], seed=0))
    elif spec["analysis"] == "stochastic":
        from symsusp.stochastic.analysis import Road
        for v in grid["speed_kmh"]:
            for c in grid["road_class"]:
                _wrap("speed_kmh", v, lambda: Road.from_class(c, v * KMH))
        for r in grid["R_load"]:
            _wrap("R_load", r, lambda: rig.electrical_damping(r))
    elif spec["analysis"] in vehicle_models():
        from symsusp.stochastic.analysis import Road
        if rig.unsprung_mass <= 0 or rig.tyre_stiffness <= 0:
            raise InputError("campaign.rig has no wheel (unsprung_mass = "
                             f"{rig.unsprung_mass:g} kg, tyre_stiffness = "
                             f"{rig.tyre_stiffness:g} N/m): analysis = "
                             f"{spec['analysis']!r} needs both > 0 (see "
                             "examples/rigs/passenger_car.toml)")
        for v in grid["speed_kmh"]:
            for c in grid["road_class"]:
                _wrap("speed_kmh", v, lambda: Road.from_class(c, v * KMH, 0.0))
        for r in grid["R_load"]:
            _wrap("R_load", r, lambda: rig.electrical_damping(r))
    elif spec["analysis"] == MODEL_ANALYSIS:
        from symsusp.stochastic.analysis import Road
        model_of(spec)                                  # derived here, before any task
        for v in grid["speed_kmh"]:
            for c in grid["road_class"]:
                _wrap("speed_kmh", v, lambda: Road.from_class(c, v * KMH,
                                                              spec["settings"]["footprint"]))
        for r in grid["R_load"]:
            _wrap("R_load", r, lambda: rig.electrical_damping(r))
    elif spec["analysis"] == "harmonic":
        from symsusp.harmonic.analysis import band_rad
        for lo in grid["f_low"]:
            for hi in grid["f_high"]:
                _wrap("f_high", hi, lambda: band_rad(lo, hi))


# -- the analyses ------------------------------------------------------------------------
def _control(spec, rig, runs_):
    from symsusp.control import runs as control
    from symsusp.control.excitations import RandomRoad
    from symsusp.control.expectation import road_expectation
    s = spec["settings"]
    groups = {}
    for run in runs_:
        groups.setdefault((run.coordinates["strategy"], run.coordinates["R_load"]),
                          []).append(run)
    rows = {}
    for (strategy, load), members in groups.items():
        params = control.control_parameters(rig, load_resistance=load)
        roads = [RandomRoad(road_class=m.coordinates["road_class"],
                            speed=m.coordinates["speed_kmh"] * KMH,
                            duration=s["duration"], seed=m.seed) for m in members]
        results = control.simulate_strategies(rig, [strategy], roads, params,
                                              time_step=s["time_step"])
        for run, road, result in zip(members, roads, results):
            summary = result.metrics
            stroke = np.asarray(field(result, "stroke"))
            # the road's own band (0.5-20 Hz), not the stochastic analysis' all frequencies
            expected = road_expectation(rig, road, params.passive_damping).in_band
            rows[run.index] = {
                "rms_acceleration": field(summary, "rms_acceleration"),
                "peak_acceleration": max(field(summary, "peak_acceleration")),
                "harvested_energy": field(summary, "energy_generated"),
                "consumed_energy": field(summary, "energy_consumed"),
                "peak_stroke": float(np.abs(stroke).max()),
                "rms_stroke": float(np.sqrt(np.mean(stroke**2))),
                "min_stored_energy": field(summary, "energy_stored_min"),
                "energy_balance_error": field(summary, "energy_balance_error"),
                "expected_passive_power": expected,
            }
    return [rows[run.index] for run in runs_]


def _stochastic(spec, rig, runs_):
    from symsusp.roads.iso8608 import white_noise_profile
    from symsusp.stochastic import analysis
    from symsusp.stochastic.simulate import simulate
    s = spec["settings"]
    rate = s["sample_rate"]
    skip = int(round(s["settle"] * rate))
    rows = []
    for run in runs_:
        x = run.coordinates
        road = analysis.Road.from_class(x["road_class"], x["speed_kmh"] * KMH)
        c = float(rig.electrical_damping(x["R_load"]))
        k = x["spring_constant"]
        _, _, velocity = white_noise_profile(road.speed, road.roughness,
                                             s["duration"] + s["settle"], rate, seed=run.seed)
        out = simulate(rig, k, c, road.speed, road.footprint, velocity, 1.0 / rate)
        a_w, xdd, z, power = (getattr(out, n)[skip:] for n in (
            "weighted_acceleration", "acceleration", "stroke", "power"))
        expected = analysis.metrics(rig, road, k, c)
        rows.append({
            "rms_weighted_acceleration": float(np.sqrt(np.mean(a_w**2))),
            "rms_acceleration": float(np.sqrt(np.mean(xdd**2))),
            "peak_acceleration": float(np.abs(xdd).max()),
            "harvested_energy": float(power.sum() / rate),
            "mean_power": float(power.mean()),
            "peak_stroke": float(np.abs(z).max()),
            "rms_stroke": float(np.sqrt(np.mean(z**2))),
            "expected_rms_weighted_acceleration": float(field(expected, "rms_a")),
            "expected_power": float(field(expected, "E_P")),
            "expected_rms_stroke": float(field(expected, "rms_relative_displacement")),
        })
    return rows


def _harmonic(spec, rig, runs_):
    from symsusp.harmonic.analysis import harmonic_summary
    rows = []
    for run in runs_:
        x = run.coordinates
        c = float(rig.electrical_damping(x["R_load"]))
        summary = harmonic_summary(rig, c, spring_constant=x["spring_constant"],
                                   f_low=x["f_low"], f_high=x["f_high"],
                                   amplitude=x["amplitude"])
        row = {"electrical_damping": c}
        for name in list(METRICS["harmonic"])[1:]:
            row[name] = field(summary, name)
        rows.append(row)
    return rows


def _vehicle(spec, rig, runs_):
    """A vehicle model's closed forms (its registered ``vehicle_metrics``), point contact."""
    from symsusp.stochastic.analysis import Road
    metrics = get_model(spec["analysis"]).fast_path("vehicle_metrics")
    rows = []
    for run in runs_:
        x = run.coordinates
        road = Road.from_class(x["road_class"], x["speed_kmh"] * KMH, 0.0)  # point contact
        c = float(rig.electrical_damping(x["R_load"]))
        result = metrics(rig, road, spring_constant=x["spring_constant"],
                         electrical_damping=c)
        row = {"electrical_damping": c}
        for name in list(METRICS[spec["analysis"]])[1:]:
            row[name] = field(result, name)
        rows.append(row)
    return rows


def _model(spec, rig, runs_):
    """A model file's closed forms (:func:`symsusp.stochastic.model.metrics`); the grid's
    model parameters replace the file's values, point contact unless a footprint is set."""
    from symsusp.stochastic import model as stochastic_model
    from symsusp.stochastic.analysis import Road
    model = model_of(spec)
    columns = list(metric_units(spec))[1:]
    rows = []
    for run in runs_:
        x = run.coordinates
        road = Road.from_class(x["road_class"], x["speed_kmh"] * KMH,
                               spec["settings"]["footprint"])
        c = float(rig.electrical_damping(x["R_load"]))
        values = {k: v for k, v in x.items() if k in model.parameter_names}
        result = stochastic_model.metrics(model, road=road, rig=rig, electrical_damping=c,
                                          **values).to_dict()
        rows.append({"electrical_damping": c, **{name: result.get(name) for name in columns}})
    return rows


_COMPUTE = {"control": _control, "stochastic": _stochastic, "harmonic": _harmonic,
            **{name: _vehicle for name in vehicle_models()}, MODEL_ANALYSIS: _model}


def schema(spec: dict):
    """The pyarrow schema of the dataset: run, grid columns, replicate, seed, metrics."""
    import pyarrow as pa
    params = ANALYSES[spec["analysis"]].parameters()
    columns = [pa.field("run", pa.int64())]
    for key in spec["grid"]:
        # a model file's parameters (not the analysis' own) are floats
        kind = pa.string() if key in params and params[key].kind == "choice" else pa.float64()
        columns.append(pa.field(key, kind))
    columns += [pa.field("replicate", pa.int64()), pa.field("seed", pa.int64())]
    columns += [pa.field(m, pa.float64()) for m in metric_units(spec)]
    return pa.schema(columns)


def compute_batch(spec: dict, batch: int):
    """The rows of task ``batch`` as a :class:`pyarrow.Table` (:func:`schema`)."""
    import pyarrow as pa
    runs_ = batch_runs(spec, batch)
    metrics = _COMPUTE[spec["analysis"]](spec, rig_of(spec), runs_)
    columns = {"run": [r.index for r in runs_]}
    for key in spec["grid"]:
        columns[key] = [r.coordinates[key] for r in runs_]
    columns["replicate"] = [r.replicate for r in runs_]
    columns["seed"] = [r.seed for r in runs_]
    for name in metric_units(spec):
        columns[name] = [_finite_or_nan(row[name]) for row in metrics]
    return pa.table(columns, schema=schema(spec))


def _finite_or_nan(value):
    """float(value); None (an infinite variance) and ±inf become NaN (a Parquet null-free
    float column)."""
    if value is None:
        return math.nan
    value = float(value)
    return value if math.isfinite(value) else math.nan


__all__ = ["METRICS", "check", "compute_batch", "field", "metric_units", "schema"]
