"""symsusp.reference.duffing.epsilon_errors: the multiple-scales amplitude is first-order
accurate against harmonic balance (the Ch. 5 ε-error table and figure)."""

from __future__ import annotations

import numpy as np
import pytest

from symsusp.reference.duffing import EpsilonErrors, epsilon_errors


def test_multiple_scales_error_is_first_order_in_epsilon():
    e = epsilon_errors((1.0,), (0.01, 0.02))
    assert isinstance(e, EpsilonErrors)
    assert np.all(e.worst > 0)
    assert e.worst[1] / e.worst[0] == pytest.approx(2.0, rel=0.05)      # O(ε)
    assert e.worst[0] == pytest.approx(0.005021925070851901, rel=1e-6)
    assert list(e.to_dict()) == ["epsilons", "sigmas", "worst"]
    assert e.plot() is not None
