"""The package's angle wrap: one convention, [−π, π), for floats and numpy arrays alike.

The autopilot compiles it into its cascade (``control.autopilot.wrap_pi``); the EKF's heading
residual, the metrics' heading error and the flight plot call it as it is. The FSM's heading
reference keeps a wrap of its own (``fsm.heading.wrap``: the angle itself inside [−π, π], else
atan2(sin, cos)): the FSM's ψ_fsm is logged, and this formula rounds even an angle inside the
range ((ψ + π) − π), so moving the FSM onto it would change every flight log's last bits.
"""

from __future__ import annotations

import math


def wrap_pi(angle):
    """``angle`` (a float or an array) wrapped to [−π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
