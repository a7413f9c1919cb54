"""symsusp.reference.stochastic: the c_opt check stays meaningful where E_P is flat."""

from __future__ import annotations

import numpy as np

from symsusp.core.rig import DEFAULT_RIG
from symsusp.reference import stochastic as ref


def test_power_optimum_check_on_an_undamped_rig():
    """With c_f = 0 at low speed E_P is flat to 1e-13 near c → 0, where no search can
    locate c_opt: the check compares the power there and still passes at 1e-6."""
    rig = DEFAULT_RIG.replace(inherent_damping=0.0)
    assert ref.power_optimum_search_error(rig, np.random.default_rng(2026), 1000) < 1e-6
    assert ref.power_optimum_search_error(DEFAULT_RIG, np.random.default_rng(2026), 300) < 1e-6
