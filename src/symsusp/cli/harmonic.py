"""``symsusp harmonic``, ``symsusp optimize harmonic``, ``symsusp chart harmonic``."""

from __future__ import annotations

import math

from symsusp.cli import (DIMENSIONLESS, _vehicle, check, common_options, flag_aliases,
                         number, table_rows)
from symsusp.core import limits
from symsusp.core.errors import InputError, require_choice, require_integer, require_range
from symsusp.core.output import FIGURE_FORMATS, atomic_path, check_output_path, emit, progress
from symsusp.core.rig import ENVELOPE, load_rig
from symsusp.core.units import KMH_PER_MS as KMH

BOUNCE_LIMIT = limits.Interval(0.0, 1000.0, "1", note="largest max |Z/Y| over the band")
"""Allowed bounce limits (max stroke transmissibility), 1."""
TYRE_LIMIT = limits.Interval(0.0, 1000.0, "1", note="largest max |(x_u − y)/Y| over the band")
"""Allowed road-holding limits (max tyre-deflection transmissibility), 1."""
_ALIASES = dict(spring_constant="k", electrical_damping="c", load_resistance="R_load",
                f_low="f_low", f_high="f_high", amplitude="amplitude")


def _band_options(p, box=False):
    more = ("over the box's corners k_low and k_high" if box else "of the design")
    default = (f"the thesis rig 2-9 Hz; a vehicle model: half its lowest to twice its "
               f"highest pole frequency |p|/2π {more}")
    p.add_argument("--f-low", dest="f_low", type=number, default=None, metavar="HZ",
                   help=f"lower band edge, Hz (default: {default})")
    p.add_argument("--f-high", dest="f_high", type=number, default=None, metavar="HZ",
                   help="upper band edge, Hz (default: as --f-low)")


def _thesis_band(args):
    """The rig's band: 2-9 Hz (thesis Ch. 3) for an edge not given."""
    args.f_low = 2.0 if args.f_low is None else args.f_low
    args.f_high = 9.0 if args.f_high is None else args.f_high


def _both_edges(args):
    if (args.f_low is None) != (args.f_high is None):
        missing = "--f-low" if args.f_low is None else "--f-high"
        raise InputError(f"{missing} is missing: give both band edges, or neither (the "
                         "band from the model's poles)")


def _range_options(p):
    p.add_argument("--bounce-limit", dest="bounce_limit", type=number, default=2.0,
                   metavar="RATIO", help="largest allowed max λ = |Z/Y| over the band (default 2)")
    p.add_argument("--k-range", dest="k_range", type=number, nargs=2, metavar=("A", "B"),
                   help="spring constants, N/m (default: the rig's k_low, k_high)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--c-range", dest="c_range", type=number, nargs=2, metavar=("A", "B"),
                   help="electrical damping, N·s/m (default: the thesis rig what R_load "
                        "10-490 Ω realise; a vehicle model c_max/1000 to c_max, what the "
                        "machine realises)")
    g.add_argument("--R-range", dest="R_range", type=number, nargs=2, metavar=("A", "B"),
                   help="load resistances, Ω (alternative to --c-range)")
    _band_options(p, box=True)


def _model_options(p):
    _vehicle.add_model_option(p)
    p.add_argument("--tyre-limit", dest="tyre_limit", type=number, metavar="RATIO",
                   help="largest allowed max |(x_u − y)/Y| over the band (road holding; "
                        "--model quarter-car only; default: none). The wheel keeps contact "
                        "at amplitude Y while Y times it stays below the static tyre "
                        "deflection")


