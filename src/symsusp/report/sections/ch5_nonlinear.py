"""Report section for Chapter 5: bandwidth enhancement with nonlinear stiffness.

Duffing suspension (synthesised inductor) by multiple scales vs harmonic balance, the
physical-spring vs inductor power comparison, and the piecewise-linear spring by
averaging vs harmonic balance and time integration; Table 5.2-style comparison, FoM vs
load resistance and clearance, and a City-road simulation.
"""

from __future__ import annotations

import math
import time

import numpy as np

from symsusp.nonlinear import duffing as D
from symsusp.plotting import nonlinear as NF
from symsusp.nonlinear import piecewise as P
from symsusp.generated import piecewise as gp
from symsusp.nonlinear import sensitivity
from symsusp.core.output import progress
from symsusp.reference import duffing as RD
from symsusp.reference import piecewise as RP
from symsusp.reference.errata import nonlinear as evidence
from symsusp.report.sections import (Check, Erratum, Figure, Section, Table, is_thesis_rig,
                                     not_applicable)

#: Thesis Table 5.2 (EXPERIMENTAL, R_load = 490 Ω, Y = 7 mm, Δ = 4 mm, 2-10 Hz).
THESIS_TABLE_5_2 = {"linear": (1.39, 1.03, 1.432), "nonlinear": (4.40, 5.91, 26.004)}
#: Thesis Fig. 5.5 foci (a, γ) at σ = 10 — shown for comparison only.
THESIS_FOCI = ((0.98, 2.99), (5.18, 0.96))


def _fig(outdir, name, caption, thesis, draw, *args):
    draw(outdir / name, *args)
    return Figure(name, caption, thesis)


def _power_cases(rig):
    order = evidence.spring_inductor_order(rig)
    rows = [[alpha, Y * 1e3, f, r.k_N, r.amplitude * 1e3, r.spring, r.inductor,
             r.spring_formula, r.inductor_formula]
            for (alpha, Y, f), r in zip(evidence.POWER_CASES, order.comparisons)]
    return rows, RD.average_power_formula_error(rig), order.worst_order


def _city_road(outdir, pr, tables, duration=10.0, seed=1):
    """Figs. 5.23-5.26 and the RMS table: linear and piecewise rig on the City road."""
    from symsusp.roads import iso8608 as road
    t, y, ydd = P.city_road(duration=duration, seed=seed)
    out = P.road_response(pr, t, ydd)
    lin, pw = out.linear, out.piecewise
    roughness = road.class_roughness(P.CITY_ROAD_CLASS)
    figures = [_fig(outdir, "fig_5_23.svg", f"City road (Table 4.1: ISO 8608 class "
                    f"{P.CITY_ROAD_CLASS}, geometric-mean G_d(n0) = {roughness * 1e6:g}e-6 m³, "
                    f"{P.CITY_SPEED * 3.6:g} km/h), random-phase profile of "
                    f"symsusp.roads.iso8608.harmonic_profile (seed {seed}).", "Fig. 5.23",
                    NF.road_figure, t, [("road y", y * 1e3)], "y (mm)")]
    for name, th, label, key, scale, unit in (
            ("fig_5_24.svg", "Fig. 5.24", "stroke", "stroke", 1e3, "z (mm)"),
            ("fig_5_25.svg", "Fig. 5.25", "absolute acceleration", "acceleration", 1.0,
             "ẍ (m/s²)"),
            ("fig_5_26.svg", "Fig. 5.26", "harvested power", "power", 1.0, "P (W)")):
        figures.append(_fig(outdir, name, f"City road: {label} of the linear and the "
                            "piecewise rig (490 Ω, Δ = 4 mm).", th, NF.road_figure, t,
                            [("linear", getattr(lin, key) * scale),
                             ("piecewise", getattr(pw, key) * scale)],
                            unit))

    def rms(v):
        return float(np.sqrt(np.mean(v**2)))
    tables.append(Table(f"City road ({duration:g} s, {P.CITY_SPEED * 3.6:g} km/h)",
                        ["quantity", "linear", "piecewise"],
                        [["RMS stroke (mm)", rms(lin.stroke) * 1e3, rms(pw.stroke) * 1e3],
                         ["RMS absolute acceleration (m/s²)", rms(lin.acceleration),
                          rms(pw.acceleration)],
                         ["mean power (W)", float(np.mean(lin.power)),
                          float(np.mean(pw.power))],
                         ["max |stroke| (mm)", float(np.max(np.abs(lin.stroke))) * 1e3,
                          float(np.max(np.abs(pw.stroke))) * 1e3]],
                        thesis="Figs. 5.24-5.26",
                        note="Road from symsusp.roads.iso8608 (harmonic_profile, 1 kHz "
                             "samples; the acceleration is the spectral derivative of its "
                             "periodic, band-limited velocity record). Both rigs start at "
                             "rest and are integrated together by DOP853 (rtol 1e-9) with the "
                             "sampled acceleration interpolated by one cubic spline (see the "
                             "check against the exact band-limited input). The second spring "
                             "acts only while |z| > Δ = 4 mm."))
    return figures


