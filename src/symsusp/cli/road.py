"""``symsusp road`` (generate, ``classify``, ``iri``, ``analyze``) and ``symsusp trip``.

``symsusp road --class C --speed-kmh 50 --out road.csv`` writes a road in time (as it
always did); with ``--distance-based --length-m L`` it writes a profile
(``distance_m,elevation_m``). km/h only here at the edge; everything below is SI.
"""

from __future__ import annotations


from symsusp.cli import COUNT, DIMENSIONLESS, check, common_options, flag_aliases, number
from symsusp.core import limits
from symsusp.core.names import DEFAULT_MODEL
from symsusp.core.errors import (InputError, require_choice, require_integer, require_positive,
                                 require_range)
from symsusp.core.output import atomic_path, check_output_path, emit, progress

CLASSES = "ABCDEFGH"
METRIC_LABELS = {"rms_a": ("RMS acceleration (weighted)", "m/s²"),
                 "E_P": ("mean harvested power E_P", "W"),
                 "E_zdot2": ("mean-square stroke velocity E[ż²]", "m²/s²"),
                 "rms_relative_displacement": ("RMS stroke", "m")}
"""Table labels and units of the metrics of ``road analyze``."""
PATH_LABELS = {"closed_form": "closed form on the fitted PSD",
               "fitted_in_band": "fitted PSD within the measured band",
               "measured_psd": "measured PSD", "time_domain": "time domain"}

IRI_RANGE = (0.01, 1000.0)
"""Allowed IRI values, m/km: from below a new highway's (≈ 0.5) to far beyond a rough
unpaved track's (≈ 20)."""


def _generator_options(p):
    from symsusp.cli.stochastic import _road_options
    p.add_argument("--class", dest="road_class", metavar="A-H", help="ISO 8608 road class")
    p.add_argument("--speed-kmh", dest="speed_kmh", type=number, metavar="KMH",
                   help="vehicle speed, km/h (0 to 360; not with --distance-based)")
    _road_options(p, need_class=False)
    p.add_argument("--duration", type=number, default=60.0, metavar="S",
                   help=f"seconds (> 0; duration × sample rate ≤ {limits.ROAD_SAMPLES:.0e})")
    p.add_argument("--seed", type=int, default=1, metavar="N", help="random seed (≥ 0)")
    p.add_argument("--sample-rate", dest="sample_rate", type=number, default=1000.0,
                   metavar="HZ", help="samples per second")
    p.add_argument("--method", default="harmonic", metavar="NAME",
                   help="harmonic (random-phase superposition, any waviness) or white-noise "
                        "(eq. 72, w = 2)")
    p.add_argument("--distance-based", dest="distance_based", action="store_true",
                   help="write a profile along the distance (distance_m,elevation_m)")
    p.add_argument("--length-m", dest="length_m", type=number, default=None, metavar="M",
                   help="profile length, m (with --distance-based)")
    p.add_argument("--spacing-m", dest="spacing_m", type=number, default=0.05, metavar="M",
                   help="profile sample spacing, m (with --distance-based; default 0.05)")
    p.add_argument("--out", metavar="FILE", help="output CSV file (required)")


def _profile_options(p):
    p.add_argument("--profile", metavar="FILE",
                   help="profile: CSV (distance_m,elevation_m) or ERD text file")
    p.add_argument("--channel", type=int, default=1, metavar="N",
                   help="ERD channel (wheel path), 1-based (default 1)")
    p.add_argument("--resample", action="store_true",
                   help="accept a non-uniform spacing by linear interpolation")


