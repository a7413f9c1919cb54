"""``symsusp duffing``, ``symsusp piecewise``, ``symsusp chart duffing|piecewise`` (Ch. 5)."""

from __future__ import annotations

import math

import numpy as np

from symsusp.cli import DIMENSIONLESS, check, common_options, flag_aliases, missing_as_text, number
from symsusp.core import limits
from symsusp.core.errors import (InputError, format_number, require_choice, require_integer,
                                 require_range)
from symsusp.core.output import FIGURE_FORMATS, atomic_path, check_output_path, emit, progress
from symsusp.core.rig import ENVELOPE

MU = limits.Interval(1e-3, 100.0, "1", low_open=False, note="scaled damping")
FORCING = limits.Interval(1e-6, 1000.0, "1", low_open=False, note="scaled forcing")
CUBIC = limits.Interval(-100.0, 100.0, "1", low_open=False, note="scaled cubic stiffness")
CUBIC_MIN = 1e-6
"""Smallest non-zero |k_N*| (a smaller one is a linear spring up to rounding), 1."""
SIGMA_MAX = 100.0
"""Largest detuning σ, 1 (the thesis sweeps σ up to 25; ω* = 1 + εσ up to 100)."""
GAP = limits.Interval(1e-6, 0.5, "m", low_open=False,
                      note="clearance before the second spring")
_ALIASES = dict(epsilon="epsilon", mu="mu", f="f", kN="kN", sigma="sigma",
                points="points", k1="k1", k2="k2", amplitude="amplitude", gap="gap",
                load_resistance="R_load", f_low="f_low", f_high="f_high")
_ALIASES.update({"R-load": "R_load", "f-low": "f_low", "f-high": "f_high"})


def register(commands, optimize, chart):
    """Add ``duffing``, ``piecewise`` and ``chart duffing|piecewise`` to the argparse
    subparsers ``commands`` and ``chart`` (``optimize`` is unused: no optimiser here)."""
    d = commands.add_parser("duffing", help="Duffing suspension: multiple scales vs harmonic "
                            "balance (thesis Ch. 5.2)")
    d.add_argument("--epsilon", type=number, required=True, metavar="NUMBER",
                   help="small parameter ε in (0, 1)")
    d.add_argument("--mu", type=number, required=True, metavar="NUMBER",
                   help="scaled damping μ > 0")
    d.add_argument("--f", type=number, required=True, metavar="NUMBER", help="scaled forcing f > 0")
    d.add_argument("--kN", type=number, required=True, metavar="NUMBER",
                   help="scaled cubic stiffness k_N*")
    g = d.add_mutually_exclusive_group(required=True)
    g.add_argument("--sigma", type=number, metavar="NUMBER", help="detuning σ")
    g.add_argument("--sigma-range", type=number, nargs=2, metavar=("A", "B"),
                   help="sweep σ from A up to B and back")
    d.add_argument("--points", type=int, default=301, metavar="N",
                   help=f"σ points for --sigma-range (3 to {limits.DUFFING_POINTS})")
    common_options(d, rig=False)
    flag_aliases(d, **_ALIASES)
    d.set_defaults(func=run_duffing)

    p = commands.add_parser("piecewise", help="piecewise-linear spring rig: bandwidth, E_p, "
                            "FoM vs the linear rig (thesis Ch. 5.4, Table 5.2)")
    _piecewise_options(p)
    p.add_argument("--method", choices=("averaging", "numerical"), default="averaging",
                   metavar="NAME",
                   help="averaging (eq. 155) or harmonic balance")
    common_options(p)
    flag_aliases(p, **_ALIASES)
    p.set_defaults(func=run_piecewise)

    c = chart.add_parser("duffing", help="Fig. 5.4/5.6: frequency response, sweeps, HB")
    c.add_argument("--epsilon", type=number, default=0.1, metavar="NUMBER",
                   help="small parameter ε in (0, 1) (0.1)")
    c.add_argument("--mu", type=number, default=1.51, metavar="NUMBER",
                   help="scaled damping μ > 0 (1.51)")
    c.add_argument("--f", type=number, default=19.10, metavar="NUMBER",
                   help="scaled forcing f > 0 (19.1)")
    c.add_argument("--kN", type=number, default=1.1, metavar="NUMBER",
                   help="scaled cubic stiffness k_N* (1.1)")
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.png/.svg/.pdf)")
    common_options(c, rig=False)
    flag_aliases(c, **_ALIASES)
    c.set_defaults(func=run_chart_duffing)
    c = chart.add_parser("piecewise", help="Fig. 5.13/5.14: piecewise frequency response")
    _piecewise_options(c)
    c.add_argument("--out", required=True, metavar="FILE", help="output file (.png/.svg/.pdf)")
    common_options(c)
    flag_aliases(c, **_ALIASES)
    c.set_defaults(func=run_chart_piecewise)


def _piecewise_options(p):
    p.add_argument("--amplitude", type=number, default=0.007, metavar="M",
                   help="base amplitude Y, m (0.007)")
    p.add_argument("--gap", type=number, default=0.004, metavar="M",
                   help="clearance Δ, m (0.004)")
    p.add_argument("--R-load", dest="R_load", type=number, default=490.0, metavar="OHM",
                   help="load resistance R_load, Ω (490)")
    p.add_argument("--k1", type=number, default=25288.0, metavar="N_PER_M",
                   help="first spring k1, N/m (25288)")
    p.add_argument("--k2", type=number, default=116109.0, metavar="N_PER_M",
                   help="second spring k2, N/m (116109)")
    p.add_argument("--f-low", dest="f_low", type=number, default=2.0, metavar="HZ",
                   help="lowest frequency, Hz (2)")
    p.add_argument("--f-high", dest="f_high", type=number, default=10.0, metavar="HZ",
                   help="highest frequency, Hz (10)")


def _duffing_params(args):
    from symsusp.nonlinear.duffing import DuffingParameters
    require_range("--epsilon", args.epsilon, 0.0, 1.0, high_open=True)
    check("--mu", args.mu, MU)
    check("--f", args.f, FORCING)
    check("--kN", args.kN, CUBIC)
    if 0 < abs(args.kN) < CUBIC_MIN:
        raise InputError(parameter="--kN", value=args.kN,
                         detail=f"is outside the allowed range: 0 (linear) or "
                                f"{format_number(CUBIC_MIN)} ≤ |kN| ≤ "
                                f"{format_number(CUBIC.high)}")
    return DuffingParameters(args.epsilon, args.mu, args.f, args.kN)


def _check_sigma(flag, value, epsilon):
    require_range(flag, value, -1.0 / epsilon, SIGMA_MAX,
                  unit=f"(ω* = 1 + εσ must be > 0 at ε = {epsilon!r})")


def duffing_result(p, sigma=None, sigma_range=None, points=301) -> dict:
    """The ``symsusp duffing`` contract (see the issue); all quantities nondimensional.

    Parameters
    ----------
    p : DuffingParameters
        ε, μ, f, k* of eq. 94.
    sigma : float, optional
        Detuning σ: return the multiple-scales ``branches`` and the harmonic-balance
        ``numerical`` states at σ.
    sigma_range : (float, float), optional
        Sweep σ up and down over [A, B] with ``points`` values: curves, jump σ and
        turning points.
    """
    from symsusp.nonlinear import duffing as D
    if sigma is not None:
        D.check_sigma(p, sigma)
        amp, gam, st = D.mms_steady_states(p, [sigma])
        ok = ~np.isnan(amp[0])
        branches = [{"a": float(a), "gamma": float(g), "stable": bool(s)}
                    for a, g, s in zip(amp[0][ok], gam[0][ok], st[0][ok])]
        return {"sigma": sigma, "branches": branches, "numerical": D.hb_states_at(p, sigma)}
    lo, hi = sigma_range
    D.check_sigma_range(lo, hi)
    D.check_sigma(p, lo, "sigma-range low")
    require_integer("points", points, 3, limits.DUFFING_POINTS)
    s = np.linspace(lo, hi, points)
    up, g_up = D.mms_sweep(p, s)
    dn, g_dn = D.mms_sweep(p, s[::-1])
    num = D.hb_sweeps(p, s)
    return {"sigma": s, "up": {"a": up, "gamma": g_up},
            "down": {"a": dn[::-1], "gamma": g_dn[::-1]},
            "jump_up": D.jump_sigmas(s, up), "jump_down": D.jump_sigmas(s[::-1], dn),
            "turning_points": D.mms_folds(p),
            "numerical": {"up": num.up, "down": num.down,
                          "turning_points": np.sort(num.folds)}}


def run_duffing(args):
    """``symsusp duffing``: multiple scales and harmonic balance at σ or over a σ range."""
    p = _duffing_params(args)
    if args.sigma is not None:
        _check_sigma("--sigma", args.sigma, args.epsilon)
    else:
        lo, hi = args.sigma_range
        _check_sigma("--sigma-range A", lo, args.epsilon)
        _check_sigma("--sigma-range B", hi, args.epsilon)
        require_range("--sigma-range B", hi, lo, math.inf, high_open=True, unit="(above A)")
        require_integer("--points", args.points, 3, limits.DUFFING_POINTS)
    if args.sigma is not None:
        res = duffing_result(p, sigma=args.sigma)
        rows = [("detuning σ", args.sigma, DIMENSIONLESS)]
        for method, states in (("multiple scales", res["branches"]),
                               ("harmonic balance", res["numerical"])):
            if not states:
                rows.append((f"{method}: steady states", "none", ""))
            for i, b in enumerate(states, 1):
                name = f"{method}, state {i} ({'stable' if b['stable'] else 'unstable'})"
                rows += [(f"{name}: amplitude a", b["a"], DIMENSIONLESS),
                         (f"{name}: phase γ", b["gamma"], "rad")]
    else:
        res = duffing_result(p, sigma_range=args.sigma_range, points=args.points)
        rows = [missing_as_text("jump σ sweeping up", res["jump_up"], DIMENSIONLESS,
                                "none (no jump)"),
                missing_as_text("jump σ sweeping down", res["jump_down"], DIMENSIONLESS,
                                "none (no jump)")]
        for method, folds in (("multiple scales", res["turning_points"]),
                              ("harmonic balance", res["numerical"]["turning_points"])):
            if len(folds) == 0:
                rows.append((f"{method}: turning points", "none", ""))
            rows += [(f"{method}: turning point {i} σ", float(v), DIMENSIONLESS)
                     for i, v in enumerate(folds, 1)]
    emit(res, args.json, rows)


