"""Report section for Chapter 6: control strategies and the self-powered skyhook."""

from __future__ import annotations

import math

import numpy as np

from symsusp.control import runs as C
from symsusp.plotting import control as charts
from symsusp.control.laws import STRATEGIES
from symsusp.control.excitations import Chirp, SpeedHump
from symsusp.core.output import progress
from symsusp.reference import control_ivp
from symsusp.reference.control_rk4 import method_comparison
from symsusp.reference.errata import control as evidence
from symsusp.report.sections import (Check, Erratum, Figure, Section, Table, is_thesis_rig,
                                     not_applicable)

#: Thesis 6.1.5 (text below Fig. 6.4): decrease of |ẍ| vs passive at Points 1-3, %.
#: None: the thesis gives no number for that point.
THESIS_BUMP_DECREASE = {
    "skyhook-onoff": (10.3, 11.2, 28.4),
    "rakheja-sankar-onoff": (10.3, 11.2, 16.2),
    "modified-skyhook": (11.3, 56.8, 43.0),
}

FIG_6_10 = ("passive", "skyhook-onoff", "modified-skyhook", "self-powered")

BUMP_POINTS = ("Points: 1 = first positive maximum (rising half of the hump), 2 = trough on "
               "the hump, 3 = just before the wheel leaves the hump (ÿ jumps there, Point 4); "
               "the last column repeats the run with a 10 kHz controller.")


def _ratio_text(value) -> str:
    return "—" if not np.isfinite(value) else f"{value:.3f}"