def _table_row(label, result, linear_band=None, nonlinear_band=None):
    """One sensitivity row: linear and piecewise Δf (Hz), E_p (W), FoM (W·Hz), jump (Hz)."""
    lin, non = result.linear, result.nonlinear
    bw_lin = lin.bandwidth_hz if linear_band is None else linear_band
    bw_non = non.bandwidth_hz if nonlinear_band is None else nonlinear_band
    jump = non.up.f_jump
    return [label, bw_lin, lin.E_p, lin.E_p * bw_lin, bw_non, non.E_p,
            non.E_p * bw_non, "none" if jump is None else f"{jump:.2f}"]


def _watts_bands(result):
    """Δf of the linear and piecewise rig from the half-power points of P in W (not P̂)."""
    c = result.curves
    lin = P.half_power_band(c.f, c.P_linear)
    up, down = P.half_power_band(c.f, c.P_up), P.half_power_band(c.f, c.P_down)
    return lin.f_high - lin.f_low, up.f_high - down.f_low


def _table_5_2_sensitivity(rig, base):
    """Sensitivity study of Table 5.2 (not a fit): rows, and numbers for the note."""
    def at(c_f=rig.inherent_damping, R=490.0, f_high=10.0):
        return sensitivity.summary_at(rig, c_f, R, 2.0, f_high)
    thesis_linear_band = THESIS_TABLE_5_2["linear"][0]
    c_f_band = sensitivity.damping_for_linear_bandwidth(rig, thesis_linear_band, 50.0,
                                                        xtol=0.01)
    # Coulomb friction F_c has the equivalent viscous coefficient 4F_c/(πωZ); for the
    # linear rig the stroke Z ∝ Y, so a c_f identified at Y = 10 mm becomes ×10/7 at 7 mm
    c_f_coulomb = rig.inherent_damping * 10.0 / 7.0
    rows = [_table_row(f"model, c_f = {rig.inherent_damping:g} N·s/m, 490 Ω (as above)", base),
            _table_row("same, Δf from half-power points of P in W instead of P̂ (eq. 169)",
                       base, *_watts_bands(base)),
            _table_row("same, frequency band 2-14 Hz", at(f_high=14.0)),
            _table_row("R_load = 200 Ω (as in 5.4.3, Fig. 5.13)", at(R=200.0)),
            _table_row(f"c_f = {c_f_band:.1f} N·s/m (the c_f giving linear Δf = "
                       f"{thesis_linear_band} Hz)", at(c_f_band)),
            _table_row(f"c_f = {c_f_coulomb:.1f} N·s/m (all of c_f Coulomb friction: its "
                       "equivalent viscous value ∝ 1/stroke, rescaled from Y = 10 to 7 mm)",
                       at(c_f_coulomb)),
            _table_row("c_f = 50 N·s/m", at(50.0)),
            _table_row("c_f = 500 N·s/m", at(500.0))]
    grid = (20.0, 50.0, 100.0, 150.0, 200.0, rig.inherent_damping, 300.0, 500.0)
    results = [at(c) for c in grid]
    ratio = max(r.nonlinear.bandwidth_hz / r.linear.bandwidth_hz for r in results)
    jumps = [r.nonlinear.up.f_jump for r in results]
    lowest_jump = min(j for j in jumps if j is not None)
    jump_c_f = [c for c, j in zip(grid, jumps) if j is not None]
    return rows, {"c_f_band": c_f_band, "c_f_coulomb": c_f_coulomb,
                  "threshold": sensitivity.hysteresis_threshold(rig),
                  "band_ratio": ratio, "grid": grid, "lowest_jump": lowest_jump,
                  "jump_c_f": (min(jump_c_f), max(jump_c_f))}


