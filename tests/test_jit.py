"""The compiled back end (issue 22): the numba controller loop gives the NumPy path's runs,
the back end is chosen by SYMSUSP_BACKEND, and the random road's block evaluation equals
its cosine sum."""

import numpy as np
import pytest

from symsusp.control import runs as C
from symsusp.control.excitations import Chirp, Harmonic, RandomRoad, SpeedHump
from symsusp.core import backend as B
from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG

STIFF_RIG = DEFAULT_RIG.replace(sprung_mass=1.0, motor_inertia=0.0, gearhead_inertia=0.0,
                                screw_inertia=0.0)
EXCITATIONS = [SpeedHump(), Harmonic(frequency=6.0, duration=2.0),
               Chirp(duration=8.0, sweep_rate=1.0), RandomRoad(duration=6.0, seed=5)]
RTOL = 1e-10


def _same_ledger(a, b):
    """The energies agree to RTOL of the largest; the closure errors (rounding) both close."""
    scale = max(abs(v) for k, v in a.ledger.items() if "error" not in k)
    for key, value in a.ledger.items():
        if "error" in key:
            assert abs(value) <= 1e-9 and abs(b.ledger[key]) <= 1e-9, (a.strategy, key)
        else:
            assert abs(b.ledger[key] - value) <= RTOL * scale, (a.strategy, key)


def _runs(monkeypatch, backend, rig, excitation, params):
    monkeypatch.setenv("SYMSUSP_BACKEND", backend)
    return C.simulate_strategies(rig, list(C.STRATEGIES), [excitation], params)


@pytest.mark.parametrize("excitation", EXCITATIONS, ids=lambda e: e.name)
@pytest.mark.parametrize("rig", [DEFAULT_RIG, STIFF_RIG], ids=["thesis-rig", "stiff-rig"])
def test_the_compiled_loop_gives_the_numpy_runs(monkeypatch, rig, excitation):
    pytest.importorskip("numba")
    params = C.control_parameters(rig, initial_energy=0.5, battery_capacity=2.0)
    ref = _runs(monkeypatch, "numpy", rig, excitation, params)
    jit = _runs(monkeypatch, "numba", rig, excitation, params)
    for a, b in zip(ref, jit):
        assert a.strategy == b.strategy
        np.testing.assert_array_equal(a.modes, b.modes, err_msg=a.strategy)
        for name in ("stroke", "stroke_velocity", "acceleration", "stored_energy",
                     "terminal_power"):
            x, y = getattr(a, name), getattr(b, name)
            scale = max(np.abs(x).max(), 1e-300)
            assert np.abs(x - y).max() <= RTOL * scale, (a.strategy, name)
        _same_ledger(a, b)


def test_the_backend_follows_symsusp_backend(monkeypatch):
    monkeypatch.setenv("SYMSUSP_BACKEND", "numpy")
    assert B.backend() == "numpy"
    monkeypatch.setenv("SYMSUSP_BACKEND", "fortran")
    with pytest.raises(InputError, match="SYMSUSP_BACKEND = 'fortran' is not one of"):
        B.backend()
    monkeypatch.delenv("SYMSUSP_BACKEND")
    assert B.backend() == ("numba" if B.numba_installed() else "numpy")
    # without numba: auto falls back to NumPy, an explicit numba is refused in one line
    monkeypatch.setattr(B, "numba_installed", lambda: False)
    assert B.backend() == "numpy"
    monkeypatch.setenv("SYMSUSP_BACKEND", "numba")
    with pytest.raises(InputError, match="numba is not installed"):
        B.backend()


def _direct(road, t):
    omega, amp, phase = road._table
    arg = np.multiply.outer(t, omega) + phase
    return (np.cos(arg) @ amp, -np.sin(arg) @ (amp * omega),
            -np.cos(arg) @ (amp * omega**2))


XI = np.array([0.07, 0.33, 0.67, 0.93])


@pytest.mark.parametrize("nodes", [0.0, XI, XI[:, None] * XI[None, :]], ids=["boundaries",
                                                                         "nodes", "inner"])
def test_the_road_on_a_grid_equals_its_cosine_sum(nodes):
    """The engine's times: period boundaries n h, Gauss nodes n h + ξ_q h and the inner
    nodes n h + ξ_q ξ_p h (60 s at 10 ms)."""
    road = RandomRoad(duration=60.0, speed=25.0, seed=11)
    h = 1e-2
    n = np.arange(6001).reshape((-1,) + (1,) * np.ndim(nodes))
    t = h * n + h * np.asarray(nodes)
    omega, amp, _ = road._table
    for got, want, scale in zip(road.evaluate(t), _direct(road, t),
                                (amp.sum(), (amp * omega).sum(), (amp * omega**2).sum())):
        assert got.shape == t.shape
        # both are exact to rounding; the direct sum's own phases ω t carry ~1e-13
        assert np.abs(got - want).max() <= 1e-12 * scale


def test_times_off_a_grid_take_the_direct_sum():
    road = RandomRoad(duration=10.0)
    t = np.sort(np.random.default_rng(1).uniform(0, 10.0, 5000))
    for got, want in zip(road.evaluate(t), _direct(road, t)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())
    assert road.evaluate(3.25)[0] == pytest.approx(_direct(road, np.array([3.25]))[0][0],
                                                   abs=1e-14)


@pytest.mark.parametrize("excitation", EXCITATIONS, ids=lambda e: e.name)
def test_the_compiled_quarter_car_loop_gives_the_numpy_runs(monkeypatch, excitation):
    pytest.importorskip("numba")
    from conftest import ROOT
    from symsusp.control import vehicle as V
    from symsusp.core.rig import load_rig
    car = load_rig(ROOT / "examples/rigs/passenger_car.toml")
    params = V.vehicle_control_parameters(car, load_resistance=40.0, minimum_damping=50.0,
                                          initial_energy=5.0, battery_capacity=50.0,
                                          hybrid_weight=0.3)
    # eq. 182's negative force pumps the wheel hop: its growth is checked on the bump only
    names = [s for s in V.VEHICLE_STRATEGIES
             if s != "modified-skyhook" or excitation.name == "bump"]
    runs = {}
    for backend in ("numpy", "numba"):
        monkeypatch.setenv("SYMSUSP_BACKEND", backend)
        runs[backend] = V.simulate_strategies(car, names, [excitation], params)
    for a, b in zip(runs["numpy"], runs["numba"]):
        np.testing.assert_array_equal(a.modes, b.modes, err_msg=a.strategy)
        for name in ("body_acceleration", "suspension_travel", "dynamic_tyre_load",
                     "stored_energy"):
            x, y = getattr(a, name), getattr(b, name)
            assert np.abs(x - y).max() <= RTOL * max(np.abs(x).max(), 1e-300), \
                (a.strategy, name)
        _same_ledger(a, b)
