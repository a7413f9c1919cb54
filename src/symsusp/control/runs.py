"""Control strategies of thesis Ch. 6 on the rig: runs, metrics and the energy ledger.

:func:`simulate_strategies` integrates several strategies (and/or parameter sets and
excitations) in one batched run (:mod:`symsusp.control.engine`) and post-processes every member
with the generated kernels (:mod:`symsusp.generated.control`):

* the absolute acceleration ẍ at the period boundaries (both one-sided limits) and at
  the Gauss nodes (for exact RMS integrals);
* the SMR reference current I_ref = F_d/K_F (eq. 184) and the synthesised load
  resistance E_m/I - R_int (eq. 183) at every period boundary;
* an energy ledger: work put in by the road ∫m ẍ ẏ dt = Δ(½mẋ² + ½m'ż² + ½kz²)
  + ∫c_f ż² + ∫I²R_int + ∫(F_d ż - E_m I) + ∫P_term, where the terminal power P_term
  splits into harvested (P_term > 0, into R_load / the battery) and spent on the active
  force (P_term < 0). The conversion term F_d ż - E_m I = (1 - k_e/k_t) F_d ż is zero
  for the Table 2.1 machine (k_e = k_t) and keeps the ledger closed when k_e ≠ k_t.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from symsusp.control.laws import (STRATEGIES, ControlParameters, law_table)
from symsusp.core.errors import InputError, require_choice, require_range
from symsusp.core.limits import CONTROL_MEMBER_STEPS, require_size
from symsusp.core.result import NOT_IN_DICT, Result
from symsusp.control.excitations import Chirp, Harmonic, RandomRoad, SpeedHump
from symsusp.generated import control as _ctl
from symsusp.control.engine import WEIGHTS, integrate, node_states
from symsusp.control.ledger import ControlSummary, close_ledger, machine_outputs, summary_fields

DEFAULT_LOAD_RESISTANCE = 40.0   # Ω, thesis 6.1.5
DEFAULT_TIME_STEP = 1e-3         # s, controller period
BLOCK = 8192                     # periods per post-processing block (memory bound)
RIG_DISSIPATION = ("dissipated_inherent", "dissipated_internal", "conversion_loss")
"""The rig's ledger dissipations, in the order :func:`close_ledger` sums them."""


def vehicle_damping(rig) -> float:
    """The electrical damping c (N·s/m) that gives ``rig`` the thesis' damping ratio.

    The thesis sets c = c_sky = c_max = c(40 Ω) on its rig (6.1.5), a damping ratio
    ζ = c/(2√(k (m + m'))) of 0.364. A vehicle gets the same ratio of its own critical
    damping, so that the laws act alike on a 20 kg bench mass and on a 2 t truck corner:
    c = c(40 Ω)_thesis · √(k (m + m')) / √(k (m + m'))_thesis, at most the machine's
    c_max (R_load = 0). On the thesis rig it is c(40 Ω) exactly.
    """
    from symsusp.core.rig import DEFAULT_RIG as thesis
    ratio = math.sqrt(rig.spring_constant * rig.equivalent_mass
                      / (thesis.spring_constant * thesis.equivalent_mass))
    c = float(thesis.electrical_damping(DEFAULT_LOAD_RESISTANCE)) * ratio
    return min(c, float(rig.maximum_damping))


def control_parameters(rig, load_resistance=None, skyhook_damping=None,
                       minimum_damping=0.0, maximum_damping=None, battery_capacity=None,
                       initial_energy=0.0) -> ControlParameters:
    """The thesis' choices unless overridden: c = c_sky = c_max, c_min = 0.

    ``load_resistance`` Ω (default: the damping of :func:`vehicle_damping`, the thesis'
    c(40 Ω) on its rig and the same damping ratio on any other vehicle); damping values
    N·s/m; battery capacity and initial energy J (default 24 kWh and 0 J, thesis 6.3).

    Raises
    ------
    InputError
        Negative damping, c_min > c_max, c_max or c_sky above what R_load ≥ 0 realises for
        the semi-active / self-powered laws, capacity ≤ 0, initial energy outside
        [0, capacity].
    """
    if load_resistance is None:
        c = vehicle_damping(rig)
    else:
        require_range("load_resistance", load_resistance, 0.0, math.inf, low_open=False,
                      high_open=True, unit="Ω")
        c = float(rig.electrical_damping(load_resistance))
    cs = c if skyhook_damping is None else skyhook_damping
    require_range("skyhook_damping", cs, 0.0, math.inf, low_open=False, high_open=True,
                  unit="N·s/m")
    cmax = cs if maximum_damping is None else maximum_damping
    require_range("maximum_damping", cmax, 0.0, rig.maximum_damping, low_open=False,
                  unit="N·s/m (what R_load ≥ 0 realises)")
    kwargs = {}
    if battery_capacity is not None:
        require_range("battery_capacity", battery_capacity, 0.0, math.inf, high_open=True,
                      unit="J")
        kwargs["battery_capacity"] = float(battery_capacity)
    return ControlParameters(passive_damping=c, skyhook_damping=float(cs),
                             minimum_damping=float(minimum_damping),
                             maximum_damping=float(cmax),
                             spring_constant=rig.spring_constant,
                             initial_energy=float(initial_energy), **kwargs)


