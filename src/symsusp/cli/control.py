"""``symsusp control`` and ``symsusp chart control``: Ch. 6 control strategies."""

from __future__ import annotations

import math

from symsusp.cli import (COUNT, DIMENSIONLESS, _vehicle, check, common_options,
                         flag_aliases, number)
from symsusp.core import limits
from symsusp.core.errors import require_choice, require_integer, require_range
from symsusp.core.output import FIGURE_FORMATS, atomic_path, check_output_path, emit, progress
from symsusp.core.rig import load_rig

EXCITATIONS = ("bump", "harmonic", "chirp", "road")
DEFAULT_DURATIONS = {"bump": 0.5, "harmonic": 6.0, "chirp": 70.0, "road": 10.0}
"""Simulated time of each excitation when ``--duration`` is not given, s."""
KMH, WH = 3.6, 3600.0       # km/h per m/s, J per W·h
TIME_STEP = limits.Interval(0.0, 0.01, "s", note="controller period")
BUMP_WIDTH = limits.Interval(1e-3, 10.0, "m", low_open=False, note="speed-hump length")
_ALIASES = dict(load_resistance="R_load", skyhook_damping="c_sky", minimum_damping="c_min",
                maximum_damping="c_max", battery_capacity=("battery_wh", 1 / WH, "W·h"),
                initial_energy="initial_energy_j", duration="duration",
                time_step="time_step", speed=("speed_kmh", KMH, "km/h"),
                width=("bump_width_mm", 1e3, "mm"), height=("bump_height_mm", 1e3, "mm"),
                seed="seed", groundhook_damping="c_gnd", hybrid_weight="hybrid_weight")


def _options(p):
    from symsusp.control.laws import STRATEGIES
    p.add_argument("--excitation", required=True, metavar="NAME",
                   help="bump | harmonic (2-9 Hz frequency response) | chirp | road")
    p.add_argument("--strategy", default="all", metavar="NAME",
                   help="all | " + " | ".join(STRATEGIES) + " (--model quarter-car also: "
                   "groundhook-active | groundhook | hybrid)")
    p.add_argument("--R-load", dest="R_load", type=number, default=None, metavar="OHM",
                   help="load resistance setting c = c_sky = c_max = c(R_load), Ω (default: "
                        "the thesis' damping ratio, c(40 Ω) on its rig, 0.364 of the "
                        "critical 2√(k(m + m')) on any vehicle, at most c_max)")
    p.add_argument("--c-sky", dest="c_sky", type=number, metavar="NS_PER_M",
                   help="skyhook damping c_sky, N·s/m (default c, as --R-load)")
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
    p.add_argument("--seed", type=int, default=8608, metavar="N", help="random-road seed (8608)")
    p.add_argument("--c-gnd", dest="c_gnd", type=number, metavar="NS_PER_M",
                   help="groundhook damping c_gnd, N·s/m (--model quarter-car; default c_sky)")
    p.add_argument("--hybrid-weight", dest="hybrid_weight", type=number, default=0.5,
                   metavar="NUMBER", help="hybrid law: α skyhook + (1 − α) groundhook (0.5)")
    _vehicle.add_model_option(p)
    common_options(p)
    flag_aliases(p, **_ALIASES)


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


def _check_length(flag, value, interval, scale=1.0, unit=None):
    """As :func:`check`, saying that 0 gives an excitation of zero length."""
    from symsusp.core.errors import InputError, format_bounds
    if value == 0:
        u = interval.unit if unit is None else unit
        rng = format_bounds(interval.low * scale, interval.high * scale, interval.low_open,
                            interval.high_open)
        raise InputError(parameter=flag, value=value,
                         detail=f"gives an excitation of zero length; allowed range {rng} {u}")
    check(flag, value, interval, scale, unit)


