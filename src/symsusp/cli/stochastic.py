"""``symsusp stochastic``, ``optimize stochastic``, ``chart stochastic`` and ``road``.

km/h only here at the edge; everything below is SI.
"""

from __future__ import annotations

import math

from symsusp.cli import (COUNT, _vehicle, check, common_options, flag_aliases,
                         number, table_rows)
from symsusp.core import limits
from symsusp.core.errors import InputError, require_choice, require_integer, require_range
from symsusp.core.output import (FIGURE_FORMATS, atomic_path, check_output_path, emit,
                                 progress)
from symsusp.core.rig import ENVELOPE, load_rig

UNITS = {"rms_a": "m/s²", "E_a2": "m²/s⁴", "E_zdot2": "m²/s²", "E_P": "W",
         "rms_relative_displacement": "m", "c_opt": "N·s/m", "R_load_opt": "Ω",
         "E_P_max": "W"}
LABELS = {"road_class": ("ISO 8608 road class", ""), "speed": ("vehicle speed", "m/s"),
          "footprint": ("tyre footprint length W", "m"), "k": ("spring constant k", "N/m"),
          "c": ("electrical damping c", "N·s/m"),
          "rms_a": ("RMS acceleration (weighted)", "m/s²"),
          "E_a2": ("mean-square acceleration E[a²] (weighted)", "m²/s⁴"),
          "E_zdot2": ("mean-square stroke velocity E[ż²]", "m²/s²"),
          "E_P": ("mean harvested power E_P", "W"),
          "rms_relative_displacement": ("RMS stroke (rattle space)", "m"),
          "c_opt": ("power-optimal damping c_opt at this k", "N·s/m"),
          "R_load_opt": ("load resistance realising c_opt", "Ω"),
          "E_P_max": ("mean harvested power at c_opt", "W")}
"""Table labels and units of ``symsusp stochastic`` (the keys of its ``--json``)."""
CLASSES = "ABCDEFGH"
KMH = 3.6    # km/h per m/s
_ALIASES = dict(speed=("speed_kmh", KMH, "km/h"), footprint="footprint", waviness="waviness",
                spring_constant="k", electrical_damping="c", load_resistance="R_load",
                duration="duration", sample_rate="sample_rate", seed="seed")


def _road_options(p, need_class=True):
    if need_class:
        p.add_argument("--class", dest="road_class", required=True, metavar="A-H",
                       help="ISO 8608 road class")
        p.add_argument("--speed-kmh", dest="speed_kmh", type=number, required=True,
                       metavar="KMH", help="vehicle speed, km/h (0 to 360)")
    p.add_argument("--class-level", dest="class_level", default="mean", metavar="NAME",
                   help="G_d(n0) of the class: mean (geometric, default), lower or upper")
    p.add_argument("--footprint", type=number, default=None, metavar="M",
                   help="tire footprint length W, m (default 0.1)")
    p.add_argument("--waviness", type=number, default=2.0, metavar="NUMBER",
                   help="ISO 8608 waviness (closed forms need 2)")


def register(commands, optimize, chart):
    p = commands.add_parser("stochastic", help="comfort, power and rattle space on an ISO 8608 "
                            "road (thesis Ch. 4, closed forms)")
    _road_options(p)
    design_options(p)
    p.add_argument("--weighting", default="thesis", metavar="NAME",
                   help="thesis (eq. 49), iso2631 (W_k) or none (quarter car)")
    _vehicle.add_model_option(p, files=True)
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter of a model file (--model FILE.toml), SI units, within "
                        "the file's range; repeatable (e.g. --param seat_mass=90)")
    common_options(p)
    flag_aliases(p, **_ALIASES)
    p.set_defaults(func=run_stochastic)

    o = optimize.add_parser("stochastic", help="global comfort/power optima and Pareto set "
                            "over (k, c) for a driving situation of Table 4.1")
    _situation_options(o, required=False)
    o.add_argument("--weighting", default="thesis", metavar="NAME",
                   help="thesis or iso2631 (none: quarter car)")
    _vehicle.add_model_option(o)
    o.add_argument("--class", dest="road_class", default=None, metavar="A-H",
                   help="ISO 8608 road class (--model quarter-car)")
    o.add_argument("--speed-kmh", dest="speed_kmh", type=number, default=None, metavar="KMH",
                   help="vehicle speed, km/h (--model quarter-car)")
    o.add_argument("--travel-limit", dest="travel_limit", type=number, default=0.05,
                   metavar="M", help="RMS suspension travel limit, m (quarter car; 0.05)")
    o.add_argument("--tyre-load-limit", dest="tyre_load_limit", type=number, default=1 / 3,
                   metavar="RATIO", help="RMS dynamic / static tyre load limit (quarter car; "
                                         "1/3)")
    common_options(o)
    flag_aliases(o, **_ALIASES)
    o.set_defaults(func=run_optimize)

    c = chart.add_parser("stochastic", help="design chart of Fig. 4.1 for a situation")
    _situation_options(c)
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.svg, .png, .pdf)")
    common_options(c)
    flag_aliases(c, **_ALIASES)
    c.set_defaults(func=run_chart)