def excitation(name: str, **kw):
    """Build an excitation by CLI name: bump, harmonic, chirp, road (thesis defaults)."""
    require_choice("excitation", name, ("bump", "harmonic", "chirp", "road"))
    return {"bump": SpeedHump, "harmonic": Harmonic, "chirp": Chirp,
            "road": RandomRoad}[name](**kw)


@dataclass
class MemberResult:
    """Time series and ledger of one member of a batched run (SI units)."""

    strategy: str
    excitation: object
    times: np.ndarray                 # period boundaries, s (N+1)
    acceleration: np.ndarray          # ẍ(t_n^+), m/s² (N+1; last entry is a left limit)
    acceleration_left: np.ndarray     # ẍ(t_n^-), m/s² (N+1; first entry is a right limit)
    stroke: np.ndarray                # z, m
    stroke_velocity: np.ndarray       # ż, m/s
    damper_force: np.ndarray          # F_d(t_n^+), N
    reference_current: np.ndarray     # I_ref(t_n^+), A (eq. 184)
    load_resistance: np.ndarray       # synthesised R_load(t_n^+), Ω (eq. 183; inf: open)
    terminal_power: np.ndarray        # P_term(t_n^+), W (battery power, Fig. 6.11)
    stored_energy: np.ndarray         # J at t_n
    modes: np.ndarray                 # mode per period
    period_energy: dict               # per-period energies, J (N,)
    ledger: dict                      # totals, J
    mean_square_acceleration: float   # (1/T) ∫ ẍ² dt, (m/s²)²
    metrics: dict = field(default_factory=dict)


def _gather(arr, members, modes):
    return arr[members[:, None], modes]


