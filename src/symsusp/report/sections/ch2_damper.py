"""Report section for Chapter 2: the electromechanical damper (Table 2.2, Fig. 2.6)."""

from __future__ import annotations

import numpy as np

from symsusp.core.output import progress
from symsusp.reference.errata.damper import damper_errata
from symsusp.plotting.damper import damping_ratio_chart
from symsusp.report.sections import Check, Erratum, Figure, Section, Table, is_thesis_rig

#: Thesis Table 2.2: load resistance (Ω), c_eq (N·s/m), ζ_eq (1) — shown for comparison.
THESIS_TABLE_2_2 = [
    (490, 304.1, 0.16), (250, 368.3, 0.19), (120, 502.0, 0.26), (100, 550.5, 0.29),
    (80, 620.6, 0.33), (60, 730.7, 0.38), (50, 813.1, 0.43), (40, 928.4, 0.49),
    (30, 1101.0, 0.58), (20, 1387.9, 0.73), (10, 1959.0, 1.03),
]


def build(outdir, rig, quiet=False) -> Section:
    """Table 2.2, Fig. 2.6, errata for eqs. 10-18 and the component-law check."""
    progress("ch2: damper model, Table 2.2", quiet)
    rng = np.random.default_rng(2)
    rows = []
    for R, c_eq_t, zeta_t in THESIS_TABLE_2_2:
        eq = rig.equivalent(rig.electrical_damping(R))
        rows.append([R, c_eq_t, float(eq.total_damping), float(eq.total_damping) - c_eq_t,
                     zeta_t, float(eq.damping_ratio), float(eq.damping_ratio) - zeta_t])
    table = Table(
        "Load resistance and equivalent damping (2-2)", thesis="Table 2.2",
        columns=["R_load (Ω)", "c_eq thesis", "c_eq symsusp", "Δ", "ζ_eq thesis",
                 "ζ_eq symsusp", "Δ"],
        rows=rows, thesis_columns=(1, 3, 4, 6), user_note="",
        note="Agreement to the printed rounding (c_eq 0.1 N·s/m, ζ 0.005). The thesis text "
             "says ζ ranges 0.059-1.46 and that 490 Ω gives ζ = 0.18; its own table (and "
             "eq. 18) give 0.16-1.03 — the text is in error.")

    # Errata: printed eqs. 14, 16, 18 vs the derived kernels at random rigs.
    ev = damper_errata(rig, rng, 200)
    errata = [
        Erratum("10", "agrees", r"F_b = c\,\dot z + m'\ddot z with c, m' as eqs. 14, 16",
                "the same (SymPy elimination of θ, I, τ_i, τ_b from eqs. 1, 2, 4, 5, 7, 9)",
                f"derived force vs a numerical linear solve of the component laws at {ev.points} "
                f"random rigs: worst relative difference {ev.force:.1e}"),
        Erratum("12", "agrees", r"m_{eq}\ddot z + (c_f + c)\dot z + kz = m\omega^2 Y\sin\omega t",
                r"m_{eq}\ddot z + (c_f+c)\dot z + kz = -m\ddot y (the same for y = Y sin ωt)",
                "coefficients checked symbolically in the derivation"),
        Erratum("14", "agrees", r"c = k_e k_t k_g^2\eta_g^2 / ((R_{int}+R_{load}) d^2\eta_b^2)",
                "the same",
                f"worst relative difference at {ev.points} random rigs "
                f"{ev.electrical_damping:.1e}"),
        Erratum("16", "agrees", r"m_{eq} = m + (J_m k_g^2\eta_g^2 + J_g + J_b)/(d^2\eta_b^2)",
                "the same",
                f"worst relative difference at {ev.points} random rigs {ev.inertance:.1e}"),
        Erratum("18", "agrees", r"\zeta_{eq} = c_{eq}/(2\sqrt{k m_{eq}})", "the same",
                f"worst relative difference at {ev.points} random rigs {ev.damping_ratio:.1e}"),
        Erratum("28", "differs",
                (r"P_{inst} = k_e^2 k_g^2\eta_g^2 R_{load}\dot z^2/(\ldots) "
                 r"= R_{load} c\,\dot z^2/(R_{int}+R_{load})"),
                (r"P_{inst} = I^2 R_{load} "
                 r"= k_e^2 k_g^2\eta_g^2 R_{load}\dot z^2/((R_{int}+R_{load})^2 d^2\eta_b^2)"),
                "the second printed form contains k_e k_t, the first k_e²: they agree only "
                "when k_e = k_t (true for Table 2.1 and for an ideal machine in SI units); "
                "symsusp uses I² R_load."),
        Erratum("40-44", "differs", "J_a in eqs. 40, 41, 44", "J_b (ball-screw inertia)",
                "typo: the inertance of eq. 16 contains J_b; J_a is not defined anywhere"),
    ]
    c_640, c_5 = (float(rig.electrical_damping(r)) for r in (640.0, 5.0))
    if is_thesis_rig(rig):    # printed numbers of the thesis rig, compared on that rig only
        errata.append(Erratum(
            "Sec. 4.3.2", "differs", "c from 70.2 N·s/m (640 Ω) to 3042.5 N·s/m (5 Ω)",
            f"eq. 14 with Table 2.1: {c_640:.1f} N·s/m (640 Ω) to {c_5:.1f} N·s/m (5 Ω)",
            f"the printed range is {70.2 / c_640:.3f}× and {3042.5 / c_5:.3f}× the derived one "
            "at its two ends: nearly one factor, as from different machine constants in the "
            "Ch. 4 set-up (the thesis does not give them); Table 2.2 (Ch. 2) agrees with eq. 14."))
    checks = [Check("damper force F_b (eq. 10)", "numerical linear solve of eqs. 1-9",
                    ev.points, ev.force, 1e-10)]
    thesis_rig = is_thesis_rig(rig)
    fig = Figure("fig_2_6.svg", "Damping ratio vs load resistance: symsusp curve" + (
        " and the points of Table 2.2." if thesis_rig else "."), "Fig. 2.6")
    points = (np.array([r for r, _, _ in THESIS_TABLE_2_2]),
              np.array([z for _, _, z in THESIS_TABLE_2_2])) if thesis_rig else None
    damping_ratio_chart(rig, outdir / fig.filename, thesis_points=points)
    c_max = rig.maximum_damping
    text = (f"Inertance m' = {rig.inertance:.4f} kg, m_eq = {rig.equivalent_mass:.4f} kg, "
            f"largest electrical damping c_max = {c_max:.1f} N·s/m at R_load = 0; the "
            f"feasible electrical damping range is (0, c_max].")
    return Section("ch2", "The electromechanical damper", "Chapter 2", text=text,
                   figures=[fig], tables=[table], errata=errata, checks=checks)