def _situation_options(p, required=True):
    p.add_argument("--situation", required=required, metavar="NAME",
                   help="highway-1, highway-2, city or off-road (Table 4.1)")
    p.add_argument("--footprint", type=number, default=None, metavar="M",
                   help="tire footprint length W, m (default 0.1)")
    p.add_argument("--k-range", dest="k_range", type=number, nargs=2, default=None,
                   metavar=("LOW", "HIGH"), help="spring constants, N/m (default: rig)")
    p.add_argument("--R-range", dest="R_range", type=number, nargs=2, default=None,
                   metavar=("LOW", "HIGH"), help="load resistances, Ω (default 5 640)")


def design_options(p, spring="spring constant k"):
    """``--k`` and one of ``--R-load`` / ``--c``: the design of a road command."""
    p.add_argument("--k", type=number, default=None, metavar="N_PER_M",
                   help=f"{spring}, N/m (default: the rig's)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--R-load", dest="R_load", type=number, metavar="OHM",
                   help="load resistance R_load, Ω (≥ 0)")
    g.add_argument("--c", dest="c", type=number, metavar="NS_PER_M",
                   help="electrical damping c, N·s/m (c_eq = c_f + c)")


def check_design_flags(args) -> None:
    """``--k`` in the rig envelope, ``--R-load`` ≥ 0 (before any work)."""
    if args.k is not None:
        check("--k", args.k, ENVELOPE["spring_constant"])
    if args.R_load is not None:
        check("--R-load", args.R_load, limits.LOAD_RESISTANCE)


