"""symsusp.control.ledger: the post-processing the rig and quarter-car runs share.

* the SMR outputs of a passive resistor's force c(R_load) ż give back that R_load, and the
  Ch. 2 current and harvested power (the damper derivation, an independent kernel);
* the closure errors of a ledger that balances are zero, and an imbalance is reported as
  the residual over the sum of magnitudes;
* both runs' summaries carry the same fields (the quarter car's adds its own).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from symsusp.control import ledger as L
from symsusp.control.vehicle import VehicleControlSummary
from symsusp.core.rig import DEFAULT_RIG
from symsusp.generated import damper as _damper


def test_machine_outputs_of_a_passive_resistor_are_the_ch2_damper(rng):
    load = rng.uniform(0.5, 500.0, 50)
    zd = rng.uniform(-1.0, 1.0, 50)
    c = DEFAULT_RIG.electrical_damping(load)
    power, r_syn = L.machine_outputs(DEFAULT_RIG, c * zd, zd)
    np.testing.assert_allclose(r_syn, load, rtol=1e-12)
    ch2 = DEFAULT_RIG.call(_damper.electrical_response, load_resistance=load, zdot=zd)
    np.testing.assert_allclose(power.current, ch2.current, rtol=1e-12)
    np.testing.assert_allclose(power.terminal_power, ch2.power, rtol=1e-12)
    ke, kf = L.motor_constants(DEFAULT_RIG)
    np.testing.assert_allclose(power.current, c * zd / kf, rtol=1e-12)
    np.testing.assert_allclose(power.back_emf, ke * zd, rtol=1e-12)


def test_zero_force_is_an_open_circuit():
    _, r_syn = L.machine_outputs(DEFAULT_RIG, np.array([0.0, 10.0]), np.array([0.3, 0.3]))
    assert r_syn[0] == np.inf and np.isfinite(r_syn[1])


def _balanced():
    return {"work_input": 10.0, "mechanical_energy_change": 1.0, "loss_a": 2.0,
            "loss_b": 3.0, "harvested": 5.0, "spent_active": 1.0, "spilled": 0.5,
            "stored_change": 3.5}


def test_close_ledger_zero_when_balanced_and_relative_residual_otherwise():
    led = L.close_ledger(_balanced(), ("loss_a", "loss_b"))
    assert led["balance_error"] == 0.0 and led["store_error"] == 0.0
    off = _balanced()
    off["work_input"] = 11.0               # 1 J unaccounted for; magnitudes sum to 23 J
    off["stored_change"] = 3.0             # 0.5 J missing from a 6.5 J store flow
    led = L.close_ledger(off, ("loss_a", "loss_b"))
    assert led["balance_error"] == pytest.approx(1.0 / 23.0, rel=1e-15)
    assert led["store_error"] == pytest.approx(0.5 / 6.5, rel=1e-15)
    quiet = {k: 0.0 for k in _balanced()}
    assert L.close_ledger(quiet, ())["balance_error"] == 0.0


def test_quarter_car_summary_extends_the_rig_summary():
    rig = [f.name for f in dataclasses.fields(L.ControlSummary)]
    car = [f.name for f in dataclasses.fields(VehicleControlSummary)]
    assert car[:len(rig)] == rig and len(car) > len(rig)