def _phase_163_evidence(pr):
    """Evidence text for the eq. 163 erratum (:func:`evidence.phase_163_erratum`)."""
    e = evidence.phase_163_erratum(pr)
    if e is None:
        return "no engaged steady state with cos β < 0 in 4-10 Hz on this rig"
    return (f"at f = {e.frequency:.2f} Hz (ω01 = {e.frequency_ratio:.3f}, a = {e.amplitude:.3f}): "
            f"printed {e.printed:.4f} rad, derived {e.derived:.4f} rad, harmonic balance "
            f"{e.harmonic_balance:.4f} rad — the printed arctangent loses the quadrant where "
            "cos β < 0 (sin β < 0 by eq. 153).")


def _errata(pr, pr_low, rig, fit, worst_fit, e1, worst_fs, worst_small):
    """Errata of eqs. 77-168 with numerical evidence computed now (``pr``: default rig,
    ``pr_low``: c_f = 50 N·s/m; the other arguments are results of the checks)."""
    printed = evidence.piecewise_printed_forms(pr, clearance=0.004)
    ev163 = _phase_163_evidence(pr)
    return [
        Erratum("130", "differs", r"F_{est} = (k_1+k_2)x + k_2x_d \text{ for } x \le x_d",
                r"\ldots \text{ for } x \le -x_d",
                f"as printed the third branch overlaps the middle one: at x = −x_d/2 it gives "
                f"{printed.force_printed:.1f} N instead of k1·x = {printed.force_derived:.1f} N "
                "(k1, k2 of Table 5.2 test, x_d = 4 mm)."),
        Erratum("130", "agrees", "least-squares fit on [0, x_max], no closed form printed",
                f"x_d/x_max = (√17 − 3)/2 = {gp.OPTIMAL_CLEARANCE_RATIO:.6f}; "
                f"k1 = {float(fit.first_stiffness) / 1e6:.6g}·k_N x_max², "
                f"k2 = {float(fit.second_stiffness) / 1e6:.6g}·k_N x_max²",
                f"Nelder-Mead on the quadrature MSE agrees to {worst_fit:.1e} (relative)."),
        Erratum("134", "differs", r"g_1(z) = \omega_{12}^2 z \text{ for } |z| < \Delta",
                r"g_1(z) = \omega_1^2 z",
                f"g/m_eq at z = Δ/2: derived {printed.restoring_derived:.1f} m/s², printed "
                f"{printed.restoring_printed:.1f} m/s²; the printed g1 would also jump by "
                f"{printed.restoring_jump:.1f} m/s² at z = Δ (g of eq. 132 is continuous)."),
        Erratum("151-154", "agrees", "a' = −(ζ1a + ½ρω01 sinβ), aβ' as printed, 153-154",
                "the same (SymPy averaging with g3 integrated on five split ranges)",
                f"vs adaptive quadrature of eqs. 147-148 at 20 random points: worst "
                f"{RP.averaged_flow_quadrature_error(5):.1e}"),
        Erratum("155-162", "agrees", "ω01² = (−H4 ± √(H4² − 4H3H5))/(2H3), H1..H5",
                "the same quadratic (coefficients equal up to a common factor, checked "
                "symbolically)", "averaging curve vs harmonic balance in the small-parameter "
                f"regime: worst amplitude difference {e1:.1e} at ε = 0.01 (first order)."),
        Erratum("163", "differs",
                r"\beta = \tan^{-1}(2\zeta_1 a\pi\omega_{01}/(a\pi\omega_{01}^2 - aH_1 - H_2))",
                (r"\beta = \operatorname{atan2}(-2\zeta_1 a \pi \omega_{01},"
                 r"\ -a\pi\omega_{01}^2 + aH_1 + H_2) \in (-\pi, 0)"),
                ev163),
        Erratum("164-167", "agrees", "J = [[−ζ1, a p], [−(p+q)/a, −ζ1]], det = ζ1² + p(p+q)",
                "the same (differentiated with φ0 = asin(δ/a), checked symbolically)",
                f"det J vs central differences: worst relative "
                f"{RP.jacobian_fd_error(pr_low):.1e}"),
        Erratum("168", "agrees",
                (r"P_{avg} = \frac12(c - c^2d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2))"
                 r"\omega^2Y^2a^2"),
                r"P_{avg} = \frac{k_e}{k_t}\cdot(\text{printed})",
                "identical for k_e = k_t (Table 2.1); symsusp uses I²R_load."),
        Erratum("110-122", "agrees", "modulation equations, eqs. 114-115, Jacobian, eq. 122",
                "the same (multiple scales in SymPy: secular terms of e^{iT0}, polar form)",
                f"foci at σ = 10 vs fsolve: worst {worst_fs:.1e}; vs harmonic balance at "
                f"ε = 0.01: worst amplitude {worst_small:.1e} (O(ε))."),
        Erratum("100", "agrees", "forcing f cos ω*T0 at O(ε)",
                "eq. 94 forces with εf(1+εσ)²; the (1+εσ)² factor is O(ε²) and drops out",
                "harmonic balance keeps it; its effect is part of the O(ε) error above."),
        Erratum("126", "differs",
                (r"z = A\cos(\omega t-\gamma) "
                 r"+ \frac{1}{32}\epsilon\beta\alpha_N A^3\cos(3\omega t - 3\gamma)"),
                r"z = A\cos(\omega t-\gamma) + \frac{k_N A^3}{32 k}\cos(3\omega t - 3\gamma)",
                "eq. 118 in SI units (u = z/z0, ε k* = k_N z0²/k); the printed 'constant β' "
                "is not defined. The average powers of 5.3 use the first harmonic only."),
        Erratum("77", "agrees",
                (r"I = \frac{k_ek_g\eta_g}{R_{int}+R_{load}}\dot\theta "
                 r"+ \frac{R_{load}\alpha_N k_e^3k_g^3\eta_g^3}{R_{int}+R_{load}}\theta^3"),
                "the same from Kirchhoff (V = E − I R_int, I = V/R_load + α_N φ³) with the flux "
                "of the back-EMF φ = k_e k_g η_g θ",
                "holds when the controller integrates E; with φ = ∫V dt the flux is "
                f"R_load/(R_int + R_load) = {490 / (490 + rig.internal_resistance):.4f} of "
                "that at 490 Ω (to first order), i.e. k_N smaller by the cube."),
    ]


