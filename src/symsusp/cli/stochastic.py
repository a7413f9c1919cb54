"""``symsusp stochastic``, ``optimize stochastic``, ``chart stochastic`` and ``road``.

km/h only here at the edge; everything below is SI.
"""

from __future__ import annotations

import math

from symsusp.cli import common_options, number
from symsusp.core.errors import InputError, require_choice, require_positive, require_range
from symsusp.core.output import atomic_path, emit, progress
from symsusp.core.rig import load_rig

UNITS = {"rms_a": "m/s²", "E_a2": "m²/s⁴", "E_zdot2": "m²/s²", "E_P": "W",
         "rms_relative_displacement": "m", "c_opt": "N·s/m", "R_load_opt": "Ω",
         "E_P_max": "W"}
CLASSES = "ABCDEFGH"


def _road_options(p, need_class=True):
    if need_class:
        p.add_argument("--class", dest="road_class", required=True, metavar="A-H",
                       help="ISO 8608 road class")
        p.add_argument("--speed-kmh", dest="speed_kmh", type=number, required=True,
                       metavar="KMH", help="vehicle speed, km/h (> 0)")
    p.add_argument("--class-level", dest="class_level", default="mean",
                   help="G_d(n0) of the class: mean (geometric, default), lower or upper")
    p.add_argument("--footprint", type=number, default=None, metavar="M",
                   help="tire footprint length W, m (default 0.1)")
    p.add_argument("--waviness", type=number, default=2.0, metavar="W",
                   help="ISO 8608 waviness (closed forms need 2)")


def register(commands, optimize, chart):
    p = commands.add_parser("stochastic", help="comfort, power and rattle space on an ISO 8608 "
                            "road (thesis Ch. 4, closed forms)")
    _road_options(p)
    p.add_argument("--k", type=number, default=None, metavar="N/M",
                   help="spring constant k, N/m (default: the rig's)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--R-load", dest="R_load", type=number, metavar="OHM",
                   help="load resistance R_load, Ω (≥ 0)")
    g.add_argument("--c", dest="c", type=number, metavar="NS/M",
                   help="electrical damping c, N·s/m (c_eq = c_f + c)")
    p.add_argument("--weighting", default="thesis", help="thesis (eq. 49) or iso2631 (W_k)")
    common_options(p)
    p.set_defaults(func=run_stochastic)

    o = optimize.add_parser("stochastic", help="global comfort/power optima and Pareto set "
                            "over (k, c) for a driving situation of Table 4.1")
    _situation_options(o)
    o.add_argument("--weighting", default="thesis", help="thesis or iso2631")
    common_options(o)
    o.set_defaults(func=run_optimize)

    c = chart.add_parser("stochastic", help="design chart of Fig. 4.1 for a situation")
    _situation_options(c)
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.svg, .png, .pdf)")
    common_options(c)
    c.set_defaults(func=run_chart)

    r = commands.add_parser("road", help="generate an ISO 8608 road profile in time (CSV)")
    _road_options(r)
    r.add_argument("--duration", type=number, default=60.0, metavar="S", help="seconds (> 0)")
    r.add_argument("--seed", type=int, default=1, help="random seed")
    r.add_argument("--sample-rate", dest="sample_rate", type=number, default=1000.0,
                   metavar="HZ", help="samples per second")
    r.add_argument("--method", default="harmonic",
                   help="harmonic (random-phase superposition, any waviness) or white-noise "
                        "(eq. 72, w = 2)")
    r.add_argument("--out", required=True, metavar="FILE.csv", help="output CSV file")
    common_options(r, rig=False)
    r.set_defaults(func=run_road)


def _situation_options(p):
    p.add_argument("--situation", required=True,
                   help="highway-1, highway-2, city or off-road (Table 4.1)")
    p.add_argument("--footprint", type=number, default=None, metavar="M",
                   help="tire footprint length W, m (default 0.1)")
    p.add_argument("--k-range", dest="k_range", type=number, nargs=2, default=None,
                   metavar=("LOW", "HIGH"), help="spring constants, N/m (default: rig)")
    p.add_argument("--R-range", dest="R_range", type=number, nargs=2, default=None,
                   metavar=("LOW", "HIGH"), help="load resistances, Ω (default 5 640)")


