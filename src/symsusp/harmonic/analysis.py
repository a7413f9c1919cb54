"""Harmonic base excitation y = Y sin ωt: transmissibilities, band indices, responses.

Numeric layer over the kernels of :mod:`symsusp.generated.harmonic` (thesis Ch. 2.3.2-
2.3.4 and Ch. 3). The band indices are closed-form integrals over ω (no quadrature),
except far below resonance where the closed form cancels and a fixed Gauss-Legendre rule
of machine accuracy takes over (:func:`band_means`); :func:`band_indices` evaluates them by
the derived in-place program ``BAND_INDEX_PROGRAM`` (one arctangent and one inverse
hyperbolic tangent per point, :mod:`symsusp.core.program`); everything is vectorised:
``spring_constant`` and ``electrical_damping`` broadcast, so a 200×200 (k, c) grid is one
call.

Units: SI throughout (N/m, N·s/m, rad/s, m, W); frequencies given in Hz are converted
once at the entry of each function.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from symsusp.core.errors import InputError, require_finite, require_positive, require_range
from symsusp.core.limits import FREQUENCY
from symsusp.core.rig import ENVELOPE
from symsusp.core.result import Result, output_arrays
from symsusp.generated import damper as _damper
from symsusp.generated import harmonic as _h
from symsusp.core.program import BlockRunner

#: Root separation |δ|, relative to the distance from the root midpoint s̄ to the cut
#: [ω_low², ω_high²] of F, below which the Taylor form of the divided differences is used
#: (its truncation error is then below 1e-18, while the two-root forms lose at most
#: ~1e3 ulp above it).
COALESCED_ROOTS = 1e-3

DEFAULT_BAND_HZ = (2.0, 9.0)
"""Thesis band of Figs. 3.2-3.6: 20-100 km/h over a 3 m road wavelength, Hz."""


# -- validation ---------------------------------------------------------------------------
def band_rad(f_low: float, f_high: float) -> tuple[float, float]:
    """Validate a band in Hz and return it in rad/s.

    Raises
    ------
    InputError
        Unless 0 < f_low < f_high < inf.
    """
    require_positive("f_low", f_low, "Hz")
    require_range("f_high", f_high, float(f_low), math.inf, high_open=True,
                  unit="Hz (above f_low)")
    FREQUENCY.check("f_high", f_high)
    return 2 * math.pi * float(f_low), 2 * math.pi * float(f_high)


def _check_plant(rig, spring_constant, electrical_damping):
    require_positive("spring_constant", spring_constant, "N/m")
    ENVELOPE["spring_constant"].check("spring_constant", spring_constant)   # finite results
    require_range("electrical_damping", electrical_damping, 0.0, rig.maximum_damping,
                  unit="N·s/m (what a load resistance R_load ≥ 0 realises)")


def _plant(rig, spring_constant, electrical_damping):
    """Kernel arguments (m, k, c_f, c, m') for the plant of ``rig``."""
    k = rig.spring_constant if spring_constant is None else spring_constant
    return (rig.sprung_mass, np.asarray(k, dtype=float), rig.inherent_damping,
            np.asarray(electrical_damping, dtype=float), rig.inertance)


_PLANT_ARGS = ("sprung_mass", "spring_constant", "inherent_damping", "electrical_damping",
               "inertance")


def _plant_kwargs(plant):
    """The plant tuple (m, k, c_f, c, m') as keyword arguments of a harmonic kernel."""
    return dict(zip(_PLANT_ARGS, plant, strict=True))


# -- pointwise responses ------------------------------------------------------------------
def transmissibilities(rig, omega, electrical_damping, spring_constant=None):
    """Transmissibilities a (1/s²), v (1/s), λ (1) and p (W/m²) at ω (rad/s).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig (m, c_f, m' and the motor chain for c_h).
    omega : array_like
        Angular frequency, rad/s.
    electrical_damping : array_like
        Electrical damping c, N·s/m, in (0, c_max].
    spring_constant : array_like, optional
        Spring constant k, N/m (default: the rig's).

    Returns
    -------
    namedtuple
        ``acceleration`` a = |Ẍ/Y|, ``stroke_velocity`` v = |Ż/Y|, ``stroke`` λ = |Z/Y|,
        ``power`` p = ½ c_h v² (eqs. 24, 32, 37, 33 as derived).
    """
    require_positive("omega", omega, "rad/s")
    k = rig.spring_constant if spring_constant is None else spring_constant
    _check_plant(rig, k, electrical_damping)
    c_h = rig.harvesting_coefficient(electrical_damping)
    plant = _plant_kwargs(_plant(rig, k, electrical_damping))
    return _h.transmissibilities(omega=omega, **plant, harvesting_coefficient=c_h)


def frequency_response(rig, omega, electrical_damping, spring_constant=None):
    """Complex responses per unit base displacement: X/Y, Z/Y (1), Ẍ/Y (1/s²), Ż/Y (1/s)."""
    require_positive("omega", omega, "rad/s")
    k = rig.spring_constant if spring_constant is None else spring_constant
    _check_plant(rig, k, electrical_damping)
    return _h.frequency_response(omega=omega,
                                 **_plant_kwargs(_plant(rig, k, electrical_damping)))


# -- band indices -------------------------------------------------------------------------
@dataclass(frozen=True)
class HarmonicIndices(Result):
    """Band indices over [ω_low, ω_high] (arrays of the broadcast shape of k and c).

    Attributes
    ----------
    rms_a : numpy.ndarray
        RMS of the acceleration transmissibility, eq. 25, 1/s².
    avg_p : numpy.ndarray
        Average power transmissibility, eq. 34, W/m².
    rms_lambda : numpy.ndarray
        RMS of the relative-displacement transmissibility λ over the band, 1.
    max_lambda : numpy.ndarray
        Maximum of λ over the band (bounce, eq. 37), 1.
    spring_constant, electrical_damping : numpy.ndarray
        The (broadcast) k in N/m and c in N·s/m.
    """

    rms_a: np.ndarray
    avg_p: np.ndarray
    rms_lambda: np.ndarray
    max_lambda: np.ndarray
    spring_constant: np.ndarray
    electrical_damping: np.ndarray


def divided_differences(omega_low, omega_high, root_mean, root_half_difference_squared,
                        root_product):
    """Divided differences of F(σ) and σF(σ) over the characteristic roots s̄ ± δ.

    Per element: for an under-damped plant (δ² < 0, conjugate roots) the real-arithmetic
    kernel (Im g(s₁)/Im s₁, one evaluation); for distinct real roots the two-root kernel,
    with the smaller root taken as s₁s₂/s_far (s̄ + δ would cancel when the roots are far
    apart); where the roots coalesce (|δ| < ``COALESCED_ROOTS`` × the distance from s̄ to
    [ω_low², ω_high²], i.e. near critical damping) the Taylor form.

    Parameters
    ----------
    omega_low, omega_high : float
        Band, rad/s.
    root_mean, root_half_difference_squared, root_product : array_like
        s̄ (rad²/s²), δ² and s₁s₂ (rad⁴/s⁴) from
        :func:`symsusp.generated.harmonic.characteristic_roots`.

    Returns
    -------
    dd_F, dd_H : numpy.ndarray
        Real arrays, s³/rad³ and s/rad.
    """
    s_bar, d2, prod = np.broadcast_arrays(
        np.asarray(root_mean, dtype=float), np.asarray(root_half_difference_squared, dtype=float),
        np.asarray(root_product, dtype=float))
    # The Taylor form about s̄ converges within the distance from s̄ to the cut
    # [ω_low², ω_high²] of F; it is needed only where the roots nearly coalesce off the
    # cut (critical damping). Light damping (small δ with s̄ inside the band) is not
    # "coalesced": the conjugate-pair kernel is accurate there.
    gap = np.maximum(np.maximum(omega_low**2 - s_bar, s_bar - omega_high**2), 0.0)
    near = np.abs(d2) < COALESCED_ROOTS**2 * gap**2
    pair = ~near & (d2 < 0)
    real = ~near & ~pair
    dd_F = np.empty(s_bar.shape)
    dd_H = np.empty(s_bar.shape)
    if np.any(pair):
        # r = √(−s₁) for the root s₁ = s̄ − i√(−δ²): principal root, p > 0, q > 0
        r = np.sqrt(-s_bar[pair] + 1j * np.sqrt(-d2[pair]))
        dd = _h.band_divided_differences_conjugate(omega_low=omega_low, omega_high=omega_high,
                                                   root_p=r.real, root_q=r.imag)
        dd_F[pair], dd_H[pair] = dd.dd_F, dd.dd_H
    if np.any(real):
        far = s_bar[real] - np.sqrt(d2[real])          # both roots < 0: the larger |s|
        dd = _h.band_divided_differences(omega_low=omega_low, omega_high=omega_high,
                                         root_one=prod[real] / far, root_two=far)
        dd_F[real], dd_H[real] = dd.dd_F, dd.dd_H
    if np.any(near):
        delta = np.sqrt(d2[near].astype(complex))
        tay = _h.band_divided_differences_coalesced(omega_low=omega_low, omega_high=omega_high,
                                                    root_mean=s_bar[near],
                                                    root_half_difference=delta)
        dd_F[near], dd_H[near] = tay.dd_F.real, tay.dd_H.real
    return dd_F, dd_H


#: Bands with ω_high² below this fraction of the larger root modulus |s| of D (k/m_eq
#: when under-damped) lie far below resonance or below the fast pole of an over-damped
#: plant. There the integrands are small powers of ω that the exact form (polynomial +
#: partial fractions) recovers only by cancelling terms larger by up to ~(|s|/ω_high²)²,
#: so a quadrature rule is used instead.
LOW_BAND = 0.1
#: Gauss-Legendre nodes per panel of the low-band rule; panels double in length from
#: ω_low (every pole of the integrand is at least a panel half-length away from its
#: panel, so each panel converges like (2 + √3)^(-2n) ≈ 1e-18).
LOW_BAND_NODES = 16


def _low_band_rule(omega_low, omega_high):
    """Nodes (rad/s) and weights of a composite Gauss-Legendre rule on geometric panels."""
    x, wts = np.polynomial.legendre.leggauss(LOW_BAND_NODES)
    panels = max(1, int(np.ceil(np.log2(omega_high / omega_low))))
    edges = np.geomspace(omega_low, omega_high, panels + 1)
    lo, hi = edges[:-1, None], edges[1:, None]
    nodes = (0.5 * (lo + hi) + 0.5 * (hi - lo) * x).ravel()
    weights = (0.5 * (hi - lo) * wts).ravel()
    return nodes, weights


def _low_band(omega_high, m, k, m_i, s_bar, d2):
    """Where ω_high² < ``LOW_BAND``·|s_far| (the band lies far below resonance)."""
    far = np.where(d2 < 0, k / (m + m_i), np.abs(s_bar) + np.sqrt(np.maximum(d2, 0.0)))
    return omega_high**2 < LOW_BAND * far


def band_means(omega_low, omega_high, sprung_mass, spring_constant, inherent_damping,
               electrical_damping, inertance, harvesting_coefficient):
    """Band means of a² (1/s⁴), p (W/m²) and λ² (1) over [ω_low, ω_high] (rad/s).

    Exact closed forms (kernels ``characteristic_roots``, the divided differences and
    ``band_means``) everywhere except where the band lies far below resonance
    (ω_high² < ``LOW_BAND``·|s_far|, |s_far| the larger root modulus of D): the
    integrands are then small powers of ω that the partial-fraction form recovers only by
    cancellation, and a composite Gauss-Legendre rule on geometric panels (machine
    accuracy there: every pole is far from the band or on the imaginary ω axis) is used
    instead.
    All plant arguments broadcast (SI units).

    Returns
    -------
    mean_a2, mean_p, mean_lambda2 : numpy.ndarray
    """
    # Scalars stay scalars inside the kernels (broadcasting them first costs ~2x).
    m, k, c_f, c, m_i, c_h = (np.asarray(v, dtype=float) for v in (
        sprung_mass, spring_constant, inherent_damping, electrical_damping, inertance,
        harvesting_coefficient))
    roots = _h.characteristic_roots(sprung_mass=m, spring_constant=k, inherent_damping=c_f,
                                    electrical_damping=c, inertance=m_i)
    s_bar, d2 = roots.root_mean, roots.root_half_difference_squared
    dd_F, dd_H = divided_differences(omega_low, omega_high, s_bar, d2, roots.root_product)
    means = _h.band_means(omega_low=omega_low, omega_high=omega_high, sprung_mass=m,
                          spring_constant=k, total_damping=c_f + c, inertance=m_i,
                          harvesting_coefficient=c_h, dd_F=dd_F, dd_H=dd_H)
    out = [means.mean_acceleration_squared, means.mean_power, means.mean_stroke_squared]
    # |s| of the root farther from 0 is at most |s̄| + |δ| (k/m_eq when complex)
    if np.any(omega_high**2 < LOW_BAND * (np.abs(s_bar) + np.sqrt(np.abs(d2)))):
        low = _low_band(omega_high, m, k, m_i, s_bar, d2)
        nodes, weights = _low_band_rule(omega_low, omega_high)
        shape = low.shape
        sub = [np.broadcast_to(v, shape)[low][:, None] for v in (m, k, c_f, c, m_i, c_h)]
        tr = _h.transmissibilities(omega=nodes, **_plant_kwargs(sub[:5]),
                                   harvesting_coefficient=sub[5])
        for i, g in enumerate((tr.acceleration**2, tr.power, tr.stroke**2)):
            out[i][low] = (g @ weights) / (omega_high - omega_low)
    return tuple(out)


def max_stroke_transmissibility(omega_low, omega_high, sprung_mass, spring_constant,
                                inherent_damping, electrical_damping, inertance):
    """Maximum of λ(ω) over [ω_low, ω_high] (rad/s), exact (eq. 37).

    λ² is unimodal in ω²: it rises up to ω*² = 2k²/(2k m_eq − c_eq²) when that is
    positive and rises monotonically otherwise, so the band maximum is λ at ω* clipped
    to the band (or at ω_high).

    Returns
    -------
    max_lambda, omega_at_max : numpy.ndarray
        The maximum (1) and where it is reached (rad/s).
    """
    plant = (sprung_mass, spring_constant, inherent_damping, electrical_damping, inertance)
    with np.errstate(divide="ignore", invalid="ignore"):
        w2 = _h.bounce_peak_frequency(**_plant_kwargs(plant)).omega_squared
        w_star = np.where((w2 > 0) & np.isfinite(w2), np.sqrt(np.abs(w2)), np.inf)
    w = np.clip(w_star, omega_low, omega_high)
    lam = _h.stroke_transmissibility(omega=w, **_plant_kwargs(plant))
    return lam, w


def band_indices(rig, spring_constant=None, electrical_damping=None, f_low=2.0, f_high=9.0,
                 out=None):
    """RMS_a (eq. 25), AVG_p (eq. 34), RMS and maximum of λ over a band, vectorised.

    Evaluated by the derived program :data:`symsusp.generated.harmonic.BAND_INDEX_PROGRAM`
    (one arctangent and one inverse hyperbolic tangent per point, for under- and
    over-damped plants alike) in blocks of ``BLOCK_SIZE`` points, with the input checks
    fused into the block loop (the block's extremes of k and c); points whose band lies far
    below resonance (``LOW_BAND``) take the general path of :func:`band_means`.

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
        The rig.
    spring_constant : array_like, optional
        Spring constant(s) k, N/m (default: the rig's).
    electrical_damping : array_like
        Electrical damping(s) c, N·s/m, in (0, c_max]; broadcasts against k.
    f_low, f_high : float
        Band edges, Hz (0 < f_low < f_high).
    out : HarmonicIndices, optional
        A result of the same shape (from an earlier call) whose index arrays are
        overwritten and returned with the new k and c (no output allocation).

    Returns
    -------
    HarmonicIndices
    """
    if electrical_damping is None:
        raise InputError("electrical_damping is required (N·s/m)")
    w_lo, w_hi = band_rad(f_low, f_high)
    k = rig.spring_constant if spring_constant is None else spring_constant
    try:
        k_b, c_b = np.broadcast_arrays(np.asarray(k, dtype=float),
                                       np.asarray(electrical_damping, dtype=float))
    except (TypeError, ValueError):
        _check_plant(rig, k, electrical_damping)      # not numbers: the check says which
        raise
    shape = k_b.shape
    arrays = output_arrays(_h.BAND_INDEX_OUTPUTS, shape, None if out is None else
                           {name: getattr(out, name) for name in _h.BAND_INDEX_OUTPUTS})
    _band_indices_blocked(rig, w_lo, w_hi, np.ascontiguousarray(k_b).reshape(-1),
                          np.ascontiguousarray(c_b).reshape(-1),
                          {name: a.reshape(-1) for name, a in arrays.items()})
    return HarmonicIndices(spring_constant=k_b, electrical_damping=c_b, **arrays)


#: Points per block of :func:`band_indices`: the program's 8 work registers, the two
#: inputs and the four outputs of one block (14 × 128 KiB) stay in a 2 MiB L2 cache.
BLOCK_SIZE = 16384

_PROGRAM_INPUTS = ("spring_constant", "electrical_damping")


@functools.lru_cache(maxsize=64)
def _program_setup(rig, omega_low, omega_high):
    """The scalar coefficients of the band-index program for ``rig`` and the band, and the
    rig's m_eq (kg), c_f and c_max (N·s/m)."""
    values = rig.call(_h.band_index_coefficients, omega_low=omega_low, omega_high=omega_high)
    coefficients = dict(zip(_h.band_index_coefficients.output_names, map(float, values),
                            strict=True))
    return coefficients, rig.equivalent_mass, rig.inherent_damping, rig.maximum_damping


def _plant_holds(k_low, k_high, c_low, c_high, c_max):
    """Whether k in [k_low, k_high] and c in [c_low, c_high] pass :func:`_check_plant`
    (False for NaN extremes)."""
    env = ENVELOPE["spring_constant"]
    k_ok = (k_low > 0 and (k_low > env.low if env.low_open else k_low >= env.low)
            and (k_high < env.high if env.high_open else k_high <= env.high))
    return bool(k_ok and k_high < math.inf and c_low > 0 and c_high <= c_max)


def _band_indices_blocked(rig, omega_low, omega_high, k, c, out):
    """:func:`band_indices` on flat arrays k (N/m) and c (N·s/m) into the flat arrays of
    ``out`` (a dict by output name)."""
    size = k.size
    if size == 0:
        _check_plant(rig, k, c)
        return out
    coefficients, m_eq, c_f, c_max = _program_setup(rig, omega_low, omega_high)
    runner = BlockRunner(_h.BAND_INDEX_PROGRAM, _h.BAND_INDEX_REGISTERS, coefficients,
                         _PROGRAM_INPUTS, _h.BAND_INDEX_OUTPUTS, min(size, BLOCK_SIZE))
    # The larger root modulus of D is at most max(k/m_eq, (c_eq/m_eq)²): below
    # far_bound no point of a block can be in the low band.
    far_bound = omega_high**2 / LOW_BAND
    blocks = {}
    with np.errstate(all="ignore"):
        for start in range(0, size, runner.block_size):
            stop = min(start + runner.block_size, size)
            kb, cb = k[start:stop], c[start:stop]
            k_low, k_high, c_low, c_high = kb.min(), kb.max(), cb.min(), cb.max()
            if not _plant_holds(k_low, k_high, c_low, c_high, c_max):
                _check_plant(rig, k, c)              # raises today's message
            blocks["spring_constant"], blocks["electrical_damping"] = kb, cb
            for name, array in out.items():
                blocks[name] = array[start:stop]
            runner.run(blocks)
            if max(k_high / m_eq, ((c_high + c_f) / m_eq)**2) > far_bound:
                _low_band_points(rig, omega_low, omega_high, kb, cb, blocks)
    return out


def _low_band_points(rig, omega_low, omega_high, k, c, out):
    """Overwrite the band means of the block's low-band points by :func:`band_means`."""
    m, m_i, c_f = rig.sprung_mass, rig.inertance, rig.inherent_damping
    roots = _h.characteristic_roots(sprung_mass=m, spring_constant=k, inherent_damping=c_f,
                                    electrical_damping=c, inertance=m_i)
    low = _low_band(omega_high, m, k, m_i, roots.root_mean, roots.root_half_difference_squared)
    if not np.any(low):
        return
    kl, cl = k[low], c[low]
    mean_a2, mean_p, mean_l2 = band_means(omega_low, omega_high, m, kl, c_f, cl, m_i,
                                          rig.harvesting_coefficient(cl))
    out["rms_a"][low] = np.sqrt(mean_a2)
    out["avg_p"][low] = mean_p
    out["rms_lambda"][low] = np.sqrt(mean_l2)


def band_indices_general(rig, spring_constant, electrical_damping, f_low=2.0, f_high=9.0):
    """:func:`band_indices` by the general path (roots of D, divided differences,
    :func:`band_means`, :func:`max_stroke_transmissibility`): the reference the program
    is tested and benchmarked against. Same arguments and result."""
    w_lo, w_hi = band_rad(f_low, f_high)
    _check_plant(rig, spring_constant, electrical_damping)
    plant = _plant(rig, spring_constant, electrical_damping)
    k_b, c_b = np.broadcast_arrays(plant[1], plant[3])
    plant = (plant[0], k_b, plant[2], c_b, plant[4])
    c_h = rig.harvesting_coefficient(c_b)
    mean_a2, mean_p, mean_l2 = band_means(w_lo, w_hi, *plant, c_h)
    max_lam, _ = max_stroke_transmissibility(w_lo, w_hi, *plant)
    return HarmonicIndices(
        rms_a=np.sqrt(mean_a2),
        avg_p=mean_p,
        rms_lambda=np.sqrt(mean_l2),
        max_lambda=max_lam,
        spring_constant=k_b,
        electrical_damping=c_b,
    )


def normalise(values):
    """Normalise to [0, 1] over all elements (eqs. 26 and 35): (v − min)/(max − min)."""
    values = np.asarray(values, dtype=float)
    lo, hi = np.nanmin(values), np.nanmax(values)
    if not hi > lo:
        return np.zeros_like(values)
    return (values - lo) / (hi - lo)


@dataclass(frozen=True)
class HarmonicSummary(Result):
    """Band indices of one (k, c) point under harmonic base excitation (the ``symsusp
    harmonic`` contract; SI units).

    Attributes
    ----------
    k : float
        Spring constant, N/m.
    c : float
        Electrical damping, N·s/m.
    R_load : float
        Load resistance realising ``c``, Ω.
    f_low, f_high : float
        Frequency band, Hz.
    amplitude : float
        Base amplitude Y, m.
    rms_a : float
        RMS of the acceleration transmissibility a over the band (eq. 25), 1/s².
    avg_p : float
        Band mean of the power transmissibility p (eq. 34), W/m².
    rms_acceleration : float
        RMS absolute acceleration, rms_a·Y, m/s².
    avg_power : float
        Average harvested power, avg_p·Y², W.
    rms_relative_displacement : float
        RMS of the stroke amplitude λY over the band, m.
    max_lambda : float
        Largest stroke transmissibility λ over the band (eq. 37), 1.
    """

    k: float
    c: float
    R_load: float
    f_low: float
    f_high: float
    amplitude: float
    rms_a: float
    avg_p: float
    rms_acceleration: float
    avg_power: float
    rms_relative_displacement: float
    max_lambda: float


def harmonic_summary(rig, electrical_damping, spring_constant=None, f_low=2.0, f_high=9.0,
                     amplitude=0.01) -> HarmonicSummary:
    """The ``symsusp harmonic`` contract for one (k, c) point (SI units).

    Returns
    -------
    HarmonicSummary
        Inputs (k, c, R_load, band, amplitude) and band indices; ``.to_dict()`` gives the
        CLI's JSON.
    """
    require_positive("amplitude", amplitude, "m")
    k = rig.spring_constant if spring_constant is None else float(spring_constant)
    ind = band_indices(rig, k, float(electrical_damping), f_low, f_high)
    rms_a, avg_p = float(ind.rms_a), float(ind.avg_p)
    return HarmonicSummary(
        k=k,
        c=float(electrical_damping),
        R_load=float(rig.load_resistance(float(electrical_damping))),
        f_low=float(f_low),
        f_high=float(f_high),
        amplitude=float(amplitude),
        rms_a=rms_a,
        avg_p=avg_p,
        rms_acceleration=rms_a * amplitude,
        avg_power=avg_p * amplitude**2,
        rms_relative_displacement=float(ind.rms_lambda) * amplitude,
        max_lambda=float(ind.max_lambda),
    )


# -- responses of the rig (Figs. 2.7-2.9) -------------------------------------------------
@dataclass(frozen=True)
class TimeResponse(Result):
    """Response to y = Y sin(2π f t) (SI units).

    Attributes
    ----------
    time : numpy.ndarray
        Time, s.
    stroke_steady, acceleration_steady, power_steady : numpy.ndarray
        Steady-state relative displacement z (m), absolute acceleration ẍ (m/s²) and
        harvested power c_h ż² (W).
    stroke_transient, acceleration_transient, power_transient : numpy.ndarray
        The same from rest (z(0) = ż(0) = 0), by time integration of the EOM.
    """

    time: np.ndarray
    stroke_steady: np.ndarray
    acceleration_steady: np.ndarray
    power_steady: np.ndarray
    stroke_transient: np.ndarray
    acceleration_transient: np.ndarray
    power_transient: np.ndarray


def _load_damping(rig, load_resistance):
    require_range("load_resistance", load_resistance, 0.0, math.inf, low_open=False,
                  high_open=True, unit="Ω")
    return float(rig.electrical_damping(load_resistance))


def stroke_ode(rig, electrical_damping, frequency_hz, amplitude, spring_constant=None):
    """Right-hand side of the z equation of motion m_eq z̈ + c_eq ż + k z = −m ÿ.

    Returns ``f(t, state)`` for ``scipy.integrate.solve_ivp`` with state (z, ż) in m, m/s,
    for y = Y sin(2π f t).
    """
    require_range("electrical_damping", electrical_damping, 0.0, math.inf, low_open=False,
                  high_open=True, unit="N·s/m")
    require_positive("frequency_hz", frequency_hz, "Hz")
    require_finite("amplitude", amplitude)
    if spring_constant is not None:
        require_positive("spring_constant", spring_constant, "N/m")
    k = rig.spring_constant if spring_constant is None else spring_constant
    m, m_eq = rig.sprung_mass, rig.equivalent_mass
    c_eq = rig.inherent_damping + electrical_damping
    w = 2 * math.pi * frequency_hz

    def rhs(t, state):
        z, zd = state[0], state[1]
        yddot = -amplitude * w**2 * np.sin(w * t)
        return np.array([zd, (-c_eq * zd - k * z - m * yddot) / m_eq])

    return rhs


def time_response(rig, frequency_hz, amplitude=0.01, load_resistance=490.0, periods=10.0,
                  points_per_period=100):
    """Steady-state and from-rest time responses (Fig. 2.7).

    Parameters
    ----------
    rig : symsusp.core.rig.Rig
    frequency_hz : float
        Excitation frequency f, Hz.
    amplitude : float
        Base amplitude Y, m.
    load_resistance : float
        R_load, Ω.
    periods : float
        Length of the record, in excitation periods.
    points_per_period : int
        Output samples per period.

    Returns
    -------
    TimeResponse
    """
    from scipy.integrate import solve_ivp

    require_positive("frequency", frequency_hz, "Hz")
    require_positive("amplitude", amplitude, "m")
    c = _load_damping(rig, load_resistance)
    w = 2 * math.pi * frequency_hz
    t = np.linspace(0.0, periods / frequency_hz, int(periods * points_per_period) + 1)
    fr = frequency_response(rig, w, c)
    phasor = amplitude * np.exp(1j * w * t)
    z_ss = np.imag(fr.stroke * phasor)
    zd_ss = np.imag(fr.stroke_velocity * phasor)
    xdd_ss = np.imag(fr.acceleration * phasor)
    c_h = float(rig.harvesting_coefficient(c))
    rhs = stroke_ode(rig, c, frequency_hz, amplitude)
    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.0], t_eval=t, method="DOP853",
                    rtol=1e-10, atol=1e-13)
    z_tr, zd_tr = sol.y
    ydd = -amplitude * w**2 * np.sin(w * t)
    zdd_tr = (-(rig.inherent_damping + c) * zd_tr - rig.spring_constant * z_tr
              - rig.sprung_mass * ydd) / rig.equivalent_mass
    return TimeResponse(t, z_ss, xdd_ss, c_h * zd_ss**2, z_tr, zdd_tr + ydd, c_h * zd_tr**2)