def _duffing_part(outdir, figures, tables, checks):
    """Figs. 5.4-5.7, the foci table, the ε-error table and checks; (worst_fs, worst_small)."""
    p, foci, worst_fs, worst_small, pts = RD.duffing_checks()
    hb_fig = D.hb_branch(p, -5, 25)
    figures.append(_fig(outdir, "fig_5_4_5_6.svg",
                        "Frequency response at primary resonance (ε = 0.1, μ = 1.51, f = 19.10, "
                        "k* = 1.1): multiple scales (eq. 114) with the unstable part (eq. 122), "
                        "quasi-static sweeps of σ up and down (jumps), and the harmonic-balance "
                        "branch of the exact eq. 94 with Floquet stability. At ε = 0.1 and "
                        "σ up to 25 (ω* up to 3.5) eq. 94 is far from primary resonance: the "
                        "exact branch does not bend back inside the range — the perturbation "
                        "result is an O(ε) approximation only for |εσ| ≪ 1.",
                        "Figs. 5.4, 5.6", lambda path: NF.duffing_response(path, p, hb_fig)))
    q = D.DuffingParameters(0.01, 0.5, 2.0, 1.0)
    figures.append(_fig(outdir, "fig_5_4_small_eps.svg",
                        "The same comparison in the small-parameter regime (ε = 0.01, μ = 0.5, "
                        "f = 2, k* = 1, |εσ| ≤ 0.05): multiple scales and harmonic balance "
                        "overlap to O(ε), turning points included.", "Fig. 5.4",
                        lambda path: NF.duffing_response(path, q, None, (-5.0, 5.0))))
    figures.append(_fig(outdir, "fig_5_5.svg", "Slow-flow trajectories at σ = 10 from "
                        "(0.5, 1.1) and (4, 0.1) and the three steady states (dots: stable foci, "
                        "cross: saddle).", "Fig. 5.5", NF.duffing_phase_plane, p))
    figures.append(_fig(outdir, "fig_5_7.svg", "Transient and steady response u(t*) at "
                        "σ = −2 and σ = 5: first-order multiple scales (slow flow + eq. 118) vs "
                        "integration of eq. 94.", "Fig. 5.7", NF.duffing_time, p))
    eps_list = (0.005, 0.01, 0.02, 0.05, 0.1)
    eps_errors = RD.epsilon_errors((1.0, 3.0), eps_list)
    errs = eps_errors.worst
    NF.duffing_error(outdir / "fig_5_eps.svg", eps_errors)
    figures.append(Figure("fig_5_eps.svg", "Worst relative error of the multiple-scales "
                          "amplitude against harmonic balance at σ = 1 and 3 (μ = 0.5, f = 2, "
                          "k* = 1) as ε grows: first order in ε.", ""))
    tables.append(Table("Fig. 5.5 foci at σ = 10", ["focus", "thesis (a, γ)", "symsusp (a, γ)"],
                        [[f"P{i + 1}", f"({t[0]}, {t[1]})", f"({s[0]:.4f}, {s[1]:.4f})"]
                         for i, (t, s) in enumerate(zip(THESIS_FOCI, foci))],
                        thesis="Fig. 5.5", note="Steady states of eqs. 110-111 (roots of the "
                        "cubic in a²); the thesis values are read to two decimals.",
                        thesis_columns=(1,), user_note="Steady states of eqs. 110-111 (roots "
                        "of the cubic in a²) at the thesis' nondimensional parameters."))
    tables.append(Table("Multiple scales vs harmonic balance as ε grows",
                        ["ε", "worst relative amplitude error", "error / ε"],
                        [[e, float(x), float(x / e)] for e, x in zip(eps_list, errs)],
                        note="σ = 1 and 3, every steady state; error/ε roughly constant: O(ε)."))
    checks.append(Check("foci of eqs. 110-111 at σ = 10 (Fig. 5.5)",
                        "scipy fsolve on the modulation right-hand sides", len(foci), worst_fs,
                        1e-9))
    checks.append(Check("multiple-scales amplitudes (eq. 114), ε = 0.01, |εσ| ≤ 0.05",
                        "harmonic balance (5 odd harmonics) of eq. 94, continuation", pts,
                        worst_small, 15 * 0.01))
    return worst_fs, worst_small