def register(commands, optimize, chart):
    p = commands.add_parser("harmonic", help="harmonic band indices RMS_a, AVG_p and bounce "
                            "for one (k, c) (thesis eqs. 25, 34, 37)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--R-load", dest="R_load", type=number, metavar="OHM",
                   help="load resistance R_load, Ω (≥ 0)")
    g.add_argument("--c", dest="c", type=number, metavar="NS_PER_M",
                   help="electrical damping c, N·s/m (0 < c ≤ c_max)")
    p.add_argument("--k", dest="k", type=number, metavar="N_PER_M",
                   help="spring constant, N/m (default: the rig's)")
    _band_options(p)
    p.add_argument("--amplitude", type=number, default=0.01, metavar="M",
                   help="base excitation amplitude Y, m (default 0.01)")
    p.add_argument("--speed-kmh", dest="speed_kmh", type=number, default=None, metavar="KMH",
                   help="road speed, km/h: a model file on several road inputs only (a half "
                        "car's rear wheel sees the front's road a wheelbase later)")
    _vehicle.add_model_option(p, files=True)
    common_options(p)
    flag_aliases(p, **_ALIASES)
    p.set_defaults(func=run_harmonic)

    o = optimize.add_parser("harmonic", help="global (k, c) optima for comfort and power "
                            "under a bounce limit, and the local optimum c per k (eq. 36-39)")
    _range_options(o)
    o.add_argument("--k-count", dest="k_count", type=int, default=8, metavar="N",
                   help="number of spring constants for the local optima (default 8, "
                        f"at most {limits.HARMONIC_K_COUNT})")
    _model_options(o)
    common_options(o)
    flag_aliases(o, **_ALIASES)
    o.set_defaults(func=run_optimize)

    c = chart.add_parser("harmonic", help="design chart (Fig. 3.2) or another harmonic "
                         "figure; format from the extension (png, svg, pdf)")
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.png/.svg/.pdf)")
    c.add_argument("--figure", default="3.2", metavar="NUMBER",
                   help="thesis figure: 3.2 (default), 3.3, 3.4, 3.5, 3.6, 2.7, 2.8, 2.9 "
                        "(--model quarter-car: 3.2, its design chart)")
    _range_options(c)
    _model_options(c)
    common_options(c)
    flag_aliases(c, **_ALIASES)
    c.set_defaults(func=run_chart)


def _check_band(args):
    check("--f-low", args.f_low, limits.FREQUENCY)
    check("--f-high", args.f_high, limits.FREQUENCY)
    require_range("--f-high", args.f_high, args.f_low, math.inf, high_open=True, unit="Hz")


