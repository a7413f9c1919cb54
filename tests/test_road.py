"""ISO 8608 roads: classes, PSD conversion, filters, generated profiles, bad input, CLI."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from scipy.integrate import quad

from symsusp.roads import iso8608 as road
from symsusp.core.errors import InputError


def test_class_values_and_levels():
    assert road.class_roughness("A") == pytest.approx(16e-6)
    assert road.class_roughness("h") == pytest.approx(262144e-6)
    assert road.class_roughness("C", "upper") == pytest.approx(512e-6)
    assert road.class_roughness("C", "lower") == pytest.approx(128e-6)
    # consecutive classes are a factor 4 apart; the upper bound of one is the lower of the next
    for x, y in zip("ABCDEFG", "BCDEFGH"):
        assert road.class_roughness(x, "upper") == pytest.approx(road.class_roughness(y, "lower"))


@pytest.mark.parametrize("bad", ["Z", "", "AB", 3])
def test_unknown_class(bad):
    with pytest.raises(InputError, match="road class"):
        road.class_roughness(bad)


def test_unknown_level():
    with pytest.raises(InputError, match="class level"):
        road.class_roughness("A", "median")


def test_temporal_psd_conserves_variance(rng):
    """∫ G_d(n) dn over [n1, n2] equals ∫ G_d(f) df over [n1 V, n2 V] (eq. 45-46)."""
    for _ in range(20):
        V, G, w = rng.uniform(3, 40), rng.uniform(1e-6, 1e-3), rng.uniform(1.5, 3.0)
        n1, n2 = 0.02, 2.0
        spatial = quad(lambda n: road.spatial_psd(n, G, w), n1, n2, epsrel=1e-12)[0]
        temporal = quad(lambda f: road.temporal_psd(f, V, G, w), n1 * V, n2 * V,
                        epsrel=1e-12)[0]
        angular = quad(lambda om: road.temporal_psd_angular(om, V, G, w),
                       2 * np.pi * n1 * V, 2 * np.pi * n2 * V, epsrel=1e-12)[0]
        assert temporal == pytest.approx(spatial, rel=1e-10)
        assert angular == pytest.approx(spatial, rel=1e-10)


def test_w2_angular_psd_is_eq46(rng):
    V, G = 20.0, 256e-6
    om = rng.uniform(0.5, 500, 50)
    g0 = G * 0.1**2
    np.testing.assert_allclose(road.temporal_psd_angular(om, V, G), 2 * np.pi * g0 * V / om**2,
                               rtol=1e-13)


def test_tire_cutoff_is_minus_3db():
    V, W = 15.0, 0.2
    wc = road.tire_cutoff(V, W)
    assert wc / (2 * np.pi) == pytest.approx(0.4 * V / W)


def test_iso2631_wk_matches_standard_table():
    """|W_k| against ISO 2631-1 Table 3 (values ×1000, rounded to 3 digits)."""
    table = {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 6.3: 1054, 8.0: 1036, 16.0: 768,
             31.5: 405, 63.0: 186}
    num, den = road.iso2631_wk()
    assert num.size == 6 and den.size == 9
    for f, ref in table.items():
        got = abs(road.frequency_response(num, den, 2 * np.pi * f))
        assert got == pytest.approx(ref / 1000, abs=1.5e-3), f


def test_thesis_weighting_is_eq49():
    num, den = road.weighting("thesis")
    np.testing.assert_allclose(num, [546.1, 86.51])
    np.testing.assert_allclose(den, [1892, 82.17, 1])
    with pytest.raises(InputError, match="weighting"):
        road.weighting("wd")


@pytest.mark.parametrize("generator, tolerance, rate", [(road.white_noise_profile, 0.15, 1000.0),
                                                        (road.harmonic_profile, 0.05, 200.0)])
def test_generated_profile_psd_matches_target(generator, tolerance, rate):
    """Welch PSD (20 s Hann segments) of a 600 s record within the tolerance of the ISO
    target, band-averaged (3 bands/decade) over 0.05-2 cycle/m. The white-noise method
    holds the velocity over each sample, which distorts the PSD by ~(π f/f_s)²/3: it
    needs f_s ≫ 2 V cycle/m (1 kHz here); its random amplitudes leave a ~5-13 % scatter
    in the lowest bands of a 600 s record (seeds 1-5), hence 15 %."""
    for cls, kmh in (("A", 120), ("C", 50), ("D", 30)):
        V, G = kmh / 3.6, road.class_roughness(cls)
        t, y, v = generator(V, G, 600.0, rate, seed=3)
        assert road.psd_band_error(t, y, V, G) < tolerance, (cls, kmh)


def test_harmonic_profile_other_waviness_and_velocity():
    V, G, w = 10.0, 1e-4, 3.0
    t, y, v = road.harmonic_profile(V, G, 600.0, 200.0, seed=5, waviness=w)
    assert road.psd_band_error(t, y, V, G, waviness=w) < 0.05
    # velocity is the derivative of the displacement
    dy = np.gradient(y, t)
    inner = slice(10, -10)
    assert np.corrcoef(dy[inner], v[inner])[0, 1] > 0.999


def test_generation_is_seeded():
    a = road.white_noise_profile(10.0, 1e-4, 5.0, 100.0, seed=7)[1]
    b = road.white_noise_profile(10.0, 1e-4, 5.0, 100.0, seed=7)[1]
    c = road.white_noise_profile(10.0, 1e-4, 5.0, 100.0, seed=8)[1]
    assert np.array_equal(a, b) and not np.array_equal(a, c)


@pytest.mark.parametrize("kwargs, match", [
    (dict(speed=0.0), "speed"), (dict(speed=-3.0), "speed"), (dict(duration=0.0), "duration"),
    (dict(roughness=-1e-6), "road_roughness"), (dict(sample_rate=0.0), "sample_rate"),
])
def test_bad_generation_input(kwargs, match):
    args = dict(speed=10.0, roughness=1e-4, duration=5.0, sample_rate=100.0) | kwargs
    with pytest.raises(InputError, match=match):
        road.harmonic_profile(**args)


def test_bad_filter_input():
    with pytest.raises(InputError, match="footprint"):
        road.tire_cutoff(10.0, 0.0)
    with pytest.raises(InputError, match="footprint"):
        road.tire_cutoff(10.0, -0.1)
    with pytest.raises(InputError, match="waviness"):
        road.spatial_psd(0.1, 1e-4, waviness=0.0)
    with pytest.raises(InputError, match="waviness"):
        road.harmonic_profile(10.0, 1e-4, 5.0, 100.0, waviness=-1.0)


def test_cli_road_writes_csv(cli, tmp_path):
    out = tmp_path / "road.csv"
    r = cli("road", "--class", "C", "--speed-kmh", "50", "--duration", "4", "--seed", "1",
            "--out", out)
    assert r.returncode == 0, r.stderr
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["time_s", "displacement_m", "velocity_m_per_s"]
    assert len(rows) == 1 + 4000
    r2 = cli("road", "--class", "C", "--speed-kmh", "50", "--duration", "4", "--seed", "1",
             "--method", "white-noise", "--out", tmp_path / "w.csv")
    assert r2.returncode == 0, r2.stderr


@pytest.mark.parametrize("args, match", [
    (["--class", "K", "--speed-kmh", "50"], "--class"),
    (["--class", "C", "--speed-kmh", "0"], "--speed-kmh"),
    (["--class", "C", "--speed-kmh", "50", "--footprint", "0"], "--footprint"),
    (["--class", "C", "--speed-kmh", "50", "--waviness", "0"], "--waviness"),
    (["--class", "C", "--speed-kmh", "50", "--duration", "-1"], "--duration"),
    (["--class", "C", "--speed-kmh", "50", "--waviness", "2.5", "--method", "white-noise"],
     "waviness"),
])
def test_cli_road_bad_input(cli, tmp_path, args, match):
    out = tmp_path / "bad.csv"
    r = cli("road", *args, "--out", out)
    assert r.returncode == 2
    assert match in r.stderr and "Traceback" not in r.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []
