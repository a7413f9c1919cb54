"""``symsusp nonlinear random`` and ``symsusp nonlinear pareto``: a nonlinear spring on an
ISO 8608 road (thesis §7.2, future work 2): statistical linearisation, Monte Carlo with
confidence intervals beside it, and the Pareto set over nonlinearity and load resistance."""

from __future__ import annotations

from symsusp.cli import DIMENSIONLESS, check, common_options, flag_aliases, number, table_rows
from symsusp.cli import _vehicle
from symsusp.cli import stochastic as _stochastic
from symsusp.core import limits
from symsusp.core.errors import InputError, require_choice, require_integer
from symsusp.core.output import emit, progress
from symsusp.core.rig import ENVELOPE, load_rig

CUBIC = limits.Interval(0.0, 1e15, "N/m³", low_open=False,
                        note="hardening cubic stiffness k₃ of F = k z + k₃ z³")
GAP = limits.Interval(0.0, 1.0, "m", note="clearance Δ before the second spring")
K_HIGH = limits.Interval(0.0, 1e8, "N/m", low_open=False,
                         note="stiffness added beyond the clearance")
MC_RUNS = limits.Interval(2.0, 1000.0, "1", low_open=False, note="independent roads")
MC_DURATION = limits.Interval(1.0, 3600.0, "s", low_open=False, note="per road")
_ALIASES = dict(spring_constant="k", electrical_damping="c", load_resistance="R_load",
                cubic_stiffness="k3", gap="gap", second_stiffness="k_high", runs="monte_carlo",
                duration="mc_duration")
LABELS = {**_stochastic.LABELS,
          "spring": ("nonlinear spring", ""), "k3": ("cubic stiffness k₃", "N/m³"),
          "gap": ("clearance Δ", "m"), "k_high": ("stiffness added beyond Δ", "N/m"),
          "k_eq": ("equivalent stiffness k_eq (Gaussian closure)", "N/m"),
          "nonlinearity": ("(k_eq − k)/k", DIMENSIONLESS),
          "weighting": ("comfort weighting", ""), "method": ("method", ""),
          "mc_runs": ("Monte Carlo: independent roads", "(count)"),
          "mc_seconds": ("Monte Carlo: simulated time per road", "s")}


def register(commands, optimize, chart):
    n = commands.add_parser("nonlinear", help="nonlinear springs on random roads (thesis "
                            "§7.2): statistical linearisation and Monte Carlo")
    sub = n.add_subparsers(dest="analysis", metavar="ANALYSIS", required=True)
    p = sub.add_parser("random", help="a Duffing or piecewise spring on an ISO 8608 road: "
                       "Gaussian-closure linearisation [and Monte Carlo]")
    p.add_argument("--spring", required=True, metavar="NAME", help="duffing | piecewise")
    p.add_argument("--k3", type=number, metavar="N_PER_M3",
                   help="cubic stiffness k₃ of F = k z + k₃ z³, N/m³ (duffing; ≥ 0)")
    p.add_argument("--gap", type=number, metavar="M",
                   help="clearance Δ of the second spring, m (piecewise)")
    p.add_argument("--k-high", dest="k_high", type=number, metavar="N_PER_M",
                   help="stiffness added beyond the clearance, N/m (piecewise; k₂ of eq. 132)")
    _stochastic._road_options(p)
    _stochastic.design_options(p, "linear spring constant k (k₁ of the piecewise spring)")
    p.add_argument("--weighting", default="thesis", metavar="NAME",
                   help="comfort weighting of rms_a: thesis (eq. 49), iso2631 or none")
    _vehicle.add_model_option(p)
    p.add_argument("--monte-carlo", dest="monte_carlo", type=int, default=None,
                   metavar="RUNS", help="also simulate RUNS independent roads: each key as "
                   "mc_<key> with its 95 %% confidence interval mc_<key>_ci95")
    p.add_argument("--mc-duration", dest="mc_duration", type=number, default=60.0,
                   metavar="S", help="simulated time per road after 5 s of settling, s (60)")
    common_options(p)
    flag_aliases(p, **_ALIASES)
    p.set_defaults(func=run_random)

    q = sub.add_parser("pareto", help="a grid of nonlinearities × load resistances on an "
                       "ISO 8608 road, linearised: the Pareto set of comfort, power and "
                       "road holding, and its chart")
    q.add_argument("--spring", required=True, metavar="NAME", help="duffing | piecewise")
    q.add_argument("--k3-range", dest="k3_range", type=number, nargs=2, metavar=("A", "B"),
                   help="cubic stiffnesses k₃ from A to B, N/m³ (duffing)")
    q.add_argument("--k-high-range", dest="k_high_range", type=number, nargs=2,
                   metavar=("A", "B"), help="stiffness added beyond the clearance from A to "
                   "B, N/m (piecewise)")
    q.add_argument("--gap", type=number, metavar="M", help="clearance Δ, m (piecewise)")
    q.add_argument("--R-range", dest="R_range", type=number, nargs=2, metavar=("A", "B"),
                   default=(5.0, 640.0), help="load resistances from A to B (geometric), Ω "
                   "(default 5 640)")
    q.add_argument("--points", type=int, default=12, metavar="N",
                   help="points per axis (default 12)")
    _stochastic._road_options(q)
    q.add_argument("--k", type=number, default=None, metavar="N_PER_M",
                   help="linear spring constant k, N/m (default: the rig's)")
    q.add_argument("--weighting", default="thesis", metavar="NAME",
                   help="comfort weighting: thesis (eq. 49), iso2631 or none")
    _vehicle.add_model_option(q)
    q.add_argument("--out", metavar="FILE", default=None,
                   help="write the chart (RMS acceleration against power, Pareto set "
                        "ringed) to FILE (.svg, .png, .pdf)")
    common_options(q)
    flag_aliases(q, **_ALIASES)
    q.set_defaults(func=run_pareto)


