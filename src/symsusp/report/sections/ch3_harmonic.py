"""Report section for Ch. 2.3.2-2.3.4 and Ch. 3: harmonic excitation and the design chart.

Figures 2.7-2.9 and 3.2-3.6, Table 3.1 (thesis experiment vs symsusp), the optima of
Sec. 3.4, the errata of eqs. 24-37 and the validation checks (computed at build time
on small random samples).
"""

from __future__ import annotations

import math

import numpy as np

from symsusp.harmonic import analysis as H
from symsusp.plotting import harmonic as charts
from symsusp.harmonic.optimize import (harmonic_global_optimum, harmonic_local_optimum,
                              harmonic_ranges)
from symsusp.core.output import progress
from symsusp.reference import harmonic as ref
from symsusp.reference.errata.harmonic import harmonic_errata
from symsusp.core.errors import InputError
from symsusp.report.sections import Check, Erratum, Figure, Section, Table, not_applicable

#: Thesis Table 3.1 (experimental): R_load (Ω), RMS relative displacement (mm),
#: RMS absolute acceleration (m/s²), average generated power (W); 2-9 Hz, Y = 10 mm.
THESIS_TABLE_3_1 = [(490, 6.98, 7.97, 3.98), (60, 3.92, 10.08, 11.73),
                    (40, 3.41, 10.95, 12.43), (10, 1.85, 12.62, 5.03)]
#: Thesis Sec. 3.4: optimum damping at the rig's spring for comfort and power, N·s/m.
THESIS_OPTIMA = {"comfort": (69.6, 490), "power": (693.9, 40)}
#: Thesis Sec. 2.3.4 (experiment, 30 Ω, 5-9 Hz): η_mech and E_f/E_all ranges, %.
THESIS_EFFICIENCY = {"eta_mech": (31, 41), "viscous": (6, 8)}

AMPLITUDE = 0.01


def _figures(outdir, rig):
    specs = [
        ("fig_2_7.png", "2.7", "Time responses to 10 mm base excitation at 5 and 8 Hz, "
         "R_load = 490 Ω: exact steady state and the response from rest (solve_ivp)."),
        ("fig_2_8.png", "2.8", "Steady-state amplitudes of relative displacement, absolute "
         "acceleration and average power, 2-9 Hz, Y = 10 mm, loads of Table 2.2."),
        ("fig_2_9.svg", "2.9", "Energy shares per cycle at 30 Ω (η_mech = E_c/E_all, E_f/E_all, "
         "E_k/E_all) and η with η_s = 1."),
        ("fig_3_2.png", "3.2", "Design chart: normalised RMS_a vs AVG_p (eqs. 26, 35); solid: "
         "constant k, dashed: constant c; bounce contours max λ (interval 0.2); shaded: "
         "max λ ≤ 2; global optima marked."),
        ("fig_3_3.svg", "3.3", "Local optimisation for ride comfort: normalised RMS_a vs c "
         "for eight spring constants, optima (eq. 38) marked."),
        ("fig_3_4.svg", "3.4", "Local optimisation for power: normalised AVG_p vs c for eight "
         "spring constants, optima (eq. 39) marked."),
        ("fig_3_5.svg", "3.5", "Normalised RMS_a vs damping at the rig's k (2-9 Hz)."),
        ("fig_3_6.svg", "3.6", "Normalised AVG_p vs damping at the rig's k (2-9 Hz)."),
    ]
    figures = []
    for filename, key, caption in specs:
        charts.draw(key, rig, outdir / filename)
        figures.append(Figure(filename, caption, f"Fig. {key}"))
    return figures


