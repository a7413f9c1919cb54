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
from symsusp.generated import stochastic as gen
from symsusp.core.output import progress
from symsusp.reference import stochastic as ref
from symsusp.report.sections import Check, Erratum, Figure, Section, Table
from symsusp.stochastic.simulate import state_space

#: Thesis Table 4.2 (experimental): RMS of absolute acceleration (m/s²) and average
#: generated power (W) at the comfort and power optima, Highway I and City.
THESIS_TABLE_4_2 = {("highway-1", "comfort"): (7.0889, 0.4496),
                    ("highway-1", "power"): (7.7261, 6.3898),
                    ("city", "comfort"): (9.0132, 1.2851),
                    ("city", "power"): (10.3372, 14.5139)}
#: Thesis Sec. 4.3.2: electrical damping range of the experiments, N·s/m (640 Ω … 5 Ω).
THESIS_DAMPING_RANGE = (70.2, 3042.5)


# -- printed thesis equations, transcribed only to compare with the derivation ---------

def _printed_coefficients(rig, road, k, c):
    """Eq. 55 (A_0…A_5, B_1…B_4) and eq. 66 (C_0…C_3, D_2) as printed."""
    wc = float(road_mod.tire_cutoff(road.speed, road.footprint))
    meq, ceq, mi = rig.sprung_mass + rig.inertance, rig.inherent_damping + c, rig.inertance
    A = [1892 * wc * k, 1892 * wc * ceq + (82.17 * wc + 1892) * k,
         1892 * wc * meq + (82.17 * wc + 1892) * ceq + (wc + 82.17) * k,
         (82.17 * wc + 1892) * meq + (wc + 82.17) * ceq + k, (wc + 82.17) * meq + ceq, meq]
    B = [0 * k, 546.1 * k, 546.1 * ceq + 86.51 * k, 546.1 * mi + 86.51 * ceq, 86.51 * mi]
    C = [wc * k, wc * ceq + k, wc * meq + ceq, meq]
    return wc, A, B, C, rig.sprung_mass


def _printed_eq56(rig, road, k, c):
    wc, A, B, _, _ = _printed_coefficients(rig, road, k, c)
    A0, A1, A2, A3, A4, A5 = A
    _, B1, B2, B3, B4 = B
    g0 = road.roughness * 0.01
    num = (A0 * B4**2 * (A0 * A3**2 + A1**2 * A4 - A0 * A1 * A5 - A1 * A2 * A3)
           + A0 * A5 * (2 * B2 * B4 - B3**2) * (A1 * A2 - A0 * A3)
           + A0 * A5 * (-2 * B1 * B3 + B2**2) * (A0 * A5 - A1 * A4)
           + A0 * A5 * (-B1**2) * (A3 * A4 - A2 * A5))
    den = A0 * A5 * (A0**2 * A5**2 - 2 * A0 * A1 * A4 * A5 - A0 * A2 * A3 * A5
                     + A1 * A2**2 * A5 + A1**2 * A4**2 + A0 * A3**2 * A4 - A1 * A2 * A3 * A4)
    return math.pi * g0 * road.speed * wc**2 * num / den


def _printed_eq65_67(rig, road, k, c):
    wc, _, _, C, D2 = _printed_coefficients(rig, road, k, c)
    C0, C1, C2, C3 = C
    g0 = road.roughness * 0.01
    e_v2 = math.pi * g0 * road.speed * wc**2 * (-C0 * C1 * D2**2) / (C0 * C3 * (C0 * C3 - C1 * C2))
    tau_c2 = c**2 / rig.maximum_damping          # c² d² η_b² R_int / (k_e k_t k_g² η_g²)
    e_p = (math.pi * g0 * road.speed * wc**2 * C0 * C1 * D2**2 * (tau_c2 - c)
           / (C0 * C3 * (C0 * C3 - C1 * C2)))
    return e_v2, e_p