def _power_part(rig, tables, checks):
    """Section 5.3: physical spring vs synthesised inductor (table and checks)."""
    rows, worst_formula, worst_order = _power_cases(rig)
    tables.append(Table("Physical cubic spring vs synthesised inductor (R_load = 490 Ω)",
                        ["α_N (A/Wb³)", "Y (mm)", "f (Hz)", "k_N (N/m³)", "A (mm)",
                         "P spring (W)", "P inductor (W)", "eq. 127 spring (W)",
                         "eq. 128 inductor (W)"], rows, thesis="Section 5.3",
                        note="Averages over the harmonic-balance periodic response of "
                             "m_eq z̈ + c_eq ż + kz + k_N z³ = mYω² cos ωt; the formulas use the "
                             "first harmonic only. The spring harvests more in every case: the "
                             "difference is the R_int R_load² α² φ⁶ term, the z³ż term has zero "
                             "mean on any periodic motion."))
    checks.append(Check("average powers eqs. 127-128 for z = A cos(ωt − γ)",
                        "trapezoidal period average of P_inst = V·I", 20, worst_formula, 1e-6))
    checks.append(Check("P_spring ≥ P_inductor on computed periodic responses",
                        "harmonic balance + period average (worst (P_ind − P_spr)/P_spr, "
                        "clipped at 0)", len(rows), worst_order, 1e-12))


def _response_figures(outdir, pr200, pr_low, figures):
    """Figs. 5.13-5.14 at 200 Ω and with c_f = 50 N·s/m."""
    f = np.linspace(2, 11, 451)
    figures.append(_fig(outdir, "fig_5_13.svg", "Frequency response of the stroke, Y = 7 mm, "
                        "Δ = 4 mm, R_load = 200 Ω, k1 = 25288 N/m, k2 = 116109 N/m, Table 2.1 "
                        "rig: averaging (eq. 155, unstable part from eq. 167), sweeps (Fig. 5.14) "
                        "and harmonic balance (15 odd harmonics) with Floquet stability.",
                        "Figs. 5.13, 5.14", NF.piecewise_response, pr200, f))
    figures.append(_fig(outdir, "fig_5_13_low_damping.svg", "The same with the inherent "
                        "damping lowered to c_f = 50 N·s/m (R_load = 490 Ω): the curve folds, "
                        "the unstable middle branch appears and sweeps up and down jump at the "
                        "turning points.", "Figs. 5.13, 5.14", NF.piecewise_response, pr_low, f))