def register(commands, optimize, chart):
    r = commands.add_parser("road", help="generate an ISO 8608 road (time or distance, CSV); "
                            "classify a profile; IRI")
    _generator_options(r)
    common_options(r, rig=False)
    from symsusp.cli.stochastic import _ALIASES
    flag_aliases(r, **_ALIASES)
    r.set_defaults(func=run_road)
    sub = r.add_subparsers(dest="road_action", metavar="[ACTION]", parser_class=type(r))
    sub.required = False

    c = sub.add_parser("classify", help="ISO 8608 class, G_d(n0) and waviness of a profile")
    _profile_options(c)
    c.add_argument("--segment-length", dest="segment_length", type=number, default=None,
                   metavar="M", help="Welch segment length, m (default: ≥ 364 m)")
    c.add_argument("--plot", metavar="FILE", help="measured PSD against the class bands "
                   "(.svg, .png, .pdf)")
    common_options(c, rig=False)
    c.set_defaults(func=run_classify)

    i = sub.add_parser("iri", help="IRI (ASTM E1926) of a profile, expected IRI of a class, "
                       "or G_d(n0) of an IRI value")
    _profile_options(i)
    g = i.add_mutually_exclusive_group()
    g.add_argument("--class", dest="iri_class", metavar="A-H",
                   help="expected IRI of an ISO 8608 class (w = 2)")
    g.add_argument("--value", dest="iri_value", type=number, metavar="M_PER_KM",
                   help="an IRI value, m/km: the G_d(n0) of the road (w = 2)")
    i.add_argument("--segment-m", dest="segment_m", type=number, default=100.0, metavar="M",
                   help="segment length for segment IRI values, m (default 100)")
    i.add_argument("--wheel-paths", dest="wheel_paths", action="store_true",
                   help="every channel of an ERD file: IRI per wheel path and their mean "
                        "(iri, segments: the mean; paths: each channel)")
    i.add_argument("--plot", metavar="FILE", help="IRI along the distance (.svg, .png, .pdf)")
    common_options(i, rig=False)
    i.set_defaults(func=run_iri)

    a = sub.add_parser("analyze", help="the rig on a measured profile: closed form on the "
                       "fitted PSD, measured PSD and time domain side by side")
    _profile_options(a)
    a.add_argument("--speed-kmh", dest="analyze_speed_kmh", type=number, required=True,
                   metavar="KMH", help="vehicle speed, km/h (> 0)")
    a.add_argument("--model", default=DEFAULT_MODEL, metavar="MODEL",
                   help="rig (default), quarter-car (point contact; --rig with a wheel) or "
                        "a model file (FILE.toml with a body_acceleration response)")
    a.add_argument("--strategies", default=None, metavar="LIST",
                   help="also drive these control strategies of Ch. 6 over the profile "
                        "(comma-separated, e.g. passive,skyhook-active; the rig only)")
    _rig_point_options(a)
    common_options(a)
    a.set_defaults(func=run_analyze)

    t = commands.add_parser("trip", help="harvested energy and comfort over a speed trace "
                            "on a class, an IRI or a profile")
    t.add_argument("--speed-trace", dest="speed_trace", required=True, metavar="FILE",
                   help="CSV time_s,speed_kmh")
    g = t.add_mutually_exclusive_group(required=True)
    g.add_argument("--class", dest="trip_class", metavar="A-H", help="ISO 8608 class")
    g.add_argument("--iri", dest="trip_iri", type=number, metavar="M_PER_KM",
                   help="road IRI, m/km (w = 2)")
    g.add_argument("--profile", metavar="FILE", help="profile (CSV or ERD)")
    t.add_argument("--channel", type=int, default=1, metavar="N", help="ERD channel (default 1)")
    t.add_argument("--resample", action="store_true",
                   help="accept a non-uniform profile spacing by linear interpolation")
    t.add_argument("--seed", type=int, default=1, metavar="N",
                   help="random seed of the road generated for the time domain")
    t.add_argument("--no-time-domain", dest="time_domain", action="store_false",
                   help="quasi-stationary closed forms only")
    t.add_argument("--model", default=DEFAULT_MODEL, metavar="MODEL",
                   help="rig (the thesis' 1-DOF rig, default), quarter-car (2-DOF, point "
                        "contact: needs unsprung_mass and tyre_stiffness in --rig, e.g. "
                        "examples/rigs/passenger_car.toml) or a model file (FILE.toml with a "
                        "body_acceleration response)")
    _rig_point_options(t)
    common_options(t)
    t.set_defaults(func=run_trip)


def _rig_point_options(p):
    p.add_argument("--k", type=number, default=None, metavar="N_PER_M",
                   help="spring constant k, N/m (default: the rig's)")
    p.add_argument("--R-load", dest="R_load", type=number, default=40.0, metavar="OHM",
                   help="load resistance R_load, Ω (≥ 0; default 40)")
    p.add_argument("--footprint", type=number, default=None, metavar="M",
                   help="tire footprint length W, m (default 0.1)")


def _rig_point(args):
    from symsusp.core.rig import load_rig
    from symsusp.roads import iso8608
    from symsusp.core.rig import ENVELOPE
    rig = load_rig(args.rig)
    k = rig.spring_constant if args.k is None else args.k
    check("--k", k, ENVELOPE["spring_constant"])
    check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
    footprint = iso8608.DEFAULT_FOOTPRINT if args.footprint is None else args.footprint
    check("--footprint", footprint, limits.FOOTPRINT)     # 1e-9 m gave E_P = 2e9 W
    return rig, k, float(rig.electrical_damping(args.R_load)), footprint


