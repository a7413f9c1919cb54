"""Generic harmonic band indices (symsusp.harmonic.model) on both models."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from symsusp.cli import main
from symsusp.core.rig import DEFAULT_RIG, Rig
from symsusp.harmonic import model as HM
from symsusp.harmonic.analysis import harmonic_summary
from symsusp.models import get_model

CAR_FILE = Path(__file__).resolve().parent.parent / "examples" / "rigs" / "passenger_car.toml"
CAR = Rig.from_toml(CAR_FILE)


@pytest.mark.parametrize("c, k", [(120.0, 11000.0), (693.9, 25220.0), (2500.0, 70000.0)])
def test_rig_model_matches_the_thesis_closed_forms(c, k):
    rig_model = get_model("rig")
    params = rig_model.parameters(DEFAULT_RIG, electrical_damping=c, spring_constant=k)
    mine = HM.summary(rig_model, DEFAULT_RIG, params, 2.0, 9.0, 0.01)
    ref = harmonic_summary(DEFAULT_RIG, c, k, 2.0, 9.0, 0.01)
    for key in ("rms_a", "avg_p", "rms_relative_displacement", "avg_power"):
        assert getattr(mine, key) == pytest.approx(getattr(ref, key), rel=1e-11), key
    assert mine.max_lambda == pytest.approx(ref.max_lambda, rel=1e-9)
    assert mine.rms_dynamic_tyre_load is None


def test_quarter_car_bounce_is_the_band_maximum():
    car = get_model("quarter-car")
    rng = np.random.default_rng(3)
    for _ in range(5):
        params = car.parameters(CAR, electrical_damping=rng.uniform(100, 3000),
                                inertance=CAR.inertance)
        w = np.linspace(2 * np.pi * 0.5, 2 * np.pi * 20, 200001)
        dense = np.max(np.abs(car.frequency_response(car.stroke, w, **params)))
        best = HM.max_transmissibility(car, car.stroke, w[0], w[-1], **params)
        assert dense <= best * (1 + 1e-12) and best == pytest.approx(dense, rel=1e-8)


def test_cli_harmonic_quarter_car(capsys):
    code = main(["harmonic", "--model", "quarter-car", "--rig", str(CAR_FILE), "--R-load",
                 "40", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    one_dof = set(harmonic_summary(DEFAULT_RIG, 500.0).to_dict())
    assert one_dof <= set(data) and data["rms_dynamic_tyre_load"] > 0