def run_harmonic(args):
    from symsusp.harmonic.analysis import harmonic_summary
    if _vehicle.is_model_file(args):
        return _run_model_file(args)
    if args.speed_kmh is not None:
        raise InputError(parameter="--speed-kmh", value=args.speed_kmh,
                         detail="is for a model file on several road inputs (--model "
                                "FILE.toml); the shipped models have one")
    vehicle = _vehicle.is_vehicle(args)
    if vehicle:
        _both_edges(args)
    else:
        _thesis_band(args)
    if args.f_low is not None:
        _check_band(args)
    check("--amplitude", args.amplitude, limits.AMPLITUDE)
    if args.k is not None:
        check("--k", args.k, ENVELOPE["spring_constant"])
    if args.R_load is not None:
        check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
    rig = _vehicle.vehicle_rig(args) if vehicle else load_rig(args.rig)
    if args.R_load is not None:
        c = float(rig.electrical_damping(args.R_load))
    else:
        require_range("--c", args.c, 0.0, rig.maximum_damping,
                      unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
        c = args.c
    if vehicle:
        from symsusp.harmonic import model as harmonic_model
        model = _vehicle.vehicle_model(args)
        k = rig.spring_constant if args.k is None else args.k
        params = model.parameters(rig, spring_constant=k, electrical_damping=c,
                                  inertance=rig.inertance)
        band = "given"
        if args.f_low is None:
            from symsusp.harmonic.model_metrics import pole_band, pole_frequencies
            args.f_low, args.f_high = pole_band(pole_frequencies(model, **params))
            band = "poles"
        result = harmonic_model.summary(model, rig, params, args.f_low, args.f_high,
                                        args.amplitude)
        data = {**result.to_dict(), "band": band}
    else:
        data = harmonic_summary(rig, c, args.k, args.f_low, args.f_high,
                                args.amplitude).to_dict()
    emit(data, args.json, table_rows(data, LABELS))


def _run_model_file(args):
    """``symsusp harmonic --model FILE.toml``: band indices of every declared response."""
    from symsusp.harmonic import model_metrics
    from symsusp.models import user
    _both_edges(args)
    if args.f_low is not None:
        _check_band(args)
    check("--amplitude", args.amplitude, limits.AMPLITUDE)
    speed = None
    if args.speed_kmh is not None:
        check("--speed-kmh", args.speed_kmh, limits.SPEED, KMH, "km/h")
        speed = args.speed_kmh / KMH
    model = user.load(args.model, args.cache)
    if len(model.roads) > 1 and speed is None:
        raise InputError(f"--speed-kmh is missing: the {model.title} has road inputs "
                         f"{', '.join(model.roads)} a distance apart, so its harmonic "
                         "response depends on the speed")
    if len(model.roads) == 1 and speed is not None:
        raise InputError(parameter="--speed-kmh", value=args.speed_kmh,
                         detail=f"is for a model on several road inputs; the {model.title} "
                                "has one")
    rig = load_rig(args.rig)
    result = model_metrics.metrics(model, rig=rig, f_low=args.f_low, f_high=args.f_high,
                                   amplitude=args.amplitude, speed=speed,
                                   **_vehicle.design_values(args, model, rig))
    data = result.to_dict()
    data = {"model": data.pop("model"), "model_file": str(args.model), **data}
    if data["speed"] is None:          # a model on one road input: no speed
        del data["speed"]
    rows = table_rows({k: v for k, v in data.items() if k != "pole_frequencies_hz"},
                      dict(model_metrics.units(model), model_file=("model file", "")))
    rows.append(("pole frequencies |p|/2π", ", ".join(
        f"{f:.3g}" for f in data["pole_frequencies_hz"]), "Hz"))
    emit(data, args.json, rows)


LABELS = {"model": ("model", ""), "k": ("spring constant k", "N/m"),
          "c": ("electrical damping c", "N·s/m"), "R_load": ("load resistance R_load", "Ω"),
          "f_low": ("band from f_low", "Hz"), "f_high": ("band to f_high", "Hz"),
          "amplitude": ("base amplitude Y", "m"),
          "rms_a": ("RMS acceleration transmissibility (per m of road)", "1/s²"),
          "avg_p": ("mean power transmissibility (per m² of road)", "W/m²"),
          "rms_acceleration": ("RMS acceleration at amplitude Y", "m/s²"),
          "avg_power": ("mean harvested power at amplitude Y", "W"),
          "rms_relative_displacement": ("RMS stroke at amplitude Y", "m"),
          "max_lambda": ("largest stroke transmissibility λ = |Z/Y|", DIMENSIONLESS),
          "rms_dynamic_tyre_load": ("RMS dynamic tyre load at amplitude Y", "N"),
          "rms_tyre_deflection": ("RMS tyre-deflection transmissibility |(x_u − y)/Y|",
                                  DIMENSIONLESS),
          "max_tyre_deflection": ("largest tyre-deflection transmissibility |(x_u − y)/Y|",
                                  DIMENSIONLESS),
          "on_bounds": ("on the box's edges or limits", ""),
          "band": ("band set by", "")}
"""Table labels and units of ``symsusp harmonic`` (the keys of its ``--json``)."""
BAND_FROM = {"poles": "the model's modes (half the lowest, twice the highest pole)",
             "given": "--f-low, --f-high"}
BOX_FROM = {"machine": "what the machine realises (c_max/1000 to c_max = c(0 Ω))",
            "given": "--c-range or --R-range", "load_range": "R_load 10-490 Ω"}


def _check_pair(flag, pair, interval, unit):
    if pair is None:
        return
    lo, hi = pair
    check(f"{flag} A", lo, interval)
    check(f"{flag} B", hi, interval)
    require_range(f"{flag} B", hi, lo, math.inf, high_open=True, unit=f"{unit} (above A)")


def _check_range_flags(args):
    check("--bounce-limit", args.bounce_limit, BOUNCE_LIMIT)
    if _vehicle.is_vehicle(args):
        _both_edges(args)
    else:
        _thesis_band(args)
    if args.f_low is not None:
        _check_band(args)
    _check_pair("--k-range", args.k_range, ENVELOPE["spring_constant"], "N/m")
    _check_pair("--R-range", args.R_range, limits.Interval(
        0.0, limits.LOAD_RESISTANCE.high, "Ω", note="R_load > 0"), "Ω")
    _check_pair("--c-range", args.c_range, limits.DAMPING, "N·s/m")


def _ranges(args, rig, model=None):
    from symsusp.harmonic.model_optimize import model_ranges
    from symsusp.harmonic.optimize import harmonic_ranges
    if args.c_range is not None:
        for part, value in zip(("A", "B"), args.c_range):
            require_range(f"--c-range {part}", value, 0.0, rig.maximum_damping,
                          unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
    if model is not None:
        return model_ranges(model, rig, args.k_range, args.c_range, args.R_range,
                            args.f_low, args.f_high)
    return harmonic_ranges(rig, args.k_range, args.c_range, args.R_range, args.f_low,
                           args.f_high)


def _model_rig(args):
    """(model or None for the thesis' rig, rig); --tyre-limit checked for the model."""
    if not _vehicle.is_vehicle(args):
        if args.tyre_limit is not None:
            raise InputError(parameter="--tyre-limit", value=args.tyre_limit,
                             detail="needs --model quarter-car (the 1-DOF rig has no tyre)")
        return None, load_rig(args.rig)
    if args.tyre_limit is not None:
        check("--tyre-limit", args.tyre_limit, TYRE_LIMIT)
    return _vehicle.vehicle_model(args), _vehicle.vehicle_rig(args)


def run_optimize(args):
    from symsusp.harmonic.optimize import harmonic_optimize
    _check_range_flags(args)
    require_integer("--k-count", args.k_count, 2, limits.HARMONIC_K_COUNT)
    model, rig = _model_rig(args)
    ranges = _ranges(args, rig, model)
    keys = ("k", "c", "R_load", "rms_a", "avg_p", "max_lambda", "on_bounds")
    if model is None:
        result = harmonic_optimize(rig, ranges, args.bounce_limit, args.k_count)
    else:
        from symsusp.harmonic.model_optimize import model_optimize
        result = model_optimize(model, rig, ranges, args.bounce_limit, args.k_count,
                                args.tyre_limit)
        keys += ("rms_tyre_deflection", "max_tyre_deflection")
    from symsusp.core.bounds import bounds_text
    rows = []
    for goal in ("comfort", "power"):
        b = getattr(result, goal)
        rows += [(f"{goal} optimum: {LABELS[key][0]}", bounds_text(b.on_bounds)
                  if key == "on_bounds" else getattr(b, key), LABELS[key][1])
                 for key in keys]
    rows += [("band", f"{ranges.f_low:.4g}-{ranges.f_high:.4g}", "Hz"),
             ("damping range", f"{ranges.c_range[0]:.6g}-{ranges.c_range[1]:.6g}", "N·s/m")]
    if model is not None:
        rows += [("band set by", BAND_FROM[ranges.band], ""),
                 ("damping range set by", BOX_FROM[ranges.box], "")]
    for e in result.comfort.local:
        rows += [(f"at k = {e.k:.0f} N/m: comfort-optimal c", e.comfort_c, "N·s/m"),
                 (f"at k = {e.k:.0f} N/m: power-optimal c", e.power_c, "N·s/m")]
    emit(result.to_dict(), args.json, rows)


def run_chart(args):
    from symsusp.plotting.harmonic import FIGURES, draw
    check_output_path(args.out, "--out", FIGURE_FORMATS)
    require_choice("--figure", args.figure, FIGURES)
    _check_range_flags(args)
    model, rig = _model_rig(args)
    ranges = _ranges(args, rig, model)
    if model is not None:
        return _model_chart(args, model, rig, ranges)
    kwargs = {}
    if args.figure.startswith("3."):
        kwargs["ranges"] = ranges
    if args.figure == "3.2":
        from symsusp.harmonic.optimize import harmonic_global_optimum
        # as `optimize harmonic`: refuse a bounce limit no design meets, before drawing
        harmonic_global_optimum(rig, "comfort", ranges, args.bounce_limit)
        kwargs["bounce_limit"] = args.bounce_limit
    progress(f"chart harmonic: Fig. {args.figure} -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        draw(args.figure, rig, tmp, **kwargs)
    emit({"out": str(args.out), "figure": args.figure}, args.json,
         [("figure written to", str(args.out), ""), ("thesis figure", f"Fig. {args.figure}", "")])


def _model_chart(args, model, rig, ranges):
    """``chart harmonic --model quarter-car``: the model's Ch. 3 design chart (Fig. 3.2)."""
    from symsusp.harmonic.model_chart import design_chart
    if args.figure != "3.2":
        raise InputError(parameter="--figure", value=args.figure,
                         detail=f"is not one of 3.2 (the {model.title} has the design chart)")
    progress(f"chart harmonic --model {args.model}: design chart -> {args.out}", args.quiet)
    chart = design_chart(model, rig, ranges, args.bounce_limit, args.tyre_limit)
    with atomic_path(args.out) as tmp:
        chart.plot(path=tmp)
    emit({"out": str(args.out), "figure": args.figure}, args.json,
         [("figure written to", str(args.out), ""), ("thesis figure", f"Fig. {args.figure}", "")])
