"""Figures of Ch. 4 (symsusp.plotting.stochastic): what they return."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy import optimize

from symsusp.core.rig import DEFAULT_RIG
from symsusp.stochastic import analysis as st


def test_local_optimisation_returns_the_marked_optima(tmp_path):
    """Fig. 4.2 returns a frozen result: the springs drawn and, at each, the c that
    maximises E_P (checked by a bounded scalar search on the closed form)."""
    from symsusp.plotting.stochastic import LocalPowerOptima, local_optimisation
    city = st.SITUATIONS["city"]
    road = city.road()
    result = local_optimisation(DEFAULT_RIG, city, road, tmp_path / "fig.svg", n_springs=4)
    assert isinstance(result, LocalPowerOptima) and (tmp_path / "fig.svg").stat().st_size
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.optimal_damping = None
    assert list(result.to_dict()) == ["spring_constants", "optimal_damping"]
    assert result.spring_constants.shape == result.optimal_damping.shape == (2,)
    for k, c in zip(result.spring_constants, result.optimal_damping):
        best = optimize.minimize_scalar(
            lambda x: -float(st.expected_power(DEFAULT_RIG, road, k, np.exp(x))),
            bounds=(np.log(10.0), np.log(DEFAULT_RIG.maximum_damping)), method="bounded",
            options={"xatol": 1e-10})
        assert c == pytest.approx(np.exp(best.x), rel=1e-6)
