"""Calling a compiled function every tick without numba's per-call type dispatch.

A numba dispatcher works out the type of every argument on each call to pick the compiled
version: ≈ 0.3 µs a call plus ≈ 0.1 µs per array, ≈ 0.02 µs per number. The closed loop makes
two such calls a tick with 48 arguments between them, ≈ 2 µs of the 20 µs a tick that 1,000× real time leaves.
A function compiled for one explicit signature has a single native entry point, the function
the dispatcher itself ends up calling; :func:`entry` returns it.

The entry point converts numbers as the signature says (an int where a float64 is declared is
converted, as through the dispatcher) but does not check arrays: the caller must pass arrays of
the declared dtype, dimensions and layout. Only code that builds its own arrays (the simulator's
tick, the FSM's segment step) calls through it; the public functions keep the dispatcher.
"""

from __future__ import annotations

from collections.abc import Callable

from numba.core.dispatcher import Dispatcher


def entry(function: Dispatcher) -> Callable:
    """The native entry point of ``function``, compiled for exactly one explicit signature."""
    signatures = function.signatures
    if len(signatures) != 1:
        name = function.__name__  # type: ignore[attr-defined]  # not in numba's stubs
        raise TypeError(f"{name}: needs exactly one compiled signature, has {len(signatures)}")
    return function.overloads[signatures[0]].entry_point  # type: ignore[attr-defined]  # not in numba's stubs
