"""Chapter 2: the damper model against Table 2.2 and an independent numerical solve."""

from __future__ import annotations

import json

import numpy as np
import pytest

from symsusp.generated import damper as gen
from symsusp.reference.damper import solve_component_laws
from symsusp.core.rig import DEFAULT_RIG, Rig

# Thesis Table 2.2 (load resistance Ω, c_eq N·s/m, ζ_eq): the comparison target.
TABLE_2_2 = [
    (490, 304.1, 0.16), (250, 368.3, 0.19), (120, 502.0, 0.26), (100, 550.5, 0.29),
    (80, 620.6, 0.33), (60, 730.7, 0.38), (50, 813.1, 0.43), (40, 928.4, 0.49),
    (30, 1101.0, 0.58), (20, 1387.9, 0.73), (10, 1959.0, 1.03),
]


@pytest.mark.parametrize("R_load, c_eq, zeta", TABLE_2_2)
def test_table_2_2_via_cli(cli, R_load, c_eq, zeta):
    proc = cli("damper", "--R-load", R_load, "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert abs(out["c_eq"] - c_eq) <= 0.1
    assert abs(out["zeta_eq"] - zeta) <= 0.005
    assert set(out) >= {"c", "c_eq", "zeta_eq", "m_eq", "inertance", "c_max"}


def _random_rig(rng):
    return Rig(
        sprung_mass=rng.uniform(5, 60), spring_constant=rng.uniform(5e3, 1e5),
        inherent_damping=rng.uniform(0, 500), motor_inertia=rng.uniform(1e-6, 1e-4),
        torque_constant=rng.uniform(0.05, 0.5), back_emf_constant=rng.uniform(0.05, 0.5),
        internal_resistance=rng.uniform(1, 30), gearhead_inertia=rng.uniform(0, 1e-5),
        gear_ratio=rng.uniform(2, 50), gearhead_efficiency=rng.uniform(0.5, 1),
        screw_inertia=rng.uniform(0, 1e-3), screw_lead=rng.uniform(0.01, 0.1),
        screw_efficiency=rng.uniform(0.5, 1))


def test_force_current_power_match_numerical_solve(rng):
    for _ in range(60):
        rig = _random_rig(rng)
        R, zd, zdd = rng.uniform(0, 1000), rng.uniform(-1, 1), rng.uniform(-50, 50)
        E_m, current, _, _, force = solve_component_laws(rig, R, zd, zdd)
        c = rig.electrical_damping(R)
        assert c * zd + rig.inertance * zdd == pytest.approx(force, rel=1e-10, abs=1e-12)
        resp = rig.call(gen.electrical_response, load_resistance=R, zdot=zd)
        assert resp.current == pytest.approx(current, rel=1e-10, abs=1e-15)
        assert resp.back_emf == pytest.approx(E_m, rel=1e-10, abs=1e-15)
        assert resp.power == pytest.approx(current**2 * R, rel=1e-10, abs=1e-18)
        assert resp.terminal_voltage == pytest.approx(E_m - current * rig.internal_resistance,
                                                      rel=1e-10, abs=1e-12)
        assert resp.generator_efficiency == pytest.approx(
            current**2 * R / (E_m * current) if current else R / (R + rig.internal_resistance),
            rel=1e-10)


def test_inverse_load_resistance_round_trips(rng):
    rig = DEFAULT_RIG
    R = rng.uniform(0, 2000, 200)
    c = rig.electrical_damping(R)
    np.testing.assert_allclose(rig.load_resistance(c), R, rtol=1e-11, atol=1e-9)
    assert rig.electrical_damping(0.0) == pytest.approx(rig.maximum_damping, rel=1e-14)


def test_harvesting_coefficient_is_power_over_velocity_squared(rng):
    rig = DEFAULT_RIG
    R = rng.uniform(0.5, 2000, 100)
    zd = rng.uniform(-1, 1, 100)
    c = rig.electrical_damping(R)
    power = rig.call(gen.electrical_response, load_resistance=R, zdot=zd).power
    # k_e = k_t in Table 2.1, so c_h(c) from eq. 30 must equal I² R_load / ż².
    np.testing.assert_allclose(rig.harvesting_coefficient(c) * zd**2, power, rtol=1e-11)


def test_unrealisable_damping_is_refused():
    from symsusp.core.errors import InputError
    with pytest.raises(InputError, match="electrical_damping"):
        DEFAULT_RIG.load_resistance(DEFAULT_RIG.maximum_damping * 1.01)
