"""The compilation settings of the plant's hot path (numba, cached on disk).

``fastmath`` is limited to reciprocal and fused multiply-add contraction: divisions by the same
value share one reciprocal, but no reassociation, and NaN/inf keep their IEEE meaning. The
numpy error model returns inf/NaN instead of raising on a division by zero (no branch per
division). Results stay bit-identical from run to run on one machine.

``kernel`` is ``jit`` without numba's runtime (NRT), for the functions that take arrays but never
allocate one (the derivative and the RK4 sub-step): with the runtime, every call counts a
reference up and down for each array argument, two atomic operations per array, which cost the
derivative more than its trigonometry. Without it numba refuses to compile an allocation there.

``inlined`` compiles a function into each caller's body (numba-level inlining): for the inflow
iteration and the tail rotor, which LLVM leaves as calls (too large); inside the derivative they
then need no argument passing and no spilling of the live registers around the call.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, TypeVar

from numba import njit
from numba.core.dispatcher import Dispatcher

_F = TypeVar("_F", bound=Callable[..., object])


class _Compiler(Protocol):
    """A decorator that compiles a function and keeps its signature for the type checker."""

    def __call__(self, function: _F, /) -> Dispatcher[_F]: ...


_SETTINGS: dict[str, Any] = {"cache": True, "error_model": "numpy", "fastmath": {"arcp", "contract"}}

jit: _Compiler = njit(**_SETTINGS)
kernel: _Compiler = njit(**_SETTINGS, _nrt=False)  # type: ignore[call-overload]  # _nrt: not in numba's stubs
inlined: _Compiler = njit(**_SETTINGS, inline="always")
