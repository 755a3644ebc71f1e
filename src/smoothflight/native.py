"""Calling a compiled function every tick without numba's per-call type dispatch.

A numba dispatcher works out the type of every argument on each call to pick the compiled
version: ≈ 0.3 µs a call plus ≈ 0.1 µs per array, ≈ 0.02 µs per number. A function compiled for
one explicit signature has a single native entry point, the function the dispatcher itself ends
up calling; :func:`entry` returns it.

The entry point converts numbers as the signature says (an int where a float64 is declared is
converted, as through the dispatcher) but does not check arrays: the caller must pass arrays of
the declared dtype, dimensions and layout. Only code that builds its own arrays (the simulator's
tick, the FSM's segment step) calls through it; the public functions keep the dispatcher.

The entry point is numba's internal ``overloads[signature].entry_point``, not a public API: it is
used with the numba versions it was verified on (``VERIFIED_NUMBA``); with any other, or with the
JIT disabled, :func:`entry` returns the function itself, which computes the same, only slower.
"""

from __future__ import annotations

from collections.abc import Callable

import numba
from numba.core.dispatcher import Dispatcher

VERIFIED_NUMBA = ((0, 68), (0, 68))
"""The (major, minor) range, both ends included, whose dispatchers' entry points were checked
(tests/test_native.py) to compute what the dispatcher does."""


def numba_version(text: str = numba.__version__) -> tuple[int, int]:
    """(major, minor) of a numba version string such as "0.68.1" or "0.69.0rc1"."""
    major, minor = text.split(".")[:2]
    return int(major), int("".join(c for c in minor if c.isdigit()) or 0)


def entry(function: Callable, version: str = numba.__version__) -> Callable:
    """The native entry point of ``function``, compiled for exactly one explicit signature; the
    function itself when numba ``version`` is outside ``VERIFIED_NUMBA`` or it is not compiled."""
    if not isinstance(function, Dispatcher):
        return function
    signatures = function.signatures
    if len(signatures) != 1:
        name = function.__name__  # type: ignore[attr-defined]  # not in numba's stubs
        raise TypeError(f"{name}: needs exactly one compiled signature, has {len(signatures)}")
    low, high = VERIFIED_NUMBA
    if not low <= numba_version(version) <= high:
        return function
    return function.overloads[signatures[0]].entry_point  # type: ignore[attr-defined]  # not in numba's stubs