def _class_name(flag, value):
    name = str(value).upper()
    require_choice(flag, name if name in CLASSES else value, tuple(CLASSES))
    return name


def _read_profile(args):
    from symsusp.roads.profile import read_profile
    if not args.profile:
        raise InputError("--profile = (none) is required: a CSV (distance_m,elevation_m) or "
                         "ERD file")
    return read_profile(args.profile, args.channel, args.resample)


def run_road(args):
    """Generate a road: in time (as ``symsusp road`` always did) or along the distance."""
    import numpy as np

    from symsusp.cli.stochastic import _road_from_args, check_time_road_flags
    from symsusp.roads import iso8608 as road_mod
    if args.road_class is None:
        raise InputError("--class = (none) is required: one of " + ", ".join(CLASSES))
    if args.out is None:
        raise InputError("--out = (none) is required: an output CSV file")
    if args.distance_based:
        return _run_profile_generator(args)
    if args.speed_kmh is None:
        raise InputError("--speed-kmh = (none) is required (or --distance-based)")
    require_choice("--method", args.method, ("harmonic", "white-noise"))
    check_time_road_flags(args)
    road = _road_from_args(args)
    if args.method == "white-noise":
        if road.waviness != 2.0:
            raise InputError(parameter="--waviness", value=args.waviness,
                             detail="is outside the range [2, 2] of the white-noise "
                                    "method; use --method harmonic")
        t, y, v = road_mod.white_noise_profile(road.speed, road.roughness, args.duration,
                                               args.sample_rate, args.seed)
    else:
        t, y, v = road_mod.harmonic_profile(road.speed, road.roughness, args.duration,
                                            args.sample_rate, args.seed, road.waviness)
    with atomic_path(args.out) as tmp:
        np.savetxt(tmp, np.column_stack([t, y, v]), delimiter=",", fmt="%.9g",
                   header="time_s,displacement_m,velocity_m_per_s", comments="")
    out = {"out": str(args.out), "samples": int(t.size), "rms_displacement": float(np.std(y)),
           "rms_velocity": float(np.std(v))}
    emit(out, args.json, [("road written to", out["out"], ""),
                          ("samples", out["samples"], COUNT),
                          ("RMS road displacement", out["rms_displacement"], "m"),
                          ("RMS road velocity", out["rms_velocity"], "m/s")])


def _run_profile_generator(args):
    import numpy as np

    from symsusp.roads import iso8608
    from symsusp.roads.profile import SPACING_RANGE, generate, write_csv
    check_output_path(args.out, "--out")
    require_integer("--seed", args.seed, limits.SEED.low, limits.SEED.high)
    name = _class_name("--class", args.road_class)
    require_choice("--class-level", args.class_level, iso8608.CLASS_LEVELS)
    require_range("--waviness", args.waviness, 0.0, 10.0)
    if args.length_m is None:
        raise InputError("--length-m = (none) is required with --distance-based")
    require_positive("--length-m", args.length_m, "m")
    require_range("--spacing-m", args.spacing_m, *SPACING_RANGE, low_open=False, unit="m")
    if args.length_m / args.spacing_m < 16:
        raise InputError(parameter="--length-m", value=args.length_m,
                         detail=f"m is outside the allowed range [{16 * args.spacing_m:g}, "
                                f"{5e7 * args.spacing_m:g}] m (16 to 5e7 samples of "
                                f"--spacing-m {args.spacing_m:g} m)")
    if args.length_m / args.spacing_m > 5e7:
        raise InputError(f"--length-m / --spacing-m = {args.length_m / args.spacing_m:g} "
                         "samples is outside the allowed range [16, 5e7]")
    profile = generate(iso8608.class_roughness(name, args.class_level), args.length_m,
                       args.spacing_m, args.seed, args.waviness)
    write_csv(args.out, profile)
    out = {"out": str(args.out), "samples": int(profile.elevation.size),
           "spacing_m": profile.spacing, "length_m": profile.length,
           "rms_elevation": float(np.std(profile.elevation))}
    emit(out, args.json, [("profile written to", out["out"], ""),
                          ("samples", out["samples"], COUNT),
                          ("sample spacing", out["spacing_m"], "m"),
                          ("profile length", out["length_m"], "m"),
                          ("RMS elevation", out["rms_elevation"], "m")])


def _check_plot(args):
    from symsusp.core.output import FIGURE_FORMATS
    if args.plot:
        check_output_path(args.plot, "--plot", FIGURE_FORMATS)


