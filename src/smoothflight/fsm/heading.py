"""The heading reference ψ (§6.1, §6.4): measured from north towards east, kept in [−π, π)."""

from __future__ import annotations

import math

from numba import njit

from smoothflight import angles
from smoothflight.trajectory.plan import Plan
from smoothflight.trajectory.segment import SegmentKind, horner_derivative, point

DEGENERATE_M = 1e-9
"""A horizontal displacement (or tangent) shorter than this has no direction."""

# wrap and rate_limited are compiled (one signature each, no fastmath): the FSM's compiled
# segment tick (fsm/segment_tick.py) turns the heading with them; Python calls them too.


wrap = njit("float64(float64)", cache=True)(angles.wrap_pi)
"""``smoothflight.angles.wrap_pi`` compiled: ``angle`` in [−π, π)."""


@njit("float64(float64, float64, float64)", cache=True)
def rate_limited(previous: float, desired: float, max_step: float) -> float:
    """Turn from ``previous`` towards ``desired`` the short way, by at most ``max_step`` (rad)."""
    delta = wrap(desired - previous)
    if delta > max_step:
        delta = max_step
    elif delta < -max_step:
        delta = -max_step
    return wrap(previous + delta)


def initial_heading(plan: Plan) -> float:
    """ψ of the Off state: atan2 of the first flight polynomial's derivative at u = 0 (§6.1).

    The paper's p_x1 is the takeoff, whose x, y derivatives vanish; the first flight segment is
    the one whose direction the vehicle will fly. Its chord stands in for a vanishing tangent, and
    a mission with no horizontal leg keeps north (0).
    """
    for segment in plan.segments:
        if segment.kind is not SegmentKind.FLIGHT:
            continue
        dx, dy = horner_derivative(segment.x, 0.0), horner_derivative(segment.y, 0.0)
        if math.hypot(dx, dy) > DEGENERATE_M:
            return math.atan2(dy, dx)
        (x0, y0, _), (x1, y1, _) = point(segment, 0.0), point(segment, 1.0)
        if math.hypot(x1 - x0, y1 - y0) > DEGENERATE_M:
            return math.atan2(y1 - y0, x1 - x0)
    return 0.0
