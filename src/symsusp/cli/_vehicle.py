"""``--model`` for the commands: the thesis rig (default), a shipped vehicle model with a
wheel (``quarter-car``: :func:`symsusp.models.vehicle_models`) or a model file.

The flags are those of the 1-DOF commands plus the vehicle's limits; a vehicle's default
road contact is a point (``--footprint 0``). The shipped models are discovered from what
``make derive`` generated; a vehicle model's closed forms are its registered fast paths
(``vehicle_metrics``, ``vehicle_optimum``: :data:`symsusp.models.FAST_PATHS`).
"""

from __future__ import annotations

from symsusp.cli import COUNT, DIMENSIONLESS, check, table_rows
from symsusp.core import limits
from symsusp.core.bounds import bounds_text
from symsusp.core.errors import InputError, did_you_mean, require_choice, require_range
from symsusp.core.names import DEFAULT_MODEL
from symsusp.core.output import emit
from symsusp.core.rig import ENVELOPE, Rig, load_rig
from symsusp.core.units import KMH_PER_MS

WEIGHTINGS = ("none", "thesis", "iso2631")
EXAMPLE_RIG = "examples/rigs/passenger_car.toml"

UNITS = {"rms_body_acceleration": "m/s²", "rms_suspension_travel": "m",
         "rms_tyre_deflection": "m", "rms_dynamic_tyre_load": "N", "tyre_load_ratio": "1",
         "E_zdot2": "m²/s²", "E_P": "W", "P_damper": "W", "c_opt": "N·s/m",
         "E_P_max": "W", "speed": "m/s", "footprint": "m", "k": "N/m", "c": "N·s/m"}
LABELS = {"model": ("model", ""), "road_class": ("ISO 8608 road class", ""),
          "speed": ("vehicle speed", "m/s"), "footprint": ("tyre footprint length W", "m"),
          "k": ("spring constant k", "N/m"), "c": ("electrical damping c", "N·s/m"),
          "rms_body_acceleration": ("RMS body acceleration", "m/s²"),
          "rms_suspension_travel": ("RMS suspension travel", "m"),
          "rms_tyre_deflection": ("RMS tyre deflection", "m"),
          "rms_dynamic_tyre_load": ("RMS dynamic tyre load", "N"),
          "tyre_load_ratio": ("RMS dynamic / static tyre load", DIMENSIONLESS),
          "E_zdot2": ("mean-square stroke velocity E[ż²]", "m²/s²"),
          "E_P": ("mean harvested power E_P", "W"),
          "P_damper": ("mean power dissipated in the damper", "W"),
          "c_opt": ("power-optimal damping c_opt at this k", "N·s/m"),
          "E_P_max": ("mean harvested power at c_opt", "W"),
          "travel_limit": ("RMS suspension travel limit", "m"),
          "tyre_load_limit": ("RMS dynamic / static tyre load limit", DIMENSIONLESS)}
"""Table labels and units of the quarter car's ``stochastic`` and ``optimize`` results."""


def add_model_option(parser, files: bool = False) -> None:
    more = (" or a model file (FILE.toml, derived on first use: see symsusp model derive; "
            "--rig then gives the machine)") if files else ""
    parser.add_argument("--model", default=DEFAULT_MODEL, metavar="MODEL",
                        help=f"{DEFAULT_MODEL} (the thesis' 1-DOF rig, default) or a "
                             "shipped vehicle with a wheel: quarter-car (needs "
                             "unsprung_mass and tyre_stiffness in --rig, e.g. "
                             f"{EXAMPLE_RIG}){more}")
    if files:
        parser.add_argument("--cache", metavar="DIR", default=None,
                            help="kernel cache of model files (default: $SYMSUSP_CACHE, "
                                 "else ~/.cache/symsusp)")


def is_model_file(args) -> bool:
    """Whether ``--model`` names a model file (TOML) rather than a shipped model."""
    from symsusp.models.spec import looks_like_file
    return looks_like_file(args.model)


def file_parameters(args, model) -> dict:
    """The model file's parameters that ``--param NAME=VALUE`` sets (SI units), each
    checked against the file's range; the damping and the machine's parameters are not
    among them (``--R-load``/``--c`` and ``--rig`` set those)."""
    import argparse

    from symsusp.cli import number
    from symsusp.models import MACHINE_PARAMETERS
    values = {}
    settable = [n for n in model.spec.parameters
                if n not in model.damping_names and n not in MACHINE_PARAMETERS]
    for text in getattr(args, "param", None) or ():
        name, sep, raw = str(text).partition("=")
        name = name.strip()
        if not sep or name not in settable:
            raise InputError(parameter="--param", value=text,
                             detail=f"is not NAME=VALUE with NAME one of {', '.join(settable)}"
                                    f"{did_you_mean(name, settable)}")
        try:
            value = number(raw.strip())
        except argparse.ArgumentTypeError:
            raise InputError(parameter=f"--param {name}", value=raw.strip(),
                             detail="is not a finite number") from None
        spec = model.spec.parameters[name]
        unit = "" if spec.unit in ("SI", "1") else spec.unit
        require_range(f"--param {name}", value, spec.range[0], spec.range[1], low_open=False,
                      unit=unit)
        values[name] = value
    return values


