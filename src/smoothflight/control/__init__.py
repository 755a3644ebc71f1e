"""Control layer (floor 3): discrete PIDs, the Hermite gain scheduler, the autopilot cascade and the
bumpless manual/automatic transfer of Fig. 2."""

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)

__all__ = [
    "autopilot",
    "design",
    "gains",
    "manual",
    "pid",
    "schedule",
]
"""The public modules (``from smoothflight.control import *`` imports them)."""
