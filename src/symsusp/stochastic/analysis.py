"""Comfort, harvested power and rattle space on ISO 8608 roads; optimal damping (Ch. 4).

All closed forms come from :mod:`symsusp.generated.stochastic` (derived in
``derivations/stochastic.py``). Inputs in SI units: spring constant k in N/m, electrical
damping c in N·s/m (the total damping is c_eq = c_f + c), speed V in m/s, road roughness
G_d(n0) in m³, footprint W in m.

Variances use the one-sided ISO 8608 PSD (variance = ∫_0^∞ S dω). The thesis'
normalisation ``(1/2π)∫_{-∞}^{∞}`` is smaller by π; :data:`THESIS_NORMALISATION` converts
(E[a²], E[ż²], E_P scale with it, RMS values with its square root).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from symsusp.roads import iso8608 as _road
from symsusp.stochastic import spectral as _spectral
from symsusp.core.bounds import on_bounds
from symsusp.core.errors import (InputError, require_choice, require_finite, require_positive,
                                 require_range)
from symsusp.core.result import Result, output_array, output_arrays
from symsusp.core.rig import ENVELOPE
from symsusp.generated import damper as _damper
from symsusp.generated import stochastic as _gen
from symsusp.models import get_model as _get_model
from symsusp.core.polyroots import (QuarticWorkspace, companion_roots, monic_quartic_real_roots,
                               newton_polish, polyval_ascending, upper_root_two_real)

THESIS_NORMALISATION = 1.0 / math.pi
"""Factor from the ISO one-sided variance to the thesis' (1/2π)∫_{-∞}^{∞} convention."""

DEFAULT_LOAD_RANGE = (5.0, 640.0)
"""Load resistances of the thesis experiments (Ω): c from ≈ 3042 down to ≈ 70 N·s/m."""


@dataclass(frozen=True)
class Road:
    """A road and a driving speed.

    Attributes
    ----------
    roughness : float
        G_d(n0) at n0 = 0.1 cycle/m, m³.
    speed : float
        Vehicle speed V, m/s.
    footprint : float
        Tire footprint length W, m.
    waviness : float
        ISO 8608 w; the closed forms need w = 2.
    """

    roughness: float
    speed: float
    footprint: float = _road.DEFAULT_FOOTPRINT
    waviness: float = _road.DEFAULT_WAVINESS

    def __post_init__(self):
        _road.check_road(speed=self.speed, waviness=self.waviness, roughness=self.roughness)
        require_range("footprint", self.footprint, 0.0, math.inf, low_open=False,
                      high_open=True, unit="m (0: point contact)")

    @classmethod
    def from_class(cls, road_class: str, speed: float, footprint: float = _road.DEFAULT_FOOTPRINT,
                   level: str = "mean", waviness: float = _road.DEFAULT_WAVINESS) -> "Road":
        """Road of an ISO 8608 class ("A"…"H") at ``speed`` m/s."""
        return cls(_road.class_roughness(road_class, level), speed, footprint, waviness)

    def require_closed_form(self, point_contact: bool = False):
        """Refuse a road the closed forms do not cover (waviness ≠ 2; point contact
        unless ``point_contact`` — the 1-DOF rig's closed forms need the footprint)."""
        if not point_contact and np.any(np.asarray(self.footprint) == 0):   # arrays too
            raise InputError("footprint = 0 is outside the allowed range (0, inf) m: the "
                             "1-DOF rig's closed forms need the tire-footprint low-pass")
        if self.waviness != 2.0:
            raise InputError(f"waviness = {self.waviness:g} is outside the closed-form range "
                             "[2, 2]: with w ≠ 2 the road spectrum is not rational; use the "
                             "time-domain path (symsusp.roads.iso8608.harmonic_profile + "
                             "simulation)")


@dataclass(frozen=True)
class Situation:
    """A driving situation of thesis Table 4.1."""

    key: str
    title: str
    road_class: str
    speed_kmh: float

    def road(self, footprint: float = _road.DEFAULT_FOOTPRINT, level: str = "mean") -> Road:
        return Road.from_class(self.road_class, self.speed_kmh / 3.6, footprint, level)


SITUATIONS = {s.key: s for s in (
    Situation("highway-1", "Highway I", "A", 120.0),
    Situation("highway-2", "Highway II", "B", 90.0),
    Situation("city", "City", "C", 50.0),
    Situation("off-road", "Off-road", "D", 30.0),
)}
"""Thesis Table 4.1."""


def situation(key: str) -> Situation:
    require_choice("situation", key, tuple(SITUATIONS))
    return SITUATIONS[key]


def _mech(rig, spring_constant, electrical_damping):
    return dict(spring_constant=spring_constant, electrical_damping=electrical_damping,
                sprung_mass=rig.sprung_mass, inherent_damping=rig.inherent_damping,
                inertance=rig.inertance)


_CHAIN = ("back_emf_constant", "torque_constant", "internal_resistance", "gear_ratio",
          "gearhead_efficiency", "screw_lead", "screw_efficiency")


def _chain(rig):
    return {name: getattr(rig, name) for name in _CHAIN}