def run_classify(args):
    from symsusp.roads.classify import classify
    _check_plot(args)
    profile = _read_profile(args)
    if args.segment_length is not None:
        require_positive("--segment-length", args.segment_length, "m")
    result = classify(profile, args.segment_length)
    out = result.to_dict()
    out["notes"] = list(profile.notes)
    if args.plot:
        from symsusp.plotting.roads import classification_plot
        progress(f"plot -> {args.plot}", args.quiet)
        with atomic_path(args.plot) as tmp:
            classification_plot(result, tmp, title=profile.source)
        out["plot"] = str(args.plot)
    rows = [("ISO 8608 class", out["class"], ""),
            ("roughness G_d(n0)", out["roughness"], "m³"),
            ("waviness w", out["waviness"], DIMENSIONLESS),
            ("fitted band from", out["band"][0], "cycle/m"),
            ("fitted band to", out["band"][1], "cycle/m")]
    if args.plot:
        rows.append(("plot written to", out["plot"], ""))
    emit(out, args.json, rows)


def run_iri(args):
    from symsusp.roads import iri
    from symsusp.roads.classify import class_of
    given = [args.profile is not None, args.iri_class is not None, args.iri_value is not None]
    if sum(given) != 1:
        raise InputError("road iri: exactly one of --profile, --class, --value is required")
    if args.iri_class is not None:
        from symsusp.roads import iso8608
        name = _class_name("--class", args.iri_class)
        roughness = iso8608.class_roughness(name)
        out = {"class": name, "roughness": roughness,
               "iri": iri.expected_iri(roughness), "iri_point": iri.expected_iri_point(roughness)}
        rows = [("ISO 8608 class", name, ""), ("roughness G_d(n0)", roughness, "m³"),
                ("expected IRI (tyre footprint)", out["iri"], "m/km"),
                ("expected IRI (point contact)", out["iri_point"], "m/km")]
        return emit(out, args.json, rows)
    if args.iri_value is not None:
        require_range("--value", args.iri_value, IRI_RANGE[0], IRI_RANGE[1], low_open=False,
                      unit="m/km")
        roughness = iri.roughness_from_iri(args.iri_value)
        out = {"iri": args.iri_value, "roughness": roughness, "waviness": 2.0,
               "class": class_of(roughness)}
        rows = [("IRI", args.iri_value, "m/km"), ("roughness G_d(n0) (w = 2)", roughness, "m³"),
                ("ISO 8608 class", out["class"], "")]
        return emit(out, args.json, rows)
    _check_plot(args)
    require_positive("--segment-m", args.segment_m, "m")
    if args.wheel_paths:
        return _run_wheel_paths(args)
    profile = _read_profile(args)
    result = iri.iri(profile, args.segment_m)
    out = result.to_dict()
    out["notes"] = list(profile.notes)
    if args.plot:
        from symsusp.plotting.roads import iri_plot
        progress(f"plot -> {args.plot}", args.quiet)
        with atomic_path(args.plot) as tmp:
            iri_plot(result, tmp, title=profile.source)
        out["plot"] = str(args.plot)
    rows = [("IRI", out["iri"], "m/km"),
            (f"segments of {args.segment_m:g} m", len(out["segments"]), COUNT)]
    if args.plot:
        rows.append(("plot written to", out["plot"], ""))
    emit(out, args.json, rows)


def _run_wheel_paths(args):
    """IRI of every channel and their mean (the mean roughness index of the wheel paths)."""
    from symsusp.roads import iri
    from symsusp.roads.profile import channel_count, read_profile
    if not args.profile:
        raise InputError("--profile = (none) is required with --wheel-paths")
    paths = []
    for channel in range(1, channel_count(args.profile) + 1):
        profile = read_profile(args.profile, channel, args.resample)
        result = iri.iri(profile, args.segment_m)
        paths.append({"channel": channel, "notes": list(profile.notes), **result.to_dict()})
    segments = [{"start_m": seg["start_m"], "end_m": seg["end_m"],
                 "iri": sum(p["segments"][j]["iri"] for p in paths) / len(paths)}
                for j, seg in enumerate(paths[0]["segments"])]
    out = {"iri": sum(p["iri"] for p in paths) / len(paths), "segments": segments,
           "paths": paths}
    if args.plot:
        from symsusp.plotting.roads import iri_plot
        progress(f"plot -> {args.plot}", args.quiet)
        result = iri.iri(read_profile(args.profile, 1, args.resample), args.segment_m)
        with atomic_path(args.plot) as tmp:
            iri_plot(result, tmp, title=f"{args.profile} (channel 1)")
        out["plot"] = str(args.plot)
    rows = [("IRI (mean of the wheel paths)", out["iri"], "m/km")] + [
        (f"IRI of channel {p['channel']}", p["iri"], "m/km") for p in paths]
    emit(out, args.json, rows)