def post_process(rig, traj, members=None):
    """Accelerations, electrical outputs and the energy ledger of each member.

    Returns
    -------
    list of MemberResult
    """
    B = traj.states.shape[0]
    members = np.arange(B) if members is None else np.asarray(members)
    h = traj.time_step
    times = traj.times
    N = times.size - 1
    m, k, cf, mi = rig.sprung_mass, rig.spring_constant, rig.inherent_damping, rig.inertance
    names = ("base", "mechanical", "inherent", "internal", "conversion", "terminal",
             "harvested", "active", "square_acceleration")
    per = {n: np.zeros((members.size, N)) for n in names}
    exc = [traj.excitations[b] for b in members]
    for start in range(0, N, BLOCK):
        stop = min(N, start + BLOCK)
        md = traj.modes[members, start:stop]
        s0 = traj.states[members, start:stop]
        inputs = None
        if traj.node_inputs is not None:
            (yq, yddq), (yg, yddg) = traj.node_inputs, traj.grid_inputs
            inputs = (yq[members, start:stop], yddq[members, start:stop],
                      yg[members, start:stop + 1], yddg[members, start:stop + 1])
        z, zd, yd, ydd = node_states(traj.plant, md, members, exc, h, times[start:stop], s0,
                                     inputs)
        gm = traj.gains[members[:, None], md]                   # (M, P, 3)
        F = gm[..., 0, None] * z + gm[..., 1, None] * zd + gm[..., 2, None] * yd
        acc = _ctl.accelerations(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                 inertance=mi, stroke=z, stroke_velocity=zd, base_acceleration=ydd,
                                 damper_force=F).absolute_acceleration
        el = rig.call(_ctl.electrical_power, damper_force=F, stroke_velocity=zd)
        w = h * WEIGHTS
        quad = lambda v: np.einsum("q,mpq->mp", w, v)
        per["base"][:, start:stop] = quad(_ctl.base_power(sprung_mass=m, absolute_acceleration=acc,
                                                          base_velocity=yd))
        per["mechanical"][:, start:stop] = quad(el.mechanical_power)
        per["inherent"][:, start:stop] = quad(cf * zd * zd)
        per["internal"][:, start:stop] = quad(el.internal_loss)
        per["conversion"][:, start:stop] = quad(el.conversion_loss)
        per["terminal"][:, start:stop] = quad(el.terminal_power)
        per["harvested"][:, start:stop] = quad(np.maximum(el.terminal_power, 0.0))
        per["active"][:, start:stop] = quad(np.maximum(-el.terminal_power, 0.0))
        per["square_acceleration"][:, start:stop] = quad(acc * acc)

    results = []
    for row, b in enumerate(members):
        e = traj.excitations[b]
        law = traj.laws[b]
        md = traj.modes[b]
        z, zd = traj.states[b, :, 0], traj.states[b, :, 1]
        if traj.grid_inputs is not None:
            yd_r, ydd_r = traj.grid_inputs[0][b], traj.grid_inputs[1][b]
        else:
            yd_r, ydd_r = e.evaluate(times, side=1)[1:]
        # left limits differ only at an excitation's breakpoints
        yd_l, ydd_l = e.evaluate(times, side=-1)[1:] if e.breakpoints else (yd_r, ydd_r)
        mode_r = np.append(md, md[-1])
        mode_l = np.insert(md, 0, md[0])
        g_r, g_l = traj.gains[b, mode_r], traj.gains[b, mode_l]
        F_r = g_r[:, 0] * z + g_r[:, 1] * zd + g_r[:, 2] * yd_r
        F_l = g_l[:, 0] * z + g_l[:, 1] * zd + g_l[:, 2] * yd_l
        a_r = _ctl.accelerations(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                 inertance=mi, stroke=z, stroke_velocity=zd,
                                 base_acceleration=ydd_r, damper_force=F_r).absolute_acceleration
        a_l = _ctl.accelerations(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                 inertance=mi, stroke=z, stroke_velocity=zd,
                                 base_acceleration=ydd_l, damper_force=F_l).absolute_acceleration
        a_r[-1] = a_l[-1]
        a_l[0] = a_r[0]
        el, r_syn = machine_outputs(rig, F_r, zd)
        pe = {n: per[n][row] for n in names}
        e_mech = _ctl.mechanical_energy(sprung_mass=m, spring_constant=k, inertance=mi,
                                        stroke=z[[0, -1]], stroke_velocity=zd[[0, -1]],
                                        base_velocity=np.array([yd_r[0], yd_l[-1]]))
        if law.self_powered:
            stored = traj.stored_energy[b]
        else:
            stored = law.initial_energy + np.concatenate([[0.0], np.cumsum(pe["terminal"])])
        spilled = float(traj.spilled_energy[b])
        ledger = {
            "work_input": float(pe["base"].sum()),
            "mechanical_energy_change": float(e_mech[1] - e_mech[0]),
            "dissipated_inherent": float(pe["inherent"].sum()),
            "dissipated_internal": float(pe["internal"].sum()),
            "conversion_loss": float(pe["conversion"].sum()),
            "harvested": float(pe["harvested"].sum()),
            "spent_active": float(pe["active"].sum()),
            "spilled": spilled,
            "stored_change": float(stored[-1] - stored[0]),
        }
        close_ledger(ledger, RIG_DISSIPATION)
        T = times[-1]
        results.append(MemberResult(
            strategy=law.strategy, excitation=e, times=times, acceleration=a_r,
            acceleration_left=a_l, stroke=z, stroke_velocity=zd, damper_force=F_r,
            reference_current=el.current, load_resistance=r_syn,
            terminal_power=el.terminal_power, stored_energy=stored, modes=md,
            period_energy=pe, ledger=ledger,
            mean_square_acceleration=float(pe["square_acceleration"].sum() / T)))
    return results


def bump_peaks(result):
    """|ẍ| at the three characteristic points of the bump response (Fig. 6.4), in time order.

    Point 1: the first (positive) maximum of ẍ, on the rising half of the hump
    (0 ≤ t ≤ w/2V); Point 2: the (negative) trough while the wheel is on the hump;
    Point 3: ẍ just before the wheel leaves the hump, t → (w/V)⁻, where ÿ jumps and the
    response drops to Point 4. m/s².
    """
    e = result.excitation
    tc = e.crossing_time
    t = result.times
    h = t[1] - t[0]
    i3 = int(round(tc / h))
    a_r, a_l = result.acceleration, result.acceleration_left
    first = slice(0, int(round(tc / (2 * h))) + 1)
    p1 = max(a_r[first].max(), a_l[first].max())
    p2 = -min(a_r[:i3].min(), a_l[:i3 + 1].min())
    return [float(abs(p1)), float(abs(p2)), float(abs(a_l[i3]))]