def check_hurwitz(rig, road: Road, spring_constant, electrical_damping):
    """Raise InputError unless the response denominator is Hurwitz at every point."""
    require_finite("spring_constant", spring_constant)
    require_finite("electrical_damping", electrical_damping)
    co = _gen.velocity_spectrum_coefficients(
        **_mech(rig, spring_constant, electrical_damping), speed=road.speed,
        footprint=road.footprint)
    den = np.stack([co.C_0, co.C_1, co.C_2, co.C_3], axis=-1)
    ok = _spectral.is_hurwitz(den)
    if not np.all(ok):
        k = np.broadcast_to(spring_constant, ok.shape)[~ok].flat[0]
        c = np.broadcast_to(electrical_damping, ok.shape)[~ok].flat[0]
        raise InputError(
            f"spring_constant = {k:g} N/m, electrical_damping = {c:g} N·s/m "
            f"(c_eq = {rig.inherent_damping + c:g} N·s/m) give a non-Hurwitz denominator: "
            "the response is unstable and its variance infinite; need k > 0 and c_f + c > 0")


def _weighted_acceleration_iso(rig, road, spring_constant, electrical_damping):
    raw = _gen.acceleration_raw_coefficients(**_mech(rig, spring_constant, electrical_damping),
                                             speed=road.speed, footprint=road.footprint)
    num = np.stack([raw.B_0, raw.B_1, raw.B_2, raw.B_3], axis=-1)
    den = np.stack([raw.A_0, raw.A_1, raw.A_2, raw.A_3], axis=-1)
    w_num, w_den = _road.iso2631_wk()
    num = _polymul(num, w_num)
    den = _polymul(den, w_den)
    # normalise to a monic denominator for conditioning
    scale = den[..., -1:]
    integral = _spectral.spectral_integral(num / scale, den / scale)
    g0 = road.roughness * _road.REFERENCE_SPATIAL_FREQUENCY**2
    return math.pi * g0 * road.speed * integral


def _polymul(a, b):
    """Product of ascending polynomials: ``a`` batched on the last axis, ``b`` a vector."""
    b = np.asarray(b, dtype=float)
    out = np.zeros(a.shape[:-1] + (a.shape[-1] + b.size - 1,))
    for j, bj in enumerate(b):
        out[..., j:j + a.shape[-1]] += a * bj
    return out


@dataclass(frozen=True)
class StochasticMetrics(Result):
    """Closed-form expectations on an ISO 8608 road, arrays of the points' broadcast shape.

    Attributes
    ----------
    rms_a : numpy.ndarray
        RMS of the weighted sprung-mass acceleration, m/s².
    E_a2 : numpy.ndarray
        E[a²] (weighted), m²/s⁴.
    E_zdot2 : numpy.ndarray
        E[ż²] of the stroke velocity, m²/s².
    E_P : numpy.ndarray
        Expected harvested electrical power, W.
    rms_relative_displacement : numpy.ndarray
        RMS stroke (rattle space), m.
    """

    rms_a: np.ndarray
    E_a2: np.ndarray
    E_zdot2: np.ndarray
    E_P: np.ndarray
    rms_relative_displacement: np.ndarray


_METRIC_FIELDS = tuple(StochasticMetrics.__dataclass_fields__)
_RIG_MODEL = _get_model("rig")


def metrics(rig, road: Road, spring_constant, electrical_damping, weighting: str = "thesis",
            check: bool = True, out: StochasticMetrics | None = None) -> StochasticMetrics:
    """Closed-form expectations on a random road (arrays broadcast).

    With one road (scalar speed, roughness and footprint) every response is evaluated as
    gain × Π f_j(k, c)^e_j from the shared polynomial factors of the rig model's design
    tables (:mod:`symsusp.models`, derived by ``derivations/linear.py``), block by block
    in cache; the checks are fused into the same loop: a block is stable where k > 0 and
    c_eq = c_f + c > 0 (the derivation proves every Hurwitz minor positive there; this
    rig is unstable elsewhere) and its outputs are finite. Arrays of roads take the
    general generated kernels.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (mass, inherent damping, damper chain).
    road : Road
        Road roughness, speed and footprint (waviness must be 2).
    spring_constant : array_like
        k, N/m.
    electrical_damping : array_like
        c, N·s/m (c_eq = c_f + c).
    weighting : str
        "thesis" (eq. 49, closed form) or "iso2631" (full W_k, Åström recursion).
    check : bool
        Check the Hurwitz condition and that the inputs are finite (default).
    out : StochasticMetrics, optional
        A result of the same shape whose (C-contiguous float64) arrays are overwritten
        and returned, for repeated calls without fresh allocations.

    Returns
    -------
    StochasticMetrics
    """
    road.require_closed_form()
    require_choice("weighting", weighting, _road.WEIGHTINGS)
    if any(np.ndim(v) for v in (road.speed, road.roughness, road.footprint)):
        return _metrics_general(rig, road, spring_constant, electrical_damping, weighting,
                                check)
    shape = np.broadcast_shapes(np.shape(spring_constant), np.shape(electrical_damping))
    arrays = _output_arrays(out, shape)
    keys = {"E_zdot2": "stroke_velocity", "E_P": "harvested_power",
            "rms_relative_displacement": "stroke"}
    if weighting == "thesis":
        keys["E_a2"] = "body_acceleration_thesis"
    targets = {key: arrays[name] for name, key in keys.items()
               if name != "rms_relative_displacement"}
    # RMS values written by the program as square roots of the variances (no pass after)
    roots = {"stroke": arrays["rms_relative_displacement"]}
    params = {"sprung_mass": rig.sprung_mass, "inherent_damping": rig.inherent_damping,
              "inertance": rig.inertance, "spring_constant": spring_constant,
              "electrical_damping": electrical_damping}

    if weighting == "thesis":
        roots["body_acceleration_thesis"] = arrays["rms_a"]
    # the sentinel (first key, E[a²] with the thesis weighting) is NaN for a NaN or ±inf
    order = tuple(sorted((*targets, "stroke"), key=lambda key: key != "body_acceleration_thesis"))
    _RIG_MODEL._design_variances(
        order, road, params, check=check, out=targets,
        maximum_damping=rig.maximum_damping,
        scales=(("harvested_power", rig.back_emf_constant / rig.torque_constant),),
        roots=roots, on_failed_check=lambda kb, cb: _raise_for_block(rig, road, kb, cb),
        damping_range=(0.0, rig.maximum_damping) if check else None)
    if weighting != "thesis":
        e_a2 = _weighted_acceleration_iso(rig, road, spring_constant, electrical_damping)
        np.copyto(arrays["E_a2"], e_a2)
        np.sqrt(arrays["E_a2"], out=arrays["rms_a"])
    return out if out is not None else StochasticMetrics(**arrays)


