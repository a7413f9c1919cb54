"""Report section for Ch. 4: ISO 8608 random roads, closed-form comfort and power, optimal
damping, design charts, road generation and the time-domain validation.

Figures 4.1-4.4, 4.7-4.8 and the Pareto fronts, Table 4.2 (thesis experiment vs symsusp),
the errata of eqs. 46-72 and the validation checks (small random samples, computed when
the report is built).
"""

from __future__ import annotations

import math

import numpy as np

from symsusp.roads import iso8608 as road_mod
from symsusp.stochastic import analysis as st
from symsusp.plotting import stochastic as charts
from symsusp.core.output import progress
from symsusp.reference import stochastic as ref
from symsusp.reference.errata.stochastic import stochastic_errata
from symsusp.report.sections import Check, Erratum, Figure, Section, Table

#: Thesis Table 4.2 (experimental): RMS of absolute acceleration (m/s²) and average
#: generated power (W) at the comfort and power optima, Highway I and City.
THESIS_TABLE_4_2 = {("highway-1", "comfort"): (7.0889, 0.4496),
                    ("highway-1", "power"): (7.7261, 6.3898),
                    ("city", "comfort"): (9.0132, 1.2851),
                    ("city", "power"): (10.3372, 14.5139)}
#: Thesis Sec. 4.3.2: electrical damping range of the experiments, N·s/m (640 Ω … 5 Ω).
THESIS_DAMPING_RANGE = (70.2, 3042.5)


# -- figures and tables --------------------------------------------------------------

def _figures(outdir, rig, quiet):
    figs = []
    progress("  ch4: Fig. 4.1 design charts", quiet)
    optima = charts.design_charts(rig, outdir / "fig_4_1.svg")
    figs.append(Figure("fig_4_1.svg", "RMS_a (weighted, eq. 49) vs E_P for the four driving "
                       "situations of Table 4.1 (a-d): solid constant k (8 springs "
                       "k_low…k_high), dashed constant c (8 values 640…5 Ω); red circle global "
                       "comfort optimum, green square global power optimum, orange the Pareto "
                       "front.", "Fig. 4.1"))
    progress("  ch4: Fig. 4.2, Pareto, road figures", quiet)
    city = st.SITUATIONS["city"]
    local = charts.local_optimisation(rig, city, city.road(), outdir / "fig_4_2.svg")
    figs.append(Figure("fig_4_2.svg", "Local power optimisation in the City situation for "
                       "k_2, k_4, k_6, k_8 with the analytic c_opt (roots of the quartic "
                       "∂E_P/∂c = 0) marked.", "Fig. 4.2"))
    charts.pareto_fronts(rig, outdir / "fig_4_pareto.svg")
    figs.append(Figure("fig_4_pareto.svg", "Pareto fronts (min RMS_a, max E_P) over the "
                       "(k, c) box for each situation, coloured by k (not in the thesis).", ""))
    charts.road_profiles(outdir / "fig_4_3.svg")
    figs.append(Figure("fig_4_3.svg", "Road profiles for Highway I and City, seed 1: white "
                       "noise through G(s) (eq. 72, ISO scaling, mean removed) and random-phase "
                       "harmonic superposition (0.011-2.83 cycle/m).", "Fig. 4.3"))
    charts.road_psds(outdir / "fig_4_4.svg")
    figs.append(Figure("fig_4_4.svg", "Welch PSD of 600 s generated profiles against the ISO "
                       "8608 target.", "Fig. 4.4"))
    progress("  ch4: Figs. 4.7-4.8 time responses", quiet)
    responses = {}
    for key, fig in (("highway-1", "4.7"), ("city", "4.8")):
        name = f"fig_{fig.replace('.', '_')}.svg"
        responses[key] = charts.time_responses(rig, key, outdir / name)
        figs.append(Figure(name, f"Weighted acceleration and power at the comfort and power "
                           f"optima, {st.SITUATIONS[key].title} (first 2 s shown; statistics "
                           f"over 10 s, seed 1).", f"Fig. {fig}"))
    return figs, optima, local, responses