def _table_3_1(rig):
    rows = []
    ratios = []
    for R, disp_t, acc_t, pow_t in THESIS_TABLE_3_1:
        s = H.harmonic_summary(rig, float(rig.electrical_damping(R)), amplitude=AMPLITUDE)
        disp = s.rms_relative_displacement * 1e3
        rows.append([R, disp_t, disp, acc_t, s.rms_acceleration, pow_t, s.avg_power])
        ratios.append((disp / disp_t, s.rms_acceleration / acc_t, s.avg_power / pow_t))
    ratios = np.array(ratios)
    best_R = THESIS_TABLE_3_1[int(np.argmax([r[6] for r in rows]))][0]
    note = (
        "Thesis values are measurements on the rig; symsusp's are the linear model of "
        "Table 2.1 with the exact band averages over 2-9 Hz (eqs. 25, 34 times Y, Y²; RMS of "
        f"λY over the band). Model/experiment ratios: displacement "
        f"{ratios[:, 0].min():.2f}-{ratios[:, 0].max():.2f}, acceleration "
        f"{ratios[:, 1].min():.2f}-{ratios[:, 1].max():.2f}, power "
        f"{ratios[:, 2].min():.2f}-{ratios[:, 2].max():.2f}. The trends agree (acceleration "
        f"rises with damping; power peaks at moderate damping, here at {best_R} Ω among the "
        "four loads, as in the thesis). The model over-predicts motion and power: the real "
        "damper adds Coulomb friction, ball-screw/gear losses and backlash that the "
        "viscous c_f only averages, and the shaker's amplitude drops near resonance. The "
        "thesis does not say how its 'RMS of relative displacement' is formed; a time-RMS "
        "(amplitude/√2) would give model values "
        f"{', '.join(f'{r[2] / math.sqrt(2):.2f}' for r in rows)} mm.")
    user_note = ("The linear model of this rig with the exact band averages over 2-9 Hz "
                 "(eqs. 25, 34 times Y, Y²; RMS of λY over the band); a time-RMS "
                 "(amplitude/√2) of the relative displacement would give "
                 f"{', '.join(f'{r[2] / math.sqrt(2):.2f}' for r in rows)} mm.")
    return Table("Performance indices for four loads, 2-9 Hz, Y = 10 mm (3-1)",
                 ["R_load (Ω)", "RMS rel. displ. thesis (mm)", "RMS rel. displ. symsusp (mm)",
                  "RMS abs. accel. thesis (m/s²)", "RMS abs. accel. symsusp (m/s²)",
                  "avg power thesis (W)", "avg power symsusp (W)"], rows, thesis="Table 3.1",
                 note=note, thesis_columns=(1, 3, 5), user_note=user_note)


def _optima_table(rig):
    ranges = harmonic_ranges(rig)
    opt = harmonic_local_optimum(rig, rig.spring_constant, ranges)
    rows = []
    for goal in ("comfort", "power"):
        c_t, R_t = THESIS_OPTIMA[goal]
        c = getattr(opt, f"{goal}_c")
        rows.append([goal, c_t, R_t, c, float(rig.load_resistance(c)),
                     "boundary" if getattr(opt, f"{goal}_on_boundary") else "interior"])
    note = ("Optimum electrical damping at k = {:.0f} N/m over the range that 10-490 Ω "
            "realise. The thesis reads the optima off the measured loads (a discrete set), so "
            "its power optimum is the best of the tested loads; symsusp's is the continuous "
            "optimum of eq. 39.").format(rig.spring_constant)
    user_note = ("Optimum electrical damping at k = {:.0f} N/m over the range that 10-490 Ω "
                 "realise (eqs. 38-39, continuous).").format(rig.spring_constant)
    return Table("Optimum damping at the rig's spring (Sec. 3.4)",
                 ["goal", "c thesis (N·s/m)", "R_load thesis (Ω)", "c symsusp (N·s/m)",
                  "R_load symsusp (Ω)", "where"], rows, thesis="Sec. 3.4", note=note,
                 thesis_columns=(1, 2), user_note=user_note)


