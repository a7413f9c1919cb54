"""symsusp.reference.harmonic results: frozen, JSON-ready, internally consistent."""

from __future__ import annotations

import json

import numpy as np
import pytest

from symsusp.core.rig import DEFAULT_RIG
from symsusp.reference import harmonic as ref


def test_phasor_response_is_a_json_ready_result():
    m, mi, k, c_eq = ref.plant(DEFAULT_RIG, DEFAULT_RIG.spring_constant, 500.0)
    w = np.array([5.0, 30.0, 60.0])
    r = ref.frequency_response(m, mi, k, c_eq, w)
    np.testing.assert_allclose(r.stroke, r.displacement - 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.stroke_velocity, 1j * w * r.stroke, rtol=1e-15)
    # Newton: m ẍ = −(k + iω c_eq)(x − y) − m'(ẍ − ÿ) with y = 1, ÿ = −ω²
    lhs = m * r.acceleration
    rhs = -(k + 1j * w * c_eq) * r.stroke - mi * (r.acceleration + w**2)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-12)
    data = json.loads(json.dumps(r.to_dict()))
    assert list(data) == ["omega", "displacement", "stroke", "acceleration", "stroke_velocity"]
    assert data["stroke"]["imag"][1] == pytest.approx(float(r.stroke[1].imag), rel=1e-15)


def test_band_and_cycle_results_have_named_fields():
    m, mi, k, c_eq = ref.plant(DEFAULT_RIG, DEFAULT_RIG.spring_constant, 500.0)
    q = ref.band_indices_quad(m, mi, k, c_eq, 400.0, 4 * np.pi, 18 * np.pi)
    assert list(q.to_dict()) == ["mean_a2", "avg_p", "mean_lambda2", "max_lambda"]
    assert q.max_lambda**2 >= q.mean_lambda2 > 0
    e = ref.cycle_energies_ivp(m, mi, k, 500.0, c_eq - 500.0, 2 * np.pi * 5.0, 0.01)
    assert e.input_work == pytest.approx(e.electrical + e.viscous, rel=1e-9)
    assert e.closure < 1e-11