@dataclass(frozen=True)
class FrequencySweep(Result):
    """Steady-state amplitudes over frequency for several loads (Fig. 2.8).

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequencies, Hz, shape (n_f,).
    load_resistance : numpy.ndarray
        Loads, Ω, shape (n_R,).
    relative_displacement : numpy.ndarray
        Stroke amplitude |Z| = λY, m, shape (n_R, n_f).
    absolute_acceleration : numpy.ndarray
        Acceleration amplitude |Ẍ| = aY, m/s².
    average_power : numpy.ndarray
        Average harvested power p Y², W.
    """

    frequency: np.ndarray
    load_resistance: np.ndarray
    relative_displacement: np.ndarray
    absolute_acceleration: np.ndarray
    average_power: np.ndarray


TABLE_2_2_LOADS = (490.0, 250.0, 120.0, 100.0, 80.0, 60.0, 50.0, 40.0, 30.0, 20.0, 10.0)
"""Load resistances of thesis Table 2.2, Ω."""


def frequency_sweep(rig, load_resistances=TABLE_2_2_LOADS, frequency_hz=None, amplitude=0.01):
    """Amplitudes of stroke, absolute acceleration and average power vs frequency (Fig. 2.8)."""
    require_positive("amplitude", amplitude, "m")
    f = np.linspace(2.0, 9.0, 141) if frequency_hz is None else np.asarray(frequency_hz, float)
    require_positive("frequency", f, "Hz")
    loads = np.asarray(load_resistances, dtype=float)
    c = np.array([_load_damping(rig, r) for r in loads])
    tr = transmissibilities(rig, 2 * np.pi * f[None, :], c[:, None])
    return FrequencySweep(f, loads, tr.stroke * amplitude, tr.acceleration * amplitude,
                          tr.power * amplitude**2)