def _output_arrays(out, shape):
    if out is not None and not isinstance(out, StochasticMetrics):
        raise InputError(f"out = {type(out).__name__} is outside the allowed range: a "
                         "StochasticMetrics of the points' shape")
    return output_arrays(_METRIC_FIELDS, shape, None if out is None else out.arrays())


def _raise_for_block(rig, road, k, c):
    """The error for a block that failed the fused check (the full checks, on the block)."""
    _require_design(rig, k, c)
    check_hurwitz(rig, road, k, c)                 # raises for non-finite or unstable points
    raise InputError(f"spring_constant in [{k.min():g}, {k.max():g}] N/m, electrical_damping "
                     f"in [{c.min():g}, {c.max():g}] N·s/m: the closed forms overflow "
                     "float64 there; allowed: the rig envelope (symsusp.core.rig.ENVELOPE)")


def _require_design(rig, spring_constant, electrical_damping):
    """k > 0 (N/m) and c in [0, c_max] (N·s/m): what a spring and a load resistance
    R_load ≥ 0 realise (c < 0 or c > c_max would harvest negative power)."""
    require_positive("spring_constant", spring_constant, "N/m")
    require_range("electrical_damping", electrical_damping, 0.0, rig.maximum_damping,
                  low_open=False, unit="N·s/m (what a load resistance R_load ≥ 0 realises)")


def _metrics_general(rig, road, spring_constant, electrical_damping, weighting, check):
    """:func:`metrics` for arrays of roads: the general generated kernels."""
    if check:
        _require_design(rig, spring_constant, electrical_damping)
        check_hurwitz(rig, road, spring_constant, electrical_damping)
    mech = _mech(rig, spring_constant, electrical_damping)
    resp = _gen.stochastic_response(**mech, speed=road.speed, road_roughness=road.roughness,
                                    footprint=road.footprint)
    power = _gen.expected_power(**mech, speed=road.speed, road_roughness=road.roughness,
                                footprint=road.footprint, **_chain(rig))
    e_a2 = resp.E_a2 if weighting == "thesis" else _weighted_acceleration_iso(
        rig, road, spring_constant, electrical_damping)
    return StochasticMetrics(**{name: np.asarray(v, dtype=float) for name, v in zip(
        _METRIC_FIELDS, (np.sqrt(e_a2), e_a2, resp.E_zdot2, power, np.sqrt(resp.E_z2)))})


_GRID_BLOCK = 1 << 15


def _bivariate_tables(rig, road: Road):
    """{name: table[i][j]} of the c^i k^j coefficients of E[a²] and E_P (generated)."""
    co = _gen.comfort_power_bivariate_coefficients(
        sprung_mass=rig.sprung_mass, inherent_damping=rig.inherent_damping,
        inertance=rig.inertance, speed=road.speed, road_roughness=road.roughness,
        footprint=road.footprint, **_chain(rig))
    return {name: [[float(getattr(co, f"{name}_{i}_{j}")) for j in range(dk + 1)]
                   for i, dk in enumerate(degrees)]
            for name, degrees in _gen.BIVARIATE_DEGREES.items()}


