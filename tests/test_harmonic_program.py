"""The band-index program (symsusp.core.program + BAND_INDEX_PROGRAM) vs independent numerics.

References: scipy.integrate.quad of the state-space transmissibilities and bounded scalar
maximisation (symsusp.reference.harmonic.band_indices_quad), and the general path of the
roots of D and their divided differences (band_indices_general, today's closed form).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG
from symsusp.generated import harmonic as gen
from symsusp.harmonic import analysis as H
from symsusp.core.program import BlockRunner
from symsusp.reference import harmonic as ref

FIELDS = ("rms_a", "avg_p", "rms_lambda", "max_lambda")


def _random_rig(rng):
    """A rig with random sprung mass, inherent damping and motor chain (inside ENVELOPE)."""
    return dataclasses.replace(
        DEFAULT_RIG, sprung_mass=rng.uniform(5, 60), inherent_damping=rng.uniform(10, 300),
        gear_ratio=rng.uniform(4, 20), screw_lead=rng.uniform(0.02, 0.08),
        internal_resistance=rng.uniform(2, 20))


def _quad(rig, k, c, f_low, f_high):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")           # quad's round-off notes on tiny integrands
        return ref.band_indices_quad(*ref.plant(rig, k, c), float(rig.harvesting_coefficient(c)),
                                     2 * np.pi * f_low, 2 * np.pi * f_high)


def _worst_vs_quad(rig, k, c, f_low, f_high):
    ind = H.band_indices(rig, k, c, f_low, f_high)
    q = _quad(rig, k, c, f_low, f_high)
    return max(abs(float(ind.rms_a)**2 / q.mean_a2 - 1), abs(float(ind.avg_p) / q.avg_p - 1),
               abs(float(ind.rms_lambda)**2 / q.mean_lambda2 - 1),
               abs(float(ind.max_lambda) / q.max_lambda - 1))


@pytest.mark.parametrize("regime", ["under", "over", "near_critical"])
def test_program_matches_quadrature(rng, regime):
    """40 random rigs, points and bands per damping regime, relative 1e-9."""
    worst = 0.0
    for _ in range(40):
        rig = _random_rig(rng)
        k = float(np.exp(rng.uniform(np.log(5e3), np.log(1e5))))
        crit = 2 * np.sqrt(k * rig.equivalent_mass)
        zeta = {"under": rng.uniform(0.02, 0.95), "over": rng.uniform(1.05, 3.0),
                "near_critical": 1 + rng.choice([-1, 1]) * 10**rng.uniform(-12, -4)}[regime]
        c = zeta * crit - rig.inherent_damping
        if not 0 < c <= rig.maximum_damping:
            continue
        f_low = rng.uniform(0.3, 5)
        f_high = f_low + rng.uniform(0.5, 20)
        worst = max(worst, _worst_vs_quad(rig, k, c, f_low, f_high))
    assert worst < 1e-9, worst


def test_program_at_exactly_critical_damping():
    rig = DEFAULT_RIG
    k = rig.spring_constant
    c = 2 * np.sqrt(k * rig.equivalent_mass) - rig.inherent_damping
    assert _worst_vs_quad(rig, k, c, 2.0, 9.0) < 1e-9


def test_program_equals_general_path_on_scattered_points(rng):
    """10⁵ scattered (k, c) on the default rig: the program and the divided differences
    agree to 1e-10 (AVG_p: c_h = h₁c − h₂c² cancels towards c_max in both forms)."""
    rig = DEFAULT_RIG
    n = 100_000
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, n)
    c = rng.uniform(0.01, 0.99, n) * rig.maximum_damping
    new, old = H.band_indices(rig, k, c), H.band_indices_general(rig, k, c)
    for name in FIELDS:
        assert np.max(np.abs(getattr(new, name) / getattr(old, name) - 1)) < 1e-10, name


def test_low_band_points_take_the_general_path(rng):
    """A band far below resonance for some points: those are exactly today's values."""
    rig = DEFAULT_RIG
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, 3000)
    c = rng.uniform(0.01, 0.99, 3000) * rig.maximum_damping
    new, old = H.band_indices(rig, k, c, 0.2, 1.5), H.band_indices_general(rig, k, c, 0.2, 1.5)
    roots = gen.characteristic_roots(sprung_mass=rig.sprung_mass, spring_constant=k,
                                     inherent_damping=rig.inherent_damping, electrical_damping=c,
                                     inertance=rig.inertance)
    low = H._low_band(2 * np.pi * 1.5, rig.sprung_mass, k, rig.inertance, roots.root_mean,
                      roots.root_half_difference_squared)
    assert 0 < low.sum() < low.size
    for name in ("rms_a", "avg_p", "rms_lambda"):
        np.testing.assert_array_equal(getattr(new, name)[low], getattr(old, name)[low])
        assert np.max(np.abs(getattr(new, name) / getattr(old, name) - 1)) < 1e-9
    for i in np.flatnonzero(low)[:5]:
        assert _worst_vs_quad(rig, k[i], c[i], 0.2, 1.5) < 1e-9


