"""The package's angle wrap: one convention, [−π, π), the same bits for floats, arrays and the
compiled copies.

An angle already inside the range is returned unchanged: (ψ + π) − π would round it, and the FSM's
rate-limited heading could then never land exactly on its target. The autopilot's cascade and the
FSM's heading reference compile :func:`wrap_pi` (``control.autopilot.wrap_pi``,
``fsm.heading.wrap``); the EKF's heading residual and the magnetometer call it as it is; the
metrics' heading error and the flight plot call :func:`wrap_pi_array` on whole log columns.
"""

from __future__ import annotations

import math

import numpy as np


def wrap_pi(angle: float) -> float:
    """``angle`` in [−π, π): itself when inside, else shifted by whole turns."""
    if -math.pi <= angle < math.pi:
        return angle
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_pi_array(angles: np.ndarray) -> np.ndarray:
    """:func:`wrap_pi` of every element."""
    inside = (angles >= -math.pi) & (angles < math.pi)
    return np.where(inside, angles, (angles + math.pi) % (2.0 * math.pi) - math.pi)
