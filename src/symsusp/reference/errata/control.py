"""Errata evidence for Ch. 6: the printed speed hump (eq. 185), the printed battery draw
(eq. 189), the energy-ledger closure of the control runs, and the readings of eq. 182
tried to explain the thesis' modified-skyhook numbers."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from symsusp.control import runs as C
from symsusp.core.result import Result
from symsusp.generated import control as _gen


def printed_bump(time):
    """Eq. 185 as printed, y = 0.05 sin²(10πt), m, at ``time`` (s)."""
    return 0.05 * np.sin(10 * np.pi * np.asarray(time, dtype=float))**2


@dataclass(frozen=True)
class BumpProfileErratum(Result):
    """Eq. 185 vs the speed hump of :class:`symsusp.control.excitations.SpeedHump`.

    Attributes
    ----------
    angular_rate : float
        πV/w of the hump, rad/s (10π for 350 mm at 12.6 km/h).
    worst_difference : float
        Largest |printed − derived| on the hump (11 points over [0, w/V]), m.
    """

    angular_rate: float
    worst_difference: float


def bump_profile_erratum(bump, samples=11) -> BumpProfileErratum:
    """Compare eq. 185 with ``bump`` on ``samples`` points of its crossing [0, w/V].

    Parameters
    ----------
    bump : symsusp.control.excitations.SpeedHump
        The hump (width w in m, speed V in m/s).
    samples : int
        Points of the comparison.

    Returns
    -------
    BumpProfileErratum
    """
    t = np.linspace(0, bump.crossing_time, samples)
    derived = bump.evaluate(t)[0]
    return BumpProfileErratum(angular_rate=math.pi * bump.speed / bump.width,
                              worst_difference=float(np.abs(printed_bump(t) - derived).max()))


def battery_draw_ratio(rig, params, result) -> float:
    """Eq. 189 erratum: battery draw over |P_d| = c_sky ż² at the negative-force decisions.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig of the run.
    params : symsusp.control.laws.ControlParameters
        Its control parameters (c_sky, N·s/m).
    result : symsusp.control.runs member result
        A self-powered run (``modes``, ``stroke_velocity``).

    Returns
    -------
    float
        Σ(−terminal power) / Σ c_sky ż² over the periods in mode 1 (dimensionless; > 1:
        the battery also pays the R_int loss).
    """
    neg = result.modes == 1
    zd0 = result.stroke_velocity[:-1][neg]
    cs = params.skyhook_damping
    el = rig.call(_gen.electrical_power, damper_force=-cs * zd0, stroke_velocity=zd0)
    return float(np.sum(-el.terminal_power)) / float(np.sum(cs * zd0**2))


def ledger_closure_error(results) -> float:
    """Worst energy-ledger closure error (road work vs all sinks, and the store's own
    balance) over control runs, dimensionless."""
    worst = 0.0
    for r in results:
        worst = max(worst, r.ledger["balance_error"], r.ledger["store_error"])
    return worst


def run_laws(rig, laws, excitations, time_step=1e-3):
    """Post-processed members of one batched run of explicit law tables."""
    from symsusp.control.engine import integrate
    traj = integrate(rig, laws, excitations, time_step=time_step)
    return C.post_process(rig, traj)


@dataclass(frozen=True)
class Motion:
    """What the window-averaged readings use of a member of a batched run.

    Attributes
    ----------
    excitation : symsusp.control.excitations.Excitation
        The member's excitation.
    times : numpy.ndarray
        Period boundaries, s (N + 1).
    stroke_velocity : numpy.ndarray
        ż at the period boundaries, m/s (N + 1).
    """

    excitation: object
    times: np.ndarray
    stroke_velocity: np.ndarray


def motions(rig, laws, excitations, time_step=1e-3):
    """The members of one batched run of explicit law tables as :class:`Motion`: the
    trajectory only, without the post-processing (accelerations at the Gauss nodes,
    ledger) that :func:`symsusp.control.runs.window_averaged_acceleration` does not read;
    the same stroke velocities as :func:`run_laws`."""
    from symsusp.control.engine import integrate
    traj = integrate(rig, laws, excitations, time_step=time_step)
    return [Motion(e, traj.times, traj.states[b, :, 1])
            for b, e in enumerate(traj.excitations)]


def active_off_law(params):
    """Eq. 182 read with the full skyhook force c_sky ẋ where ẋ(ẋ − ẏ) < 0 (not the
    default reading)."""
    from symsusp.control.laws import OFF, UNFUNDED, law_table
    base = law_table("modified-skyhook", params)
    gains = base.gains.copy()
    gains[OFF] = gains[UNFUNDED] = (0.0, params.skyhook_damping, params.skyhook_damping)
    return dataclasses.replace(base, gains=gains, strategy="modified-skyhook (c_sky ẋ)")


def averaged_transmissibility(result, tail=2.0, window=1e-3):
    """RMS of the window-averaged ẍ over the last ``tail`` s over RMS(ÿ) (harmonic input),
    dimensionless; ``window`` s."""
    tm, acc = C.window_averaged_acceleration(result, window)
    e = result.excitation
    sel = tm >= result.times[-1] - tail
    return float(np.sqrt(np.mean(acc[sel] ** 2))
                 / (e.amplitude * (2 * math.pi * e.frequency) ** 2 / math.sqrt(2)))


@dataclass(frozen=True)
class ModifiedSkyhookReadings(Result):
    """Readings of eq. 182 on the bump and below f_n (changes vs passive in %).

    Attributes
    ----------
    averaged : numpy.ndarray
        Bump Points 1-3 with ẍ averaged over 1 ms, 10 kHz controller, %.
    averaged_100k : numpy.ndarray
        The same at 100 kHz, %.
    averaged_short : numpy.ndarray
        100 kHz, ẍ averaged over 0.2 ms, %.
    full_skyhook_force : numpy.ndarray
        Eq. 182 with c_sky ẋ where ẋ(ẋ − ẏ) < 0 (:func:`active_off_law`), 1 kHz, %.
    active : numpy.ndarray
        The fully active skyhook (eq. 174), 1 kHz, %.
    no_inertance : numpy.ndarray
        The modified skyhook without inertance (m' ≈ 1e-9 kg), %.
    passive_no_inertance : numpy.ndarray
        Passive bump peaks |ẍ| without inertance, m/s².
    low_frequencies : numpy.ndarray
        Test frequencies below f_n, Hz.
    low_ratio, low_ratio_full_skyhook_force : numpy.ndarray
        Averaged-acceleration transmissibility over passive at those frequencies (10 kHz,
        1 ms average), modified skyhook and the full-force reading (dimensionless).
    """

    averaged: np.ndarray
    averaged_100k: np.ndarray
    averaged_short: np.ndarray
    full_skyhook_force: np.ndarray
    active: np.ndarray
    no_inertance: np.ndarray
    passive_no_inertance: np.ndarray
    low_frequencies: np.ndarray
    low_ratio: np.ndarray
    low_ratio_full_skyhook_force: np.ndarray


def modified_skyhook_readings(rig, params, bump, fine, by, natural_frequency):
    """Computed evidence on the modified skyhook's bump Point 2 and its low band.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig.
    params : symsusp.control.laws.ControlParameters
        Its control parameters.
    bump : symsusp.control.excitations.SpeedHump
        The speed hump of the bump runs.
    fine : dict
        Bump runs at a 10 kHz controller by strategy ("passive", "modified-skyhook").
    by : dict
        Bump runs at 1 kHz by strategy ("passive", "skyhook-active").
    natural_frequency : float
        f_n of the rig, Hz (the low band is below it).

    Returns
    -------
    ModifiedSkyhookReadings
    """
    from symsusp.control.excitations import Harmonic
    from symsusp.control.laws import law_table
    msk = "modified-skyhook"

    def avg(r):
        return np.array(C.averaged_bump_peaks(r))

    def short(r):
        return np.array(C.averaged_bump_peaks(r, 2e-4))
    p_avg = C.percent_change(avg(fine[msk]), avg(fine["passive"]))
    finest = dict(zip(("passive", msk), motions(
        rig, [law_table("passive", params), law_table(msk, params)], [bump, bump],
        time_step=1e-5)))
    p_avg_100k = C.percent_change(avg(finest[msk]), avg(finest["passive"]))
    p_avg_short = C.percent_change(short(finest[msk]), short(finest["passive"]))
    passive = np.array(C.bump_peaks(by["passive"]))
    variant = run_laws(rig, [active_off_law(params)], [bump])[0]
    p_variant = C.percent_change(C.bump_peaks(variant), passive)
    p_active = C.percent_change(C.bump_peaks(by["skyhook-active"]), passive)
    tiny = 1e-15     # kg·m²: the rig needs positive inertias; m' ≈ 1e-9 kg
    rig0 = rig.replace(motor_inertia=tiny, gearhead_inertia=tiny, screw_inertia=tiny)
    p0 = C.control_parameters(rig0)
    r0 = {r.strategy: r for r in C.simulate_strategies(rig0, ("passive", msk), [bump], p0)}
    p_no_inertance = C.percent_change(C.bump_peaks(r0[msk]), C.bump_peaks(r0["passive"]))
    # low band at a 10 kHz controller, chatter averaged over 1 ms (continuous-time limit)
    freqs = [float(f) for f in C.THESIS_FREQUENCIES if f < natural_frequency]
    excs = [Harmonic(frequency=f, amplitude=0.02, duration=6.0) for f in freqs]
    laws = [law_table("passive", params), law_table(msk, params), active_off_law(params)]
    members = [(law, e) for law in laws for e in excs]
    res = motions(rig, [m[0] for m in members], [m[1] for m in members], time_step=1e-4)
    tr = np.array([averaged_transmissibility(r) for r in res]).reshape(3, len(freqs))
    return ModifiedSkyhookReadings(
        averaged=np.asarray(p_avg), averaged_100k=np.asarray(p_avg_100k),
        averaged_short=np.asarray(p_avg_short), full_skyhook_force=np.asarray(p_variant),
        active=np.asarray(p_active), no_inertance=np.asarray(p_no_inertance),
        passive_no_inertance=np.asarray(C.bump_peaks(r0["passive"])),
        low_frequencies=np.array(freqs), low_ratio=tr[1] / tr[0],
        low_ratio_full_skyhook_force=tr[2] / tr[0])


__all__ = ["BumpProfileErratum", "ModifiedSkyhookReadings", "Motion", "active_off_law",
           "averaged_transmissibility", "battery_draw_ratio", "bump_profile_erratum",
           "ledger_closure_error", "modified_skyhook_readings", "motions", "printed_bump",
           "run_laws"]