def _table_5_2(outdir, rig, pr, figures, tables, notices):
    """Fig. 5.15, Table 5.2 (averaging and harmonic balance) and its sensitivity study."""
    s_avg = P.summary(pr, 2, 10, "averaging")
    s_num = P.summary(pr, 2, 10, "numerical")
    figures.append(_fig(outdir, "fig_5_15.svg", "Normalised power P̂ = P/(ωY)² (eq. 169) "
                        "for sweep up, sweep down and the linear rig with the half-power points "
                        "(R_load = 490 Ω).", "Fig. 5.15", NF.piecewise_power, s_avg))
    t_rows = []
    for key, label in (("linear", "linear"), ("nonlinear", "piecewise")):
        th = THESIS_TABLE_5_2[key]
        for j, (q, unit) in enumerate((("bandwidth_hz", "Δf (Hz)"), ("E_p", "E_p (W)"),
                                       ("FoM", "FoM (W·Hz)"))):
            t_rows.append([f"{label} {unit}", th[j], getattr(getattr(s_avg, key), q),
                           getattr(getattr(s_num, key), q)])
    title = ("Bandwidth, E_p and FoM, linear vs piecewise (490 Ω, Y = 7 mm, Δ = 4 mm, "
             "2-10 Hz, p_U = p_D = 1/2)")
    columns = ["quantity", "thesis (experiment)", "symsusp averaging",
               "symsusp harmonic balance"]
    user_note = ("Δf = f_HU − f_LD of the half-power points of P̂ = P/(ωY)² (eqs. 169-170), "
                 "E_p the 2-10 Hz mean of P in W (eq. 171); the piecewise spring of Table 5.2 "
                 f"(k1 = {pr.first_stiffness:.0f} N/m, k2 = {pr.second_stiffness:.0f} N/m, "
                 f"Δ = {pr.gap * 1e3:g} mm) on this rig (m_eq = {pr.equivalent_mass:.2f} kg).")
    if not is_thesis_rig(rig):
        notices.append(not_applicable(
            "Table 5.2 sensitivity study", "it searches the c_f that would reproduce the "
            "bandwidths measured on the thesis prototype"))
        tables.append(Table(title, columns, t_rows, thesis="Table 5.2", thesis_columns=(1,),
                            note=user_note))
        return
    sens_rows, sens = _table_5_2_sensitivity(rig, s_avg)
    f12 = math.sqrt((pr.first_stiffness + pr.second_stiffness) / pr.equivalent_mass) / (
        2 * math.pi)
    th_lin, th_non = THESIS_TABLE_5_2["linear"], THESIS_TABLE_5_2["nonlinear"]
    lin_ep, non_ep = s_avg.linear.E_p, s_avg.nonlinear.E_p
    tables.append(Table(
        title, columns, t_rows, thesis="Table 5.2", thesis_columns=(1,), user_note=user_note,
        note=(f"The thesis values are measured on the prototype; symsusp evaluates the model "
              f"(Table 2.1 rig, c_f = {rig.inherent_damping:g} N·s/m, m_eq = "
              f"{pr.equivalent_mass:.2f} kg) with Δf = f_HU − f_LD of the half-power points "
              f"of P̂ = P/(ωY)² (eqs. 169-170) and E_p the 2-10 Hz mean of P in W (eq. 171). "
              f"The engaged resonance √((k1 + k2)/m_eq)/2π = {f12:.2f} Hz lies at the top of "
              f"the band, so the model's sweep-up peak sits near "
              f"{s_avg.nonlinear.up.f_peak:.2f} Hz and, at this damping, sweep up "
              f"and down coincide (no jump). The averaging sweeps jump only for c_f < "
              f"{sens['threshold']:.1f} N·s/m, and then at or above {sens['lowest_jump']:.2f} Hz "
              f"(the lowest sweep-up jump for c_f = {sens['jump_c_f'][0]:g}-"
              f"{sens['jump_c_f'][1]:g} N·s/m); for every c_f in "
              f"{', '.join(f'{c:g}' for c in sens['grid'])} N·s/m the model's piecewise Δf "
              f"stays below {sens['band_ratio']:.2f}× the linear one, whereas the "
              f"experiment reports {th_non[0] / th_lin[0]:.2f}×, so no choice of c_f "
              f"reproduces the measured widening (see the sensitivity table). An inherent "
              f"damping identified at 10 mm is not obviously smaller at 7 mm: a friction "
              f"(Coulomb) share would make the equivalent viscous c_f larger at the smaller "
              f"stroke (up to {sens['c_f_coulomb']:.1f} N·s/m if it were all friction), "
              f"which moves the model further from a jump. The model's linear E_p is "
              f"{lin_ep / th_lin[1]:.2f}× the measured one; "
              f"half of it ({lin_ep / 2:.2f} W) is close to {th_lin[1]} W but half of the "
              f"piecewise E_p ({non_ep / 2:.2f} W) is not {th_non[1]} W, so no single "
              f"factor (such as an extra ½ from mixing amplitude and RMS, or p_U = ½ applied "
              f"to the linear curve) explains both. The prototype's nonlinear behaviour "
              f"between 4 and 8 Hz (text of Figs. "
              f"5.18-5.20) points to a softer effective engaged stiffness (coupler "
              f"compliance) or a different mass than Table 2.1; symsusp tunes neither.")))
    tables.append(Table(
        "Table 5.2 sensitivity study (averaging, 2-10 Hz unless stated; NOT a fit)",
        ["case", "linear Δf (Hz)", "linear E_p (W)", "linear FoM (W·Hz)", "piecewise Δf (Hz)",
         "piecewise E_p (W)", "piecewise FoM (W·Hz)", "sweep-up jump (Hz)"], sens_rows,
        thesis="Table 5.2",
        note=(f"One parameter or definition changed at a time from the model row. With P in W "
              f"the linear power P = P̂ (ωY)² keeps rising with ω and never falls to half "
              f"inside the band, so its Δf runs to the band edge. c_f = "
              f"{sens['c_f_band']:.1f} N·s/m is the value at which the model's linear Δf "
              f"equals the thesis' {th_lin[0]} Hz; it is shown to see whether a damping "
              f"mismatch alone explains the piecewise row (it does not).")))