def _check_flags(args):
    """Every flag in the user's units, before any work; returns the strategies."""
    from symsusp.control.laws import STRATEGIES
    from symsusp.control.runs import THESIS_FREQUENCIES
    from symsusp.cli.stochastic import road_class
    require_choice("--excitation", args.excitation, EXCITATIONS)
    if _vehicle.is_vehicle(args):
        from symsusp.control.vehicle import VEHICLE_STRATEGIES as STRATEGIES  # noqa: N811
        if args.c_gnd is not None:
            check("--c-gnd", args.c_gnd, limits.DAMPING)
        require_range("--hybrid-weight", args.hybrid_weight, 0.0, 1.0, low_open=False)
    require_choice("--strategy", args.strategy, ("all",) + STRATEGIES)
    strategies = list(STRATEGIES) if args.strategy == "all" else [args.strategy]
    check("--time-step", args.time_step, TIME_STEP)
    if args.R_load is not None:
        check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
    for flag, value in (("--c-sky", args.c_sky), ("--c-min", args.c_min),
                        ("--c-max", args.c_max)):
        if value is not None:
            check(flag, value, limits.DAMPING)
    check("--battery-wh", args.battery_wh, limits.BATTERY, 1 / WH, "W·h")
    require_range("--initial-energy-j", args.initial_energy_j, 0.0, args.battery_wh * WH,
                  low_open=False, unit="J (0 to the battery capacity)")
    if args.duration is not None:
        _check_length("--duration", args.duration, limits.DURATION)
    _check_length("--bump-width-mm", args.bump_width_mm, BUMP_WIDTH, 1e3, "mm")
    check("--bump-height-mm", args.bump_height_mm, limits.AMPLITUDE, 1e3, "mm")
    if args.speed_kmh is not None:
        _check_length("--speed-kmh", args.speed_kmh, limits.SPEED, KMH, "km/h")
    road_class("--road-class", args.road_class)
    require_integer("--seed", args.seed, limits.SEED.low, limits.SEED.high)
    duration = DEFAULT_DURATIONS[args.excitation] if args.duration is None else args.duration
    members = len(strategies) * (THESIS_FREQUENCIES.size if args.excitation == "harmonic"
                                 else 1)
    limits.require_size("--duration", duration, members * duration / args.time_step,
                        limits.CONTROL_MEMBER_STEPS,
                        f"member-steps ({members} strategy runs × duration / --time-step "
                        f"{args.time_step:g} s)",
                        "run fewer strategies (--strategy NAME), a shorter --duration or "
                        "a longer --time-step, and join the results", unit="s")
    return strategies


def _setup(args):
    from symsusp.control import runs as control
    from symsusp.cli.stochastic import road_class
    strategies = _check_flags(args)
    vehicle = _vehicle.is_vehicle(args)
    rig = _vehicle.vehicle_rig(args) if vehicle else load_rig(args.rig)
    c = (control.vehicle_damping(rig) if args.R_load is None else
         float(rig.electrical_damping(args.R_load)))
    c_max = args.c_max if args.c_max is not None else (
        args.c_sky if args.c_sky is not None else c)
    require_range("--c-min", args.c_min, 0.0, c_max, low_open=False,
                  unit=f"N·s/m (c_min must not exceed c_max = {c_max:.6g} N·s/m: --c-max, "
                       "else --c-sky, else c(--R-load))")
    params = control.control_parameters(
        rig, load_resistance=args.R_load, skyhook_damping=args.c_sky,
        minimum_damping=args.c_min, maximum_damping=args.c_max,
        battery_capacity=args.battery_wh * WH, initial_energy=args.initial_energy_j)
    if vehicle:
        from symsusp.control.vehicle import VehicleControlParameters
        params = VehicleControlParameters(
            params, params.skyhook_damping if args.c_gnd is None else args.c_gnd,
            args.hybrid_weight)
    kw = {}
    if args.duration is not None:
        kw["duration"] = args.duration
    if args.excitation == "bump":
        kw.update(width=args.bump_width_mm * 1e-3, height=args.bump_height_mm * 1e-3)
        if args.speed_kmh is not None:
            kw["speed"] = args.speed_kmh / KMH
    elif args.excitation == "road":
        kw.update(road_class=road_class("--road-class", args.road_class), seed=args.seed)
        if args.speed_kmh is not None:
            kw["speed"] = args.speed_kmh / KMH
    if args.excitation != "harmonic":
        control.excitation(args.excitation, **kw)      # validate before any work
    if not vehicle:
        control.check_time_step(rig, strategies, params, args.time_step)
    return rig, params, strategies, kw