def _table_4_1():
    rows = [[s.title, s.road_class, s.speed_kmh, road_mod.class_roughness(s.road_class) * 1e6,
             float(road_mod.tire_cutoff(s.speed_kmh / 3.6)) / (2 * math.pi)]
            for s in st.SITUATIONS.values()]
    return Table("Driving situations (4.1)", ["situation", "class", "speed, km/h",
                                              "G_d(n0), 1e-6 m³", "f_c (W = 0.1 m), Hz"], rows,
                 thesis="Table 4.1",
                 note="G_d(n0): ISO 8608 geometric class mean; f_c = 0.4 V/W (eq. 47).")


def _table_4_2(rig, optima, responses):
    rows = []
    for (key, which), (acc_t, pow_t) in THESIS_TABLE_4_2.items():
        p = getattr(optima[key], which)
        sim = responses[key][which]
        rows.append([f"{st.SITUATIONS[key].title}, {which} optimum (k={p.k:.0f}, "
                     f"c={p.c:.0f})", acc_t, p.rms_a,
                     p.rms_a * math.sqrt(st.THESIS_NORMALISATION), sim["rms_a"], pow_t,
                     p.E_P, p.E_P * st.THESIS_NORMALISATION, sim["mean_power"]])
    return Table(
        "Performance at the optima, Highway I and City (4.2)",
        ["point", "thesis RMS_a", "symsusp RMS_a (ISO)", "symsusp RMS_a (thesis norm.)",
         "10 s simulation RMS_a", "thesis E_P", "symsusp E_P (ISO)", "symsusp E_P (thesis norm.)",
         "10 s simulation E_P"],
        rows, thesis="Table 4.2", thesis_columns=(1, 5),
        user_note="Closed forms at the global optima over k_low…k_high × c(640 Ω)…c(5 Ω) with "
                  "the thesis comfort filter, W = 0.1 m; 'ISO' uses the one-sided ISO 8608 "
                  "PSD, 'thesis norm.' the thesis' (1/2π)∫ convention (÷π, RMS ÷√π); the 10 s "
                  "simulation column shows the scatter of a single 10 s realisation.",
        note="Thesis: experiments on the rig (RMS in m/s², mean power in W). symsusp: closed "
             "forms at the global optima over k_low…k_high × c(640 Ω)…c(5 Ω) with the thesis "
             "comfort filter, W = 0.1 m; 'ISO' uses the one-sided ISO 8608 PSD, 'thesis "
             "norm.' the thesis' (1/2π)∫ convention (÷π, RMS ÷√π), which is what the thesis' "
             "road generator (eq. 72) produced on the rig. The model's damping range "
             f"c(640 Ω)…c(5 Ω) = {st.damping_range(rig)[0]:.1f}…{st.damping_range(rig)[1]:.1f} "
             f"N·s/m differs from the thesis' {THESIS_DAMPING_RANGE[0]}…"
             f"{THESIS_DAMPING_RANGE[1]} N·s/m (eq. 14 with Table 2.1), and the experiment "
             "includes friction and backlash; the 10 s simulation column shows the scatter "
             "of a short record like the thesis' (a single 10 s realisation).")


# -- errata --------------------------------------------------------------------------

