"""SET_POSITION_TARGET_LOCAL_NED → the live vehicle's setpoint, or the reason it is refused.

The vehicle takes what PX4 and ArduPilot both fly: MAV_FRAME_LOCAL_NED (the mission's frame at
home, as LOCAL_POSITION_NED reports it), a position, with or without its velocity as feed-forward,
with or without a yaw; no acceleration or force, no yaw rate. Anything else is refused with a
STATUSTEXT (once per reason, the stream would otherwise flood the link) and changes nothing.
"""

from __future__ import annotations

import math
from typing import Any

from pymavlink.dialects.v20 import common as m

from smoothflight.sim.live_reference import Reference

__all__ = ["POSITION_BITS", "setpoint_from"]

POSITION_BITS = (
    m.POSITION_TARGET_TYPEMASK_X_IGNORE | m.POSITION_TARGET_TYPEMASK_Y_IGNORE
    | m.POSITION_TARGET_TYPEMASK_Z_IGNORE
)
VELOCITY_BITS = (
    m.POSITION_TARGET_TYPEMASK_VX_IGNORE | m.POSITION_TARGET_TYPEMASK_VY_IGNORE
    | m.POSITION_TARGET_TYPEMASK_VZ_IGNORE
)
ACCELERATION_BITS = (
    m.POSITION_TARGET_TYPEMASK_AX_IGNORE | m.POSITION_TARGET_TYPEMASK_AY_IGNORE
    | m.POSITION_TARGET_TYPEMASK_AZ_IGNORE
)
YAW_BIT = m.POSITION_TARGET_TYPEMASK_YAW_IGNORE
YAW_RATE_BIT = m.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
FORCE_BIT = m.POSITION_TARGET_TYPEMASK_FORCE_SET


def setpoint_from(msg: Any, heading_rad: float) -> Reference | str:
    """The reference ``msg`` asks for, or why it is refused; a yaw it leaves out is ``heading_rad``."""
    mask = msg.type_mask
    if msg.coordinate_frame != m.MAV_FRAME_LOCAL_NED:
        return f"setpoint: frame {msg.coordinate_frame} not supported (MAV_FRAME_LOCAL_NED only)"
    if mask & POSITION_BITS:
        return f"setpoint: type_mask {mask:#06x}: a position is needed (x, y, z)"
    if mask & VELOCITY_BITS not in (0, VELOCITY_BITS):
        return f"setpoint: type_mask {mask:#06x}: a velocity needs all three axes"
    if mask & ACCELERATION_BITS != ACCELERATION_BITS or mask & FORCE_BIT:
        return f"setpoint: type_mask {mask:#06x}: acceleration or force setpoints not supported"
    if not mask & YAW_RATE_BIT:
        return f"setpoint: type_mask {mask:#06x}: yaw rate setpoints not supported"
    velocity = (0.0, 0.0, 0.0) if mask & VELOCITY_BITS else (msg.vx, msg.vy, msg.vz)
    yaw = heading_rad if mask & YAW_BIT else msg.yaw
    values = (msg.x, msg.y, msg.z, *velocity, yaw)
    if not all(math.isfinite(v) for v in values):
        return "setpoint: values must be finite"
    return Reference(*(float(v) for v in values))