def _road_from_args(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import Road
    name = str(args.road_class).upper()
    require_choice("--class", name if name in CLASSES else args.road_class, tuple(CLASSES))
    require_choice("--class-level", args.class_level, road_mod.CLASS_LEVELS)
    require_positive("--speed-kmh", args.speed_kmh, "km/h")
    footprint = road_mod.DEFAULT_FOOTPRINT if args.footprint is None else args.footprint
    require_positive("--footprint", footprint, "m")
    require_range("--waviness", args.waviness, 0.0, 10.0)
    return Road.from_class(name, args.speed_kmh / 3.6, footprint, args.class_level,
                           args.waviness)


def run_stochastic(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import summary
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    road = _road_from_args(args)
    if road.waviness != 2.0:
        raise InputError(f"--waviness = {road.waviness:g} is outside the closed-form range "
                         "[2, 2] (the spectrum is not rational); use `symsusp road` and a "
                         "time-domain simulation")
    rig = load_rig(args.rig)
    k = rig.spring_constant if args.k is None else args.k
    if args.R_load is not None:
        require_range("--R-load", args.R_load, 0.0, math.inf, low_open=False, high_open=True,
                      unit="Ω")
        c = float(rig.electrical_damping(args.R_load))
    else:
        c = args.c
    result = {"road_class": args.road_class.upper(),
              "speed": road.speed, "footprint": road.footprint, "k": k, "c": c}
    result.update(summary(rig, road, k, c, weighting=args.weighting))
    units = dict(UNITS, speed="m/s", footprint="m", k="N/m", c="N·s/m")
    emit(result, args.json, [(key, v, units.get(key, "")) for key, v in result.items()])


def _situation_from_args(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import situation
    sit = situation(args.situation)
    footprint = road_mod.DEFAULT_FOOTPRINT if args.footprint is None else args.footprint
    require_positive("--footprint", footprint, "m")
    return sit, sit.road(footprint)


def _ranges(args, rig):
    from symsusp.stochastic.analysis import DEFAULT_LOAD_RANGE, damping_range
    k_range = None
    if args.k_range is not None:
        lo, hi = args.k_range
        require_positive("--k-range LOW", lo, "N/m")
        require_range("--k-range HIGH", hi, lo, math.inf, unit="N/m")
        k_range = (lo, hi)
    r_range = DEFAULT_LOAD_RANGE
    if args.R_range is not None:
        lo, hi = args.R_range
        require_range("--R-range LOW", lo, 0.0, math.inf, low_open=False, high_open=True,
                      unit="Ω")
        require_range("--R-range HIGH", hi, lo, math.inf, unit="Ω")
        r_range = (lo, hi)
    return k_range, damping_range(rig, r_range)


def run_optimize(args):
    from symsusp.roads import iso8608 as road_mod
    from symsusp.stochastic.analysis import optimize
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    sit, road = _situation_from_args(args)
    rig = load_rig(args.rig)
    k_range, c_range = _ranges(args, rig)
    result = optimize(rig, road, k_range, c_range, weighting=args.weighting)
    result = {"situation": sit.key, "road_class": sit.road_class, "speed": road.speed,
              "footprint": road.footprint, **result}
    rows = [("situation", sit.title, ""), ("comfort k", result["comfort"]["k"], "N/m"),
            ("comfort c", result["comfort"]["c"], "N·s/m"),
            ("comfort rms_a", result["comfort"]["rms_a"], "m/s²"),
            ("power k", result["power"]["k"], "N/m"), ("power c", result["power"]["c"], "N·s/m"),
            ("power E_P", result["power"]["E_P"], "W"),
            ("pareto points", len(result["pareto"]), "")]
    emit(result, args.json, rows)


def run_chart(args):
    from symsusp.plotting.stochastic import design_chart
    sit, road = _situation_from_args(args)
    rig = load_rig(args.rig)
    k_range, c_range = _ranges(args, rig)
    progress(f"chart {sit.key} -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        design_chart(rig, sit, road, tmp, k_range=k_range, c_range=c_range)
    emit({"out": str(args.out), "situation": sit.key}, args.json)


def run_road(args):
    import numpy as np

    from symsusp.roads import iso8608 as road_mod
    require_choice("--method", args.method, ("harmonic", "white-noise"))
    road = _road_from_args(args)
    require_positive("--duration", args.duration, "s")
    require_positive("--sample-rate", args.sample_rate, "Hz")
    if args.method == "white-noise":
        if road.waviness != 2.0:
            raise InputError(f"--waviness = {road.waviness:g} is outside the range [2, 2] of "
                             "the white-noise method; use --method harmonic")
        t, y, v = road_mod.white_noise_profile(road.speed, road.roughness, args.duration,
                                               args.sample_rate, args.seed)
    else:
        t, y, v = road_mod.harmonic_profile(road.speed, road.roughness, args.duration,
                                            args.sample_rate, args.seed, road.waviness)
    with atomic_path(args.out) as tmp:
        np.savetxt(tmp, np.column_stack([t, y, v]), delimiter=",", fmt="%.9g",
                   header="time_s,displacement_m,velocity_m_per_s", comments="")
    emit({"out": str(args.out), "samples": int(t.size), "rms_displacement": float(np.std(y)),
          "rms_velocity": float(np.std(v))}, args.json)