def _global_table(rig):
    ranges = harmonic_ranges(rig)
    thesis = {"comfort": "k₁ (softest), c₁ (softest)", "power": "k₈ (hardest), c₅ (moderate)"}
    rows = []
    found = {}
    for goal in ("comfort", "power"):
        b = harmonic_global_optimum(rig, goal, ranges, 2.0)
        found[goal] = b
        rows.append([goal, thesis[goal], b.k, b.c, b.R_load, b.rms_a, b.avg_p, b.max_lambda])
    soft = band_indices_at(rig, ranges.k_range[0], ranges.c_range[0], ranges)
    note = (f"Bounce limit 2, k ∈ [{ranges.k_range[0]:.0f}, {ranges.k_range[1]:.0f}] N/m, "
            f"c from R_load 490-10 Ω, 2-9 Hz. The power optimum agrees with the thesis "
            f"(hardest spring, moderate damping; max λ = {found['power'].max_lambda:.2f}, "
            f"so the bounce limit is "
            f"{'active' if found['power'].max_lambda > 1.999 else 'not active'}). For "
            f"comfort the softest damping is optimal as in the thesis, but the model's best "
            f"spring is k = {found['comfort'].k:.0f} N/m, slightly above k_low: at k_low "
            f"RMS_a is {soft:.1f} 1/s², {100 * (soft / found['comfort'].rms_a - 1):.2f} % "
            "higher (the thesis reads its optimum off a coarse 8-value grid of k).")
    user_note = (f"Bounce limit 2, k ∈ [{ranges.k_range[0]:.0f}, {ranges.k_range[1]:.0f}] N/m, "
                 f"c from R_load 490-10 Ω, 2-9 Hz; at the power optimum max λ = "
                 f"{found['power'].max_lambda:.2f}; at (k_low, c(490 Ω)) RMS_a is "
                 f"{soft:.1f} 1/s².")
    return Table("Global optima of eq. 36 (Sec. 3.3.3)",
                 ["goal", "thesis", "k (N/m)", "c (N·s/m)", "R_load (Ω)", "RMS_a (1/s²)",
                  "AVG_p (W/m²)", "max λ"], rows, thesis="Fig. 3.2", note=note,
                 thesis_columns=(1,), user_note=user_note)


def band_indices_at(rig, k, c, ranges):
    """RMS_a (1/s²) at one (k, c) over the ranges' band."""
    return float(H.band_indices(rig, k, c, ranges.f_low, ranges.f_high).rms_a)


def _efficiency_table(rig):
    f = np.linspace(5.0, 9.0, 41)
    e = H.energy_balance(rig, f, 30.0, AMPLITUDE)
    rows = [["η_mech = E_c/E_all (%)", "31-41",
             f"{100 * e.mechanical_efficiency.min():.1f}-"
             f"{100 * e.mechanical_efficiency.max():.1f}"],
            ["E_f/E_all (%)", "6-8",
             f"{100 * e.viscous_loss_ratio.min():.1f}-{100 * e.viscous_loss_ratio.max():.1f}"],
            ["E_k/E_all (%)", "51-63",
             f"{100 * (e.oscillation / e.total).min():.1f}-"
             f"{100 * (e.oscillation / e.total).max():.1f}"],
            ["η_gen = R_load/(R_int+R_load) (%)", "—", f"{100 * e.generator_efficiency:.1f}"]]
    convention = ("E_k is counted as the peak kinetic ½ m_eq ż² plus peak potential ½ k z² "
                  "energy of the stroke oscillation (the thesis does not define it; in steady "
                  "state no net energy enters the oscillation per cycle, so any E_k is a "
                  "convention).")
    if rig.inherent_damping > 0:
        ratio = float(rig.electrical_damping(30.0)) / rig.inherent_damping
        fixed = f" Whatever E_k is, the model fixes E_c/E_f = c/c_f = {ratio:.2f}"
    else:
        fixed = " With c_f = 0 the rig has no viscous loss (E_f = 0)"
    note = (convention + fixed + ", while the thesis' ranges imply E_c/E_f ≈ 5: its "
            "measured viscous loss is smaller than the c_f of Table 2.1 predicts.")
    return Table("Energy bookkeeping at 30 Ω, 5-9 Hz, Y = 10 mm (eqs. 19-23)",
                 ["quantity", "thesis (experiment)", "symsusp"], rows, thesis="Fig. 2.9",
                 note=note, thesis_columns=(1,), user_note=convention + fixed + ".")