def grid_metrics(rig, road: Road, spring_constants, dampings, check: bool = True, out=None):
    """RMS_a (weighted, thesis filter) and E_P on the grid spring_constants × dampings.

    E[a²] and E_P are rational in c with coefficients polynomial in k (generated
    ``comfort_power_bivariate_coefficients``, evaluated once per call): the per-k
    coefficients are one small matrix product, and each block of rows of the grid is a
    matrix product with the powers of c written straight into the result, a division
    in place and (for RMS_a) a square root in place.

    Parameters
    ----------
    spring_constants : array_like, shape (n_k,)
        k, N/m.
    dampings : array_like, shape (n_c,)
        Electrical damping c, N·s/m.
    check : bool
        Check the Hurwitz condition (default).
    out : tuple of two numpy.ndarray, optional
        Preallocated C-contiguous float64 arrays of shape (n_k, n_c) for RMS_a and E_P
        (for repeated grids: no fresh 16 MB per call to be zeroed by the OS).

    Returns
    -------
    rms_a, E_P : numpy.ndarray, shape (n_k, n_c)
        m/s² and W (the arrays of ``out`` if given).
    """
    road.require_closed_form()
    if np.ndim(road.speed) or np.ndim(road.footprint):
        raise InputError("grid_metrics needs a scalar speed and footprint (one road); "
                         "use metrics() for arrays of roads")
    for name, axis in (("spring_constants", spring_constants), ("dampings", dampings)):
        if np.ndim(axis) > 1:
            raise InputError(f"{name} = an array of shape {np.shape(axis)} is not a grid "
                             "axis: one value or a 1-D array is allowed")
    k = np.asarray(spring_constants, dtype=float).ravel()
    c = np.asarray(dampings, dtype=float).ravel()
    _require_design(rig, k, c)
    if check:
        check_hurwitz(rig, road, k[:, None], c[None, [0, -1]])
    tables = _bivariate_tables(rig, road)
    # Scaled variables x = c/c_scale, y = k/k_scale keep the powers near 1.
    c_scale = float(np.max(np.abs(c))) or 1.0
    k_scale = float(np.max(np.abs(k))) or 1.0
    deg_c = max(len(t) for t in tables.values()) - 1
    deg_k = max(len(row) for t in tables.values() for row in t) - 1
    powers_c = np.vstack([(c / c_scale) ** i for i in range(deg_c + 1)])
    powers_k = np.column_stack([(k / k_scale) ** j for j in range(deg_k + 1)])

    def per_k(name):
        """(n_k, deg + 1) coefficients of the powers of x for every k."""
        t = np.zeros((deg_k + 1, len(tables[name])))
        for i, row in enumerate(tables[name]):
            for j, value in enumerate(row):
                t[j, i] = value * k_scale**j * c_scale**i
        return powers_k @ t

    names = ("a_num", "a_den", "p_num", "p_den")
    # (4, n_k, deg_c + 1): the four polynomials in x for every k, zero-padded to one degree
    stacked = np.zeros((len(names), k.size, deg_c + 1))
    for n, name in enumerate(names):
        block = per_k(name)
        stacked[n, :, :block.shape[1]] = block
    if out is None:
        # One allocation for both results (views): a freed block may stay in the heap
        # for the next call instead of being unmapped and re-zeroed page by page.
        rms_a, e_p = np.empty((2, k.size, c.size))
    else:
        rms_a, e_p = (output_array((k.size, c.size), array, f"out[{i}]")
                      for i, array in enumerate(out))
    rows = max(1, _GRID_BLOCK // max(1, c.size))    # a block of rows stays in cache
    work = np.empty(len(names) * rows * c.size)
    for start in range(0, k.size, rows):
        sl = slice(start, min(start + rows, k.size))
        v = work[:len(names) * (sl.stop - sl.start) * c.size].reshape(len(names), -1, c.size)
        coefficients = stacked[:, sl].reshape(-1, deg_c + 1)
        np.matmul(coefficients, powers_c, v.reshape(-1, c.size))   # all four polynomials
        top = rms_a[sl]
        np.divide(v[0], v[1], top)
        np.sqrt(top, top)
        np.divide(v[2], v[3], e_p[sl])
    return rms_a, e_p


def expected_power(rig, road: Road, spring_constant, electrical_damping):
    """E_P in W (closed form, no checks: for inner loops)."""
    return _gen.expected_power(**_mech(rig, spring_constant, electrical_damping),
                               speed=road.speed, road_roughness=road.roughness,
                               footprint=road.footprint, **_chain(rig))


_BLOCK = 1 << 15

class _PowerOptimumWorkspace:
    """Work arrays for one block of :func:`power_optimal_damping` (no allocation per block).

    ``basis`` holds the monomials λ^m σ^n of ``POWER_OPTIMUM_MONOMIALS`` (σ = V/W,
    λ = kW/V, degree ≤ 2); σ and λ are computed straight into their rows and λσ is k.
    """

    def __init__(self, size: int):
        monomials = [tuple(m) for m in _gen.POWER_OPTIMUM_MONOMIALS]
        assert set(monomials) <= {(2, 0), (1, 1), (0, 2), (1, 0), (0, 1), (0, 0)}, monomials
        self.row = {m: j for j, m in enumerate(monomials)}
        self.basis = np.empty((len(monomials), size))
        spare = np.empty((2, size))
        self.lam = self.basis[self.row[(1, 0)]] if (1, 0) in self.row else spare[0]
        self.sig = self.basis[self.row[(0, 1)]] if (0, 1) in self.row else spare[1]
        if (0, 0) in self.row:
            self.basis[self.row[(0, 0)]] = 1.0
        self.coefficients = np.empty((5, size))
        self.quartic = QuarticWorkspace(size)
        self.inside, self.below = np.empty((2, size), dtype=bool)


def _c_opt_block(table, c_max, k, speed, footprint, ws, out):
    """Power-optimal c for one block, written to ``out`` (N·s/m); returns the mask of the
    points the fast path covers (exactly two real roots and the root x = c/c_max in
    (0, 1))."""
    n = k.shape[0]
    lam, sig = ws.lam[:n], ws.sig[:n]
    np.divide(speed, footprint, out=sig)
    np.divide(k, sig, out=lam)
    basis = ws.basis[:, :n]
    if (1, 1) in ws.row:
        basis[ws.row[(1, 1)]] = k                 # λσ = k
    for pair, (x, y) in (((2, 0), (lam, lam)), ((0, 2), (sig, sig))):
        if pair in ws.row:
            np.multiply(x, y, out=basis[ws.row[pair]])
    e = ws.coefficients[:, :n]
    np.matmul(table, basis, out=e)
    e0, e1, e2, e3, g = e
    upper_root_two_real(e0, e1, e2, e3, ws.quartic, out, g)
    inside, below = ws.inside[:n], ws.below[:n]
    np.greater(out, 0.0, out=inside)          # False at NaN (four real roots)
    np.less(out, 1.0, out=below)
    inside &= below
    out *= c_max
    return inside


def power_optimal_damping(rig, road: Road, spring_constant, out=None):
    """Electrical damping c that maximises E_P for each k (closed form, vectorised).

    ∂E_P/∂c = 0 is a monic quartic in x = c/c_max whose coefficients, and the square
    root g of the linear coefficient of its depressed resolvent cubic, are quadratic in
    σ = V/W and λ = kW/V (generated ``power_optimum_table``, from the reduced form in
    a = (c_f + k/ω_c)/c_max, b = m_eq ω_c/c_max): one small matrix product per block,
    the table evaluated once per call. Where the quartic
    has exactly two real roots (a positive resolvent-cubic discriminant; all but a few
    points in 10⁴ of the design space) its value at 0 is negative, so the maximiser is its
    largest root; it comes from Ferrari's method in real arithmetic without branches and
    one Newton step. Elsewhere (four real roots, or no interior maximum) the general
    path keeps every root in (0, 1) where ∂E_P/∂c changes sign from + to - and the
    largest E_P among them. Evaluated in cache-sized blocks with preallocated work arrays.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    road : Road
        Speed and footprint may be arrays broadcasting with ``spring_constant``.
    spring_constant : array_like
        k, N/m.
    out : numpy.ndarray, optional
        A writeable C-contiguous float64 array of the broadcast shape that receives c_opt
        (no output allocation).

    Returns
    -------
    numpy.ndarray
        c_opt, N·s/m (NaN where no interior maximum exists); ``out`` if given.
    """
    road.require_closed_form()
    shape = np.broadcast_shapes(np.shape(spring_constant), np.shape(road.speed),
                                np.shape(road.footprint))
    flat = [np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), shape)).ravel()
            for x in (spring_constant, road.speed, road.footprint)]
    n = flat[0].size
    c_max = rig.maximum_damping
    table = np.array(_gen.power_optimum_table(equivalent_mass=rig.sprung_mass + rig.inertance,
                                              inherent_damping=rig.inherent_damping,
                                              maximum_damping=c_max),
                     dtype=float).reshape(5, -1)
    ws = _PowerOptimumWorkspace(min(n, _BLOCK))
    result = output_array(shape, out)
    out = result.reshape(-1)
    fallback = []
    with np.errstate(all="ignore"):
        for start in range(0, n, _BLOCK):
            sl = slice(start, start + _BLOCK)
            if not flat[0][sl].min() > 0:          # also NaN: k > 0 and finite, N/m
                require_positive("spring_constant", flat[0][sl], "N/m")
            ok = _c_opt_block(table, c_max, *(f[sl] for f in flat), ws, out[sl])
            if not ok.all():
                fallback.append(start + np.flatnonzero(~ok))
    if fallback:
        idx = np.concatenate(fallback)
        sub = Road(road.roughness, flat[1][idx], flat[2][idx], road.waviness)
        out[idx] = _power_optimal_damping_general(rig, sub, flat[0][idx])
    return result


