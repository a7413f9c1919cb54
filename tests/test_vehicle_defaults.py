"""Defaults follow the vehicle, not the thesis rig (issue 20, item 2): the harmonic band from
the model's modes, the damping box from what the machine realises, control damping at the
thesis' damping ratio, and every harmonic optimum says which edges and limits it lies on."""

import json
import math

import numpy as np
import pytest

from symsusp.core.rig import DEFAULT_RIG, load_rig
from symsusp.harmonic.model_optimize import MACHINE_FLOOR, model_optimize, model_ranges
from symsusp.harmonic.optimize import harmonic_optimize, harmonic_ranges
from symsusp.models import get_model

from conftest import ROOT

CAR = load_rig(ROOT / "examples/rigs/passenger_car.toml")
TRUCK = load_rig(ROOT / "examples/rigs/truck_corner.toml")


def _mode_frequencies(rig, k, c):
    """|λ|/2π (Hz) of the quarter car's eigenvalues, from M, C, K written out here (the
    inertance m' between body and wheel), by a dense eigenvalue solve."""
    m_s, m_u, m_i = rig.sprung_mass, rig.unsprung_mass, rig.inertance
    d = rig.inherent_damping + c
    M = np.array([[m_s + m_i, -m_i], [-m_i, m_u + m_i]])
    K = np.array([[k, -k], [-k, k + rig.tyre_stiffness]])
    C = np.array([[d, -d], [-d, d + rig.tyre_damping]])
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    lam = np.linalg.eigvals(A)
    return np.abs(lam[lam.imag >= 0]) / (2 * math.pi)


@pytest.mark.parametrize("rig", [CAR, TRUCK], ids=["car", "truck"])
def test_a_vehicles_band_holds_every_mode_and_its_box_is_the_machines(rig):
    car = get_model("quarter-car")
    ranges = model_ranges(car, rig)
    c_max = rig.maximum_damping
    assert ranges.c_range == pytest.approx((MACHINE_FLOOR * c_max, c_max), rel=1e-15)
    assert (ranges.band, ranges.box) == ("poles", "machine")
    low = _mode_frequencies(rig, rig.spring_constant_low, ranges.c_range[0])
    high = _mode_frequencies(rig, rig.spring_constant_high, ranges.c_range[0])
    both = np.concatenate([low, high])
    assert ranges.f_low == pytest.approx(0.5 * both.min(), rel=1e-9)
    assert ranges.f_high == pytest.approx(2.0 * both.max(), rel=1e-9)
    # the body bounce (1.2 Hz on the car) that the thesis' 2-9 Hz leaves out is inside
    assert ranges.f_low < low.min() < 2.0 if rig is CAR else ranges.f_low < low.min()


def test_the_rig_keeps_the_thesis_bench_box_and_band():
    mine = model_ranges(get_model("rig"), DEFAULT_RIG)
    assert mine == harmonic_ranges(DEFAULT_RIG)
    assert (mine.f_low, mine.f_high) == (2.0, 9.0)
    assert mine.c_range == (DEFAULT_RIG.electrical_damping(490.0),
                            DEFAULT_RIG.electrical_damping(10.0))


def test_the_thesis_comfort_optimum_says_it_is_on_the_490_ohm_edge():
    opt = harmonic_optimize(DEFAULT_RIG, k_count=2)
    assert opt.comfort.on_bounds == ("c_low",)
    assert opt.comfort.R_load == pytest.approx(490.0, rel=1e-12)


def test_an_optimum_on_an_edge_is_flagged_and_a_wider_box_does_better():
    car = get_model("quarter-car")
    wide = model_ranges(car, CAR)
    free = model_optimize(car, CAR, wide, bounce_limit=1e3, k_count=2)
    c_cap = 0.5 * free.power.c
    narrow = model_ranges(car, CAR, c_range=(wide.c_range[0], c_cap))
    capped = model_optimize(car, CAR, narrow, bounce_limit=1e3, k_count=2)
    assert "c_high" in capped.power.on_bounds and capped.power.c == pytest.approx(c_cap)
    assert capped.power.avg_p < free.power.avg_p                  # the box's answer
    assert "c_high" not in free.power.on_bounds
    assert free.to_dict()["band"] == "poles" and free.to_dict()["box"] == "machine"


def test_a_binding_bounce_limit_is_named():
    car = get_model("quarter-car")
    opt = model_optimize(car, CAR, bounce_limit=2.0, k_count=2)
    for goal in (opt.comfort, opt.power):
        assert ("bounce_limit" in goal.on_bounds) == (goal.max_lambda >= 2.0 * (1 - 1e-6))


def test_control_damping_follows_the_vehicle_at_the_thesis_damping_ratio():
    from symsusp.control.runs import control_parameters, vehicle_damping
    assert vehicle_damping(DEFAULT_RIG) == DEFAULT_RIG.electrical_damping(40.0)   # exactly

    def ratio(rig, c):
        return c / (2 * math.sqrt(rig.spring_constant * rig.equivalent_mass))

    thesis = ratio(DEFAULT_RIG, DEFAULT_RIG.electrical_damping(40.0))
    for rig in (CAR, TRUCK):
        assert ratio(rig, vehicle_damping(rig)) == pytest.approx(thesis, rel=1e-12)
        p = control_parameters(rig)
        assert p.passive_damping == p.skyhook_damping == p.maximum_damping \
            == vehicle_damping(rig)
    weak = CAR.replace(torque_constant=0.02, back_emf_constant=0.02)   # c_max too small
    assert vehicle_damping(weak) == weak.maximum_damping
    assert control_parameters(CAR, load_resistance=40.0).passive_damping == \
        CAR.electrical_damping(40.0)


def test_the_cli_states_where_its_defaults_come_from(cli):
    car = ROOT / "examples/rigs/passenger_car.toml"
    out = cli("harmonic", "--model", "quarter-car", "--rig", car, "--R-load", "40", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    modes = _mode_frequencies(CAR, CAR.spring_constant, CAR.electrical_damping(40.0))
    assert data["band"] == "poles"
    assert data["f_low"] == pytest.approx(0.5 * modes.min(), rel=1e-9)
    assert data["f_high"] == pytest.approx(2.0 * modes.max(), rel=1e-9)
    out = cli("harmonic", "--model", "quarter-car", "--rig", car, "--R-load", "40",
              "--f-low", "2")
    assert out.returncode == 2 and "--f-high is missing" in out.stderr
    out = cli("control", "--model", "quarter-car", "--rig", car, "--excitation", "bump",
              "--strategy", "passive", "--json", "--quiet")
    params = json.loads(out.stdout)["parameters"]
    assert params["damping_from"] == "damping_ratio"
    from symsusp.control.runs import vehicle_damping
    assert params["c"] == vehicle_damping(CAR)
    out = cli("optimize", "harmonic", "--model", "quarter-car", "--rig", car, "--k-count",
              "2", "--json")
    data = json.loads(out.stdout)
    assert (data["band"], data["box"]) == ("poles", "machine")
    assert isinstance(data["power"]["on_bounds"], list)
