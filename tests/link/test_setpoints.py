"""SET_POSITION_TARGET_LOCAL_NED as serve takes it (link/setpoints.py)."""

from __future__ import annotations

import math

import pytest
from pymavlink.dialects.v20 import common as m

from smoothflight.link.setpoints import setpoint_from
from smoothflight.sim.live_reference import Reference


def _message(mask: int, frame: int = m.MAV_FRAME_LOCAL_NED, x: float = 1.0):
    return m.MAVLink_set_position_target_local_ned_message(
        0, 1, 1, frame, mask, x, 2.0, -3.0, 0.5, 0.25, -0.1, 0.0, 0.0, 0.0, 0.7, 0.0
    )


def test_position_velocity_and_yaw_is_taken_whole():
    reference = setpoint_from(_message(0x09C0), heading_rad=0.0)
    assert reference == pytest.approx(Reference(1.0, 2.0, -3.0, 0.5, 0.25, -0.1, 0.7), abs=1e-6)


def test_position_only_has_no_velocity_and_a_left_out_yaw_keeps_the_heading():
    # 3576: ArduPilot's documented position-only mask (velocity, acceleration, yaw, yaw rate ignored).
    reference = setpoint_from(_message(3576), heading_rad=1.25)
    assert isinstance(reference, Reference)
    assert (reference.vx, reference.vy, reference.vz, reference.psi) == (0.0, 0.0, 0.0, 1.25)


@pytest.mark.parametrize(
    ("mask", "frame", "x", "rule"),
    [
        (0x09C0, m.MAV_FRAME_BODY_NED, 1.0, "frame 8 not supported"),
        (0x09C7, m.MAV_FRAME_LOCAL_NED, 1.0, "a position is needed"),
        (0x09C8, m.MAV_FRAME_LOCAL_NED, 1.0, "a velocity needs all three axes"),
        (0x0800, m.MAV_FRAME_LOCAL_NED, 1.0, "acceleration or force"),
        (0x01C0, m.MAV_FRAME_LOCAL_NED, 1.0, "yaw rate"),
        (0x09C0, m.MAV_FRAME_LOCAL_NED, math.nan, "finite"),
    ],
)
def test_what_the_vehicle_does_not_fly_is_refused_with_the_rule(mask, frame, x, rule):
    refusal = setpoint_from(_message(mask, frame, x), heading_rad=0.0)
    assert isinstance(refusal, str) and rule in refusal
