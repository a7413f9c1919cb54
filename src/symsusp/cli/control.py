"""``symsusp control`` and ``symsusp chart control``: Ch. 6 control strategies."""

from __future__ import annotations

import math
from pathlib import Path

from symsusp.cli import common_options, number
from symsusp.core.errors import InputError, require_choice, require_range
from symsusp.core.output import atomic_path, emit, progress
from symsusp.core.rig import load_rig

EXCITATIONS = ("bump", "harmonic", "chirp", "road")
FORMATS = ("png", "svg", "pdf")


def _options(p):
    from symsusp.control.laws import STRATEGIES
    p.add_argument("--excitation", required=True, metavar="NAME",
                   help="bump | harmonic (2-9 Hz frequency response) | chirp | road")
    p.add_argument("--strategy", default="all", metavar="NAME",
                   help="all | " + " | ".join(STRATEGIES))
    p.add_argument("--R-load", dest="R_load", type=number, default=40.0, metavar="OHM",
                   help="load resistance setting c = c_sky = c_max = c(R_load), Ω (40)")
    p.add_argument("--c-sky", dest="c_sky", type=number, metavar="NS_PER_M",
                   help="skyhook damping c_sky, N·s/m (default c(R_load))")
    p.add_argument("--c-min", dest="c_min", type=number, default=0.0, metavar="NS_PER_M",
                   help="minimum damping c_min, N·s/m (0)")
    p.add_argument("--c-max", dest="c_max", type=number, metavar="NS_PER_M",
                   help="maximum damping c_max, N·s/m (default c_sky)")
    p.add_argument("--battery-wh", dest="battery_wh", type=number, default=24000.0,
                   metavar="WH", help="self-powered battery capacity, W·h (24000)")
    p.add_argument("--initial-energy-j", dest="initial_energy_j", type=number, default=0.0,
                   metavar="J", help="energy stored at t = 0, J (0)")
    p.add_argument("--duration", type=number, metavar="S",
                   help="simulated time, s (bump 0.5, chirp 70, road 10, harmonic 6)")
    p.add_argument("--time-step", dest="time_step", type=number, default=1e-3, metavar="S",
                   help="controller period, s (1e-3)")
    p.add_argument("--bump-width-mm", dest="bump_width_mm", type=number, default=350.0,
                   metavar="MM", help="speed-hump width, mm (350)")
    p.add_argument("--bump-height-mm", dest="bump_height_mm", type=number, default=50.0,
                   metavar="MM", help="speed-hump height, mm (50)")
    p.add_argument("--speed-kmh", dest="speed_kmh", type=number, metavar="KMH",
                   help="vehicle speed, km/h (bump 12.6, road 36)")
    p.add_argument("--road-class", dest="road_class", default="C", metavar="A-H",
                   help="ISO 8608 road class (C)")
    p.add_argument("--seed", type=int, default=8608, help="random-road seed (8608)")
    common_options(p)


def register(commands, optimize, chart):
    p = commands.add_parser("control", help="control strategies, self-powered skyhook and "
                            "energy ledger (thesis Ch. 6)")
    _options(p)
    p.set_defaults(func=run)
    c = chart.add_parser("control", help="Ch. 6 figure: accelerations (bump, chirp, road) "
                         "or transmissibility (harmonic)")
    _options(c)
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.png/.svg/.pdf)")
    c.set_defaults(func=run_chart)


