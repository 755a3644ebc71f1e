"""The native entry point: the same results as the dispatcher, for one-signature functions only."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from smoothflight.fsm.heading import rate_limited, wrap
from smoothflight.native import entry


@njit("float64(float64[::1], int64, float64)")
def _scaled(values, k, factor):
    values[k] *= factor
    return values.sum()


def test_the_entry_point_computes_what_the_dispatcher_does():
    a, b = np.arange(4.0), np.arange(4.0)
    assert entry(_scaled)(a, 2, 1.5) == _scaled(b, 2, 1.5) == 7.0
    assert a.tolist() == b.tolist() == [0.0, 1.0, 3.0, 3.0]
    # Numbers are converted as the signature declares them, as through the dispatcher.
    assert entry(wrap)(4) == wrap(4) == pytest.approx(4.0 - 2.0 * np.pi)
    assert entry(rate_limited)(0.0, 1, 0.25) == 0.25


def test_only_a_single_explicit_signature_has_one_entry_point():
    @njit
    def lazy(x):
        return x + 1

    with pytest.raises(TypeError, match="exactly one compiled signature, has 0"):
        entry(lazy)
    lazy(1)
    lazy(1.0)
    with pytest.raises(TypeError, match="has 2"):
        entry(lazy)