def window_averaged_acceleration(result, window=1e-3):
    """ẍ averaged over consecutive windows: (ẋ(t + T) - ẋ(t)) / T, m/s².

    ``window`` T (s, a whole number of controller periods). This is what an accelerometer
    averaging over T reports; for a law that chatters on a sliding surface (modified
    skyhook on ẋ = 0) it tends, as the controller period shrinks, to the acceleration of
    the continuous-time (Filippov) sliding solution. Returns the window mid-times (s) and
    the averaged accelerations.
    """
    t = result.times
    h = t[1] - t[0]
    k = max(1, int(round(window / h)))
    xdot = result.stroke_velocity + result.excitation.evaluate(t)[1]
    idx = np.arange(0, t.size, k)
    return t[idx[:-1]] + 0.5 * k * h, np.diff(xdot[idx]) / (k * h)


def averaged_bump_peaks(result, window=1e-3):
    """Points 1 and 2 of :func:`bump_peaks` on the window-averaged ẍ, m/s² (magnitudes)."""
    tm, acc = window_averaged_acceleration(result, window)
    tc = result.excitation.crossing_time
    return [float(abs(acc[tm < tc / 2].max())), float(abs(acc[tm < tc].min()))]


def transmissibility(result, cycles=None):
    """RMS acceleration transmissibility RMS(ẍ)/RMS(ÿ) over the last whole cycles.

    ``cycles``: number of excitation cycles averaged (default: those in the last 2 s,
    at least 2). Harmonic excitations only. Dimensionless.
    """
    e = result.excitation
    f = e.frequency
    period = 1.0 / f
    n_cyc = cycles or max(2, int(2.0 * f))
    span = n_cyc * period
    h = result.times[1] - result.times[0]
    n_per = int(round(span / h))
    msq = result.period_energy["square_acceleration"][-n_per:].sum() / (n_per * h)
    base_rms = e.amplitude * (2 * math.pi * f) ** 2 / math.sqrt(2)
    return math.sqrt(msq) / base_rms


@dataclass(frozen=True)
class FrequencyResponse(Result):
    """Steady-state acceleration transmissibility per strategy and frequency (Figs. 6.5-6.6).

    Attributes
    ----------
    strategies : tuple of str
        The strategies, in row order.
    frequencies : numpy.ndarray, shape (F,)
        Excitation frequencies, Hz.
    transmissibility : numpy.ndarray, shape (S, F)
        RMS(ẍ)/RMS(ÿ) over the last 2 s, 1.
    rms_transmissibility : numpy.ndarray, shape (S,)
        RMS of ``transmissibility`` over the frequencies (Fig. 6.6), 1.
    peak : numpy.ndarray, shape (S, F)
        Steady-state max |ẍ|, m/s².
    results : list of MemberResult
        The simulated members, strategy-major (not in ``to_dict()``).
    """

    strategies: tuple
    frequencies: np.ndarray
    transmissibility: np.ndarray
    rms_transmissibility: np.ndarray
    peak: np.ndarray
    results: list = field(default_factory=list, metadata=NOT_IN_DICT)

    def plot(self, ax=None):
        """Fig. 6.5: transmissibility vs frequency per strategy
        (:func:`symsusp.plotting.control.transmissibility_axes`)."""
        from symsusp.plotting.control import transmissibility_axes
        return transmissibility_axes(self, ax=ax)


def summarise(result, rig=None) -> ControlSummary:
    """The CLI contract for one member (SI units; see :class:`ControlSummary`); ``rig``
    gives the ratings it is flagged against."""
    from symsusp.control.excitations import SpeedHump
    if isinstance(result.excitation, SpeedHump):
        peaks = bump_peaks(result)
    else:
        peaks = [float(max(np.abs(result.acceleration).max(),
                           np.abs(result.acceleration_left).max()))]
    # SMR outputs (full series in MemberResult): eq. 184 current, eq. 183 resistance
    return ControlSummary(**summary_fields(
        peaks, result.mean_square_acceleration, result.ledger, result.stored_energy,
        result.reference_current, result.load_resistance, rig,
        float(result.excitation.duration), result.stroke))