def design_values(args, model, rig) -> dict:
    """The model parameters that ``--param``, ``--k`` and ``--R-load`` or ``--c`` set, SI
    units."""
    values = file_parameters(args, model) if model.spec is not None else {}
    if args.k is not None:
        if "spring_constant" not in model.parameter_names:
            raise InputError(parameter="--k", value=args.k, detail="has no parameter "
                             f"spring_constant to set in the {model.title}")
        check("--k", args.k, ENVELOPE["spring_constant"])
        values["spring_constant"] = args.k
    if args.R_load is not None:
        check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
        values["electrical_damping"] = float(rig.electrical_damping(args.R_load))
    else:
        require_range("--c", args.c, 0.0, rig.maximum_damping, low_open=False,
                      unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
        values["electrical_damping"] = args.c
    return values


def run_model_file(args) -> None:
    """``symsusp stochastic --model FILE.toml``: the metrics of one design of a model file."""
    from symsusp.models import user
    from symsusp.stochastic import model as stochastic_model
    require_choice("--weighting", args.weighting, WEIGHTINGS)
    model = user.load(args.model, args.cache)
    rig = load_rig(args.rig)
    if args.footprint is None and model.uses_footprint:     # the low-pass it needs
        from symsusp.roads.iso8608 import DEFAULT_FOOTPRINT
        args.footprint = DEFAULT_FOOTPRINT
    road = _road(args)
    values = design_values(args, model, rig)
    result = stochastic_model.metrics(model, road=road, rig=rig, weighting=args.weighting,
                                      **values).to_dict()
    result = {"model": result.pop("model"), "model_file": str(args.model),
              "road_class": road_class_name(args), "speed": road.speed, **result}
    from symsusp.core import validity
    result.update(validity.rows(_model_validity(model, rig, road, values)))
    labels = dict(stochastic_model.units(model), model_file=("model file", ""),
                  road_class=LABELS["road_class"], speed=LABELS["speed"], **validity.LABELS)
    emit(result, args.json, table_rows(result, labels) + [validity.flag_row(result)])


def _model_validity(model, rig, road, values):
    """The validity of a model file's design (``values``: what the metrics were given):
    each damper is one machine of the rig's type, so the most loaded one (largest E[ż²],
    its power and travel) is checked."""
    from symsusp.core import validity
    params = model.design_parameters(rig, **values)
    zdot2 = {d: float(model.variance(d.stroke_velocity, road, **params)) for d in model.dampers}
    worst = max(zdot2, key=zdot2.get)
    c = float(params[worst.damping])
    return validity.stochastic_validity(
        rig, c, zdot2[worst], float(rig.harvesting_coefficient(c)) * zdot2[worst],
        travel_variance=float(model.variance(worst.stroke, road, **params)))


def vehicle_rig(args) -> Rig:
    """The rig file, which must describe a wheel (the default rig has none)."""
    rig = load_rig(args.rig)
    if rig.unsprung_mass <= 0 or rig.tyre_stiffness <= 0:
        raise InputError(parameter="--rig", value=args.rig or "(thesis Table 2.1)",
                         detail="has no wheel: --model quarter-car needs unsprung_mass > 0 "
                                f"and tyre_stiffness > 0 (see {EXAMPLE_RIG})")
    return rig


def _road(args):
    from symsusp.cli.stochastic import road_class
    from symsusp.stochastic.analysis import Road
    name = road_class("--class", args.road_class)
    check("--speed-kmh", args.speed_kmh, limits.SPEED, KMH_PER_MS, "km/h")
    footprint = 0.0 if args.footprint is None else args.footprint
    if footprint != 0:
        check("--footprint", footprint, limits.FOOTPRINT)
    if getattr(args, "waviness", 2.0) != 2.0:
        raise InputError(parameter="--waviness", value=args.waviness,
                         detail="is outside the closed-form range [2, 2]")
    return Road.from_class(name, args.speed_kmh / KMH_PER_MS, footprint,
                           getattr(args, "class_level", "mean"))


def run_stochastic(args) -> None:
    """``symsusp stochastic --model VEHICLE``: the metrics of one design."""
    model = vehicle_model(args)
    require_choice("--weighting", args.weighting, WEIGHTINGS)
    road = _road(args)
    rig = vehicle_rig(args)
    k = rig.spring_constant if args.k is None else args.k
    check("--k", k, ENVELOPE["spring_constant"])
    if args.R_load is not None:
        check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
        c = float(rig.electrical_damping(args.R_load))
    else:
        require_range("--c", args.c, 0.0, rig.maximum_damping, low_open=False,
                      unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
        c = args.c
    result = {"model": args.model, "road_class": road_class_name(args),
              "speed": road.speed, "footprint": road.footprint, "k": k, "c": c}
    metrics = model.fast_path("vehicle_metrics")
    result.update(metrics(rig, road, k, c, weighting=args.weighting).to_dict())
    from symsusp.core import validity
    tyre = result["rms_dynamic_tyre_load"]
    result.update(validity.rows(validity.stochastic_validity(
        rig, c, result["E_zdot2"], result["E_P"],
        travel_variance=result["rms_suspension_travel"] ** 2,
        tyre_load_variance=None if tyre is None else tyre**2,
        static_load=model.fast_path("static_tyre_load")(rig))))
    emit(result, args.json, table_rows(result, {**LABELS, **validity.LABELS})
         + [validity.flag_row(result)])


def road_class_name(args) -> str:
    from symsusp.cli.stochastic import road_class
    return road_class("--class", args.road_class)


def run_optimize(args) -> None:
    """``symsusp optimize stochastic --model VEHICLE``: comfort and power optima."""
    require_choice("--weighting", args.weighting, WEIGHTINGS)
    if args.road_class is None or args.speed_kmh is None:
        raise InputError(parameter="--class", value=args.road_class,
                         detail=f"and --speed-kmh are required with --model {args.model}")
    road = _road(args)
    rig = vehicle_rig(args)
    require_range("--travel-limit", args.travel_limit, 0.0, 10.0, unit="m")
    require_range("--tyre-load-limit", args.tyre_load_limit, 0.0, 10.0)
    k_range = tuple(args.k_range) if args.k_range else None
    if k_range:
        for value in k_range:
            check("--k-range", value, ENVELOPE["spring_constant"])
        require_range("--k-range HIGH", k_range[1], k_range[0], float("inf"), high_open=True,
                      unit="N/m (above LOW)")
    optimize = vehicle_model(args).fast_path("vehicle_optimum")
    opt = optimize(rig, road, args.travel_limit, args.tyre_load_limit, k_range,
                   weighting=args.weighting)
    result = {"model": args.model, "road_class": road_class_name(args),
              "speed": road.speed, "footprint": road.footprint,
              "travel_limit": opt.travel_limit, "tyre_load_limit": opt.tyre_load_limit}
    rows = table_rows(result, LABELS)
    for goal in ("comfort", "power"):
        design = getattr(opt, goal)
        if design is None:
            result[goal] = None
            rows.append((f"{goal} optimum", "none (no design meets the limits)", ""))
            continue
        result[goal] = {"k": design.k, "c": design.c, **design.metrics.to_dict(),
                        "on_bounds": list(design.on_bounds)}
        rows += [(f"{goal} optimum: {LABELS[key][0]}", result[goal][key], LABELS[key][1])
                 for key in ("k", "c", "rms_body_acceleration", "tyre_load_ratio", "E_P")]
        rows.append((f"{goal} optimum on the search box's edge or a limit",
                     bounds_text(design.on_bounds), ""))
    result["pareto"] = [dict(zip(("k", "c", "rms_body_acceleration", "tyre_load_ratio",
                                  "E_P"), row)) for row in opt.pareto]
    rows.append(("Pareto-optimal designs", len(opt.pareto), COUNT))
    emit(result, args.json, rows)


def is_vehicle(args) -> bool:
    """Whether ``--model`` names a shipped vehicle model (one with a wheel) rather than
    the thesis rig; a model file or an unknown name is refused."""
    from symsusp.models import command_models, vehicle_models
    if is_model_file(args):
        raise InputError(parameter="--model", value=args.model,
                         detail="is a model file: model files work with `symsusp "
                                "stochastic`, `harmonic`, `road analyze` and `trip` for now "
                                f"(here: {', '.join(command_models())})")
    require_choice("--model", args.model, command_models())
    return args.model in vehicle_models()


def vehicle_model(args):
    """The :class:`~symsusp.models.Model` of a vehicle ``--model``."""
    from symsusp.models import get_model
    return get_model(args.model)