def _control_json(rig, params, strategies, excitation_name, kw, time_step) -> dict:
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
        F = resp.frequencies.size
        out["frequencies"] = resp.frequencies
        for i, s in enumerate(strategies):
            members = resp.results[i * F:(i + 1) * F]
            summ = [m.metrics for m in members]
            out["strategies"][s] = {
                "peak_acceleration": [float(v) for v in resp.peak[i]],
                "rms_acceleration": math.sqrt(sum(m.mean_square_acceleration
                                                  for m in members) / F),
                "energy_generated": sum(x.energy_generated for x in summ),
                "energy_consumed": sum(x.energy_consumed for x in summ),
                "energy_stored_min": min(x.energy_stored_min for x in summ),
                "energy_balance_error": max(x.energy_balance_error for x in summ),
                "transmissibility": [float(v) for v in resp.transmissibility[i]],
                "rms_transmissibility": float(resp.rms_transmissibility[i]),
            }
        return out
    exc = control.excitation(excitation_name, **kw)
    out["excitation_parameters"] = exc.describe()
    for r in control.simulate_strategies(rig, strategies, [exc], params, time_step=time_step):
        out["strategies"][r.strategy] = r.metrics.to_dict()
    if excitation_name == "road":
        out["road_expectation"] = _road_expectation(rig, exc, params.passive_damping)
    return out


def _road_expectation(rig, road, damping, model=None, parameters=None) -> dict:
    """The ``road_expectation`` block of a road run: the road's band and the passive
    design's expected mean harvested power on it, in the band and over all frequencies
    (:mod:`symsusp.control.expectation`), W."""
    from symsusp.control.expectation import road_expectation
    return road_expectation(rig, road, damping, model, parameters).to_dict()


def _vehicle_control_json(rig, params, strategies, excitation_name, kw, time_step,
                          model_name) -> dict:
    """The ``symsusp control --model quarter-car --json`` contract: the keys of the 1-DOF
    form (:func:`_control_json`) plus ``model``, ``c_gnd``, ``hybrid_weight`` and the
    quarter car's metrics per strategy (SI units).

    ``excitation_name`` bump | harmonic | chirp | road, ``kw`` its keyword arguments
    (harmonic: only ``duration``), ``time_step`` s.
    """
    from symsusp.control.runs import excitation
    from symsusp.control.vehicle import frequency_response, simulate_strategies
    b = params.base
    out = {"model": model_name, "excitation": excitation_name, "parameters": {
        "c": b.passive_damping, "c_sky": b.skyhook_damping, "c_min": b.minimum_damping,
        "c_max": b.maximum_damping, "battery_capacity_j": b.battery_capacity,
        "initial_energy_j": b.initial_energy, "time_step": time_step,
        "c_gnd": params.groundhook_damping, "hybrid_weight": params.hybrid_weight},
        "strategies": {}}
    if excitation_name == "harmonic":
        resp = frequency_response(rig, strategies, params, time_step=time_step,
                                  **({"duration": kw["duration"]} if "duration" in kw else {}))
        F = resp.frequencies.size
        out["frequencies"] = resp.frequencies
        for i, s in enumerate(strategies):
            members = resp.results[i * F:(i + 1) * F]
            summ = [m.metrics for m in members]
            out["strategies"][s] = {
                "peak_acceleration": [float(v) for v in resp.peak[i]],
                "rms_acceleration": math.sqrt(sum(m.mean_square["body_acceleration"]
                                                  for m in members) / F),
                "energy_generated": sum(x.energy_generated for x in summ),
                "energy_consumed": sum(x.energy_consumed for x in summ),
                "energy_stored_min": min(x.energy_stored_min for x in summ),
                "energy_balance_error": max(x.energy_balance_error for x in summ),
                "transmissibility": [float(v) for v in resp.transmissibility[i]],
                "rms_transmissibility": float(resp.rms_transmissibility[i]),
                "peak_suspension_travel": max(x.peak_suspension_travel for x in summ),
                "rms_dynamic_tyre_load": [x.rms_dynamic_tyre_load for x in summ],
            }
        return out
    exc = excitation(excitation_name, **kw)
    out["excitation_parameters"] = exc.describe()
    for r in simulate_strategies(rig, strategies, [exc], params, time_step=time_step):
        out["strategies"][r.strategy] = r.metrics.to_dict()
    if excitation_name == "road":
        from symsusp.models import get_model
        model = get_model(model_name)
        parameters = model.fast_path("vehicle_parameters")(rig, electrical_damping=0.0)
        out["road_expectation"] = _road_expectation(rig, exc, b.passive_damping, model,
                                                    parameters)
    return out