def _power_optimal_damping_general(rig, road: Road, spring_constant):
    """Reference path of :func:`power_optimal_damping` (all roots kept, any shapes).

    The quartic ∂E_P/∂c ∝ p(c) (generated coefficients) is scaled to x = c/c_max and
    solved by Ferrari's method in real arithmetic; the maximiser is the real root in
    (0, 1) where p changes sign from + to - (the largest E_P if there are several),
    polished by two Newton steps.

    Returns
    -------
    numpy.ndarray
        c_opt, N·s/m (NaN where no interior maximum exists).
    """
    road.require_closed_form()
    k = np.asarray(spring_constant, dtype=float)
    c_max = rig.maximum_damping
    co = _gen.power_optimum_polynomial(
        spring_constant=k, sprung_mass=rig.sprung_mass, inherent_damping=rig.inherent_damping,
        inertance=rig.inertance, speed=road.speed, footprint=road.footprint, **_chain(rig))
    lead = co.p_4 * c_max**4
    e = [co.p_0 / lead, co.p_1 * c_max / lead, co.p_2 * c_max**2 / lead,
         co.p_3 * c_max**3 / lead]
    roots = monic_quartic_real_roots(*e)
    e = list(np.broadcast_arrays(*e))
    d = [e[1], 2 * e[2], 3 * e[3], np.full_like(e[0], 4.0)]
    with np.errstate(invalid="ignore"):
        slope = (polyval_ascending(np.stack(d, axis=-1)[..., None, :], roots)
                 * np.sign(lead)[..., None])
        candidate = (roots > 0) & (roots < 1) & (slope < 0)
    count = candidate.sum(axis=-1)
    x = np.where(candidate, roots, np.inf).min(axis=-1)
    several = count > 1
    if np.any(several):   # rare: two interior maxima; keep the larger E_P
        idx = np.nonzero(several)
        kk = np.broadcast_to(k, count.shape)[idx]
        # the road's speed and footprint may be arrays of the points' shape: take the
        # same points, as columns broadcasting against the candidate roots
        sub = Road(road.roughness, np.broadcast_to(road.speed, count.shape)[idx][:, None],
                   np.broadcast_to(road.footprint, count.shape)[idx][:, None], road.waviness)
        cand = np.where(candidate[idx], roots[idx], np.nan) * c_max
        with np.errstate(divide="ignore", invalid="ignore"):   # c = 0 placeholders, c_f = 0
            ep = np.where(np.isnan(cand), -np.inf,
                          expected_power(rig, sub, kk[:, None], np.nan_to_num(cand, nan=0.5)))
        x = x.copy()
        x[idx] = cand[np.arange(cand.shape[0]), np.argmax(ep, axis=1)] / c_max
    x = np.where(count > 0, x, np.nan)
    coeffs = np.stack(e + [np.ones_like(e[0])], axis=-1)
    x = newton_polish(coeffs, x, steps=2)
    return x * c_max


