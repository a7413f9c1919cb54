"""``import symsusp``: the notebook facade (issue 20, item 3) and ``Result.to_pandas``."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import symsusp
from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic import analysis as st
from symsusp.stochastic import quarter_car


def test_import_symsusp_loads_only_the_standard_library():
    code = ("import sys, symsusp; heavy = [m for m in ('numpy', 'scipy', 'matplotlib') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_facade_names_resolve_and_unknown_names_fail():
    for name in symsusp._EXPORTS:
        assert getattr(symsusp, name) is not None
        assert name in dir(symsusp)
    assert symsusp.DEFAULT_RIG is DEFAULT_RIG
    with pytest.raises(AttributeError, match="no attribute 'stochastic_metric'"):
        symsusp.stochastic_metric


def test_the_docstring_example_runs_and_agrees_with_the_quarter_car_module():
    car = symsusp.load_rig("examples/rigs/passenger_car.toml")
    model = symsusp.load_model("quarter-car")
    road = symsusp.Road.from_class("C", 80 / 3.6, footprint=0.0)
    m = symsusp.stochastic_metrics(model, road=road, rig=car, electrical_damping=1500.0)
    shipped = quarter_car.metrics(car, road, car.spring_constant, 1500.0, weighting="none")
    data = m.to_dict()
    assert data["rms_body_acceleration"] == pytest.approx(shipped.rms_body_acceleration,
                                                          rel=1e-12)
    assert data["E_P"] == pytest.approx(shipped.E_P, rel=1e-12)
    assert data["c_opt"] == pytest.approx(shipped.c_opt, rel=1e-12)
    frame = m.to_pandas()
    assert len(frame) == 1 and frame["E_P"].iloc[0] == data["E_P"]
    assert "rms_suspension_travel" in frame.columns and "weighted" not in frame.columns


def test_load_model_takes_names_files_and_models():
    model = symsusp.load_model("rig")
    assert symsusp.load_model(model) is model
    with pytest.raises(symsusp.InputError, match="model = 'half-car'"):
        symsusp.load_model("half-car")


def test_to_pandas_gives_one_row_per_design_point():
    road = st.Road.from_class("C", 50 / 3.6)
    k = np.array([20000.0, 25220.0, 30000.0])
    c = np.array([100.0, 300.0, 900.0])
    result = st.metrics(DEFAULT_RIG, road, k, c)
    frame = result.to_pandas()
    assert len(frame) == 3
    for key, values in result.to_dict().items():
        if isinstance(values, list):
            assert np.allclose(frame[key].to_numpy(), values, rtol=0, atol=0)