def run(args):
    rig, params, strategies, kw = _setup(args)
    progress(f"control: {args.excitation}, {len(strategies)} strategies", args.quiet)
    if _vehicle.is_vehicle(args):
        result = _vehicle_control_json(rig, params, strategies, args.excitation, kw,
                                       args.time_step, args.model)
    else:
        result = _control_json(rig, params, strategies, args.excitation, kw, args.time_step)
    result["parameters"]["damping_from"] = ("R_load" if args.R_load is not None
                                            else "damping_ratio")
    emit(result, args.json, control_rows(result))


DAMPING_FROM = {"R_load": "--R-load",
                "damping_ratio": "the thesis' damping ratio (see --R-load)"}


def control_rows(result: dict) -> list:
    """Table rows of a ``control`` result: per strategy, the peak accelerations (bump
    Points 1-3, or the largest), RMS acceleration, energies and the ledger error."""
    rows = []
    body = "body " if "model" in result else ""       # a vehicle: its body's acceleration
    for s, v in result["strategies"].items():
        peaks = v["peak_acceleration"]
        if result["excitation"] == "harmonic":
            rows.append((f"{s}: largest peak {body}acceleration (all frequencies)",
                         max(peaks), "m/s²"))
            rows.append((f"{s}: RMS acceleration transmissibility",
                         v["rms_transmissibility"], DIMENSIONLESS))
        elif len(peaks) > 1:
            rows += [(f"{s}: peak {body}acceleration at point {i}", p, "m/s²")
                     for i, p in enumerate(peaks, 1)]
        else:
            rows += [(f"{s}: peak {body}acceleration", p, "m/s²") for p in peaks]
        rows += [(f"{s}: RMS {body}acceleration", v["rms_acceleration"], "m/s²"),
                 (f"{s}: energy generated", v["energy_generated"], "J")]
        if result["excitation"] == "road":
            rows.append((f"{s}: mean power generated", v["energy_generated"]
                         / result["excitation_parameters"]["duration"], "W"))
        rows += [(f"{s}: energy consumed (active force)", v["energy_consumed"], "J"),
                 (f"{s}: energy-ledger closure error", v["energy_balance_error"],
                  DIMENSIONLESS)]
        if "reference_current_rms" in v:
            rows += [(f"{s}: RMS machine current", v["reference_current_rms"], "A"),
                     (f"{s}: outside ratings or stroke", ", ".join(v["flags"]) or "none",
                      "")]
    e = result.get("road_expectation")
    if e is not None:
        low, high = e["band_hz"]
        rows += [("road: ISO 8608 band of the cosine sum from (point contact)", low, "Hz"),
                 ("road: ISO 8608 band of the cosine sum to", high, "Hz"),
                 ("road: cosines in the sum", e["components"], COUNT),
                 ("passive: expected mean power on this road", e["on_this_road"], "W"),
                 ("passive: expected mean power, ISO 8608 spectrum in the band",
                  e["in_band"], "W"),
                 ("passive: expected mean power, all frequencies (symsusp stochastic, "
                  f"footprint {e['all_frequencies_footprint']:g} m)",
                  e["all_frequencies"], "W")]
    p = result["parameters"]
    rows.append(("passive damping c", p["c"], "N·s/m"))
    if "damping_from" in p:
        rows.append(("damping set by", DAMPING_FROM[p["damping_from"]], ""))
    return rows


def run_chart(args):
    from symsusp.plotting.control import control_chart
    check_output_path(args.out, "--out", FIGURE_FORMATS)
    if _vehicle.is_vehicle(args):
        from symsusp.core.errors import InputError
        raise InputError(parameter="--model", value=args.model,
                         detail="is not charted yet: chart control draws --model rig only")
    rig, params, strategies, kw = _setup(args)
    progress(f"chart control: {args.excitation} -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        control_chart(args.excitation, rig, params, strategies, tmp, excitation_kwargs=kw,
                      time_step=args.time_step)
    emit({"out": str(args.out), "excitation": args.excitation}, args.json,
         [("figure written to", str(args.out), ""), ("excitation", args.excitation, "")])