@dataclass(frozen=True)
class EnergyBalance(Result):
    """Energy per steady-state cycle and the efficiencies of 2.3.4 (eqs. 19-23).

    Attributes
    ----------
    electrical, viscous, oscillation, total : numpy.ndarray
        E_c = ∮ c ż² dt, E_f = ∮ c_f ż² dt, E_k (peak kinetic ½ m_eq ż² plus peak
        potential ½ k z² of the stroke oscillation), E_all = E_c + E_f + E_k; J.
    mechanical_efficiency : numpy.ndarray
        η_mech = E_c/E_all (eq. 19), 1.
    viscous_loss_ratio : numpy.ndarray
        E_f/E_all, 1.
    generator_efficiency : float
        η_gen = R_load/(R_int + R_load) (eq. 20), 1.
    converter_efficiency : float
        η_s, the SMR power-conversion efficiency (eq. 21; a parameter), 1.
    electrical_efficiency : float
        η_elec = η_gen η_s (eq. 22), 1.
    efficiency : numpy.ndarray
        η = η_mech η_elec (eq. 23), 1.
    """

    frequency: np.ndarray
    electrical: np.ndarray
    viscous: np.ndarray
    oscillation: np.ndarray
    total: np.ndarray
    mechanical_efficiency: np.ndarray
    viscous_loss_ratio: np.ndarray
    generator_efficiency: float
    converter_efficiency: float
    electrical_efficiency: float
    efficiency: np.ndarray


