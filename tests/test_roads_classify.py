"""ISO 8608 classification (symsusp.roads.classify) of generated and synthetic profiles."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.roads import classify as cl
from symsusp.roads import iso8608
from symsusp.roads import profile as pr


@pytest.mark.parametrize("road_class", list("ABCDEFGH"))
def test_generated_class_roads_classify_as_their_class(road_class):
    for seed in (1, 2, 3):
        result = cl.classify(pr.generate(road_class, 1000.0, 0.05, seed))
        assert result.road_class == road_class
        assert result.roughness == pytest.approx(iso8608.class_roughness(road_class), rel=0.15)
        assert result.waviness == pytest.approx(2.0, abs=0.1)


def test_class_bounds_are_geometric():
    assert cl.class_of(31.9e-6) == "A" and cl.class_of(32.1e-6) == "B"
    assert cl.class_of(1e-9) == "A" and cl.class_of(10.0) == "H"
    for name in "BCDEFG":
        lo, hi = cl.class_bounds(name)
        assert np.sqrt(lo * hi) == pytest.approx(iso8608.class_roughness(name))
        assert cl.class_of(1.01 * lo) == name and cl.class_of(0.99 * hi) == name


@pytest.mark.parametrize("waviness", [1.5, 2.5, 3.0])
def test_waviness_recovered(waviness):
    """Other exponents: G_d(n0) and w of generated profiles (fits over two seeds)."""
    fits = [cl.classify(pr.generate(1e-4, 2000.0, 0.05, seed, waviness=waviness))
            for seed in (4, 5)]
    assert np.mean([f.waviness for f in fits]) == pytest.approx(waviness, abs=0.08)
    assert np.mean([f.roughness for f in fits]) == pytest.approx(1e-4, rel=0.1)


def test_band_average_of_exact_power_law_is_unbiased():
    """For w = 2 the band mean of n⁻² equals the value at the geometric centre."""
    n = np.arange(0.005, 3.5, 1e-6)          # bins of 1 µcycle/m: edge effects < 1e-4
    psd = 1e-4 * (n / 0.1) ** -2
    centres, values = cl.band_average(n, psd, 0.011, 2.83)
    np.testing.assert_allclose(values, 1e-4 * (centres / 0.1) ** -2, rtol=1e-4)


def test_band_limited_by_length_and_spacing():
    short = cl.classify(pr.generate("C", 200.0, 0.05, 1))
    coarse = cl.classify(pr.generate("C", 1000.0, 0.25, 1))
    assert short.band[0] > 4 / 200.0 * 0.99
    assert coarse.band[1] <= 0.25 / 0.25 * 1.0001
    assert short.road_class == coarse.road_class == "C"


def test_fixed_waviness_fit():
    result = cl.classify(pr.generate("E", 1000.0, 0.05, 7), waviness=2.0)
    assert result.waviness == 2.0 and result.road_class == "E"


def test_too_short_profile_refused():
    with pytest.raises(InputError, match="third-octave band"):
        cl.classify(pr.Profile(np.zeros(64), 0.05))


def test_classification_is_a_frozen_result_with_the_cli_keys():
    import dataclasses
    import json

    import matplotlib
    matplotlib.use("Agg")
    result = cl.classify(pr.generate("C", 800.0, 0.05, 1))
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.roughness = 0.0
    data = result.to_dict()
    assert list(data) == ["class", "roughness", "waviness", "band", "class_bounds",
                          "bands_fitted"]
    assert data["class"] == result.road_class and data["band"] == list(result.band)
    assert data["bands_fitted"] == result.band_centres.size
    json.dumps(data, allow_nan=False)
    assert result.plot().get_xscale() == "log"


def test_the_fits_known_bias_is_the_documented_one():
    """docs/roads.md: the fitted G_d(n0) reads 2.2 % low on average (log-regression over
    band averages); 100 profiles of class C, 1 km at 0.05 m."""
    truth = iso8608.class_roughness("C")
    ratios = [cl.classify(pr.generate("C", 1000.0, 0.05, seed)).roughness / truth
              for seed in range(100)]
    assert np.mean(ratios) == pytest.approx(0.978, abs=0.002)