def build(outdir, rig, quiet=False) -> Section:
    """Figs. 6.3-6.6, 6.9-6.11, the bump percentages, the energy ledger and checks."""
    progress("ch6: control strategies (bump, frequency response, chirp)", quiet)
    params = C.control_parameters(rig)
    bump = SpeedHump()
    figures, tables, checks, notices = [], [], [], []

    # -- bump (Figs. 6.3, 6.4) -------------------------------------------------------------
    bump_res = C.simulate_strategies(rig, STRATEGIES, [bump], params)
    by = {r.strategy: r for r in bump_res}
    f63 = Figure("fig_6_3.svg", "Speed-hump profile: 350 mm wide, 50 mm high at 12.6 km/h "
                 "(eq. 185).", "Fig. 6.3")
    charts.excitation_profile(bump, outdir / f63.filename, duration=0.2)
    f64 = Figure("fig_6_4.svg", "Absolute acceleration over the speed hump for every "
                 "strategy (1 kHz controller).", "Fig. 6.4")
    charts.acceleration_series(bump_res, outdir / f64.filename, t_max=0.4,
                               title="speed hump: absolute acceleration")
    figures += [f63, f64]
    passive = np.array(C.bump_peaks(by["passive"]))
    # the same at a 10 kHz controller: how much of the difference is controller latency
    fine_s = ("passive",) + tuple(THESIS_BUMP_DECREASE)
    fine = {r.strategy: r for r in C.simulate_strategies(rig, fine_s, [bump], params,
                                                         time_step=1e-4)}
    passive_fine = np.array(C.bump_peaks(fine["passive"]))
    p1_gap = max(abs(C.percent_change(C.bump_peaks(fine[s]), passive_fine)[0] + v[0])
                 for s, v in THESIS_BUMP_DECREASE.items())
    f_n = math.sqrt(rig.spring_constant / rig.equivalent_mass) / (2 * math.pi)
    thesis_rig = is_thesis_rig(rig)
    if thesis_rig:
        progress("ch6: readings of eq. 182 (variants, 10 kHz, averaged acceleration)", quiet)
        ev = evidence.modified_skyhook_readings(rig, params, bump, fine, by, f_n)
    else:
        ev = None
        notices.append(not_applicable(
            "Readings of eq. 182 (why the thesis' modified-skyhook percentages are not "
            "reproduced)", "they test the thesis' printed bump and low-band numbers, which "
            "describe the thesis rig"))
    msk_fine = C.percent_change(C.bump_peaks(fine["modified-skyhook"]), passive_fine)
    rows = []
    for s in STRATEGIES[1:]:
        change = C.percent_change(C.bump_peaks(by[s]), passive)
        thesis = THESIS_BUMP_DECREASE.get(s)
        ch_fine = C.percent_change(C.bump_peaks(fine[s]), passive_fine) if thesis else None
        for i in range(3):
            t_val = f"-{thesis[i]:.1f}" if thesis else "—"
            diff = f"{change[i] + thesis[i]:+.1f}" if thesis else "—"
            f_val = f"{ch_fine[i]:+.1f}" if thesis else "—"
            rows.append([s, f"Point {i + 1}", f"{C.bump_peaks(by[s])[i]:.2f}",
                         f"{passive[i]:.2f}", t_val, f"{change[i]:+.1f}", diff, f_val])
    tables.append(Table(
        "Peak absolute acceleration over the speed hump: change vs passive (%)",
        thesis="Fig. 6.4 / 6.1.5",
        columns=["strategy", "point", "|ẍ| (m/s²)", "passive |ẍ| (m/s²)", "thesis (%)",
                 "symsusp 1 kHz (%)", "difference (pp)", "symsusp 10 kHz (%)"], rows=rows,
        thesis_columns=(4, 6), user_note=BUMP_POINTS,
        note="" if ev is None else
        "Points: 1 = first positive maximum (rising half of the hump), 2 = trough on "
             "the hump, 3 = just before the wheel leaves the hump (ÿ jumps there, Point 4). "
             "The thesis quotes one pair (10.3 %, 11.2 %) for 'both semi-active methods' "
             "and one value at Point 3 per method; here both on-off laws have identical "
             "Points 1-2 because they switch identically while the hump rises. Differences "
             "come from (i) the controller model: symsusp decides at 1 kHz and holds the "
             "choice for the period, the thesis' Matlab model is continuous (solver and "
             "step not given) - the last column repeats the run at 10 kHz, where Point 1 "
             f"moves to within {p1_gap:.1f} pp of the thesis: the 1 kHz gap at Point 1 is "
             "controller latency; (ii) the modified skyhook switches between +c_sky ż and "
             "-c_sky ż every period on the trough (a sampled sliding mode on ẋ = 0, "
             f"visible in Fig. 6.4): its Point 2 is {msk_fine[1]:+.1f} % at 10 kHz, and "
             f"{ev.averaged[1]:+.1f} % (Point 1 {ev.averaged[0]:+.1f} %) with ẍ averaged "
             f"over 1 ms ({ev.averaged_100k[1]:+.1f} % at 100 kHz: converged; "
             f"{ev.averaged_short[1]:+.1f} % averaged over 0.2 ms), which "
             "removes the chatter and approximates a continuous-time (sliding, Filippov) "
             "controller - closer to, but not, the thesis' -56.8 %. The other "
             "readings do not reproduce it either: c_min = 0 and c_max = c_sky = c(40 Ω) as "
             "the thesis states (6.1.5); with the full skyhook force c_sky ẋ where "
             "ẋ(ẋ-ẏ) < 0 (the text's 'active Skyhook control') Point 2 is "
             f"{ev.full_skyhook_force[1]:+.1f} %; without the inertance (m' → 0) the passive "
             f"peaks become {', '.join(f'{v:.1f}' for v in ev.passive_no_inertance)} "
             f"m/s² and Point 2 {ev.no_inertance[1]:+.1f} %; even the fully active "
             f"skyhook (eq. 174, same c_sky) reaches only {ev.active[1]:+.1f} %. "
             "Thesis ambiguous: it gives neither its solver nor its controller rate, nor how "
             "it read a point on a chattering curve; (iii) the thesis reads the values off "
             "its own curves."))

    # -- frequency response (Figs. 6.5, 6.6) -----------------------------------------------
    resp = C.frequency_response(rig, STRATEGIES, params)
    f65 = Figure("fig_6_5.svg", "Acceleration transmissibility RMS(ẍ)/RMS(ÿ), 20 mm "
                 "harmonic base motion, steady state.", "Fig. 6.5")
    charts.transmissibility_chart(resp, STRATEGIES, outdir / f65.filename)
    f66 = Figure("fig_6_6.svg", "RMS of the acceleration transmissibility over 2-9 Hz "
                 "(lower is better).", "Fig. 6.6")
    charts.rms_transmissibility_chart(resp, STRATEGIES, outdir / f66.filename)
    figures += [f65, f66]
    rms_p = resp.rms_transmissibility[0]
    low = resp.frequencies < f_n
    tr = resp.transmissibility
    def mean_ratio(band):   # mean ratio to passive over the band (NaN: band empty)
        if not band.any():
            return np.full(len(STRATEGIES), np.nan)
        return np.mean(tr[:, band] / tr[0, band], axis=1)
    ratio_low, ratio_high = mean_ratio(low), mean_ratio(~low)
    better_low = [s for s, v in zip(STRATEGIES, ratio_low) if v < 0.99]
    worse_low = [s for s, v in zip(STRATEGIES, ratio_low) if v > 1.01]
    i_mod = STRATEGIES.index("modified-skyhook")
    mod_worse = resp.frequencies[tr[i_mod] > tr[0] * (1 + 1e-3)]
    tables.append(Table(
        "RMS acceleration transmissibility over 2-9 Hz", thesis="Fig. 6.6",
        columns=["strategy", "RMS transmissibility", "change vs passive (%)",
                 f"mean ratio to passive below f_n = {f_n:.2f} Hz",
                 "mean ratio to passive above f_n"],
        rows=[[s, f"{v:.4f}", f"{100 * (v / rms_p - 1):+.1f}", _ratio_text(lo),
               _ratio_text(hi)]
              for s, v, lo, hi in zip(STRATEGIES, resp.rms_transmissibility, ratio_low,
                                      ratio_high)],
        user_note=(f"Mean ratio to passive below f_n (1 % margin): better "
                   f"{', '.join(better_low) or 'none'}; worse {', '.join(worse_low) or 'none'}"
                   f"; above f_n: better "
                   f"{', '.join(s for s, v in zip(STRATEGIES, ratio_high) if v < 0.99) or 'none'}"
                   "; '—': no test frequency (2-9 Hz) on that side of f_n."),
        note="" if ev is None else
        "The thesis prints no numbers for Fig. 6.6. Mean ratio to passive below f_n "
             f"(1 % margin): better {', '.join(better_low) or 'none'}; worse "
             f"{', '.join(worse_low) or 'none'}; the others about equal. Above f_n: better "
             f"{', '.join(s for s, v in zip(STRATEGIES, ratio_high) if v < 0.99) or 'none'}"
             ". As in the thesis, the semi-active laws do not gain below f_n and "
             "Rakheja-Sankar on-off is worse there. Unlike the thesis (a reduction over the "
             "whole band), the modified skyhook is above passive at "
             f"{', '.join(f'{f:g}' for f in mod_worse) or 'no'} Hz. Not reproduced, and not "
             "a controller artefact: with a 10 kHz controller and ẍ averaged over 1 ms "
             "(continuous-time limit) its ratio to passive at "
             f"{', '.join(f'{f:g}' for f in ev.low_frequencies)} Hz is "
             f"{', '.join(f'{v:.3f}' for v in ev.low_ratio)}; reading eq. 182's "
             "negative branch as the full skyhook force c_sky ẋ gives "
             f"{', '.join(f'{v:.3f}' for v in ev.low_ratio_full_skyhook_force)}. Below f_n the "
             "stroke velocity is small (the mass follows the base), so the law's force "
             "c_sky|ż| sgn(ẋ) cannot supply the skyhook force c_sky ẋ; only the fully active "
             "skyhook (eq. 174) is below passive over the whole band, as the thesis "
             "describes for the modified skyhook."))

    # -- chirp (Figs. 6.9-6.11) ------------------------------------------------------------
    chirp = Chirp()
    chirp_res = C.simulate_strategies(rig, FIG_6_10, [chirp], params)
    f69 = Figure("fig_6_9.svg", "Chirp excitation: 20 mm, 2 → 9 Hz at 0.1 Hz/s for 70 s.",
                 "Fig. 6.9")
    charts.excitation_profile(chirp, outdir / f69.filename, duration=7.0)
    f610 = Figure("fig_6_10.svg", "Absolute acceleration on the chirp: passive, semi-active "
                  "skyhook, externally powered and self-powered modified skyhook; (b) "
                  "zoom 1-3 s.", "Fig. 6.10")
    charts.acceleration_series(chirp_res, outdir / f610.filename, t_max=7.0, zoom=(1.0, 3.0),
                               title="chirp: absolute acceleration")
    sp = chirp_res[FIG_6_10.index("self-powered")]
    f611 = Figure("fig_6_11.svg", "Self-powered modified skyhook: battery power (positive: "
                  "charging) and stored energy (24 kWh battery, empty at t = 0).", "Fig. 6.11")
    charts.battery_chart(sp, outdir / f611.filename)
    figures += [f69, f610, f611]

    ledger_rows = []
    worst_ledger = evidence.ledger_closure_error(chirp_res + bump_res)
    for r in chirp_res:
        L = r.ledger
        ledger_rows.append([r.strategy, f"{L['work_input']:.1f}", f"{L['harvested']:.1f}",
                            f"{L['spent_active']:.1f}", f"{L['stored_change']:.1f}",
                            f"{L['dissipated_internal']:.1f}",
                            f"{L['dissipated_inherent']:.1f}", f"{L['conversion_loss']:.2g}",
                            f"{L['mechanical_energy_change']:.3g}",
                            f"{math.sqrt(r.mean_square_acceleration):.3f}",
                            f"{L['balance_error']:.1e}"])
    tables.append(Table(
        "Energy ledger on the 70 s chirp (J)", thesis="6.3",
        columns=["strategy", "road work in", "harvested", "spent on active force",
                 "stored", "R_int loss", "c_f loss", "conversion", "Δ mechanical",
                 "RMS ẍ (m/s²)", "closure error"], rows=ledger_rows,
        note="Road work = Δ mechanical + c_f + R_int + conversion + harvested - spent. The "
             "conversion term (1 - k_e/k_t) F_d ż is zero for Table 2.1 (k_e = k_t). "
             "Externally powered strategies store into an unbounded store (negative "
             "'stored': energy bought from outside); the self-powered store never goes "
             "below zero."))

    # -- checks ------------------------------------------------------------------------------
    progress("ch6: engine vs solve_ivp (bump, every strategy)", quiet)
    worst_engine, ch2_err, n = control_ivp.engine_errors(
        rig, C.control_parameters(rig, initial_energy=0.5), SpeedHump(duration=0.4))
    checks += [
        Check("control engine: bump peaks and RMS ẍ (exact per-period propagation)",
              "per-period solve_ivp DOP853, rtol 1e-12, independent scalar laws", n,
              worst_engine, 1e-8),
        Check("energy ledger closure (road work vs all sinks)",
              "Gauss-Legendre energies vs road work, chirp and bump runs",
              len(chirp_res) + len(bump_res), worst_ledger, 1e-6),
        Check("passive harvested energy vs Ch. 2 harvested power",
              "solve_ivp integral of generated.damper.electrical_response power", 1,
              ch2_err, 1e-9),
        Check("self-powered stored energy ≥ 0", "minimum over the 70 s chirp (J below 0)",
              sp.stored_energy.size, max(0.0, -float(sp.stored_energy.min())), 0.0),
    ]

    # -- method choice (measured) -----------------------------------------------------------
    progress("ch6: RK4 alternative (measured, for the method choice)", quiet)
    method = method_comparison(rig, params, SpeedHump(duration=0.3))
    us_step = 1e6 * method.rk4_step_cost
    tables.append(Table(
        "Integration method (measured at build time)", thesis="",
        columns=["method", "step (s)", "error", "cost", "70 s chirp, 3 strategies"],
        rows=[["RK4, law re-selected in every stage (continuous-time law)", "4e-5",
               f"{method.rk4_error:.1e} (vs h/2, max |z| relative)",
               f"{us_step:.0f} µs per step (batch of 3)",
               f"≈ {us_step * 1e-6 * 70 / 2e-5:.0f} s at 2e-5 s"],
              ["symsusp: exact per-period propagation, 1 kHz sampled law", "1e-3",
               f"{worst_engine:.1e} (vs per-period solve_ivp)",
               f"{1e3 * method.engine_seconds:.0f} ms for the 0.3 s bump", "see bench/control.py"]],
        note="A switch (or the hump's ÿ jump) inside an RK4 step makes its local error "
             "O(h²), so RK4 converges only to first order here (the error falls about "
             "linearly with h); reaching 1e-4 needs h ≈ 1e-5 s, i.e. 100 RK4 steps (400 "
             "law evaluations) per engine period. The engine is exact for "
             "the sampled-data controller, so its step is the controller period, not an "
             "accuracy choice."))

    # -- errata ------------------------------------------------------------------------------
    draw_ratio = evidence.battery_draw_ratio(rig, params, sp)
    hump = evidence.bump_profile_erratum(bump)
    errata = [
        Erratum("185", "agrees", r"y = 0.05\,[\sin(10\pi t)]^2",
                r"y = h\sin^2(\pi V t/w),\ 0 \le t \le w/V (0 elsewhere)",
                f"350 mm, 50 mm, 12.6 km/h give πV/w = {hump.angular_rate:.6f}"
                f" rad/s = 10π; max difference on the hump {hump.worst_difference:.1e}"
                " m. The printed form omits that y = 0 after t = w/V = 0.1 s."),
        Erratum("183", "agrees",
                r"R_{load} = k_e k_t k_g^2\eta_g^2/(c_{sky} d^2\eta_b^2) - R_{int}",
                r"E_m/I - R_{int} for F_d = c_{sky}\dot z", "checked symbolically in "
                "derivations/control.py"),
        Erratum("184", "agrees", r"I_{ref} = \pm k_e k_g\eta_g\dot z/((R_{int}+R_{load})d\eta_b)",
                r"I_{ref} = F_d/K_F,\ K_F = k_t k_g\eta_g/(d\eta_b)", "equal with R_load of "
                "eq. 183 (symbolic); the force constant uses k_t, the printed form k_e: equal "
                "only through eq. 183."),
        Erratum("186", "agrees", r"P_{gen} = (E_m/(R_{int}+R_{load}))^2 R_{load}",
                r"I^2 R_{load} (Ch. 2 eq. 28)", f"passive harvested energy vs solve_ivp "
                f"integral of the Ch. 2 power: {ch2_err:.1e}"),
        Erratum("189", "differs", r"P_d = -c_{sky}(\dot x - \dot y)^2",
                r"battery draw = c_{sky}\dot z^2 k_e/k_t + I^2 R_{int} (I = c_{sky}\dot z/K_F)",
                f"P_d is the mechanical power only; on the 70 s chirp the battery pays "
                f"{draw_ratio:.3f}× |P_d| at the negative-force decisions (the R_int loss). "
                "symsusp decides with the exact energy of the coming period."),
        Erratum("180", "agrees", r"F_d = -k(x-y)\ \text{if}\ (x-y)(\dot x-\dot y) \le 0",
                r"F_d = -kz cancels the spring force (F_d enters as "
                r"m_{eq}\ddot z + c_f\dot z + kz + F_d = -m\ddot y)",
                "the force has the sign of ż, so it is dissipative, but it needs R_load < 0 "
                "when |kz| > c_max|ż|: the ledger shows that energy as 'spent'."),
    ]
    n_neg = float(np.mean(sp.modes == 1))
    text = (
        "Every law is piecewise linear in the state, F_d = αz + βż + γẏ, so a controller "
        "that decides at 1 kHz and holds its choice for one period makes the rig a linear "
        "system per period. symsusp integrates each period exactly (closed-form 2×2 matrix "
        "exponential, 4-node Gauss-Legendre input convolution). All members (strategies, "
        "parameter sets, excitations) share one vectorised precomputation of the per-mode "
        "one-period maps and input terms; laws with one mode then advance in NumPy chunks, "
        "switching laws period by period in plain Python floats (the mode sequence is "
        "sequential; measured faster than speculative chunks, bench/control.py). "
        "A fixed-step RK4 with the switching law in the stage "
        "evaluations was measured and rejected (table 'Integration method'). "
        "The inertance m' is always in m_eq; the controller sets only the electrical force. "
        f"Self-powered run on the chirp: negative force in {100 * n_neg:.1f} % of the "
        f"periods, harvested {sp.ledger['harvested']:.1f} J, spent "
        f"{sp.ledger['spent_active']:.1f} J, minimum store {sp.stored_energy.min():.3g} J. "
        "The modified skyhook chatters between +c_sky and -c_sky (a sampled sliding mode "
        "on ẋ = 0); its result depends on the controller rate.")
    return Section("ch6", "Control strategies and the self-powered skyhook", "Chapter 6",
                   text=text, figures=figures, tables=tables, errata=errata, checks=checks,
                   notices=notices)