def _errata(rig, rng):
    errata = []
    e = stochastic_errata(rig, rng)
    errata.append(Erratum(
        "46, 51, 63, 72", "differs",
        r"$E[a^2] = \frac{1}{2\pi}\int_{-\infty}^{\infty} S_{aa}\,d\omega$ with "
        r"$G_d(\omega) = 2\pi G_0 V/\omega^2$; road $G(s) = \sqrt{2\pi G_0 V}/s$ on unit "
        r"white noise",
        r"$G_d(\omega)$ of eq. 46 is one-sided (ISO 8608: $\int_0^\infty G_d\,d\omega$ is the "
        r"variance), so $E[a^2] = \int_0^\infty S_{aa}\,d\omega = \frac12\int_{-\infty}^{\infty}$, "
        r"$\pi$ times the printed value; the generator needs $\pi\sqrt{2G_0V}$ instead of "
        r"$\sqrt{2\pi G_0V}$",
        f"Welch PSD of √(2πG0V)·(unit white noise), City, 600 s: "
        f"{e.generator_psd_ratio:.4f} of the ISO one-sided target 4π²G0V "
        f"(1/π = {1 / math.pi:.4f}). symsusp's closed forms use the ISO normalisation and "
        "agree with a Lyapunov solve and the time-domain simulation on an ISO-scaled road "
        "(checks below)."))

    errata.append(Erratum("48", "agrees", r"$H_a = \frac{m' s^4 + (c_f+c)s^3 + ks^2}"
                          r"{m_{eq}s^2 + (c_f+c)s + k}$", "same (Laplace transform of eq. 42)",
                          f"against the state-space model of the rig at 10 frequencies: "
                          f"max rel. diff. {e.transfer_acceleration:.1e}"))
    errata.append(Erratum("61", "agrees", r"$H_v = \frac{-m s^3}{m_{eq}s^2 + (c_f+c)s + k}$",
                          "same (Laplace transform of eq. 43)",
                          f"state-space model, 10 frequencies: max rel. diff. "
                          f"{e.transfer_stroke_velocity:.1e}"))

    errata.append(Erratum(
        "54-55", "agrees", "A_0…A_5, B_1…B_4 as printed (with ω_c² factored out of S_aa)",
        "same rational function (generated acceleration_spectrum_coefficients, monic)",
        f"20 random (k, c), City: max rel. diff. of A_i/A_5 and ω_c B_i/A_5: {e.coefficients:.1e}; "
        f"derivation constant ACCELERATION_COEFFICIENTS_AGREE_WITH_EQ55 = "
        f"{e.derivation_agrees_with_eq55}"))
    errata.append(Erratum(
        "56", "agrees" if e.acceleration_variance < 1e-9 else "differs",
        "E[a²] = πG0Vω_c² {A_0B_4²(…) + A_0A_5(2B_2B_4 − B_3²)(…) + …}/{A_0A_5(…)}",
        "I_5 of the derived spectral integral (generated spectral_integral_5) with the "
        "coefficients of eq. 55",
        f"printed eq. 56 / (symsusp E[a²] ÷ π), 20 random (k, c): max |ratio − 1| = "
        f"{e.acceleration_variance:.2e} (the printed form is the thesis normalisation; the "
        "factor π is the erratum above)"))
    errata.append(Erratum("65-66", "agrees" if e.stroke_velocity_variance < 1e-9 else "differs",
                          (r"$E[\dot z^2] = \pi G_0V\omega_c^2(-C_0C_1D_2^2)"
                           r"/(C_0C_3(C_0C_3 - C_1C_2))$"),
                          r"$\pi G_0 V\omega_c^2 m^2(\omega_c c_{eq} + k)/(m_{eq}c_{eq}"
                          r"(\omega_c^2 m_{eq} + \omega_c c_{eq} + k))$ × π (ISO)",
                          f"printed / (symsusp ÷ π): max |ratio − 1| = "
                          f"{e.stroke_velocity_variance:.2e}"))
    errata.append(Erratum(
        "59-60, 67", "agrees" if e.power < 1e-9 else "differs",
        r"$E_P = \pi G_0V\omega_c^2 C_0C_1D_2^2(\tau c^2 - c)/(C_0C_3(C_0C_3 - C_1C_2))$",
        r"$E_P = c_h E[\dot z^2]$, $c_h = (k_e/k_t)\,c(1 - c/c_{max})$ (damper derivation); "
        "both printed factors are negative, so the sign is right; the printed "
        r"$c - c^2d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2)$ assumes $k_e = k_t$",
        f"printed eq. 67 / (symsusp E_P ÷ π), k_e = k_t (Table 2.1): max |ratio − 1| = "
        f"{e.power:.2e}"))

    errata.append(Erratum(
        "70-71", "differs",
        r"$c_{opt} = -\beta/(4\alpha) - \rho_6 "
        r"+ \tfrac12\sqrt{-4\rho_6^2 - 2\rho_3 + \rho_4/\rho_6}$ "
        r"with $\tau = c^2d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2)$",
        r"$\tau$ cannot contain $c^2$ (c_opt would depend on itself): read "
        r"$\tau = d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2) = 1/c_{max}$. symsusp solves the "
        r"derived quartic $\partial E_P/\partial c \propto \sum p_i c^i$ (generated "
        r"power_optimum_polynomial) by Ferrari's method and keeps the real root in "
        r"$(0, c_{max})$ where the sign goes + → −",
        f"City, 8 springs k_low…k_high: the quartic of eq. 71 (α…φ, τ = 1/c_max) is right: "
        f"its residual at symsusp's c_opt is ≤ {e.quartic_residual:.1e} of its largest term. "
        f"Eq. 70 with the principal cube root ρ5 gives "
        f"{e.printed_complex} complex value(s) out of {e.spring_constants.size} "
        f"(e.g. {e.printed_optimum_real[0]:.1f}{e.printed_optimum_imag[0]:+.1f}i N·s/m vs "
        f"symsusp {e.power_optimum[0]:.1f}); "
        f"with ρ6 → −ρ6 (c = −β/4α + ρ6 + ½√(−4ρ6² − 2ρ3 − ρ4/ρ6), i.e. another cube-root "
        f"branch) it gives symsusp's root to {e.alternate_branch:.1e}; symsusp c_opt = "
        f"{', '.join(f'{x:.1f}' for x in e.power_optimum)} N·s/m; "
        "the thesis' τ with c² is a typo"))
    return errata