def _models():
    """The shipped models whose spring_constant can be made nonlinear."""
    from symsusp.models import command_models, get_model
    return tuple(name for name in command_models()
                 if "spring_constant" in get_model(name).parameter_names)


def _spring(args):
    from symsusp.nonlinear.random_road import SPRINGS, Spring
    require_choice("--spring", args.spring, SPRINGS)
    if args.spring == "duffing":
        for flag, value in (("--gap", args.gap), ("--k-high", args.k_high)):
            if value is not None:
                raise InputError(parameter=flag, value=value,
                                 detail="is for --spring piecewise")
        if args.k3 is None:
            raise InputError("--k3 is missing: the Duffing spring's cubic stiffness, N/m³")
        check("--k3", args.k3, CUBIC)
        return Spring("duffing", cubic_stiffness=args.k3)
    if args.k3 is not None:
        raise InputError(parameter="--k3", value=args.k3, detail="is for --spring duffing")
    if args.gap is None or args.k_high is None:
        missing = "--gap" if args.gap is None else "--k-high"
        raise InputError(f"{missing} is missing: the piecewise spring needs --gap M and "
                         "--k-high N_PER_M")
    check("--gap", args.gap, GAP)
    check("--k-high", args.k_high, K_HIGH)
    return Spring("piecewise", gap=args.gap, second_stiffness=args.k_high)


def _model_and_rig(args, road):
    if _vehicle.is_model_file(args):
        raise InputError(parameter="--model", value=args.model,
                         detail="is a model file: not supported here yet (the shipped "
                                "models: " + ", ".join(_models()) + ")")
    require_choice("--model", args.model, _models())
    vehicle = _vehicle.is_vehicle(args)
    road.require_closed_form(point_contact=vehicle)
    rig = _vehicle.vehicle_rig(args) if vehicle else load_rig(args.rig)
    return (_vehicle.vehicle_model(args) if vehicle else None), rig   # None: the thesis rig


def _range(flag, pair, interval):
    low, high = pair
    check(f"{flag} A", low, interval)
    check(f"{flag} B", high, interval)
    if not high > low:
        raise InputError(parameter=f"{flag} B", value=high,
                         detail=f"must be above A = {low:g}")
    return low, high


