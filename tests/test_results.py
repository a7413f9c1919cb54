"""Analysis results are frozen dataclasses: named fields, ``to_dict()`` with plain
JSON-ready data (the keys the CLI prints), ``plot(ax=None)`` where a figure fits."""

from __future__ import annotations

import numpy as np

from symsusp.core.rig import DEFAULT_RIG


def test_harmonic_results(frozen_result):
    from symsusp.harmonic.analysis import harmonic_summary
    from symsusp.harmonic.optimize import harmonic_local_optimum, harmonic_optimize
    c = float(DEFAULT_RIG.electrical_damping(40.0))
    s = harmonic_summary(DEFAULT_RIG, c)
    frozen_result(s, ["k", "c", "R_load", "f_low", "f_high", "amplitude", "rms_a", "avg_p",
                      "rms_acceleration", "avg_power", "rms_relative_displacement", "max_lambda"])
    local = harmonic_local_optimum(DEFAULT_RIG, DEFAULT_RIG.spring_constant)
    assert frozen_result(local)["power_c"] == local.power_c
    opt = harmonic_optimize(DEFAULT_RIG, k_count=2)
    data = frozen_result(opt, ["comfort", "power", "bounce_limit", "k_range", "c_range", "f_low",
                               "f_high"])
    assert list(data["comfort"]) == ["k", "c", "R_load", "rms_a", "avg_p", "max_lambda",
                                     "on_bounds", "local"]
    assert data["comfort"]["on_bounds"] == ["c_low"]        # the thesis' 490 Ω optimum
    assert len(data["power"]["local"]) == 2 and data["power"]["local"][0]["rms_a"] is None


def test_stochastic_results(frozen_result):
    import matplotlib
    matplotlib.use("Agg")
    from symsusp.stochastic import analysis as st
    road = st.situation("city").road()
    s = st.summary(DEFAULT_RIG, road, 25220.0, 500.0)
    frozen_result(s, ["rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement", "c_opt",
                      "R_load_opt", "E_P_max"])
    opt = st.optimize(DEFAULT_RIG, road, n_k=11, n_c=21)
    data = frozen_result(opt, ["comfort", "power", "pareto", "k_range", "c_range"])
    assert list(data["pareto"][0]) == ["k", "c", "rms_a", "E_P"]
    assert opt.plot() is not None


def test_control_results(frozen_result):
    from symsusp.control import runs as C
    from symsusp.control.excitations import SpeedHump
    params = C.control_parameters(DEFAULT_RIG)
    (r,) = C.simulate_strategies(DEFAULT_RIG, ["passive"], [SpeedHump(duration=0.3)], params)
    data = frozen_result(r.metrics)
    assert {"peak_acceleration", "rms_acceleration", "energy_generated", "ledger"} <= set(data)
    assert len(data["peak_acceleration"]) == 3
    resp = C.frequency_response(DEFAULT_RIG, ["passive"], params,
                                frequencies=np.array([3.0, 6.0]), duration=3.0)
    data = frozen_result(resp, ["strategies", "frequencies", "transmissibility",
                                "rms_transmissibility", "peak"])       # members left out
    assert np.shape(data["transmissibility"]) == (1, 2) and len(resp.results) == 2
    assert resp.plot() is not None


def test_nonlinear_results(frozen_result):
    from symsusp.nonlinear import duffing as D
    from symsusp.nonlinear import piecewise as P
    s = P.summary(P.PiecewiseRig(DEFAULT_RIG), 2, 10, points=201)
    data = frozen_result(s, ["method", "linear", "nonlinear", "curves"])
    assert list(data["nonlinear"]["up"]) == ["f_peak", "f_low", "f_high", "f_jump"]
    assert len(data["curves"]["f"]) == 201
    assert s.plot() is not None
    t, _, ydd = P.city_road(duration=0.5, seed=2)
    road = P.road_response(P.PiecewiseRig(DEFAULT_RIG), t, ydd)
    data = frozen_result(road, ["time", "linear", "piecewise"])
    assert list(data["piecewise"]) == ["stroke", "acceleration", "power"]
    assert road.plot(quantity="power") is not None
    curve = D.mms_curve(D.DuffingParameters(), points=50)
    assert list(frozen_result(curve)) == ["a", "sigma", "gamma", "stable"]
    assert curve.plot(quantity="gamma") is not None
    r = D.power_comparison(DEFAULT_RIG, 0.3, 490.0, 0.004, 4.5)
    frozen_result(r, ["spring", "inductor", "spring_formula", "inductor_formula", "amplitude",
                      "k_N", "converged"])