def _piecewise_rig(args):
    from symsusp.nonlinear.piecewise import PiecewiseRig, check_frequency_range
    from symsusp.core.rig import load_rig
    check("--amplitude", args.amplitude, limits.AMPLITUDE)
    check("--gap", args.gap, GAP)
    check("--R-load", args.R_load, limits.Interval(0.0, limits.LOAD_RESISTANCE.high, "Ω",
                                                   note="R_load > 0"))
    check("--k1", args.k1, ENVELOPE["spring_constant"])
    check("--k2", args.k2, limits.Interval(0.0, ENVELOPE["spring_constant"].high, "N/m",
                                           low_open=False))
    check("--f-low", args.f_low, limits.FREQUENCY)
    check("--f-high", args.f_high, limits.FREQUENCY)
    require_range("--f-high", args.f_high, args.f_low, math.inf, high_open=True, unit="Hz")
    pr = PiecewiseRig(load_rig(args.rig), args.k1, args.k2, args.amplitude, args.gap,
                      args.R_load)
    check_frequency_range(args.f_low, args.f_high)
    return pr


def run_piecewise(args):
    """``symsusp piecewise``: bandwidth (Hz), E_p (W) and FoM (W·Hz), linear vs piecewise."""
    from symsusp.nonlinear.piecewise import summary
    require_choice("--method", args.method, ("averaging", "numerical"))
    pr = _piecewise_rig(args)
    progress(f"piecewise: {args.method} over {args.f_low:g}-{args.f_high:g} Hz", args.quiet)
    res = summary(pr, args.f_low, args.f_high, args.method).to_dict()
    res.pop("curves")
    lin, non = res["linear"], res["nonlinear"]
    names = {"f_peak": "peak frequency f_peak", "f_low": "band from f_low",
             "f_high": "band to f_high", "f_jump": "jump frequency f_jump"}
    rows = [("linear rig: bandwidth", lin["bandwidth_hz"], "Hz"),
            ("linear rig: band-mean power E_p", lin["E_p"], "W"),
            ("linear rig: figure of merit FoM = E_p·Δf", lin["FoM"], "W·Hz"),
            ("linear rig: peak frequency f_peak", lin["f_peak"], "Hz"),
            ("piecewise rig: bandwidth", non["bandwidth_hz"], "Hz"),
            ("piecewise rig: band-mean power E_p", non["E_p"], "W"),
            ("piecewise rig: figure of merit FoM = E_p·Δf", non["FoM"], "W·Hz")]
    for d in ("up", "down"):
        rows += [missing_as_text(f"piecewise rig, sweep {d}: {names.get(k, k)}", v, "Hz",
                                 "none (no jump)") for k, v in non[d].items()]
    emit(res, args.json, rows)


def run_chart_duffing(args):
    """``symsusp chart duffing``: Fig. 5.4/5.6-style frequency response to ``--out``."""
    from symsusp.plotting.nonlinear import duffing_response
    check_output_path(args.out, "--out", FIGURE_FORMATS)
    p = _duffing_params(args)
    progress(f"chart duffing -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        duffing_response(tmp, p)
    emit({"out": str(args.out), "figure": "duffing frequency response"}, args.json,
         [("figure written to", str(args.out), ""),
          ("figure", "duffing frequency response", "")])


def run_chart_piecewise(args):
    """``symsusp chart piecewise``: Fig. 5.13/5.14-style stroke response to ``--out``."""
    from symsusp.plotting.nonlinear import piecewise_response
    check_output_path(args.out, "--out", FIGURE_FORMATS)
    pr = _piecewise_rig(args)
    progress(f"chart piecewise -> {args.out}", args.quiet)
    with atomic_path(args.out) as tmp:
        piecewise_response(tmp, pr, np.linspace(args.f_low, args.f_high, 801))
    emit({"out": str(args.out), "figure": "piecewise frequency response"}, args.json,
         [("figure written to", str(args.out), ""),
          ("figure", "piecewise frequency response", "")])