def run_pareto(args):
    import numpy as np
    from symsusp.nonlinear.random_road import SPRINGS, designs
    from symsusp.roads import iso8608 as road_mod
    from symsusp.core.output import FIGURE_FORMATS, atomic_path, check_output_path
    require_choice("--spring", args.spring, SPRINGS)
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    if args.out is not None:
        check_output_path(args.out, "--out", FIGURE_FORMATS)
    require_integer("--points", args.points, 2, 60)
    if args.spring == "duffing":
        if args.k3_range is None:
            raise InputError("--k3-range is missing: the cubic stiffnesses k₃, N/m³")
        values = _range("--k3-range", args.k3_range, CUBIC)
        gap = None
    else:
        if args.k_high_range is None or args.gap is None:
            missing = "--gap" if args.gap is None else "--k-high-range"
            raise InputError(f"{missing} is missing: the piecewise spring needs --gap M and "
                             "--k-high-range A B")
        values = _range("--k-high-range", args.k_high_range, K_HIGH)
        check("--gap", args.gap, GAP)
        gap = args.gap
    loads = _range("--R-range", args.R_range, limits.LOAD_RESISTANCE)
    if args.k is not None:
        check("--k", args.k, ENVELOPE["spring_constant"])
    _stochastic._check_road_flags(args)
    road = _stochastic._road_from_args(args)
    model, rig = _model_and_rig(args, road)
    k = rig.spring_constant if args.k is None else args.k
    n = args.points
    grid_values = np.linspace(*values, n)
    grid_loads = np.geomspace(max(loads[0], 1e-3), loads[1], n)
    result = designs(rig, road, args.spring, grid_values, grid_loads, spring_constant=k,
                     gap=gap, weighting=args.weighting, model=model,
                     progress=lambda done, total: progress(
                         f"nonlinear pareto: {done}/{total} nonlinearities", args.quiet)
                     if done in (1, total // 2, total) else None)
    if args.out is not None:
        with atomic_path(args.out) as tmp:
            result.plot(path=tmp)
    data = result.to_dict()
    front = np.flatnonzero(result.pareto)
    data["pareto_count"] = int(front.size)
    best_power = int(front[np.argmax(result.E_P[front])])
    best_comfort = int(front[np.argmin(result.rms_a[front])])
    name = "k3" if args.spring == "duffing" else "k_high"
    rows = [("designs", result.rms_a.size, "(count)"),
            ("Pareto set (comfort, power" + (", road holding)" if
                                             result.rms_dynamic_tyre_load is not None
                                             else ")"), front.size, "(count)")]
    for what, i in (("most power", best_power), ("most comfort", best_comfort)):
        rows += [(f"{what} on the Pareto set: {LABELS[name][0]}", result.nonlinearity[i],
                  LABELS[name][1]),
                 (f"{what} on the Pareto set: load resistance R_load", result.R_load[i], "Ω"),
                 (f"{what} on the Pareto set: RMS acceleration", result.rms_a[i], "m/s²"),
                 (f"{what} on the Pareto set: mean harvested power", result.E_P[i], "W")]
    if args.out is not None:
        data["out"] = str(args.out)
        rows.append(("chart written to", str(args.out), ""))
    emit(data, args.json, rows)


def run_random(args):
    from symsusp.nonlinear.random_road import KEYS
    from symsusp.roads import iso8608 as road_mod
    from symsusp.nonlinear.random_road import linearise, monte_carlo
    require_choice("--weighting", args.weighting, road_mod.WEIGHTINGS)
    spring = _spring(args)
    _stochastic._check_road_flags(args)
    if args.waviness != 2.0:
        raise InputError(parameter="--waviness", value=args.waviness,
                         detail="is outside the closed-form range [2, 2]")
    _stochastic.check_design_flags(args)
    if args.monte_carlo is not None:
        require_integer("--monte-carlo", args.monte_carlo, 2, int(MC_RUNS.high))
        check("--mc-duration", args.mc_duration, MC_DURATION)
    road = _stochastic._road_from_args(args)
    model, rig = _model_and_rig(args, road)
    k, c = _stochastic.design_from_args(args, rig)
    lin = linearise(rig, road, spring, spring_constant=k, electrical_damping=c,
                    weighting=args.weighting, model=model)
    result = {"road_class": _stochastic.road_class("--class", args.road_class),
              "speed": road.speed, "footprint": road.footprint, **spring.describe(),
              "weighting": args.weighting, **lin.to_dict()}
    rows_extra = []
    if args.monte_carlo is not None:
        progress(f"nonlinear random: Monte Carlo, {args.monte_carlo} roads of "
                 f"{args.mc_duration:g} s", args.quiet)
        mc = monte_carlo(rig, road, spring, spring_constant=k, electrical_damping=c,
                         runs=args.monte_carlo, duration=args.mc_duration,
                         weighting=args.weighting, model=model)
        result.update(mc_runs=mc.runs, mc_seconds=mc.seconds)
        for key in KEYS:
            low, high = mc.ci95[key]
            result[f"mc_{key}"] = mc.estimates[key]
            result[f"mc_{key}_ci95"] = [low, high]
            label, unit = LABELS[key]
            rows_extra += [(f"Monte Carlo: {label}", mc.estimates[key], unit),
                           (f"Monte Carlo: {label}, 95 % interval",
                            f"{low:.6g} to {high:.6g}", unit)]
    labels = {**LABELS, **{f"mc_{key}": LABELS[key] for key in KEYS}}
    rows = table_rows({key: value for key, value in result.items()
                       if not (key.startswith("mc_") and key[3:].split("_ci95")[0] in KEYS)},
                      labels)
    emit(result, args.json, rows + rows_extra)


__all__ = ["register"]