def _foms(pr):
    """(FoM piecewise, FoM linear), W·Hz, averaging over 2-10 Hz on 801 points."""
    s = P.summary(pr, 2, 10, points=801)
    return s.nonlinear.FoM, s.linear.FoM


def _fom_figures(outdir, rig, figures, tables):
    """Figs. 5.21-5.22: FoM vs load resistance and clearance (averaging)."""
    Rs = np.array([50, 100, 200, 300, 490, 700, 1000.0])
    fom_R = np.array([_foms(P.PiecewiseRig(rig, load_resistance=R)) for R in Rs])
    figures.append(_fig(outdir, "fig_5_21.svg", "FoM vs load resistance (averaging, Y = 7 mm, "
                        "Δ = 4 mm).", "Fig. 5.21", NF.fom_sweep, Rs, fom_R, "R_load (Ω)"))
    gaps = np.array([1, 2, 3, 4, 5, 6, 8.0])
    fom_g = np.array([_foms(P.PiecewiseRig(rig, gap=g * 1e-3)) for g in gaps])
    figures.append(_fig(outdir, "fig_5_22.svg", "FoM vs clearance Δ (averaging, 490 Ω, "
                        "Y = 7 mm).", "Fig. 5.22", NF.fom_sweep, gaps, fom_g, "clearance Δ (mm)"))
    tables.append(Table("FoM vs R_load and clearance (averaging)",
                        ["parameter", "value", "FoM piecewise (W·Hz)", "FoM linear (W·Hz)"],
                        [["R_load (Ω)", float(R), *map(float, v)] for R, v in zip(Rs, fom_R)]
                        + [["Δ (mm)", float(g), *map(float, v)] for g, v in zip(gaps, fom_g)],
                        thesis="Figs. 5.21-5.22"))


