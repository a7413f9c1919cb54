"""symsusp.reference.errata: the printed thesis equations evaluated as printed, compared
with the derivation. Each derived form agrees to round-off where the thesis is right, and
each erratum's deviation has the size an independent argument predicts. Pinned values:
Table 2.1 with the report's seeds, computed by the code that ran inside the report
sections before it moved here (the report's evidence strings are unchanged)."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.core.rig import DEFAULT_RIG
from symsusp.reference.errata import damper, harmonic, stochastic

ROUNDOFF = 1e-12


def test_damper_printed_forms_agree_with_the_derivation():
    e = damper.damper_errata(DEFAULT_RIG, np.random.default_rng(2), 200)
    assert e.points == 200
    assert max(e.electrical_damping, e.inertance, e.damping_ratio) < ROUNDOFF
    assert e.force == pytest.approx(7.53594677764083e-14, abs=1e-12)
    assert set(e.to_dict()) == {"points", "force", "electrical_damping", "inertance",
                                "damping_ratio"}


def test_printed_damper_forms_see_a_wrong_rig():
    """The comparison can fail: a rig whose inertias differ from those the derivation
    sees gives a printed m' off by the same factor."""
    c, m_prime, _ = damper.printed_damper_forms(DEFAULT_RIG, 40.0)
    assert c == pytest.approx(float(DEFAULT_RIG.electrical_damping(40.0)), rel=ROUNDOFF)
    heavier = DEFAULT_RIG.replace(screw_inertia=2 * DEFAULT_RIG.screw_inertia)
    _, m_heavy, _ = damper.printed_damper_forms(heavier, 40.0)
    assert abs(DEFAULT_RIG.inertance / m_heavy - 1) > 1e-3
    assert DEFAULT_RIG.inertance == pytest.approx(m_prime, rel=ROUNDOFF)


@pytest.fixture(scope="module")
def harmonic_evidence():
    return harmonic.harmonic_errata(DEFAULT_RIG, amplitude=0.01)


def test_harmonic_derived_forms_agree(harmonic_evidence):
    e = harmonic_evidence
    for name in ("acceleration_derived", "stroke_velocity", "stroke", "current",
                 "load_round_trip", "harvesting_coefficient", "band_mean_square",
                 "band_power", "power_eq33"):
        assert getattr(e, name) < ROUNDOFF, name
    assert e.average_power < 1e-12          # solve_ivp, rtol 1e-12
    assert (e.normalised_min, e.normalised_max) == (0.0, 1.0)


def test_harmonic_errata_have_the_predicted_size(harmonic_evidence):
    """Eqs. 28 and 30 drop the factor k_e/k_t: on the k_e = 1.3 k_t rig the printed power
    is 1/1.3 of I² R_load. Eq. 24 is wrong by more than round-off (pinned)."""
    e = harmonic_evidence
    expected = 1 - 1 / harmonic.EMF_RATIO
    assert e.power_second_form == pytest.approx(expected, rel=1e-12)
    assert e.power_eq30 == pytest.approx(expected, rel=1e-12)
    assert e.acceleration_printed == pytest.approx(0.44752636701287407, rel=1e-10)
    assert e.rms_acceleration_printed == pytest.approx(706.5890067284449, rel=1e-10)
    assert e.rms_acceleration == pytest.approx(1113.7031913683795, rel=1e-10)


@pytest.fixture(scope="module")
def stochastic_evidence():
    return stochastic.stochastic_errata(DEFAULT_RIG, np.random.default_rng(2026))


def test_stochastic_printed_forms_agree(stochastic_evidence):
    e = stochastic_evidence
    for name in ("transfer_acceleration", "transfer_stroke_velocity", "coefficients",
                 "acceleration_variance", "stroke_velocity_variance", "power",
                 "quartic_residual"):
        assert getattr(e, name) < ROUNDOFF, name
    assert e.derivation_agrees_with_eq55 is True
    assert e.alternate_branch < 1e-10


def test_stochastic_errata_have_the_predicted_size(stochastic_evidence):
    """The printed generator is √π short in amplitude: its PSD is 1/π of the ISO target
    (Welch, 600 s: a few % scatter); the printed eq. 70 is complex at every spring."""
    e = stochastic_evidence
    assert e.generator_psd_ratio == pytest.approx(1 / np.pi, rel=0.03)
    assert e.generator_psd_ratio == pytest.approx(0.31383525110631644, rel=1e-10)
    assert e.printed_complex == e.spring_constants.size == 8
    assert np.all(np.abs(e.printed_optimum_imag) > 1.0)
    assert e.power_optimum[1] == pytest.approx(1583.1538971078244, rel=1e-8)
    assert e.printed_optimum_real[0] == pytest.approx(-236.67615687111538, rel=1e-8)
    assert e.printed_optimum_imag[0] == pytest.approx(82.11340316547056, rel=1e-8)
    data = e.to_dict()
    assert len(data["printed_optimum_real"]) == 8 and data["printed_complex"] == 8


def test_printed_bump_is_the_hump_at_the_thesis_speed_only():
    from symsusp.control.excitations import SpeedHump
    from symsusp.reference.errata import control
    e = control.bump_profile_erratum(SpeedHump())
    assert e.angular_rate == pytest.approx(10 * np.pi, rel=1e-12)
    assert e.worst_difference < 1e-15
    slower = control.bump_profile_erratum(SpeedHump(speed=3.0))
    assert slower.worst_difference > 1e-3


