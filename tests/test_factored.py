"""symsusp.core.factored and the scattered-point path of stochastic.metrics."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from symsusp.core.errors import InputError
from symsusp.core.factored import FactoredForms
from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic import analysis as st


def _direct(tables, plans, x, y):
    """The same products evaluated term by term (powers, no Horner, no blocks)."""
    values = {f: sum(a * x**i * y**j for i, row in enumerate(rows) for j, a in enumerate(row))
              for f, rows in tables.items()}
    out = {}
    for name, (gain, factors) in plans.items():
        v = np.full_like(x, gain)
        for f, e in factors:
            v = v * values[f] ** float(e)
        out[name] = v
    return out


def _named(tables):
    """Factor names f0, f1, … and the tables by name."""
    names = [f"f{i}" for i in range(len(tables))]
    return names, dict(zip(names, tables))


def _random_plans(rng, factors, most, gains):
    """Three responses r0, r1, r2: a gain drawn from ``gains`` (low, high) times up to
    ``most`` of ``factors``, each to a power ±1 or ±2."""
    plans = {}
    for r in range(3):
        picks = rng.choice(factors, size=rng.integers(1, most + 1), replace=False)
        plans[f"r{r}"] = (float(rng.uniform(*gains)),
                          [(f, int(rng.choice([-2, -1, 1, 2]))) for f in picks])
    return plans


_row = hs.lists(hs.floats(0.1, 10.0), min_size=1, max_size=4)
_table = hs.lists(_row, min_size=1, max_size=4)


def _random_cases(test):
    """Hypothesis cases: up to four factor tables, a seed for the plans, a block size."""
    return settings(max_examples=60, deadline=None)(given(
        tables=hs.lists(_table, min_size=1, max_size=4), seed=hs.integers(0, 2**32 - 1),
        block=hs.sampled_from([1, 7, 64, 1000]))(test))


@_random_cases
def test_programs_match_term_by_term_evaluation(tables, seed, block):
    rng = np.random.default_rng(seed)
    names, tables = _named(tables)
    tables["y"] = [[0.0, 1.0]]                                   # a factor equal to y
    plans = _random_plans(rng, list(tables), min(4, len(tables)), gains=(-3.0, 3.0))
    plans["extended"] = (2.5, list(plans["r0"][1]) + [("y", 1)])   # r0 × y: reuses r0
    x, y = rng.uniform(0.5, 2.0, (2, 300))
    forms = FactoredForms(tables, plans)
    outputs = {name: np.empty(300) for name in plans}
    forms.evaluate(x, y, list(plans), outputs, block=block)
    expected = _direct(tables, plans, x, y)
    for name in plans:
        np.testing.assert_allclose(outputs[name], expected[name], rtol=1e-12, err_msg=name)


@_random_cases
def test_roots_multiples_and_constants_match_term_by_term_evaluation(tables, seed, block):
    rng = np.random.default_rng(seed)
    names, tables = _named(tables)
    # positive gains (the factors are positive at these points): every square root is a
    # number to compare, not NaN against NaN
    plans = _random_plans(rng, names, len(names), gains=(0.1, 3.0))
    plans["multiple"] = (float(rng.uniform(0.1, 3)), plans["r1"][1])   # a multiple of r1
    plans["constant"] = (float(rng.uniform(0.1, 3)), [])
    order = list(rng.permutation(list(plans)))
    kinds = {n: rng.choice(["value", "root", "both"]) for n in order}
    x, y = rng.uniform(0.5, 2.0, (2, 300))
    outputs = {n: np.full(300, -7.0) for n in order if kinds[n] != "root"}
    roots = {n: np.full(300, -7.0) for n in order if kinds[n] != "value"}
    seen = []
    with np.errstate(invalid="raise"):
        FactoredForms(tables, plans).evaluate(x, y, order, outputs, block=block, roots=roots,
                                              nonfinite=seen.append)
    assert not seen
    expected = _direct(tables, plans, x, y)
    for n in order:
        if n in outputs:
            np.testing.assert_allclose(outputs[n], expected[n], rtol=1e-12, err_msg=n)
        if n in roots:
            np.testing.assert_allclose(roots[n], np.sqrt(expected[n]), rtol=1e-12, err_msg=n)


@pytest.mark.parametrize("root_only", [False, True])
def test_nonfinite_hook_sees_the_first_response_of_each_block(root_only):
    forms = FactoredForms({"f": [[1.0, 2.0], [3.0]]},
                          {"r": (1.0, [("f", -1)]), "s": (2.0, [("f", 1)])})
    x = np.linspace(1.0, 2.0, 10)
    y = np.zeros(10)
    x[6] = np.nan
    out = {"s": np.empty(10)} if root_only else {"r": np.empty(10), "s": np.empty(10)}
    roots = {"r": np.empty(10)}
    seen = []
    forms.evaluate(x, y, ["r", "s"], out, block=4, roots=roots, nonfinite=seen.append)
    assert seen == [slice(4, 8)]
    good = ~np.isnan(x)
    np.testing.assert_allclose(roots["r"][good], np.sqrt(1 / (1 + 3 * x[good])), rtol=1e-15)
    np.testing.assert_allclose(out["s"][good], 2 * (1 + 3 * x[good]), rtol=1e-15)


def test_a_zero_gain_is_no_base():
    # b = 2 g h / f is a multiple of a = 0 × g / f in its factors, but not a value of a
    tables = {"f": [[1.0, 2.0], [3.0]], "g": [[2.0], [1.0]], "h": [[0.0, 1.0]]}
    plans = {"a": (0.0, [("g", 1), ("f", -1)]), "b": (2.0, [("f", -1), ("g", 1), ("h", 1)])}
    x, y = np.linspace(1.0, 2.0, 5), np.linspace(0.5, 1.5, 5)
    out = {"a": np.empty(5), "b": np.empty(5)}
    FactoredForms(tables, plans).evaluate(x, y, ["a", "b"], out)
    assert np.all(out["a"] == 0.0)
    np.testing.assert_allclose(out["b"], 2 * (2 + x) * y / (1 + 2 * y + 3 * x), rtol=1e-15)


def test_check_and_finish_hooks():
    forms = FactoredForms({"f": [[1.0, 2.0], [3.0]]}, {"r": (1.0, [("f", -1)])})
    x, y = np.array([1.0, 2.0, 3.0]), np.array([0.5, 0.25, 0.0])
    out = {"r": np.empty(3)}
    seen = []
    forms.evaluate(x, y, ["r"], out, check=lambda xb, yb, sl: seen.append(yb.copy()),
                   finish=lambda sl: seen.append(sl), block=2)
    np.testing.assert_allclose(out["r"], 1 / (1 + 2 * y + 3 * x), rtol=1e-15)
    np.testing.assert_array_equal(seen[0], y[:2])
    assert seen[1] == slice(0, 2) and seen[3] == slice(2, 3)


def _points(n, seed=3):
    rng = np.random.default_rng(seed)
    k = rng.uniform(DEFAULT_RIG.spring_constant_low, DEFAULT_RIG.spring_constant_high, n)
    c = rng.uniform(0.0, 1.0, n) * DEFAULT_RIG.maximum_damping
    return k, c


@pytest.mark.parametrize("situation", sorted(st.SITUATIONS))
def test_scattered_path_matches_the_general_kernels(situation):
    road = st.situation(situation).road()
    rigs = [DEFAULT_RIG, DEFAULT_RIG.replace(sprung_mass=45.0, internal_resistance=3.0),
            DEFAULT_RIG.replace(inherent_damping=20.0, screw_lead=0.02, sprung_mass=8.0)]
    for rig in rigs:
        k, c = _points(5000)
        c = c * 0.98 * rig.maximum_damping / DEFAULT_RIG.maximum_damping
        fast = st.metrics(rig, road, k, c)
        general = st._metrics_general(rig, road, k, c, "thesis", True)
        for name in ("rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement"):
            # E_P ∝ c (1 − c/c_max): relative accuracy is that of 1 − c/c_max (≤ 50 here)
            np.testing.assert_allclose(getattr(fast, name), getattr(general, name),
                                       rtol=5e-13, err_msg=name)


def test_block_size_does_not_change_a_bit(monkeypatch):
    from symsusp.core import factored
    road = st.situation("city").road()
    k, c = _points(70_001)
    reference = st.metrics(DEFAULT_RIG, road, k, c)
    monkeypatch.setattr(factored, "BLOCK_POINTS", 999)
    other = st.metrics(DEFAULT_RIG, road, k, c)
    for name, value in reference.arrays().items():
        np.testing.assert_array_equal(value, getattr(other, name))


def test_out_is_filled_in_place_and_validated():
    road = st.situation("city").road()
    k, c = _points(1000)
    first = st.metrics(DEFAULT_RIG, road, k, c)
    again = st.metrics(DEFAULT_RIG, road, k[::-1], c[::-1], out=first)
    assert again is first
    np.testing.assert_array_equal(first.E_P, st.metrics(DEFAULT_RIG, road, k[::-1], c[::-1]).E_P)
    with pytest.raises(InputError, match="out.rms_a"):
        st.metrics(DEFAULT_RIG, road, k[:10], c[:10], out=first)
    with pytest.raises(InputError, match="out = dict"):
        st.metrics(DEFAULT_RIG, road, k, c, out={})


@pytest.mark.parametrize("where", [0, 40_000, 99_999])
@pytest.mark.parametrize("bad", ["unstable k", "unstable c", "nan", "inf k", "inf c"])
def test_fused_checks_find_a_bad_point_in_any_block(where, bad):
    road = st.situation("city").road()
    k, c = _points(100_000)
    if bad == "unstable k":
        k[where] = -1.0
    elif bad == "unstable c":
        c[where] = -2 * DEFAULT_RIG.inherent_damping
    elif bad == "nan":
        c[where] = np.nan
    elif bad == "inf k":
        k[where] = np.inf
    else:
        c[where] = np.inf
    with pytest.raises(InputError, match="spring_constant|electrical_damping"):
        st.metrics(DEFAULT_RIG, road, k, c)
    st.metrics(DEFAULT_RIG, road, k, c, check=False)       # unchecked: no error