def design_from_args(args, rig) -> tuple[float, float]:
    """(k, c) of ``--k`` (default the rig's) and ``--R-load`` or ``--c`` (N/m, N·s/m)."""
    k = rig.spring_constant if args.k is None else args.k
    if args.R_load is not None:
        return k, float(rig.electrical_damping(args.R_load))
    require_range("--c", args.c, 0.0, rig.maximum_damping,
                  unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
    return k, args.c


def road_class(flag: str, text: str) -> str:
    """An ISO 8608 class letter from the command line (``c`` or ``C``), upper case."""
    name = str(text).strip().upper()
    require_choice(flag, name if name in CLASSES else text, tuple(CLASSES))
    return name


def _check_road_flags(args):
    from symsusp.roads import iso8608 as road_mod
    road_class("--class", args.road_class)
    require_choice("--class-level", args.class_level, road_mod.CLASS_LEVELS)
    check("--speed-kmh", args.speed_kmh, limits.SPEED, KMH, "km/h")
    if args.footprint is not None:
        check("--footprint", args.footprint, limits.FOOTPRINT)
    require_range("--waviness", args.waviness, 0.0, 10.0)


def _road_from_args(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import Road
    _check_road_flags(args)
    footprint = road_mod.DEFAULT_FOOTPRINT if args.footprint is None else args.footprint
    return Road.from_class(road_class("--class", args.road_class), args.speed_kmh / KMH,
                           footprint, args.class_level, args.waviness)


def run_stochastic(args):
    if _vehicle.is_model_file(args):
        return _vehicle.run_model_file(args)
    if args.param:
        raise InputError(parameter="--param", value=args.param[0],
                         detail="sets a parameter of a model file (--model FILE.toml); a "
                                "shipped model takes its vehicle from --rig")
    if _vehicle.is_vehicle(args):
        return _vehicle.run_stochastic(args)
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import summary
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    _check_road_flags(args)
    if args.waviness != 2.0:
        raise InputError(parameter="--waviness", value=args.waviness,
                         detail="is outside the closed-form range [2, 2] (the spectrum is "
                                "not rational); use `symsusp road` and a time-domain "
                                "simulation")
    check_design_flags(args)
    road = _road_from_args(args)
    rig = load_rig(args.rig)
    k, c = design_from_args(args, rig)
    result = {"road_class": road_class("--class", args.road_class),
              "speed": road.speed, "footprint": road.footprint, "k": k, "c": c}
    result.update(summary(rig, road, k, c, weighting=args.weighting).to_dict())
    from symsusp.core import validity
    result.update(validity.rows(validity.stochastic_validity(
        rig, c, result["E_zdot2"], result["E_P"],
        travel_variance=result["rms_relative_displacement"] ** 2)))
    emit(result, args.json, table_rows(result, {**LABELS, **validity.LABELS})
         + [validity.flag_row(result)])


def _situation_from_args(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import situation
    sit = situation(args.situation)
    footprint = road_mod.DEFAULT_FOOTPRINT if args.footprint is None else args.footprint
    check("--footprint", footprint, limits.FOOTPRINT)
    return sit, sit.road(footprint)


def _ranges(args, rig):
    from symsusp.stochastic.analysis import DEFAULT_LOAD_RANGE, damping_range
    k_range = None
    if args.k_range is not None:
        lo, hi = args.k_range
        check("--k-range LOW", lo, ENVELOPE["spring_constant"])
        check("--k-range HIGH", hi, ENVELOPE["spring_constant"])
        require_range("--k-range HIGH", hi, lo, math.inf, high_open=True,
                      unit="N/m (above LOW)")
        k_range = (lo, hi)
    r_range = DEFAULT_LOAD_RANGE
    if args.R_range is not None:
        lo, hi = args.R_range
        check("--R-range LOW", lo, limits.LOAD_RESISTANCE)
        check("--R-range HIGH", hi, limits.LOAD_RESISTANCE)
        require_range("--R-range HIGH", hi, lo, math.inf, high_open=True, unit="Ω (above LOW)")
        r_range = (lo, hi)
    return k_range, damping_range(rig, r_range)


def run_optimize(args):
    if _vehicle.is_vehicle(args):
        return _vehicle.run_optimize(args)
    if args.situation is None:
        raise InputError(parameter="--situation", value=None,
                         detail="is required for --model rig (highway-1, highway-2, city or "
                                "off-road)")
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import optimize
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    sit, road = _situation_from_args(args)
    rig = load_rig(args.rig)
    k_range, c_range = _ranges(args, rig)
    result = optimize(rig, road, k_range, c_range, weighting=args.weighting)
    result = {"situation": sit.key, "road_class": sit.road_class, "speed": road.speed,
              "footprint": road.footprint, **result.to_dict()}
    rows = [("driving situation (Table 4.1)", sit.title, "")]
    rows += [(f"comfort optimum: {LABELS[key][0]}", result["comfort"][key], LABELS[key][1])
             for key in ("k", "c", "rms_a")]
    rows += [(f"power optimum: {LABELS[key][0]}", result["power"][key], LABELS[key][1])
             for key in ("k", "c", "E_P")]
    from symsusp.core.bounds import bounds_text
    rows += [(f"{goal} optimum on the search box's edge", bounds_text(result[goal]["on_bounds"]),
              "") for goal in ("comfort", "power")]
    rows.append(("Pareto-optimal designs", len(result["pareto"]), COUNT))
    emit(result, args.json, rows)


def run_chart(args):
    from symsusp.plotting.stochastic import design_chart
    check_output_path(args.out, "--out", FIGURE_FORMATS)
    sit, road = _situation_from_args(args)
    rig = load_rig(args.rig)
    k_range, c_range = _ranges(args, rig)
    progress(f"chart {sit.key} -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        design_chart(rig, sit, road, tmp, k_range=k_range, c_range=c_range)
    emit({"out": str(args.out), "situation": sit.key}, args.json,
         [("figure written to", str(args.out), ""), ("driving situation", sit.title, "")])


def check_time_road_flags(args):
    """Checks of ``symsusp road`` (a road in time) before any work, in the user's units.

    ``args`` has ``out``, ``road_class``, ``class_level``, ``speed_kmh``, ``footprint``,
    ``waviness``, ``duration`` (s), ``sample_rate`` (Hz) and ``seed``: the output path is
    writable, every value in its physical range, the seed a non-negative integer and
    duration × sample rate within :data:`symsusp.core.limits.ROAD_SAMPLES`.
    """
    check_output_path(args.out, "--out")
    _check_road_flags(args)
    check("--duration", args.duration, limits.DURATION)
    check("--sample-rate", args.sample_rate, limits.SAMPLE_RATE)
    require_integer("--seed", args.seed, limits.SEED.low, limits.SEED.high)
    samples = args.duration * args.sample_rate
    limits.require_size("--duration", args.duration, samples, limits.ROAD_SAMPLES,
                        f"samples at --sample-rate {args.sample_rate:g} Hz",
                        "generate several shorter records (different --seed values) or "
                        "lower --sample-rate", unit="s")
