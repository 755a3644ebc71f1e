"""The native entry point: the same results as the dispatcher, for one-signature functions only, and
only with the numba versions verified; the dispatcher otherwise."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit
from numba.core.dispatcher import Dispatcher

from smoothflight.fsm.heading import rate_limited, wrap
from smoothflight.native import VERIFIED_NUMBA, entry, numba_version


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


@pytest.mark.parametrize("version", ["0.67.1", "0.69.0", "1.0.0", "0.70.0rc1"])
def test_outside_the_verified_numba_versions_the_dispatcher_is_called(version):
    low, high = VERIFIED_NUMBA
    assert not low <= numba_version(version) <= high
    called = entry(_scaled, version)
    assert called is _scaled
    values = np.arange(4.0)
    assert called(values, 1, 2.0) == 7.0 and values.tolist() == [0.0, 2.0, 2.0, 3.0]


def test_inside_the_verified_versions_the_native_entry_point_is_called():
    (major, minor), _ = VERIFIED_NUMBA
    version = f"{major}.{minor}.0"
    called = entry(_scaled, version)
    assert called is not _scaled and not isinstance(called, Dispatcher)
    values = np.arange(4.0)
    assert called(values, 3, 0.5) == 4.5 and values.tolist() == [0.0, 1.0, 2.0, 1.5]


def test_the_installed_numba_is_a_verified_one():
    """The simulator's ticks run through the native entry points with the numba installed."""
    low, high = VERIFIED_NUMBA
    assert low <= numba_version() <= high


def test_a_function_that_is_not_compiled_is_called_as_it_is():
    def plain(x):
        return x + 1

    assert entry(plain) is plain


@pytest.mark.parametrize(("text", "expected"), [("0.68.1", (0, 68)), ("0.69.0rc1", (0, 69)), ("1.2", (1, 2))])
def test_numba_version_reads_major_and_minor(text, expected):
    assert numba_version(text) == expected