def _printed_eq70(rig, road, k, tau):
    """Eq. 70-71 as printed, with τ given (complex arithmetic)."""
    wc = float(road_mod.tire_cutoff(road.speed, road.footprint))
    meq, cf = rig.sprung_mass + rig.inertance, rig.inherent_damping
    g = wc**2 * meq + wc * cf + k
    alpha = wc**2 * tau
    beta = 2 * wc * tau * (wc**2 * meq + 2 * wc * cf + k)
    gamma = g * (4 * wc * cf * tau - wc + k * tau) + wc * (wc * cf**2 * tau + cf * k * tau + k)
    delta = -2 * cf * g * (wc - wc * cf * tau - k * tau)
    phi = -cf * g * (wc * cf + k)
    r1 = gamma**2 - 3 * beta * delta + 12 * alpha * phi
    r2 = (2 * gamma**3 - 9 * beta * gamma * delta + 27 * beta**2 * phi + 27 * alpha * delta**2
          - 72 * alpha * gamma * phi)
    r3 = (8 * alpha * gamma - 3 * beta**2) / (8 * alpha**2)
    r4 = (beta**3 - 4 * alpha * beta * gamma + 8 * alpha**2 * delta) / (8 * alpha**3)
    r5 = ((r2 + np.sqrt(complex(r2**2 - 4 * r1**3))) / 2) ** (1 / 3)
    r6 = 0.5 * np.sqrt(-2 / 3 * r3 + (r5 + r1 / r5) / (3 * alpha))
    c_opt = -beta / (4 * alpha) - r6 + 0.5 * np.sqrt(-4 * r6**2 - 2 * r3 + r4 / r6)
    # the same Ferrari root with the other sign of ρ6 (another branch of the cube root ρ5)
    c_alt = -beta / (4 * alpha) + r6 + 0.5 * np.sqrt(-4 * r6**2 - 2 * r3 - r4 / r6)
    return c_opt, (alpha, beta, gamma, delta, phi), c_alt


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
    road = st.situation("city").road()
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, 20)
    c = np.exp(rng.uniform(np.log(50.0), np.log(3000.0), 20))
    m = st.metrics(rig, road, k, c)

    # eqs. 46, 51, 63, 72: normalisation
    g0 = road.roughness * 0.01
    fs, T = 200.0, 600.0
    thesis_v = math.sqrt(2 * math.pi * g0 * road.speed * fs) * \
        np.random.default_rng(1).standard_normal(int(T * fs))
    f, p = road_mod.welch_psd(thesis_v, fs)
    band = (f > 1) & (f < 50)
    ratio = float(np.mean(p[band]) / (4 * math.pi**2 * g0 * road.speed))
    errata.append(Erratum(
        "46, 51, 63, 72", "differs",
        r"$E[a^2] = \frac{1}{2\pi}\int_{-\infty}^{\infty} S_{aa}\,d\omega$ with "
        r"$G_d(\omega) = 2\pi G_0 V/\omega^2$; road $G(s) = \sqrt{2\pi G_0 V}/s$ on unit "
        r"white noise",
        r"$G_d(\omega)$ of eq. 46 is one-sided (ISO 8608: $\int_0^\infty G_d\,d\omega$ is the "
        r"variance), so $E[a^2] = \int_0^\infty S_{aa}\,d\omega = \frac12\int_{-\infty}^{\infty}$, "
        r"$\pi$ times the printed value; the generator needs $\pi\sqrt{2G_0V}$ instead of "
        r"$\sqrt{2\pi G_0V}$",
        f"Welch PSD of √(2πG0V)·(unit white noise), City, 600 s: {ratio:.4f} of the ISO "
        f"one-sided target 4π²G0V (1/π = {1 / math.pi:.4f}). symsusp's closed forms use the ISO "
        "normalisation and agree with a Lyapunov solve and the time-domain simulation on an "
        "ISO-scaled road (checks below)."))

    # eqs. 48 and 61
    A, B, C, D = state_space(rig, 25220.0, 500.0, road.speed, road.footprint)
    w = rng.uniform(1, 300, 10)
    meq, ceq, mi, mm = rig.sprung_mass + rig.inertance, rig.inherent_damping + 500.0, \
        rig.inertance, rig.sprung_mass
    err48 = err61 = 0.0
    wc = float(road_mod.tire_cutoff(road.speed, road.footprint))
    for wi in w:
        s = 1j * wi
        G = (C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D)[:, 0]
        tire = wc / (s + wc)
        Ha = (mi * s**4 + ceq * s**3 + 25220.0 * s**2) / (meq * s**2 + ceq * s + 25220.0)
        Hv = -mm * s**3 / (meq * s**2 + ceq * s + 25220.0)
        err48 = max(err48, abs(G[3] / (Ha / s * tire) - 1))
        err61 = max(err61, abs(G[1] / (Hv / s * tire) - 1))
    errata.append(Erratum("48", "agrees", r"$H_a = \frac{m' s^4 + (c_f+c)s^3 + ks^2}"
                          r"{m_{eq}s^2 + (c_f+c)s + k}$", "same (Laplace transform of eq. 42)",
                          f"against the state-space model of the rig at 10 frequencies: "
                          f"max rel. diff. {err48:.1e}"))
    errata.append(Erratum("61", "agrees", r"$H_v = \frac{-m s^3}{m_{eq}s^2 + (c_f+c)s + k}$",
                          "same (Laplace transform of eq. 43)",
                          f"state-space model, 10 frequencies: max rel. diff. {err61:.1e}"))

    # eq. 55 coefficients and eq. 56
    co = gen.acceleration_spectrum_coefficients(spring_constant=k, electrical_damping=c,
                                                sprung_mass=rig.sprung_mass,
                                                inherent_damping=rig.inherent_damping,
                                                inertance=rig.inertance, speed=road.speed,
                                                footprint=road.footprint)
    wc, Ap, Bp, Cp, D2 = _printed_coefficients(rig, road, k, c)
    worst55 = 0.0
    for i in range(6):
        worst55 = max(worst55, np.max(np.abs(co[i] / (Ap[i] / Ap[5]) - 1)))
    for i in range(1, 5):
        worst55 = max(worst55, np.max(np.abs(co[6 + i] / (wc * Bp[i] / Ap[5]) - 1)))
    errata.append(Erratum(
        "54-55", "agrees", "A_0…A_5, B_1…B_4 as printed (with ω_c² factored out of S_aa)",
        "same rational function (generated acceleration_spectrum_coefficients, monic)",
        f"20 random (k, c), City: max rel. diff. of A_i/A_5 and ω_c B_i/A_5: {worst55:.1e}; "
        f"derivation constant ACCELERATION_COEFFICIENTS_AGREE_WITH_EQ55 = "
        f"{gen.ACCELERATION_COEFFICIENTS_AGREE_WITH_EQ55}"))
    printed56 = np.array([_printed_eq56(rig, road, ki, ci) for ki, ci in zip(k, c)])
    dev56 = np.abs(printed56 / (m["E_a2"] * st.THESIS_NORMALISATION) - 1)
    errata.append(Erratum(
        "56", "agrees" if dev56.max() < 1e-9 else "differs",
        "E[a²] = πG0Vω_c² {A_0B_4²(…) + A_0A_5(2B_2B_4 − B_3²)(…) + …}/{A_0A_5(…)}",
        "I_5 of the derived spectral integral (generated spectral_integral_5) with the "
        "coefficients of eq. 55",
        f"printed eq. 56 / (symsusp E[a²] ÷ π), 20 random (k, c): max |ratio − 1| = "
        f"{dev56.max():.2e} (the printed form is the thesis normalisation; the factor π is "
        "the erratum above)"))
    pv, pp = zip(*[_printed_eq65_67(rig, road, ki, ci) for ki, ci in zip(k, c)])
    dev65 = np.abs(np.array(pv) / (m["E_zdot2"] * st.THESIS_NORMALISATION) - 1)
    dev67 = np.abs(np.array(pp) / (m["E_P"] * st.THESIS_NORMALISATION) - 1)
    errata.append(Erratum("65-66", "agrees" if dev65.max() < 1e-9 else "differs",
                          (r"$E[\dot z^2] = \pi G_0V\omega_c^2(-C_0C_1D_2^2)"
                           r"/(C_0C_3(C_0C_3 - C_1C_2))$"),
                          r"$\pi G_0 V\omega_c^2 m^2(\omega_c c_{eq} + k)/(m_{eq}c_{eq}"
                          r"(\omega_c^2 m_{eq} + \omega_c c_{eq} + k))$ × π (ISO)",
                          f"printed / (symsusp ÷ π): max |ratio − 1| = {dev65.max():.2e}"))
    errata.append(Erratum(
        "59-60, 67", "agrees" if dev67.max() < 1e-9 else "differs",
        r"$E_P = \pi G_0V\omega_c^2 C_0C_1D_2^2(\tau c^2 - c)/(C_0C_3(C_0C_3 - C_1C_2))$",
        r"$E_P = c_h E[\dot z^2]$, $c_h = (k_e/k_t)\,c(1 - c/c_{max})$ (damper derivation); "
        "both printed factors are negative, so the sign is right; the printed "
        r"$c - c^2d^2\eta_b^2R_{int}/(k_ek_tk_g^2\eta_g^2)$ assumes $k_e = k_t$",
        f"printed eq. 67 / (symsusp E_P ÷ π), k_e = k_t (Table 2.1): max |ratio − 1| = "
        f"{dev67.max():.2e}"))

    # eqs. 70-71
    ks = np.linspace(rig.spring_constant_low, rig.spring_constant_high, 8)
    ours = st.power_optimal_damping(rig, road, ks)
    printed = np.array([_printed_eq70(rig, road, kk, 1 / rig.maximum_damping)[0] for kk in ks])
    # does the printed quartic have our root?
    quartic_res = []
    for kk, co_ in zip(ks, ours):
        _, (a4, a3, a2, a1, a0), _ = _printed_eq70(rig, road, kk, 1 / rig.maximum_damping)
        scale = max(abs(a4 * co_**4), abs(a3 * co_**3), abs(a2 * co_**2), abs(a1 * co_), abs(a0))
        quartic_res.append(abs(a4 * co_**4 + a3 * co_**3 + a2 * co_**2 + a1 * co_ + a0) / scale)
    alt = np.array([_printed_eq70(rig, road, kk, 1 / rig.maximum_damping)[2] for kk in ks])
    printed_real = np.where(np.abs(printed.imag) < 1e-6 * np.abs(printed), printed.real, np.nan)
    rel_alt = np.max(np.abs(alt / ours - 1))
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
        f"its residual at symsusp's c_opt is ≤ {max(quartic_res):.1e} of its largest term. "
        f"Eq. 70 with the principal cube root ρ5 gives "
        f"{sum(~np.isfinite(printed_real))} complex value(s) out of {ks.size} "
        f"(e.g. {printed[0].real:.1f}{printed[0].imag:+.1f}i N·s/m vs symsusp {ours[0]:.1f}); "
        f"with ρ6 → −ρ6 (c = −β/4α + ρ6 + ½√(−4ρ6² − 2ρ3 − ρ4/ρ6), i.e. another cube-root "
        f"branch) it gives symsusp's root to {rel_alt:.1e}; symsusp c_opt = "
        f"{', '.join(f'{x:.1f}' for x in ours)} N·s/m; "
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
                    [[k, c, float(st.load_resistance_for(rig, c))] for k, c in local.items()],
                    thesis="Fig. 4.2",
                    note="c_opt barely depends on k, as the thesis observes (Sec. 4.2.1 (4)).",
                    user_note="c_opt: the root of the quartic ∂E_P/∂c = 0 at each k.")]
    return Section(key="ch4_stochastic", title="Optimisation under ISO 8608 random roads",
                   chapter="4", text=TEXT, figures=figures, tables=tables,
                   errata=_errata(rig, rng), checks=_checks(rig, rng))
