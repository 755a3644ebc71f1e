"""Trajectory smoothing (§5): splines, speed schedules, lengths (Eq. 3), times (Eq. 4)."""

__all__ = [
    "build",
    "length",
    "plan",
    "render",
    "segment",
    "serialise",
    "speed",
    "spline",
    "timing",
]
"""The public modules (``from smoothflight.trajectory import *`` imports them)."""