def test_blocks_broadcasting_and_shapes():
    """A grid across several blocks (and a partial one) equals point-by-point calls."""
    rig = DEFAULT_RIG
    k = np.linspace(rig.spring_constant_low, rig.spring_constant_high, 70)[:, None]
    c = np.linspace(50, rig.maximum_damping, 3 * H.BLOCK_SIZE // 70 + 3)[None, :]
    grid = H.band_indices(rig, k, c)
    assert grid.rms_a.shape == (70, c.shape[1]) and grid.spring_constant.shape == grid.rms_a.shape
    for i, j in ((0, 0), (69, c.shape[1] - 1), (35, 300), (12, c.shape[1] // 2)):
        one = H.band_indices(rig, float(k[i, 0]), float(c[0, j]))
        for name in FIELDS:
            assert getattr(one, name).shape == ()
            assert float(getattr(one, name)) == getattr(grid, name)[i, j]
    empty = H.band_indices(rig, np.zeros((0, 3)) + 2e4, 500.0)
    assert empty.rms_a.shape == (0, 3)


@pytest.mark.parametrize("k, c, word", [
    (-1.0, 500.0, "spring_constant"), (np.nan, 500.0, "spring_constant"),
    (np.inf, 500.0, "spring_constant"), (25220.0, 0.0, "electrical_damping"),
    (25220.0, np.nan, "electrical_damping"), (25220.0, 1e5, "electrical_damping"),
])
def test_fused_checks_raise_todays_message(k, c, word):
    """A bad value in the last (partial) block raises the whole-array check's message."""
    n = H.BLOCK_SIZE + 17
    kk, cc = np.full(n, 25220.0), np.full(n, 500.0)
    kk[-1], cc[-1] = k, c
    with pytest.raises(InputError, match=word) as fast:
        H.band_indices(DEFAULT_RIG, kk, cc)
    with pytest.raises(InputError) as general:
        H.band_indices_general(DEFAULT_RIG, kk, cc)
    assert str(fast.value) == str(general.value)


def test_block_runner_refuses_an_unknown_operand():
    with pytest.raises(KeyError, match="nonsense"):
        BlockRunner((("add", "r0", "x", "nonsense"),), 1, {}, ("x",), (), 4)


def test_out_overwrites_an_earlier_result(rng):
    rig = DEFAULT_RIG
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, 1000)
    c = rng.uniform(0.05, 1.0, 1000) * rig.maximum_damping
    first = H.band_indices(rig, k, c)
    again = H.band_indices(rig, k[::-1].copy(), c[::-1].copy(), out=first)
    assert again.rms_a is first.rms_a
    fresh = H.band_indices(rig, k[::-1].copy(), c[::-1].copy())
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(again, name), getattr(fresh, name))
    with pytest.raises(InputError, match=r"out\.rms_lambda = ndarray \(1000,\)"):
        H.band_indices(rig, k[:10], c[:10], out=first)


def _program_at(m, mi, k, cf, c, w_lo, w_hi):
    """BAND_INDEX_PROGRAM at one plant (motor chain of the default rig for c_h)."""
    names = gen.band_index_coefficients.arg_names
    chain = {n: getattr(DEFAULT_RIG, n) for n in names
             if n not in ("omega_low", "omega_high", "sprung_mass", "inertance",
                          "inherent_damping")}
    values = gen.band_index_coefficients(omega_low=w_lo, omega_high=w_hi, sprung_mass=m,
                                         inertance=mi, inherent_damping=cf, **chain)
    runner = BlockRunner(gen.BAND_INDEX_PROGRAM, gen.BAND_INDEX_REGISTERS,
                         dict(zip(gen.band_index_coefficients.output_names, values)),
                         ("spring_constant", "electrical_damping"), gen.BAND_INDEX_OUTPUTS, 1)
    out = {name: np.empty(1) for name in gen.BAND_INDEX_OUTPUTS}
    with np.errstate(all="ignore"):
        runner.run(dict(spring_constant=np.array([k]), electrical_damping=np.array([c]), **out))
    return {name: float(v[0]) for name, v in out.items()}


def test_program_over_a_wide_domain(rng):
    """Masses 1-500 kg, k 1e2-1e7 N/m, damping ratios 1e-3 to ~100, bands from far above
    to just above resonance (the low band takes the general path): quadrature, 1e-9."""
    rig = DEFAULT_RIG
    worst, n = 0.0, 0
    while n < 60:
        m, mi = rng.uniform(1, 500), rng.uniform(0.01, 100)
        k = 10 ** rng.uniform(2, 7)
        cf, c = 10 ** rng.uniform(-1, 3), 10 ** rng.uniform(0, 4.5)
        w_lo = 10 ** rng.uniform(-1.5, 2.5)
        w_hi = w_lo * 10 ** rng.uniform(0.01, 2.5)
        roots = gen.characteristic_roots(sprung_mass=m, spring_constant=k, inherent_damping=cf,
                                         electrical_damping=c, inertance=mi)
        zeta = (cf + c) / (2 * np.sqrt(k * (m + mi)))
        if zeta < 1e-3 or H._low_band(w_hi, m, k, mi, roots.root_mean,
                                      roots.root_half_difference_squared):
            continue
        n += 1
        got = _program_at(m, mi, k, cf, c, w_lo, w_hi)
        c_h = float(rig.harvesting_coefficient(c))       # the program's c_h (< 0 above c_max)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            q = ref.band_indices_quad(m, mi, k, cf + c, c_h, w_lo, w_hi)
        worst = max(worst, abs(got["rms_a"]**2 / q.mean_a2 - 1), abs(got["avg_p"] / q.avg_p - 1),
                    abs(got["rms_lambda"]**2 / q.mean_lambda2 - 1),
                    abs(got["max_lambda"] / q.max_lambda - 1))
    assert worst < 1e-9, worst