def comfort_optimal_damping(rig, road: Road, spring_constant, upper=None):
    """Electrical damping c that minimises the weighted RMS_a for each k, where interior.

    ∂E[a²]/∂c ∝ q(c), a polynomial of degree 6 (generated coefficients), solved by a
    batched companion-matrix eigenvalue solve; the minimiser is the real root in
    (0, upper) where q changes sign from - to + (the smallest E[a²] if several).

    Parameters
    ----------
    upper : float, optional
        Largest admissible c, N·s/m (default: c_max of the rig).

    Returns
    -------
    numpy.ndarray
        c, N·s/m; NaN where the minimum over (0, upper) is on the boundary.
    """
    road.require_closed_form()
    shape = np.broadcast_shapes(np.shape(spring_constant), np.shape(road.speed),
                                np.shape(road.footprint))
    k = np.atleast_1d(np.broadcast_to(np.asarray(spring_constant, dtype=float), shape)).ravel()
    road = Road(road.roughness, np.broadcast_to(road.speed, shape).ravel() if shape else
                road.speed, np.broadcast_to(road.footprint, shape).ravel() if shape else
                road.footprint, road.waviness)
    upper = rig.maximum_damping if upper is None else float(upper)
    co = _gen.comfort_optimum_polynomial(
        spring_constant=k, sprung_mass=rig.sprung_mass, inherent_damping=rig.inherent_damping,
        inertance=rig.inertance, speed=road.speed, footprint=road.footprint)
    q = np.stack([getattr(co, f"q_{i}") * upper**i for i in range(len(co))], axis=-1)
    q = q / np.abs(q[..., -1:])
    roots = companion_roots(q)
    real = np.abs(roots.imag) <= 1e-7 * np.maximum(1.0, np.abs(roots.real))
    x = roots.real
    dq = q[..., 1:] * np.arange(1, q.shape[-1])
    slope = polyval_ascending(dq[..., None, :], x)
    candidate = real & (x > 0) & (x < 1) & (slope > 0)
    x = newton_polish(q[..., None, :], np.where(candidate, x, 0.5), steps=2)
    c = np.where(candidate, x * upper, np.nan)
    col = lambda x: np.asarray(x)[..., None] if np.ndim(x) else x  # noqa: E731
    e_a2 = np.where(candidate, _gen.stochastic_response(
        **_mech(rig, k[:, None], np.nan_to_num(c, nan=1.0)), speed=col(road.speed),
        road_roughness=road.roughness, footprint=col(road.footprint)).E_a2, np.inf)
    best = np.argmin(e_a2, axis=-1)
    out = np.take_along_axis(c, best[:, None], axis=-1)[:, 0]
    out = np.where(candidate.any(axis=-1), out, np.nan)
    return out.reshape(shape)


def load_resistance_for(rig, electrical_damping):
    """R_load realising c (Ω), or NaN where c ∉ (0, c_max] (not realisable).

    Raises :class:`~symsusp.core.errors.InputError` for a NaN or infinite ``c`` (the NaN
    out marks a number that no load realises, never a number that was not one).
    """
    require_finite("electrical_damping", electrical_damping)
    c = np.asarray(electrical_damping, dtype=float)
    ok = (c > 0) & (c <= rig.maximum_damping)
    r = rig.call(_damper.load_resistance, electrical_damping=np.where(ok, c, 1.0))
    return np.where(ok, r, np.nan)


def damping_range(rig, load_range=DEFAULT_LOAD_RANGE):
    """(c_low, c_high) in N·s/m realised by R_load from ``load_range`` (Ω, high to low)."""
    lo, hi = load_range
    return (float(rig.electrical_damping(hi)), float(rig.electrical_damping(lo)))


