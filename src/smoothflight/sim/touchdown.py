"""The touchdown of a flight: how fast the skids met the ground, and whether that was a landing.

A run whose FSM reaches End has touched down, but the FSM only hears "touchdown" (§6.5): it does
not know whether the vehicle settled at the Descent's sink rate or flew into the ground. The
simulator judges it from the true state before contact, against the limits of a skid landing.
"""

from __future__ import annotations

import math

import numpy as np

from smoothflight.sim.log import FlightLog
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, ned_velocity

MAX_SINK_MPS = 1.0
"""The fastest touchdown sink rate that counts as a landing (skid gear; Descent sinks at 0.3 m/s)."""
MAX_GROUND_SPEED_MPS = 2.0
"""The fastest horizontal speed at touchdown that counts as a landing (a short run-on on the skids)."""
HOP_M = 0.01
"""Skids that rise less than this off the ground and come down again never left it: the plant sets
a vehicle that meets the ground level and at rest, and its rotor may lift it again (by up to 1.3 mm
seen, for a quarter of a second), which is no second touchdown, from rest."""


def touchdown_speeds_mps(log: FlightLog) -> tuple[float, float] | None:
    """(sink rate, ground speed) on the last airborne tick before the last touchdown; None if the
    flight never touches down after being airborne.

    The last touchdown is the last airborne → contact change (not the last airborne tick: a skid
    lifting off again in the run's final tick must not hide the touchdown before it), walked back
    to the first contact after the skids were last ``HOP_M`` above the ground: a vehicle set down
    and lifted by a millimetre is still on the ground, and its next contact is from rest."""
    contact = log["contact"]
    touchdowns = np.flatnonzero((contact[:-1] == 0) & (contact[1:] == 1))
    if not len(touchdowns):
        return None
    k = int(touchdowns[-1])
    height = -log["z"][: k + 1] - float(log.meta[REFERENCE_OFFSET_KEY])
    flying = np.flatnonzero(height > HOP_M)
    if len(flying):
        last_flying = int(flying[-1])
        k = last_flying + int(np.argmax(contact[last_flying + 1 : k + 2] == 1))
    columns = ("u", "v", "w", "phi", "theta", "psi")
    north, east, down = ned_velocity(*(log[name][k : k + 1] for name in columns))
    return float(down[0]), float(math.hypot(north[0], east[0]))


def hard_touchdown(speeds: tuple[float, float] | None) -> str:
    """Why a touchdown at ``speeds`` (sink, ground speed) was no landing; "" for a soft one or none."""
    if speeds is None:
        return ""
    sink, across = speeds
    if sink > MAX_SINK_MPS or across > MAX_GROUND_SPEED_MPS:
        return (f"hard touchdown: {sink:.2f} m/s down (limit {MAX_SINK_MPS:g}), {across:.2f} m/s across "
                f"(limit {MAX_GROUND_SPEED_MPS:g})")
    return ""
