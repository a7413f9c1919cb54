"""The Ch. 3 design chart and optima of the quarter car (symsusp.harmonic.model_chart,
symsusp.harmonic.model_optimize, symsusp.harmonic.model band indices).

Independent methods: adaptive quadrature (scipy quad) of |H|² with H from Newton's law
written out by hand (symsusp.reference.quarter_car), a dense frequency sweep of the same
direct solve, bounded Brent search, the rig's own Ch. 3 optimiser, and dense searches
over the design box.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from symsusp.cli import main
from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG, Rig
from symsusp.harmonic import model as HM
from symsusp.harmonic.model_chart import design_chart
from symsusp.harmonic.model_optimize import (model_global_optimum, model_local_optimum,
                                             model_optimize)
from symsusp.harmonic.optimize import harmonic_optimize, harmonic_ranges
from symsusp.models import get_model
from symsusp.reference.quarter_car import frequency_responses, newton_matrices
from symsusp.stochastic.quarter_car import static_tyre_load

CAR_FILE = Path(__file__).resolve().parent.parent / "examples" / "rigs" / "passenger_car.toml"
CAR = Rig.from_toml(CAR_FILE)
QC = get_model("quarter-car")
RANGES = harmonic_ranges(CAR)                       # 2-9 Hz, k_low..k_high, c(490..10 Ω)
#: the wheel keeps contact at Y = 10 mm: max |(x_u − y)/Y| ≤ static deflection / Y
TYRE_LIMIT = static_tyre_load(CAR) / CAR.tyre_stiffness / 0.01


def _vehicles(rng, n):
    """``n`` random cars around the example (masses, spring, tyre, inertance, band)."""
    out = []
    for _ in range(n):
        rig = CAR.replace(sprung_mass=rng.uniform(200, 600), unsprung_mass=rng.uniform(20, 70),
                          tyre_stiffness=rng.uniform(1.2e5, 3.5e5),
                          tyre_damping=rng.choice([0.0, rng.uniform(10, 300)]),
                          screw_inertia=rng.uniform(0, 3e-4))
        k = rng.uniform(*rig_k(rig))
        c = rng.uniform(0.02, 1.0) * rig.maximum_damping
        band = (rng.uniform(0.3, 3.0), rng.uniform(6.0, 25.0))
        out.append((rig, k, c, band))
    return out


def rig_k(rig):
    return rig.spring_constant_low, rig.spring_constant_high


def _quad_mean(p, response, w1, w2, velocity=False):
    """Band mean of |H|² by adaptive quadrature of the hand-built direct solve."""
    def f(w):
        h = getattr(frequency_responses(p, w), response)
        return abs(1j * w * h if velocity else h) ** 2
    peaks = [w for w in np.sqrt(np.abs(np.linalg.eigvals(
        np.linalg.solve(newton_matrices(p)[0], newton_matrices(p)[2])))) if w1 < w < w2]
    value, _ = integrate.quad(f, w1, w2, epsabs=0.0, epsrel=1e-13, limit=400,
                              points=peaks or None)
    return value / (w2 - w1)


def _plain(p):
    return {k: float(v) for k, v in p.items()}


def test_band_indices_match_quadrature_of_newtons_law():
    rng = np.random.default_rng(20261216)
    worst = 0.0
    for rig, k, c, (f1, f2) in _vehicles(rng, 6):
        ind = HM.band_indices(QC, rig, k, c, f1, f2)
        p = _plain(HM.design_parameters(QC, rig, k, c))
        w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
        c_h = float(rig.harvesting_coefficient(c))
        pairs = [(float(ind.rms_a), math.sqrt(_quad_mean(p, "body_acceleration", w1, w2))),
                 (float(ind.avg_p),
                  0.5 * c_h * _quad_mean(p, "suspension_travel", w1, w2, velocity=True)),
                 (float(ind.rms_lambda), math.sqrt(_quad_mean(p, "suspension_travel", w1, w2))),
                 (float(ind.rms_tyre_deflection),
                  math.sqrt(_quad_mean(p, "tyre_deflection", w1, w2)))]
        worst = max(worst, *(abs(mine / ref - 1) for mine, ref in pairs))
    assert worst < 1e-10


def test_band_indices_broadcast_over_the_design_grid():
    k = np.array([12000.0, 30000.0, 55000.0])[:, None]
    c = np.array([100.0, 800.0, 1700.0])[None, :]
    grid = HM.band_indices(QC, CAR, k, c, 2.0, 9.0)
    assert grid.rms_a.shape == grid.max_tyre_deflection.shape == (3, 3)
    one = HM.band_indices(QC, CAR, 30000.0, 1700.0, 2.0, 9.0)
    for name in ("rms_a", "avg_p", "rms_lambda", "max_lambda", "rms_tyre_deflection",
                 "max_tyre_deflection"):
        assert getattr(grid, name)[1, 2] == pytest.approx(float(getattr(one, name)),
                                                          rel=1e-13), name


@pytest.mark.parametrize("response", ["suspension_travel", "tyre_deflection"])
def test_band_maximum_matches_a_dense_sweep_and_brent(response):
    rng = np.random.default_rng(7 if response == "suspension_travel" else 8)
    for rig, k, c, (f1, f2) in _vehicles(rng, 6):
        p = HM.design_parameters(QC, rig, k, c)
        w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
        exact = float(HM.band_maximum(QC, response, w1, w2, **p))
        M, C, K, Ky, Cy = newton_matrices(_plain(p))
        w = np.linspace(w1, w2, 40001)
        dyn = -(w[:, None, None] ** 2) * M + 1j * w[:, None, None] * C + K
        X = np.linalg.solve(dyn, (Ky + 1j * w[:, None] * Cy)[..., None])[..., 0]
        h = X[:, 0] - X[:, 1] if response == "suspension_travel" else X[:, 1] - 1
        dense = float(np.max(np.abs(h)))
        brent = HM.max_transmissibility(QC, response, w1, w2, **p)
        assert dense <= exact * (1 + 1e-12)
        assert exact == pytest.approx(brent, rel=1e-9)
        assert exact == pytest.approx(dense, rel=1e-6)
        peaks = HM.band_peaks(QC, response, w1, w2, **p)
        assert np.nanmax(peaks) == pytest.approx(exact, rel=1e-12)


def test_the_generic_optimiser_on_the_rig_model_gives_the_rigs_optimum():
    mine = model_optimize(get_model("rig"), DEFAULT_RIG, k_count=3)
    ref = harmonic_optimize(DEFAULT_RIG, k_count=3)
    assert mine.comfort.rms_a <= ref.comfort.rms_a * (1 + 1e-12)
    assert mine.comfort.rms_a == pytest.approx(ref.comfort.rms_a, rel=1e-7)
    assert mine.power.avg_p >= ref.power.avg_p * (1 - 1e-12)
    assert mine.power.avg_p == pytest.approx(ref.power.avg_p, rel=1e-7)
    for a, b in zip(mine.comfort.local + mine.power.local, ref.comfort.local + ref.power.local):
        assert a.c == pytest.approx(b.c, rel=1e-6)
        assert a.on_boundary == b.on_boundary
    assert mine.comfort.rms_tyre_deflection is None
    assert set(ref.to_dict()) <= set(mine.to_dict())


@pytest.fixture(scope="module")
def dense():
    """Every index over a 161 × 161 grid of the design box."""
    k = np.linspace(*RANGES.k_range, 161)
    c = np.linspace(*RANGES.c_range, 161)
    return HM.band_indices(QC, CAR, k[:, None], c[None, :], RANGES.f_low, RANGES.f_high)


@pytest.mark.parametrize("tyre_limit", [None, TYRE_LIMIT])
def test_the_global_optima_beat_a_dense_search(dense, tyre_limit):
    # the optimum is at least as good as every feasible design of the dense grid, and in
    # the same region (within 1 %: a grid point next to a limit is off the optimum)
    ok = dense.max_lambda <= 2.0
    if tyre_limit is not None:
        ok &= dense.max_tyre_deflection <= tyre_limit
    assert ok.any() and not ok.all()
    for goal in ("comfort", "power"):
        best = model_global_optimum(QC, CAR, goal, RANGES, 2.0, tyre_limit, grid=61)
        again = HM.band_indices(QC, CAR, best.k, best.c, RANGES.f_low, RANGES.f_high)
        assert float(again.max_lambda) <= 2.0
        if tyre_limit is not None:
            assert float(again.max_tyre_deflection) <= tyre_limit
        if goal == "comfort":
            searched = float(np.min(dense.rms_a[ok]))
            assert best.rms_a <= searched and best.rms_a == pytest.approx(searched, rel=1e-2)
        else:
            searched = float(np.max(dense.avg_p[ok]))
            assert best.avg_p >= searched and best.avg_p == pytest.approx(searched, rel=1e-2)


def test_the_global_optimum_does_not_depend_on_the_first_grid():
    # on the road-holding limit the power objective is nearly flat: the zoom search alone
    # lands on different designs for different first grids; the polish does not
    values = [model_global_optimum(QC, CAR, "power", RANGES, 2.0, TYRE_LIMIT, grid=g).avg_p
              for g in (41, 61, 101)]
    assert max(values) == pytest.approx(min(values), rel=1e-9)


def test_local_optima_beat_a_dense_damping_sweep():
    c = np.linspace(*RANGES.c_range, 4001)
    for k in (RANGES.k_range[0], 35000.0, RANGES.k_range[1]):
        opt = model_local_optimum(QC, CAR, k, RANGES)
        sweep = HM.band_indices(QC, CAR, k, c, RANGES.f_low, RANGES.f_high)
        assert opt.comfort_rms_a <= np.min(sweep.rms_a) * (1 + 1e-12)
        assert opt.power_avg_p >= np.max(sweep.avg_p) * (1 - 1e-12)
        assert RANGES.c_range[0] <= opt.power_c <= RANGES.c_range[1]


def test_chart_fields_optima_and_figure(tmp_path):
    chart = design_chart(QC, CAR, RANGES, 2.0, TYRE_LIMIT, lines=3, line_step=2, grid=31)
    assert chart.rms_a.shape == (5, 5) and list(chart.k_lines) == [0, 2, 4]
    for name in ("rms_a", "avg_p", "max_lambda", "rms_tyre_deflection"):
        n = chart.normalised(name)
        assert n.min() == 0.0 and n.max() == 1.0
    assert chart.scale("rms_a", chart.rms_a.max()) == 1.0
    w1, w2 = 2 * math.pi * chart.f_low, 2 * math.pi * chart.f_high
    for i, j in ((0, 4), (3, 1)):            # chart values against quadrature
        p = _plain(HM.design_parameters(QC, CAR, chart.k[i], chart.c[j]))
        c_h = float(CAR.harvesting_coefficient(chart.c[j]))
        assert chart.rms_a[i, j] == pytest.approx(
            math.sqrt(_quad_mean(p, "body_acceleration", w1, w2)), rel=1e-10)
        assert chart.avg_p[i, j] == pytest.approx(
            0.5 * c_h * _quad_mean(p, "suspension_travel", w1, w2, velocity=True), rel=1e-10)
        assert chart.rms_tyre_deflection[i, j] == pytest.approx(
            math.sqrt(_quad_mean(p, "tyre_deflection", w1, w2)), rel=1e-10)
    np.testing.assert_array_equal(
        chart.feasible, (chart.max_lambda <= 2.0) & (chart.max_tyre_deflection <= TYRE_LIMIT))
    assert [e.k for e in chart.optimum.comfort.local] == pytest.approx(chart.k[chart.k_lines])
    assert chart.local_power.avg_p == pytest.approx(
        [e.avg_p for e in chart.optimum.power.local], rel=1e-12)
    data = json.loads(json.dumps(chart.to_dict()))
    assert data["optimum"]["tyre_deflection_limit"] == pytest.approx(TYRE_LIMIT)
    assert len(data["rms_tyre_deflection"]) == 5
    assert chart.plot(path=tmp_path / "chart.svg").stat().st_size > 0
    with pytest.raises(InputError, match="index"):
        chart.normalised("E_P")


def test_rig_model_chart_has_no_road_holding_panel(tmp_path):
    chart = design_chart(get_model("rig"), DEFAULT_RIG, lines=2, line_step=2, grid=21)
    assert chart.rms_tyre_deflection is None and chart.optimum.comfort.max_tyre_deflection is None
    assert chart.plot(path=tmp_path / "rig.svg").exists()
    with pytest.raises(InputError, match="tyre"):
        model_optimize(get_model("rig"), DEFAULT_RIG, tyre_limit=2.0)


def test_cli_optimize_harmonic_quarter_car_keys(capsys):
    code = main(["optimize", "harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE),
                 "--k-count", "2", "--tyre-limit", f"{TYRE_LIMIT}", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    one_dof = harmonic_optimize(DEFAULT_RIG, k_count=2).to_dict()
    assert set(one_dof) <= set(data) and data["model"] == "quarter_car"
    for goal in ("comfort", "power"):
        assert set(one_dof[goal]) <= set(data[goal])
        assert set(one_dof[goal]["local"][0]) == set(data[goal]["local"][0])
        assert data[goal]["max_lambda"] <= 2.0
        assert data[goal]["max_tyre_deflection"] <= TYRE_LIMIT


def test_cli_chart_harmonic_quarter_car(tmp_path, capsys):
    out_file = tmp_path / "qc.svg"
    code = main(["chart", "harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE),
                 "--out", str(out_file), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert json.loads(out)["out"] == str(out_file) and out_file.stat().st_size > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["qc.svg"]


@pytest.mark.parametrize("argv, flag", [
    (["optimize", "harmonic", "--tyre-limit", "2"], "--tyre-limit"),
    (["optimize", "harmonic", "--model", "quarter-car"], "--rig"),
    (["optimize", "harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE),
      "--tyre-limit", "0.01"], "--tyre-limit"),
    (["optimize", "harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE),
      "--tyre-limit", "-1"], "--tyre-limit"),
    (["chart", "harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE), "--figure", "2.8",
      "--out", "never.svg"], "--figure"),
    (["optimize", "harmonic", "--model", "truck"], "--model"),
])
def test_cli_bad_input_is_one_line_naming_the_flag(argv, flag, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and flag in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())