def _checks(rig, rng):
    pts = ref.random_plants(rng, 24, near_critical=8)
    worst_band, worst_max = ref.band_mean_errors(pts)
    return [Check("band means of a², p, λ² (eqs. 25, 34; exact antiderivatives)",
                  "scipy.integrate.quad (epsrel 1e-12); 8 of the points within 1e-6 "
                  "of critical damping", len(pts), worst_band, 1e-9),
            Check("max λ over the band (eq. 37, ω*² = 2k²/(2k m_eq − c_eq²))",
                  "bounded scalar maximisation of the state-space |Z/Y|", len(pts),
                  worst_max, 1e-9),
            Check("frequency responses X/Y, Z/Y, Ẍ/Y, Ż/Y and a, v, λ (eqs. 24, 32, 37)",
                  "complex response of a separately built state-space model "
                  "(numpy.linalg.solve)", (len(pts) - 8) * 9,
                  ref.transmissibility_errors(pts[8:]), 1e-10),
            Check("energies per cycle E_c, E_f and the balance E_c + E_f = input work "
                  "(eq. 19)", "solve_ivp (DOP853, rtol 1e-12) over one steady cycle",
                  4, ref.cycle_energy_errors(rig, amplitude=AMPLITUDE), 1e-9)]


def _errata(rig):
    e = harmonic_errata(rig, amplitude=AMPLITUDE)
    return [
        Erratum("24", "differs",
                r"a = \frac{(m/m_{eq})\,\omega^2\sqrt{k^2 + c_{eq}^2\omega^2}}"
                r"{\sqrt{(k-m_{eq}\omega^2)^2 + c_{eq}^2\omega^2}}",
                r"a = \frac{\omega^2\sqrt{(k-m'\omega^2)^2 + c_{eq}^2\omega^2}}"
                r"{\sqrt{(k-m_{eq}\omega^2)^2 + c_{eq}^2\omega^2}} (from X/Y of eq. 42)",
                f"vs the state-space |Ẍ/Y| at 40 Ω, 2-9 Hz: derived worst relative error "
                f"{e.acceleration_derived:.1e}, printed {e.acceleration_printed:.2f}; the "
                f"printed form gives RMS_a = {e.rms_acceleration_printed:.0f} 1/s² instead of "
                f"{e.rms_acceleration:.0f} 1/s². (The two coincide only for m' = 0.)"),
        Erratum("25", "agrees", r"RMS_a = \sqrt{\frac{1}{\omega_h-\omega_l}\int a^2 d\omega}",
                "the same, integrated exactly (polynomial part + divided differences of F over "
                "the roots of D)", f"exact vs quad at 40 Ω: {e.band_mean_square:.1e}"),
        Erratum("26, 35", "agrees", r"\overline{X}(i) = (X(i) - \min X)/(\max X - \min X)",
                "the same (symsusp.harmonic.analysis.normalise)",
                f"on the 120×120 design grid: min {e.normalised_min:g}, max {e.normalised_max:g}"),
        Erratum("27", "agrees", r"I = k_e k_g\eta_g\dot z/((R_{int}+R_{load}) d\eta_b)",
                "the same (damper derivation)",
                f"vs the derived current on a rig with k_e = 1.3 k_t: {e.current:.1e}"),
        Erratum("28", "differs", r"P_{inst} = \ldots = \frac{R_{load}}{R_{int}+R_{load}} c\dot z^2",
                (r"P_{inst} = I^2R_{load} "
                 r"= \frac{k_e}{k_t}\frac{R_{load}}{R_{int}+R_{load}}c\dot z^2"),
                f"the second form needs k_e = k_t: on a rig with k_e = 1.3 k_t it is off by "
                f"{e.power_second_form:.3f} (relative) from I² R_load"),
        Erratum("29", "agrees", r"R_{load} = k_e k_t k_g^2\eta_g^2/(c d^2\eta_b^2) - R_{int}",
                "the same", f"round trip R_load → c → R_load: {e.load_round_trip:.1e}"),
        Erratum("30", "differs",
                r"P_{inst} = (c - c^2 d^2\eta_b^2 R_{int}/(k_e k_t k_g^2\eta_g^2))\dot z^2",
                r"P_{inst} = \frac{k_e}{k_t}(c - c^2 d^2\eta_b^2 R_{int}/(k_e k_t k_g^2\eta_g^2))"
                r"\dot z^2 = c_h \dot z^2",
                f"inherits eq. 28's k_e = k_t: off by {e.power_eq30:.3f} on the k_e = 1.3 k_t "
                f"rig; on Table 2.1 (k_e = k_t) the printed c_h agrees to "
                f"{e.harvesting_coefficient:.1e}"),
        Erratum("31", "agrees", r"P_{avg} = \frac{1}{T}\int_0^T P_{inst}dt = \frac12 c_h|\dot Z|^2",
                "the same (with c_h of eq. 30 as derived)",
                f"vs the time average of c_h ż² over a steady cycle (solve_ivp, 5 Hz, 40 Ω): "
                f"{e.average_power:.1e}"),
        Erratum("32", "agrees", r"\nu = m\omega^3/\sqrt{(k-m_{eq}\omega^2)^2 + c_{eq}^2\omega^2}",
                "the same", f"vs the state-space |Ż/Y|: {e.stroke_velocity:.1e}"),
        Erratum("33", "differs", r"p = \frac{(c - c^2 d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2))"
                r"m^2\omega^6}{2[(k-\omega^2m_{eq})^2 + c_{eq}^2\omega^2]}",
                r"p = \frac{c_h m^2\omega^6}{2[(k-\omega^2m_{eq})^2 + c_{eq}^2\omega^2]}",
                f"printed form vs ½(I²R_load/ż²)|Ż/Y|² (state space), 40 Ω, 2-9 Hz: "
                f"{e.power_eq33:.1e} on Table 2.1 (k_e = k_t); otherwise off by the factor k_e/k_t "
                f"of eq. 30"),
        Erratum("34", "agrees", r"AVG_p = \frac{1}{\omega_h-\omega_l}\int p\,d\omega",
                "the same, integrated exactly", f"exact vs quad at 40 Ω: {e.band_power:.1e}"),
        Erratum("37", "agrees",
                r"\lambda = m\omega^2/\sqrt{(k-m_{eq}\omega^2)^2 + c_{eq}^2\omega^2}",
                r"the same; its band maximum is at \omega^{*2} = 2k^2/(2km_{eq}-c_{eq}^2) "
                r"(clipped to the band) or at \omega_{high} when c_{eq}^2 \ge 2km_{eq}",
                f"vs the state-space |Z/Y|: {e.stroke:.1e}"),
    ]