@pytest.fixture(scope="module")
def self_powered_bump():
    from symsusp.control import runs as C
    from symsusp.control.excitations import SpeedHump
    params = C.control_parameters(DEFAULT_RIG)
    return params, C.simulate_strategies(DEFAULT_RIG, ("passive", "self-powered"),
                                         [SpeedHump(duration=0.5)], params)


def test_battery_draw_ratio_is_the_machine_loss(self_powered_bump):
    """Eq. 189 erratum: at F_d = −c_sky ż the battery pays c_sky ż² k_e/k_t + I² R_int with
    I = c_sky ż/K_F, so the ratio to |P_d| is k_e/k_t + c_sky R_int/K_F² at every ż."""
    import math
    from symsusp.reference.errata import control
    params, (passive, sp) = self_powered_bump
    assert np.sum(sp.modes == 1) > 0
    rig = DEFAULT_RIG
    d = rig.screw_lead / (2 * math.pi)
    K_F = rig.torque_constant * rig.gear_ratio * rig.gearhead_efficiency / (
        d * rig.screw_efficiency)
    want = (rig.back_emf_constant / rig.torque_constant
            + params.skyhook_damping * rig.internal_resistance / K_F**2)
    assert control.battery_draw_ratio(rig, params, sp) == pytest.approx(want, rel=1e-12)
    assert control.ledger_closure_error([passive, sp]) < 1e-12


def test_averaged_transmissibility_is_the_filtered_closed_form():
    """Passive rig at 3 Hz: the 1 ms moving average scales the steady acceleration by
    sinc(π f T) ≈ 1 − (π f T)²/6; the rest is the harmonic closed form |Ẍ/Y|/ω²."""
    from symsusp.control import runs as C
    from symsusp.control.excitations import Harmonic
    from symsusp.control.laws import law_table
    from symsusp.harmonic import analysis as H
    from symsusp.reference.errata import control
    params = C.control_parameters(DEFAULT_RIG)
    f = 3.0
    r = control.run_laws(DEFAULT_RIG, [law_table("passive", params)],
                         [Harmonic(frequency=f, amplitude=0.02, duration=6.0)])[0]
    w = 2 * np.pi * f
    closed = float(H.transmissibilities(DEFAULT_RIG, np.array([w]),
                                        params.passive_damping).acceleration[0]) / w**2
    ratio = control.averaged_transmissibility(r, window=1e-3) / closed
    assert ratio - 1 == pytest.approx(-(np.pi * f * 1e-3) ** 2 / 6, abs=1e-7)
    law = control.active_off_law(params)
    assert law.strategy.startswith("modified-skyhook") and law.gains.shape == \
        law_table("modified-skyhook", params).gains.shape


@pytest.fixture(scope="module")
def piecewise_rig():
    from symsusp.nonlinear import piecewise as P
    return P.PiecewiseRig(DEFAULT_RIG)


def test_printed_piecewise_spring_is_off_by_the_second_spring(piecewise_rig):
    """Eq. 130's third branch at −x_d/2 adds k2 x_d/2; eq. 134's g1 adds k2 Δ/(2 m_eq)
    inside the gap and jumps by k2 Δ/m_eq at z = Δ."""
    from symsusp.reference.errata import nonlinear
    pr = piecewise_rig
    e = nonlinear.piecewise_printed_forms(pr, clearance=0.004)
    k2, m_eq = pr.second_stiffness, pr.equivalent_mass
    assert e.force_printed - e.force_derived == pytest.approx(k2 * 0.004 / 2, rel=1e-12)
    assert e.restoring_printed - e.restoring_derived == pytest.approx(k2 * pr.gap / (2 * m_eq),
                                                                      rel=1e-12)
    assert e.restoring_jump == pytest.approx(k2 * pr.gap / m_eq, rel=1e-12)
    assert e.restoring_derived == pytest.approx(1.4047897446569892, rel=1e-12)


def test_printed_phase_loses_the_quadrant(piecewise_rig):
    """Eq. 163's arctangent is the derived phase shifted by π where cos β < 0; the derived
    phase is the harmonic-balance one to the averaging method's accuracy."""
    from symsusp.reference.errata import nonlinear
    e = nonlinear.phase_163_erratum(piecewise_rig)
    assert e is not None
    assert e.printed - e.derived == pytest.approx(np.pi, abs=1e-9)
    assert abs(e.derived - e.harmonic_balance) < 1e-2
    assert e.frequency == pytest.approx(9.2, abs=1e-12)
    assert e.harmonic_balance == pytest.approx(-1.6324701477607702, rel=1e-6)


def test_spring_harvests_at_least_the_inductor():
    from symsusp.reference.errata import nonlinear
    order = nonlinear.spring_inductor_order(DEFAULT_RIG)
    assert len(order.comparisons) == len(nonlinear.POWER_CASES)
    assert order.worst_order == 0.0
    assert all(r.spring >= r.inductor for r in order.comparisons)
    assert order.comparisons[0].spring == pytest.approx(0.7386040220948822, rel=1e-8)
