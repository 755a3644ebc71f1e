"""The closed loop: FSM, autopilot, faults and estimator around the plant, every T_s; the flight log,
its metrics (Eq. 7) and the checks every flight must pass."""

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)

__all__ = [
    "check",
    "configurations",
    "estimator",
    "fault_table",
    "faults",
    "health",
    "log",
    "loop",
    "metrics",
    "ordinary",
    "plot",
    "tick",
    "touchdown",
    "vehicle",
]
"""The public modules (``from smoothflight.sim import *`` imports them)."""