def build(outdir, rig, quiet=False) -> Section:
    """Figs. 2.7-2.9, 3.2-3.6, Table 3.1, optima, errata of eqs. 24-37, validation."""
    progress("ch3: harmonic excitation, design chart", quiet)
    rng = np.random.default_rng(3)
    figures = _figures(outdir, rig)
    notices = []
    try:
        global_table = [_global_table(rig)]
    except InputError as exc:   # the bounce limit excludes the whole design box
        global_table = []
        notices.append(not_applicable("Global optima of eq. 36 (Sec. 3.3.3)", str(exc)))
    tables = [_table_3_1(rig), *global_table, _optima_table(rig), _efficiency_table(rig)]
    errata = _errata(rig)
    checks = _checks(rig, rng)
    ranges = harmonic_ranges(rig)
    text = (
        "Transmissibilities follow from the Laplace transfer functions of the equations of "
        "motion at s = iω. The band indices RMS_a (eq. 25) and AVG_p (eq. 34) are integrated "
        "exactly: every squared transmissibility is a polynomial in σ = ω² over "
        "D(σ) = m_eq²σ² + (c_eq² − 2k m_eq)σ + k²; polynomial division leaves a remainder "
        "whose integral is a divided difference of F(σ) = atan((b−a)√−σ/(ab−σ))/√−σ over "
        "the roots of D (a Taylor form where they coalesce at critical damping; far below "
        "resonance, where the closed form cancels, a Gauss-Legendre rule of machine "
        "accuracy). "
        f"Default design box: k ∈ [{ranges.k_range[0]:.0f}, {ranges.k_range[1]:.0f}] N/m, "
        f"c ∈ [{ranges.c_range[0]:.1f}, {ranges.c_range[1]:.1f}] N·s/m (R_load 490-10 Ω), "
        "2-9 Hz, bounce limit 2.")
    return Section("ch3", "Harmonic excitation and the design chart", "Chapters 2.3, 3",
                   text=text, figures=figures, tables=tables, errata=errata, checks=checks,
                   notices=notices)
