"""The Python API refuses what it cannot compute (issue 21, item 2): one InputError naming
the parameter, never a NaN or an impossible number returned.

Each case is a call a user made; the match is the start of the one-line message. The
kernels' own NaN check (``symsusp.core.kernel_support``) is exercised through the public
functions that reach a kernel without a check of their own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from symsusp.core.errors import InputError
from symsusp.core.kernel_support import nan_as_poison
from symsusp.core.rig import DEFAULT_RIG as RIG
from symsusp.generated import damper as _damper
from symsusp.harmonic import analysis as harmonic
from symsusp.roads import iso8608
from symsusp.stochastic import analysis as stochastic

ROAD = stochastic.Road.from_class("C", 10.0)
NAN = math.nan
C_MAX = RIG.maximum_damping

CASES = [
    ("metrics-negative-c", lambda: stochastic.metrics(RIG, ROAD, 25220, -100),
     "electrical_damping = -100 is outside the allowed range [0,"),
    ("metrics-c-above-c-max", lambda: stochastic.metrics(RIG, ROAD, 25220, 10 * C_MAX),
     "electrical_damping = "),
    ("metrics-nan-array", lambda: stochastic.metrics(RIG, ROAD, np.array([25220, NAN]), 100),
     "spring_constant = nan must be a finite number"),
    ("metrics-complex", lambda: stochastic.metrics(RIG, ROAD, 25220 + 1j, 100),
     "spring_constant = (25220+1j) is not a real number"),
    ("power-optimum-negative-k", lambda: stochastic.power_optimal_damping(RIG, ROAD, -5),
     "spring_constant = -5 is outside the allowed range (0, inf)"),
    ("expected-power-nan", lambda: stochastic.expected_power(RIG, ROAD, 25220, NAN),
     "electrical_damping = nan must be a number"),
    ("comfort-optimum-nan", lambda: stochastic.comfort_optimal_damping(RIG, ROAD, NAN),
     "spring_constant = nan must be a number"),
    ("load-resistance-for-nan", lambda: stochastic.load_resistance_for(RIG, NAN),
     "electrical_damping = nan must be a finite number"),
    ("grid-2d-axis", lambda: stochastic.grid_metrics(RIG, ROAD, np.full((2, 2), 25e3),
                                                     np.full(3, 100.0)),
     "spring_constants = an array of shape (2, 2) is not a grid axis"),
    ("grid-c-above-c-max", lambda: stochastic.grid_metrics(RIG, ROAD, [25e3],
                                                           [100.0, 2 * C_MAX]),
     "electrical_damping = "),
    ("harvesting-coefficient-nan", lambda: RIG.harvesting_coefficient(NAN),
     "electrical_damping = nan must be a number"),
    ("rig-replace-typo", lambda: RIG.replace(gear_ratoi=20),
     "Rig.replace: unknown key 'gear_ratoi' (did you mean 'gear_ratio'?)"),
    ("rig-call-typo", lambda: RIG.call(_damper.maximum_damping, gear_ratoi=20),
     "gear_ratoi is not an argument of maximum_damping (did you mean 'gear_ratio'?)"),
    ("kernel-nan", lambda: _damper.electrical_damping(**RIG.kernel_args(
        _damper.electrical_damping, load_resistance=np.array([40.0, NAN]))),
     "load_resistance = nan must be a number"),
    ("spatial-psd-nan", lambda: iso8608.spatial_psd(NAN, 1e-6),
     "spatial_frequency = nan must be a finite number"),
    ("stroke-ode-nan", lambda: harmonic.stroke_ode(RIG, NAN, 3.0, 0.01),
     "electrical_damping = nan must be a finite number"),
    ("stroke-ode-frequency", lambda: harmonic.stroke_ode(RIG, 100.0, 0.0, 0.01),
     "frequency_hz = 0 is outside the allowed range (0, inf)"),
]


@pytest.mark.parametrize("call,message", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_the_api_refuses_with_one_line(call, message):
    with pytest.raises(InputError) as info:
        call()
    text = str(info.value)
    assert text.startswith(message)
    assert "\n" not in text


def test_the_kernel_check_names_the_argument_in_blocks_too():
    """Above one block (8192 elements) the check runs block by block and still names the
    argument; a NaN in the last block is found."""
    load = np.full(3 * 8192 + 5, 40.0)
    load[-1] = NAN
    with pytest.raises(InputError, match="^load_resistance = nan"):
        _damper.electrical_damping(**RIG.kernel_args(_damper.electrical_damping,
                                                     load_resistance=load))


def test_nan_as_poison_lets_a_deliberate_nan_through_and_only_inside():
    args = RIG.kernel_args(_damper.electrical_damping, load_resistance=NAN)
    with nan_as_poison():
        assert math.isnan(float(_damper.electrical_damping(**args)))
    with pytest.raises(InputError):
        _damper.electrical_damping(**args)


def test_infinity_passes_the_kernels_where_it_is_a_limit():
    """An open circuit (R_load = inf) is no damping: the kernels' arithmetic decides."""
    c = _damper.electrical_damping(**RIG.kernel_args(_damper.electrical_damping,
                                                     load_resistance=math.inf))
    assert float(c) == 0.0
