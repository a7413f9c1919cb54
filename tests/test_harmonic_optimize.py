"""Harmonic optima (eqs. 36-39) vs scipy.optimize."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import NonlinearConstraint, differential_evolution, minimize_scalar

from symsusp.core.errors import InputError
from symsusp.harmonic.analysis import band_indices
from symsusp.harmonic.optimize import (harmonic_global_optimum, harmonic_local_optimum,
                              harmonic_optimize, harmonic_ranges)
from symsusp.core.rig import DEFAULT_RIG


def _scalar(rig, ranges, goal):
    def f(x):
        ind = band_indices(rig, x[0], x[1], ranges.f_low, ranges.f_high)
        return float(ind.rms_a if goal == "comfort" else -ind.avg_p)
    return f


@pytest.mark.parametrize("goal, limit", [("comfort", 2.0), ("power", 2.0), ("power", 1.2),
                                         ("comfort", 1.0)])
def test_global_optimum_vs_differential_evolution(goal, limit):
    rig = DEFAULT_RIG
    ranges = harmonic_ranges(rig)
    best = harmonic_global_optimum(rig, goal, ranges, limit)
    assert best.max_lambda <= limit * (1 + 1e-12)
    bounce = NonlinearConstraint(
        lambda x: float(band_indices(rig, x[0], x[1], ranges.f_low, ranges.f_high).max_lambda),
        -np.inf, limit)
    res = differential_evolution(_scalar(rig, ranges, goal), [ranges.k_range, ranges.c_range],
                                 constraints=(bounce,), seed=3, tol=1e-12, maxiter=300,
                                 polish=True)
    ours = best.rms_a if goal == "comfort" else -best.avg_p
    # ours is at least as good (to 1e-7) and the two agree to 1e-5
    assert ours <= res.fun + 1e-7 * abs(res.fun)
    assert abs(ours - res.fun) <= 1e-5 * abs(res.fun)


def test_local_optima_satisfy_eqs_38_39():
    rig = DEFAULT_RIG
    ranges = harmonic_ranges(rig)
    c_lo, c_hi = ranges.c_range
    for k in np.linspace(*ranges.k_range, 5):
        opt = harmonic_local_optimum(rig, k, ranges)
        for goal in ("comfort", "power"):
            f = lambda c, g=goal: float(  # noqa: E731
                (lambda i: i.rms_a if g == "comfort" else -i.avg_p)(band_indices(rig, k, c)))
            c_opt = getattr(opt, f"{goal}_c")
            res = minimize_scalar(f, bounds=(c_lo, c_hi), method="bounded",
                                  options={"xatol": 1e-9 * c_hi})
            dense = min(f(c) for c in np.linspace(c_lo, c_hi, 600))
            assert f(c_opt) <= min(res.fun, dense) + 1e-10 * abs(dense)
            if not getattr(opt, f"{goal}_on_boundary"):
                h = 1e-4 * c_opt
                d1 = (f(c_opt + h) - f(c_opt - h)) / (2 * h)
                d2 = (f(c_opt + h) - 2 * f(c_opt) + f(c_opt - h)) / h**2
                assert abs(d1) * c_opt < 1e-6 * abs(f(c_opt))     # ∂/∂c = 0
                assert d2 > 0                                       # min RMS_a / max AVG_p


def test_optimize_contract_keys():
    out = harmonic_optimize(DEFAULT_RIG, k_count=3).to_dict()
    for goal in ("comfort", "power"):
        for key in ("k", "c", "rms_a", "avg_p", "local"):
            assert key in out[goal]
        assert len(out[goal]["local"]) == 3
        for e in out[goal]["local"]:
            assert {"k", "comfort_c", "power_c"} <= set(e)


def test_ranges_defaults_and_errors():
    rig = DEFAULT_RIG
    r = harmonic_ranges(rig)
    assert r.k_range == (rig.spring_constant_low, rig.spring_constant_high)
    assert r.c_range[0] == pytest.approx(float(rig.electrical_damping(490.0)), rel=1e-14)
    assert r.c_range[1] == pytest.approx(float(rig.electrical_damping(10.0)), rel=1e-14)
    with pytest.raises(InputError, match="c-range"):
        harmonic_ranges(rig, c_range=(100.0, 1e5))
    with pytest.raises(InputError, match="k-range"):
        harmonic_ranges(rig, k_range=(5e4, 1e4))
    with pytest.raises(InputError, match="R-range"):
        harmonic_ranges(rig, R_range=(-1.0, 10.0))
    with pytest.raises(InputError, match="bounce-limit"):
        harmonic_global_optimum(rig, "power", r, bounce_limit=0.01)