def _strategy_names(args):
    from symsusp.control.laws import STRATEGIES
    if not args.strategies:
        return []
    if args.model != DEFAULT_MODEL:
        raise InputError(f"--strategies = {args.strategies!r} runs the {DEFAULT_MODEL} only; "
                         f"leave out --model {args.model}")
    names = [n.strip() for n in args.strategies.split(",") if n.strip()]
    for name in names:
        require_choice("--strategies", name, STRATEGIES)
    return names


def _road_model(args, shipped):
    """The model of ``--model``: a shipped one of ``shipped`` or a model file (derived on
    first use)."""
    from symsusp.models import get_model
    from symsusp.models.spec import looks_like_file
    from symsusp.stochastic.road_state import require_road_model
    if looks_like_file(args.model):
        from symsusp.models.user import load
        model = load(args.model)
        require_road_model(model)
        return model
    require_choice("--model", args.model, shipped)
    return get_model(args.model)


def run_analyze(args):
    from symsusp.roads import measured
    names = _strategy_names(args)
    profile = _read_profile(args)
    require_positive("--speed-kmh", args.analyze_speed_kmh, "km/h")
    _road_model(args, measured.MODELS)
    rig, k, c, footprint = _rig_point(args)
    try:
        result = measured.compare(rig, profile, args.analyze_speed_kmh / 3.6, k, c, footprint,
                                  model=args.model).to_dict()
    except InputError as exc:
        if not str(exc).startswith("profile length"):
            raise
        raise InputError(parameter="--profile", value=args.profile,
                         detail=f"is too short for --speed-kmh {args.analyze_speed_kmh:g}: "
                                f"{exc}") from None
    if names:
        result["control"] = measured.control_strategies(
            rig, profile, args.analyze_speed_kmh / 3.6, names, args.R_load, footprint).to_dict()
    out = {"model": args.model, "speed": args.analyze_speed_kmh / 3.6, "k": k, "c": c,
           **result,
           "notes": list(profile.notes)}
    rows = []
    for key in measured.METRICS:
        label, unit = METRIC_LABELS[key]
        for path in ("closed_form", "fitted_in_band", "measured_psd", "time_domain"):
            rows.append((f"{label}: {PATH_LABELS[path]}", result[path][key], unit))
    for name, values in result.get("control", {}).items():
        rows.append((f"mean harvested power, {name} control (time domain)",
                     values["mean_power"], "W"))
    emit(out, args.json, rows)


def run_trip(args):
    from symsusp.roads import trip
    model = _road_model(args, trip.MODELS)
    if args.footprint is not None and not model.uses_footprint:
        raise InputError(f"--footprint = {args.footprint:g} is not used by --model "
                         f"{args.model} (point contact); leave it out")
    trace = trip.read_speed_trace(args.speed_trace)
    rig, k, c, footprint = _rig_point(args)
    road = {}
    if args.trip_class is not None:
        road["road_class"] = _class_name("--class", args.trip_class)
    elif args.trip_iri is not None:
        require_range("--iri", args.trip_iri, IRI_RANGE[0], IRI_RANGE[1], low_open=False,
                      unit="m/km")
        road["iri_value"] = args.trip_iri
    else:
        road["profile"] = _read_profile(args)
    result = trip.trip(rig, trace, k, c, footprint=footprint, seed=args.seed,
                       time_domain_path=args.time_domain, model=args.model, **road).to_dict()
    rows = [("harvested energy (closed forms)", result["energy_wh"], "W·h"),
            ("harvested energy per km", result["energy_wh_per_km"], "W·h/km"),
            ("distance", result["distance_km"], "km"),
            ("RMS acceleration (weighted, over the trip)", result["rms_a"], "m/s²")]
    if result["time_domain"]:
        td = result["time_domain"]
        low, high = td["spatial_band"]
        rows += [("harvested energy (time domain)", td["energy_wh"], "W·h"),
                 ("RMS acceleration (time domain)", td["rms_a"], "m/s²"),
                 (f"road band of the time domain, {low:.4g}-{high:.4g} cycle/m", "", ""),
                 ("harvested energy (closed forms, that band)", td["expected_energy_wh"],
                  "W·h"),
                 ("RMS acceleration (closed forms, that band)", td["expected_rms_a"], "m/s²")]
    emit(result, args.json, rows)