def _setup(args):
    from symsusp.control import runs as control
    from symsusp.control.laws import STRATEGIES, WH
    require_choice("--excitation", args.excitation, EXCITATIONS)
    if args.strategy != "all":
        require_choice("--strategy", args.strategy, ("all",) + STRATEGIES)
    strategies = list(STRATEGIES) if args.strategy == "all" else [args.strategy]
    require_range("--time-step", args.time_step, 0.0, 0.01, unit="s")
    if args.battery_wh <= 0:
        raise InputError(f"--battery-wh = {args.battery_wh:g} W·h is outside the allowed "
                         "range (0, inf) W·h")
    if args.c_sky is not None and args.c_sky < 0:
        raise InputError(f"--c-sky = {args.c_sky:g} N·s/m is outside the allowed range "
                         "[0, inf) N·s/m")
    rig = load_rig(args.rig)
    params = control.control_parameters(
        rig, load_resistance=args.R_load, skyhook_damping=args.c_sky,
        minimum_damping=args.c_min, maximum_damping=args.c_max,
        battery_capacity=args.battery_wh * WH, initial_energy=args.initial_energy_j)
    kw = {}
    if args.duration is not None:
        if args.duration <= 0:
            raise InputError(f"--duration = {args.duration:g} s is an excitation of zero "
                             "length; allowed range (0, inf) s")
        kw["duration"] = args.duration
    if args.excitation == "bump":
        kw.update(width=args.bump_width_mm * 1e-3, height=args.bump_height_mm * 1e-3)
        if args.speed_kmh is not None:
            kw["speed"] = args.speed_kmh / 3.6
    elif args.excitation == "road":
        kw.update(road_class=args.road_class, seed=args.seed)
        if args.speed_kmh is not None:
            kw["speed"] = args.speed_kmh / 3.6
    if args.excitation != "harmonic":
        control.excitation(args.excitation, **kw)      # validate before any work
    return rig, params, strategies, kw


def control_result(rig, params, strategies, excitation_name, kw, time_step) -> dict:
    """The ``symsusp control --json`` contract (SI units)."""
    from symsusp.control import runs as control
    out = {"excitation": excitation_name, "parameters": {
        "c": params.passive_damping, "c_sky": params.skyhook_damping,
        "c_min": params.minimum_damping, "c_max": params.maximum_damping,
        "battery_capacity_j": params.battery_capacity,
        "initial_energy_j": params.initial_energy, "time_step": time_step},
        "strategies": {}}
    if excitation_name == "harmonic":
        resp = control.frequency_response(rig, strategies, params, time_step=time_step,
                                          **({"duration": kw["duration"]}
                                             if "duration" in kw else {}))
        F = resp["frequencies"].size
        out["frequencies"] = resp["frequencies"]
        for i, s in enumerate(strategies):
            members = resp["results"][i * F:(i + 1) * F]
            summ = [m.metrics for m in members]
            out["strategies"][s] = {
                "peak_acceleration": [float(v) for v in resp["peak"][i]],
                "rms_acceleration": math.sqrt(sum(m.mean_square_acceleration
                                                  for m in members) / F),
                "energy_generated": sum(x["energy_generated"] for x in summ),
                "energy_consumed": sum(x["energy_consumed"] for x in summ),
                "energy_stored_min": min(x["energy_stored_min"] for x in summ),
                "energy_balance_error": max(x["energy_balance_error"] for x in summ),
                "transmissibility": [float(v) for v in resp["transmissibility"][i]],
                "rms_transmissibility": float(resp["rms_transmissibility"][i]),
            }
        return out
    exc = control.excitation(excitation_name, **kw)
    out["excitation_parameters"] = exc.describe()
    for r in control.simulate_strategies(rig, strategies, [exc], params, time_step=time_step):
        out["strategies"][r.strategy] = r.metrics
    return out


def run(args):
    rig, params, strategies, kw = _setup(args)
    progress(f"control: {args.excitation}, {len(strategies)} strategies", args.quiet)
    result = control_result(rig, params, strategies, args.excitation, kw, args.time_step)
    rows = []
    for s, v in result["strategies"].items():
        peaks = ", ".join(f"{p:.3g}" for p in v["peak_acceleration"][:3])
        rows.append((s, f"peak [{peaks}] rms {v['rms_acceleration']:.4g} m/s², generated "
                     f"{v['energy_generated']:.4g} J, consumed {v['energy_consumed']:.4g} J, "
                     f"ledger error {v['energy_balance_error']:.1e}", ""))
    emit(result, args.json, rows)


def run_chart(args):
    from symsusp.plotting.control import control_chart
    ext = Path(args.out).suffix.lower().lstrip(".")
    if ext not in FORMATS:
        raise InputError(f"--out {args.out!r}: extension {('.' + ext) if ext else '(none)'} "
                         "is not one of .png, .svg, .pdf")
    rig, params, strategies, kw = _setup(args)
    progress(f"chart control: {args.excitation} -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        control_chart(args.excitation, rig, params, strategies, tmp, excitation_kwargs=kw,
                      time_step=args.time_step)
    emit({"out": str(args.out), "excitation": args.excitation}, args.json)
