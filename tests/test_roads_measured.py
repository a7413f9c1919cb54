"""The rig on a measured road (symsusp.roads.measured): the paths against each other."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.core.rig import load_rig
from symsusp.roads import iso8608, measured
from symsusp.roads import profile as pr
from symsusp.stochastic.analysis import Road, metrics


@pytest.fixture(scope="module")
def setting():
    rig = load_rig()
    return rig, rig.spring_constant, 1000.0, 50 / 3.6


@pytest.fixture(scope="module")
def wide_profile():
    return pr.generate("C", 3000.0, 0.05, 1, spatial_band=(0.005, 10.0))


def test_frequency_response_matches_generated_closed_form(setting, rng):
    """The state-space response used for the measured PSD against the generated spectrum."""
    from symsusp.generated import stochastic as gen
    rig, k, c, speed = setting
    omega = rng.uniform(1.0, 500.0, 30)
    h = measured.frequency_response(rig, k, c, speed, 0.1, omega)
    co = gen.velocity_spectrum_coefficients(
        spring_constant=k, electrical_damping=c, sprung_mass=rig.sprung_mass,
        inherent_damping=rig.inherent_damping, inertance=rig.inertance, speed=speed,
        footprint=0.1)
    den = np.array([co.C_0, co.C_1, co.C_2, co.C_3], dtype=float)
    num = np.array([getattr(co, name) for name in co._fields if name.startswith("D_")],
                   dtype=float)
    ref = np.abs(iso8608.frequency_response(num, den, omega))
    np.testing.assert_allclose(np.abs(h[1]), ref, rtol=1e-10)


def test_fitted_spectrum_in_band_equals_closed_form_quadrature(setting, wide_profile):
    """The bin sum of the fitted spectrum against the closed form restricted to the band
    by quadrature of the same response (different discretisation, same integral)."""
    from scipy.integrate import quad
    rig, k, c, speed = setting
    g = measured.fitted_roughness(wide_profile)
    band = measured.measured_psd(rig, wide_profile, speed, k, c, roughness=g)
    n_hi = 0.5 / wide_profile.spacing

    def integrand(n):
        h = measured.frequency_response(rig, k, c, speed, 0.1, [2 * np.pi * speed * n])
        return abs(h[1, 0]) ** 2 * (2 * np.pi * speed * n) ** 2 * iso8608.spatial_psd(n, g)

    edges = np.geomspace(1e-4, n_hi, 60)
    ref = sum(quad(integrand, a, b, epsrel=1e-10)[0] for a, b in zip(edges[:-1], edges[1:]))
    assert band.E_zdot2 == pytest.approx(ref, rel=0.01)


def test_paths_agree(setting, wide_profile):
    rig, k, c, speed = setting
    result = measured.compare(rig, wide_profile, speed, k, c)
    closed, fitted, psd, td = (result.closed_form, result.fitted_in_band, result.measured_psd,
                               result.time_domain)
    for key in measured.METRICS:
        assert getattr(psd, key) == pytest.approx(getattr(fitted, key), rel=0.03), key
        # the time domain holds the road velocity over each 0.05 m sample
        assert getattr(td, key) == pytest.approx(getattr(psd, key), rel=0.05), key
        assert getattr(closed, key) >= getattr(fitted, key) * 0.99, key
    # the closed form equals the generated kernels on the fitted roughness
    m = metrics(rig, Road(closed.roughness, speed), k, c)
    assert closed.E_P == pytest.approx(float(m.E_P), rel=1e-12)
    assert closed.roughness == pytest.approx(iso8608.class_roughness("C"), rel=0.15)


def test_short_profile_refused(setting):
    from symsusp.core.errors import InputError
    rig, k, c, speed = setting
    with pytest.raises(InputError, match="profile length"):
        measured.time_domain(rig, pr.generate("C", 50.0, 0.05, 1), speed, k, c)


def test_quarter_car_paths_agree(wide_profile):
    """Point-contact quarter car: the tyre band-limits the response, so even the closed
    form (spectrum to n → ∞) agrees with the in-band sum, and all four paths agree."""
    from pathlib import Path
    rig = load_rig(Path(__file__).resolve().parent.parent / "examples/rigs/passenger_car.toml")
    c = float(rig.electrical_damping(40.0))
    result = measured.compare(rig, wide_profile, 50 / 3.6, rig.spring_constant, c,
                              model="quarter-car")
    for key in measured.METRICS:
        closed = getattr(result.closed_form, key)
        assert getattr(result.fitted_in_band, key) == pytest.approx(closed, rel=1e-3), key
        assert getattr(result.measured_psd, key) == pytest.approx(closed, rel=0.03), key
        assert getattr(result.time_domain, key) == pytest.approx(closed, rel=0.03), key


def test_control_engine_passive_matches_time_domain(setting):
    """The control engine's passive strategy over the footprint-filtered profile (cubic
    spline, its own integrator) against the lfilter simulation of the raw profile."""
    rig, k, _, speed = setting
    profile = pr.generate("C", 150.0, 0.02, 1, spatial_band=(0.005, 6.0))
    c = float(rig.electrical_damping(40.0))
    control = measured.control_strategies(rig, profile, speed, ("passive",), 40.0)
    td = measured.time_domain(rig, profile, speed, k, c, settle=0.0)
    assert control["passive"].mean_power == pytest.approx(td.E_P, rel=0.05)
    assert control["passive"].energy_consumed == 0.0



def test_results_are_frozen_with_the_cli_keys(setting, frozen_result):
    import matplotlib
    matplotlib.use("Agg")
    rig, k, c, speed = setting
    profile = pr.generate("C", 400.0, 0.05, 2)
    result = measured.compare(rig, profile, speed, k, c)
    data = frozen_result(result, ["closed_form", "fitted_in_band", "measured_psd",
                                  "time_domain"])
    assert list(data["closed_form"]) == list(measured.METRICS) + ["roughness"]
    for path in ("fitted_in_band", "measured_psd", "time_domain"):
        assert list(data[path]) == list(measured.METRICS), path
        assert data[path]["E_P"] == getattr(result, path).E_P
    assert isinstance(result.closed_form, measured.ClosedFormMetrics)
    assert result.plot() is not None
    control = measured.control_strategies(rig, profile, speed, ("passive", "skyhook-active"),
                                          40.0, duration=0.5)
    assert control.strategies == ("passive", "skyhook-active")
    data = frozen_result(control, ["passive", "skyhook-active"])
    assert list(data["passive"]) == ["mean_power", "rms_acceleration", "energy_generated",
                                     "energy_consumed", "duration"]
    assert data["passive"]["duration"] == control["passive"].duration == 0.5
    with pytest.raises(KeyError):
        control["groundhook"]