def pareto_front(rms_a, e_p):
    """Indices of the non-dominated points (minimise rms_a, maximise E_P), by rms_a."""
    rms_a = np.ravel(rms_a)
    e_p = np.ravel(e_p)
    order = np.lexsort((-e_p, rms_a))
    best = np.maximum.accumulate(e_p[order])
    keep = np.concatenate([[True], e_p[order][1:] > best[:-1]])
    return order[keep]


@dataclass(frozen=True)
class DesignPoint(Result):
    """One (k, c) design on a random road (SI units).

    Attributes
    ----------
    k : float
        Spring constant, N/m.
    c : float
        Electrical damping, N·s/m.
    R_load : float or None
        Load resistance realising ``c``, Ω (None when no R_load ≥ 0 realises it).
    rms_a : float
        RMS of the weighted absolute acceleration, m/s².
    E_P : float
        Expected harvested power, W.
    on_bounds : tuple of str
        The edges of the search box the design lies on (an optimum's:
        :func:`symsusp.core.bounds.on_bounds`; empty: interior).
    """

    k: float
    c: float
    R_load: float | None
    rms_a: float
    E_P: float
    on_bounds: tuple = ()


@dataclass(frozen=True)
class ParetoPoint(Result):
    """A point of the Pareto front (min RMS_a, max E_P): k (N/m), c (N·s/m), rms_a (m/s²),
    E_P (W)."""

    k: float
    c: float
    rms_a: float
    E_P: float


@dataclass(frozen=True)
class StochasticOptimum(Result):
    """Global optima and Pareto front over a (k, c) box on one road (the ``symsusp
    optimize stochastic`` contract).

    Attributes
    ----------
    comfort, power : DesignPoint
        The design of least weighted RMS_a and of largest E_P.
    pareto : tuple of ParetoPoint
        The non-dominated grid points, by increasing RMS_a (and E_P).
    k_range, c_range : tuple of float
        The box, N/m and N·s/m.
    """

    comfort: DesignPoint
    power: DesignPoint
    pareto: tuple[ParetoPoint, ...]
    k_range: tuple[float, float]
    c_range: tuple[float, float]

    def plot(self, ax=None, title=""):
        """The Pareto front with both optima (:func:`symsusp.plotting.stochastic.pareto_plot`)."""
        from symsusp.plotting.stochastic import pareto_plot
        return pareto_plot(self, ax=ax, title=title)


@dataclass(frozen=True)
class StochasticSummary(Result):
    """Closed-form expectations at one (k, c) on one road and the power optimum at that k
    (the ``symsusp stochastic`` contract; SI units).

    Attributes
    ----------
    rms_a : float
        RMS of the weighted absolute acceleration, m/s².
    E_a2 : float
        Mean square of the weighted absolute acceleration, m²/s⁴.
    E_zdot2 : float
        Mean square stroke velocity, m²/s².
    E_P : float
        Expected harvested power, W.
    rms_relative_displacement : float
        RMS stroke, m.
    c_opt : float or None
        Power-optimal electrical damping at this k, N·s/m (None: no interior optimum).
    R_load_opt : float or None
        Load resistance realising ``c_opt``, Ω.
    E_P_max : float or None
        Expected power at ``c_opt``, W.
    """

    rms_a: float
    E_a2: float
    E_zdot2: float
    E_P: float
    rms_relative_displacement: float
    c_opt: float | None
    R_load_opt: float | None
    E_P_max: float | None


def optimize(rig, road: Road, k_range=None, c_range=None, n_k=161, n_c=321,
             weighting="thesis") -> StochasticOptimum:
    """Global comfort and power optima over the box k_range × c_range, and the Pareto set.

    The box is scanned on a grid of k × c plus, for every k, the analytic local optima
    (power: the root of the quartic; comfort: the root of the degree-6 polynomial, thesis
    weighting), clipped to the box. With the thesis weighting the best k is then refined
    by a bounded scalar search between its grid neighbours, the damping always being the
    analytic local optimum (or a bound) for that k.

    Returns
    -------
    StochasticOptimum
        ``.to_dict()`` gives the CLI's JSON: ``comfort``/``power``: {k, c, R_load, rms_a,
        E_P}; ``pareto``: list of {k, c, rms_a, E_P}; ``k_range``, ``c_range``.
    """
    k_lo, k_hi = k_range or (rig.spring_constant_low, rig.spring_constant_high)
    c_lo, c_hi = c_range or damping_range(rig)
    ks = np.linspace(k_lo, k_hi, n_k)
    cs = np.geomspace(c_lo, c_hi, n_c)
    c_pow = np.clip(power_optimal_damping(rig, road, ks), c_lo, c_hi)
    c_com = comfort_optimal_damping(rig, road, ks, upper=c_hi)
    c_com = np.where(np.isnan(c_com), c_lo, np.clip(c_com, c_lo, c_hi))
    K = np.concatenate([np.repeat(ks[:, None], n_c, 1), ks[:, None], ks[:, None]], axis=1)
    C = np.concatenate([np.broadcast_to(cs, (n_k, n_c)), c_pow[:, None], c_com[:, None]], axis=1)
    m = metrics(rig, road, K, C, weighting=weighting)
    i_com = np.unravel_index(np.argmin(m.rms_a), K.shape)
    i_pow = np.unravel_index(np.argmax(m.E_P), K.shape)

    def point(i):
        return _point(rig, road, float(K[i]), float(C[i]), weighting)

    comfort, power = point(i_com), point(i_pow)
    if weighting == "thesis":
        comfort = _refine(rig, road, ks, i_com[0], (c_lo, c_hi), "comfort", comfort)
        power = _refine(rig, road, ks, i_pow[0], (c_lo, c_hi), "power", power)

    grid_k, grid_c = K[:, :n_c], C[:, :n_c]
    front = pareto_front(m.rms_a[:, :n_c], m.E_P[:, :n_c])
    pareto = tuple(ParetoPoint(k=float(grid_k.flat[j]), c=float(grid_c.flat[j]),
                               rms_a=float(m.rms_a[:, :n_c].flat[j]),
                               E_P=float(m.E_P[:, :n_c].flat[j])) for j in front)
    box = {"k": (float(k_lo), float(k_hi)), "c": (float(c_lo), float(c_hi))}
    comfort, power = (dataclasses.replace(d, on_bounds=on_bounds({"k": d.k, "c": d.c}, box))
                      for d in (comfort, power))
    return StochasticOptimum(comfort=comfort, power=power, pareto=pareto,
                             k_range=box["k"], c_range=box["c"])