# -- checks --------------------------------------------------------------------------

def _checks(rig, rng):
    worst_l, worst_q = ref.variance_errors(rig, rng, 12)
    checks = [Check("E[a²], E[ż²], E[z²] closed forms (eqs. 56, 65, rattle space)",
                    "Lyapunov solve of the rig's state-space model on an ISO white road "
                    "velocity, 12 random points (all classes, 10-150 km/h, W 0.05-0.5 m)",
                    12, worst_l, 1e-9),
              Check("E[ż²] closed form (eq. 65)", "adaptive quadrature (epsrel 1e-12) of "
                    "the state-space frequency response", 12, worst_q, 1e-9),
              Check("spectral integrals I_1…I_6 (generated closed forms)",
                    "Åström's recursion (independent algorithm), 20 random Hurwitz "
                    "polynomials per degree", 120, ref.spectral_integral_error(rng), 1e-11),
              Check("power-optimal damping c_opt (quartic ∂E_P/∂c = 0, Ferrari)",
                    "grid (1200 points) + golden-section maximisation of E_P, random k, "
                    "V, W", 1000, ref.power_optimum_search_error(rig, rng, 1000), 1e-6),
              Check("E_P and RMS_a closed forms", "time-domain simulation of the rig "
                    "(exact ZOH discretisation) on white-noise ISO roads, 4 seeds × 150 s "
                    "at 4 kHz, Highway I and City", 2, ref.time_domain_error(rig), 0.03),
              Check("generated road profile (random-phase harmonics)",
                    "Welch PSD vs ISO 8608 target, 3 bands/decade over 0.05-2 cycle/m, "
                    "600 s", 2, ref.road_psd_error(), 0.05)]
    return checks


TEXT = """The ISO 8608 road (one-sided displacement PSD G_d(n) = G_d(n0)(n/n0)^-2) excites
the rig through the tire-footprint low-pass (eq. 47, default footprint W = 0.1 m, see
symsusp.roads.iso8608). All variances are closed forms of spectral integrals derived from the
equation of motion (partial fractions; degrees 1-6) and use the ISO normalisation
∫_0^∞ S dω, which is π times the thesis' (1/2π)∫_{-∞}^{∞} S dω (erratum of eqs. 46-72).
The power-optimal damping is the root of a derived quartic (Ferrari, vectorised); the
comfort-optimal damping a root of a degree-6 polynomial (batched companion matrices)."""


def build(outdir, rig, quiet=False) -> Section:
    rng = np.random.default_rng(2026)
    figures, optima, local, responses = _figures(outdir, rig, quiet)
    progress("  ch4: errata and checks", quiet)
    tables = [_table_4_1(), _table_4_2(rig, optima, responses),
              Table("Analytic local power optima, City (Fig. 4.2)",
                    ["k, N/m", "c_opt, N·s/m", "R_load, Ω"],
                    [[k, c, float(st.load_resistance_for(rig, c))] for k, c in
                     zip(local.spring_constants.tolist(), local.optimal_damping.tolist())],
                    thesis="Fig. 4.2",
                    note="c_opt barely depends on k, as the thesis observes (Sec. 4.2.1 (4)).",
                    user_note="c_opt: the root of the quartic ∂E_P/∂c = 0 at each k.")]
    return Section(key="ch4_stochastic", title="Optimisation under ISO 8608 random roads",
                   chapter="4", text=TEXT, figures=figures, tables=tables,
                   errata=_errata(rig, rng), checks=_checks(rig, rng))