def check_time_step(rig, strategies, params, time_step=DEFAULT_TIME_STEP) -> None:
    """Refuse a controller period the rig's fastest mode under these strategies' laws does
    not resolve (:func:`symsusp.control.engine.require_resolved`), before any work.

    Raises
    ------
    InputError
        Names ``time_step`` and the longest period allowed for this rig and law.
    """
    from symsusp.control.engine import plant, require_resolved
    gains = np.stack([law_table(s, params).gains for s in strategies])     # (S, J, 3)
    require_resolved(plant(rig, gains), float(time_step))


LEDGER_TOLERANCE = 1e-6
"""Largest relative energy-balance error of a run (:mod:`symsusp.control.ledger`)."""


def simulate_strategies(rig, strategies, excitations, params, time_step=DEFAULT_TIME_STEP):
    """Run every (strategy, excitation) pair in one batch; ``excitations`` a list.

    Returns
    -------
    list of MemberResult, strategy-major (for s in strategies for e in excitations).
    """
    strategies = list(strategies)
    for s in strategies:
        require_choice("strategy", s, STRATEGIES)
    require_range("time_step", time_step, 0.0, 0.01, unit="s")
    longest = max((e.duration for e in excitations), default=0.0)
    require_size("duration", longest,
                 len(strategies) * len(excitations) * longest / time_step,
                 CONTROL_MEMBER_STEPS, "member-steps (strategies × excitations × duration / "
                 "time_step)", "simulate fewer strategies or excitations, or shorter ones, "
                 "per call", unit="s")
    if params.skyhook_damping > rig.maximum_damping and "self-powered" in strategies:
        raise InputError(f"skyhook_damping = {params.skyhook_damping:g} N·s/m is above "
                         f"c_max = {rig.maximum_damping:g} N·s/m: the self-powered "
                         "regeneration mode cannot harvest; allowed range [0, c_max]")
    laws, excs = [], []
    for s in strategies:
        table = law_table(s, params)
        for e in excitations:
            laws.append(table)
            excs.append(e)
    traj = integrate(rig, laws, excs, time_step=time_step)
    results = post_process(rig, traj)
    for r in results:
        r.metrics = summarise(r, rig)
        if not r.ledger["balance_error"] <= LEDGER_TOLERANCE:
            raise InputError(f"the energy ledger of {r.strategy} on the {r.excitation.name} "
                             f"does not close (relative error {r.ledger['balance_error']:.3g}, "
                             f"more than {LEDGER_TOLERANCE:g}): this rig needs a shorter "
                             f"time_step than {time_step:g} s")
    return results


THESIS_FREQUENCIES = np.arange(2.0, 9.0 + 1e-9, 0.5)
"""Frequencies of the thesis' harmonic frequency response (Figs. 6.5-6.6), Hz."""


def frequency_response(rig, strategies, params, frequencies=THESIS_FREQUENCIES,
                       amplitude=0.02, duration=6.0, time_step=DEFAULT_TIME_STEP):
    """Steady-state acceleration transmissibility of each strategy at each frequency.

    All (strategy, frequency) pairs run in one batch. The transmissibility is
    RMS(ẍ)/RMS(ÿ) over the whole cycles of the last 2 s (the transient has decayed by
    then: e^{-c_f t / 2 m_eq} < 1e-5 at 4 s). Frequencies Hz, amplitude m, duration s.

    Returns
    -------
    FrequencyResponse
    """
    excs = [Harmonic(frequency=float(f), amplitude=amplitude, duration=duration)
            for f in frequencies]
    results = simulate_strategies(rig, strategies, excs, params, time_step=time_step)
    S, F = len(strategies), len(excs)
    tr = np.array([transmissibility(r) for r in results]).reshape(S, F)
    peak = np.empty((S, F))
    for i, r in enumerate(results):
        tail = r.times >= r.times[-1] - 2.0
        peak.flat[i] = max(np.abs(r.acceleration[tail]).max(),
                           np.abs(r.acceleration_left[tail]).max())
    return FrequencyResponse(strategies=tuple(strategies),
                             frequencies=np.asarray(frequencies, dtype=float),
                             transmissibility=tr,
                             rms_transmissibility=np.sqrt(np.mean(tr**2, axis=1)), peak=peak,
                             results=results)


def percent_change(value, passive):
    """Change vs passive, % (negative: a decrease)."""
    return 100.0 * (np.asarray(value) / np.asarray(passive) - 1.0)