def _piecewise_checks(pr, pr_low, checks, notices):
    """Checks of the piecewise closed forms and numerics; returns (worst_fit, fit, e1)."""
    road_err, road_points = RP.road_integration_error(pr)
    checks.append(Check("City-road stroke, piecewise rig (cubic-spline input, DOP853 rtol 1e-9, "
                        "1 kHz samples)", "DOP853 (rtol 1e-11) with the exact Fourier-sum road "
                        "acceleration, 2 s", road_points, road_err, 1e-4))
    worst_fit, fit = RP.least_squares_fit_error()
    checks.append(Check("least-squares fit (k1, k2, x_d) of eq. 130", "Nelder-Mead on the "
                        "quadrature MSE", 3, worst_fit, 1e-5))
    checks.append(Check("averaged flow eqs. 151-152 (split-range integrals of g3)",
                        "adaptive quadrature of eqs. 147-148 with the true g2(a sin φ)", 20,
                        RP.averaged_flow_quadrature_error(), 1e-10))
    checks.append(Check("det J of eqs. 164-167", "central differences of the averaged flow",
                        6, RP.jacobian_fd_error(pr_low), 1e-5))
    e1, e2 = RP.small_parameter_error(0.01), RP.small_parameter_error(0.005)
    checks.append(Check("averaging amplitude, small-parameter regime ε = 0.01 (ζ1 = ε/2, "
                        "ρ = ε, ω21² = 2ε, δ = 0.4)", "harmonic balance (7 odd harmonics, AFT "
                        f"1024); error ratio ε=0.01/0.005 = {e1 / e2:.2f}", 25, e1, 0.05 * 0.01))
    fr = np.array([3.0, 4.2, 6.0, 8.0, 9.3])
    checks.append(Check("harmonic balance sweep (first harmonic), default rig",
                        "stepped-sine time integration (odeint, rtol 1e-10)", len(fr),
                        RP.hb_vs_time_error(pr, fr), 1e-3))
    step = 0.01
    fold_error = RP.turning_point_error(pr_low, step)
    if fold_error is None:
        notices.append(not_applicable(
            "Turning-point check (c_f = 50 N·s/m)", "on this rig the response has no single "
            "hysteresis loop (one pair of folds) in 8-10.5 Hz, the window the thesis rig's "
            "jumps fall in"))
    else:
        checks.append(Check("continuation turning points (c_f = 50 N·s/m), |f_jump − f_fold| "
                            "in Hz", f"time-integration sweeps up/down, step {step} Hz "
                            "(tolerance = step)", 2, fold_error, step))
    return worst_fit, fit, e1



def build(outdir, rig, quiet=False) -> Section:
    """Figures 5.4-5.7, 5.13-5.15, 5.21-5.26, Table 5.2, errata and checks (Ch. 5)."""
    t_start = time.perf_counter()
    figures, tables, errata, checks, notices = [], [], [], [], []
    progress("ch5: Duffing / multiple scales", quiet)
    worst_fs, worst_small = _duffing_part(outdir, figures, tables, checks)
    progress("ch5: physical spring vs synthesised inductor", quiet)
    _power_part(rig, tables, checks)
    progress("ch5: piecewise spring", quiet)
    pr200 = P.PiecewiseRig(rig, load_resistance=200.0)
    pr = P.PiecewiseRig(rig)
    pr_low = P.PiecewiseRig(rig.replace(inherent_damping=50.0))
    _response_figures(outdir, pr200, pr_low, figures)
    _table_5_2(outdir, rig, pr, figures, tables, notices)
    _fom_figures(outdir, rig, figures, tables)
    progress("ch5: City road", quiet)
    figures += _city_road(outdir, pr, tables)
    progress("ch5: piecewise checks", quiet)
    worst_fit, fit, e1 = _piecewise_checks(pr, pr_low, checks, notices)
    errata += _errata(pr, pr_low, rig, fit, worst_fit, e1, worst_fs, worst_small)
    z1, _, w21, dl = pr.ratios()
    f1 = float(pr.nondimensional().natural_frequency) / (2 * np.pi)
    elapsed = time.perf_counter() - t_start
    text = (f"Multiple scales (Duffing, eqs. 83-122) and averaging (piecewise, eqs. 133-167) "
            f"are derived in SymPy; the exact reference is harmonic balance with FFT-based "
            f"alternating frequency-time evaluation, pseudo-arclength continuation and Floquet "
            f"multipliers, plus stepped-sine time integration. Piecewise rig at 490 Ω: "
            f"m_eq = {pr.equivalent_mass:.2f} kg, c_eq = {pr.total_damping:.1f} N·s/m, "
            f"ζ1 = {z1:.4f}, f1 = {f1:.3f} Hz, ω21 = {w21:.4f}, "
            f"δ = {dl:.4f}. Section built in {elapsed:.1f} s.")
    return Section("ch5", "Bandwidth enhancement with nonlinear stiffness", "Chapter 5",
                   text=text, figures=figures, tables=tables, errata=errata, checks=checks,
                   notices=notices)
