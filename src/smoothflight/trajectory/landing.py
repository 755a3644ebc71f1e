"""The landing as it is flown (§6.5): the landing segment down to ``descent_height``, then Descent.

The FSM's WP_land follows the landing segment's schedule (the ``landing_speed`` parabola) until
the vehicle is ``descent_height`` above the ground; Descent then changes the sink rate at
``descent_ramp`` towards ``descent_speed`` and holds it until touchdown. The plan's landing time is
the sum of the two, so that the predicted time (and the endurance check) is what is flown.
"""

from __future__ import annotations

import math

import numpy as np

from smoothflight.mission import V_EPSILON, Settings
from smoothflight.trajectory.timing import cubic_time


def handover_sigma(length: float, settings: Settings) -> float:
    """σ of the landing segment where WP_land hands over to Descent: ``descent_height`` above the
    ground, or σ = 0 when the segment is no taller than that."""
    return max(length - settings.descent_height_m, 0.0) / length


def descent_time(distance: float, v0: float, settings: Settings) -> float:
    """Time to sink ``distance`` starting at ``v0``, the rate changing at ``descent_ramp`` until it
    is ``descent_speed`` and then held (uniform acceleration, then uniform speed)."""
    target, ramp = settings.descent_speed_mps, settings.descent_ramp_mps2
    change = target - v0
    if change == 0.0:
        return distance / target
    ramp_distance = abs(target * target - v0 * v0) / (2.0 * ramp)
    if ramp_distance < distance:
        return abs(change) / ramp + (distance - ramp_distance) / target
    accel = math.copysign(ramp, change)
    # distance = v0 t + accel t² / 2, the root reached first; written to avoid cancellation.
    return 2.0 * distance / (v0 + math.sqrt(v0 * v0 + 2.0 * accel * distance))


def landing_time(length: float, schedule: np.ndarray, settings: Settings) -> float:
    """WP_land on ``schedule`` (a cubic in σ) down to the handover, plus Descent to the ground."""
    sigma = handover_sigma(length, settings)
    a, b, c, d = (float(x) for x in schedule)
    v_handover = max(((a * sigma + b) * sigma + c) * sigma + d, V_EPSILON)
    wp_land = cubic_time(length, schedule, sigma) if sigma > 0.0 else 0.0
    return wp_land + descent_time(length * (1.0 - sigma), v_handover, settings)