def _point(rig, road, k, c, weighting="thesis"):
    m = metrics(rig, road, k, c, weighting=weighting)
    return DesignPoint(k=k, c=c, R_load=_nan_none(float(load_resistance_for(rig, c))),
                       rms_a=float(m.rms_a), E_P=float(m.E_P))


def _best_damping(rig, road, k, c_range, goal):
    """The best c in c_range for one k: the analytic local optimum or a bound."""
    c_lo, c_hi = c_range
    if goal == "power":
        c_opt = float(power_optimal_damping(rig, road, k))
        cands = [c_lo, c_hi] + ([min(max(c_opt, c_lo), c_hi)] if np.isfinite(c_opt) else [])
        vals = [float(expected_power(rig, road, k, c)) for c in cands]
        j = int(np.argmax(vals))
        return cands[j], -vals[j]
    c_opt = float(comfort_optimal_damping(rig, road, k, upper=c_hi))
    cands = [c_lo, c_hi] + ([min(max(c_opt, c_lo), c_hi)] if np.isfinite(c_opt) else [])
    vals = [float(metrics(rig, road, k, c, check=False).rms_a) for c in cands]
    j = int(np.argmin(vals))
    return cands[j], vals[j]


def _refine(rig, road, ks, i, c_range, goal, grid_point):
    from scipy.optimize import minimize_scalar
    lo, hi = ks[max(i - 1, 0)], ks[min(i + 1, ks.size - 1)]
    res = minimize_scalar(lambda k: _best_damping(rig, road, k, c_range, goal)[1],
                          bounds=(lo, hi), method="bounded", options={"xatol": 1e-6 * hi})
    candidates = [(float(res.x), _best_damping(rig, road, float(res.x), c_range, goal)),
                  (float(lo), _best_damping(rig, road, float(lo), c_range, goal)),
                  (float(hi), _best_damping(rig, road, float(hi), c_range, goal))]
    k_best, (c_best, value) = min(candidates, key=lambda t: t[1][1])
    key = "E_P" if goal == "power" else "rms_a"
    sign = -1.0 if goal == "power" else 1.0
    if sign * getattr(grid_point, key) <= value:
        return grid_point
    return _point(rig, road, k_best, c_best)


def _nan_none(x):
    return None if x is None or not np.isfinite(x) else x


def summary(rig, road: Road, spring_constant: float, electrical_damping: float,
            weighting: str = "thesis") -> StochasticSummary:
    """The ``symsusp stochastic`` contract for one (k, c) point (SI units; see
    :class:`StochasticSummary`).

    ``electrical_damping`` must be in [0, c_max] (what a load resistance realises: the
    harvested power of a larger c would be negative).
    """
    ENVELOPE["spring_constant"].check("spring_constant", spring_constant)
    require_range("electrical_damping", electrical_damping, 0.0, rig.maximum_damping,
                  low_open=False, unit="N·s/m (what a load resistance R_load ≥ 0 realises)")
    m = metrics(rig, road, spring_constant, electrical_damping, weighting=weighting)
    c_opt = float(power_optimal_damping(rig, road, spring_constant))
    r_opt = float(load_resistance_for(rig, c_opt))
    e_p_max = float(expected_power(rig, road, spring_constant, c_opt))
    return StochasticSummary(**{key: float(v) for key, v in m.arrays().items()},
                             c_opt=_nan_none(c_opt), R_load_opt=_nan_none(r_opt),
                             E_P_max=_nan_none(e_p_max))


__all__ = ["DEFAULT_LOAD_RANGE", "DesignPoint", "ParetoPoint", "Road", "StochasticMetrics",
           "StochasticOptimum",
           "StochasticSummary", "SITUATIONS", "Situation", "THESIS_NORMALISATION",
           "check_hurwitz", "comfort_optimal_damping", "damping_range", "expected_power",
           "grid_metrics",
           "load_resistance_for", "metrics", "optimize", "pareto_front",
           "power_optimal_damping", "situation", "summary"]