def energy_balance(rig, frequency_hz, load_resistance=30.0, amplitude=0.01,
                   converter_efficiency=1.0):
    """Energy bookkeeping of one steady-state cycle (eqs. 19-23, Fig. 2.9 style).

    E_k, which the thesis leaves undefined, is counted as the energy the stroke
    oscillation holds at its peaks: ½ m_eq (ωZ₀)² (kinetic, sprung mass plus the
    inertance's rotating parts, at zero stroke) plus ½ k Z₀² (potential, at the turning
    points). In steady state no net energy flows into the oscillation per cycle, so any
    E_k is a convention; this one is the energy the oscillator stores, counted once.

    Parameters
    ----------
    frequency_hz : array_like
        Excitation frequency, Hz.
    load_resistance : float
        R_load, Ω.
    amplitude : float
        Base amplitude Y, m.
    converter_efficiency : float
        η_s in (0, 1] (default 1: an ideal converter).

    Returns
    -------
    EnergyBalance
    """
    require_positive("frequency", frequency_hz, "Hz")
    require_positive("amplitude", amplitude, "m")
    require_range("converter_efficiency", converter_efficiency, 0.0, 1.0)
    c = _load_damping(rig, load_resistance)
    f = np.asarray(frequency_hz, dtype=float)
    e = _h.cycle_energies(omega=2 * np.pi * f, amplitude=amplitude,
                          **_plant_kwargs(_plant(rig, None, c)))
    eta_gen = float(rig.call(_damper.electrical_response, load_resistance=load_resistance,
                             zdot=1.0).generator_efficiency)
    eta_elec = eta_gen * converter_efficiency
    return EnergyBalance(f, e.electrical, e.viscous, e.oscillation, e.total,
                         e.mechanical_efficiency, e.viscous / e.total, eta_gen,
                         float(converter_efficiency), eta_elec,
                         e.mechanical_efficiency * eta_elec)


__all__ = ["DEFAULT_BAND_HZ", "EnergyBalance", "FrequencySweep", "HarmonicIndices",
           "TABLE_2_2_LOADS", "TimeResponse", "band_indices", "band_indices_general",
           "band_means", "band_rad",
           "divided_differences", "energy_balance", "frequency_response", "frequency_sweep",
           "HarmonicSummary", "harmonic_summary", "max_stroke_transmissibility", "normalise",
           "stroke_ode", "time_response", "transmissibilities"]
