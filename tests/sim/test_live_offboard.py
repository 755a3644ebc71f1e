"""OFFBOARD's pieces on the live vehicle's side (sim/live_offboard.py) and entering the mode."""

from __future__ import annotations

import pytest

from smoothflight.fsm import Mode
from smoothflight.sim.live import FlightMode, LiveVehicle, Refused
from smoothflight.sim.live_offboard import GUIDED_TIMEOUT_S, SETPOINT_FRESH_S, Setpoints, setpoint_mode
from smoothflight.sim.live_reference import Reference

MOVING = Reference(1.0, 2.0, -3.0, 1.0, 0.0, 0.0, 0.5)


def test_a_velocity_is_dropped_after_guid_timeout_and_the_position_kept():
    setpoints = Setpoints()
    assert setpoints.reference(0.0) is None and setpoints.age_s(5.0) == float("inf")
    setpoints.take(10.0, MOVING)
    assert setpoints.reference(10.0 + GUIDED_TIMEOUT_S) == MOVING
    held = setpoints.reference(10.0 + GUIDED_TIMEOUT_S + 0.02)
    assert held == MOVING._replace(vx=0.0)


def test_the_gains_are_takeoff_on_the_skids_hover_when_still_else_wp_follow():
    assert setpoint_mode(MOVING, on_skids=True) is Mode.TAKEOFF
    assert setpoint_mode(MOVING, on_skids=False) is Mode.WP_FOLLOW
    assert setpoint_mode(MOVING._replace(vx=0.01), on_skids=False) is Mode.HOVER


def test_px4_enters_offboard_only_with_a_setpoint_in_the_last_second():
    vehicle = LiveVehicle()
    with pytest.raises(Refused, match="no setpoint in the last 1 s"):
        vehicle.offboard()
    vehicle.setpoint(MOVING._replace(z=0.0))
    for _ in range(round(SETPOINT_FRESH_S / vehicle.ts) + 1):
        vehicle.step()
    with pytest.raises(Refused):
        vehicle.offboard()
    vehicle.setpoint(MOVING._replace(z=0.0))
    vehicle.offboard()
    assert vehicle.flight_mode is FlightMode.OFFBOARD
    vehicle.arm()
    assert vehicle.flight_mode is FlightMode.OFFBOARD


def test_ardupilot_drops_setpoints_until_its_own_takeoff_is_done():
    vehicle = LiveVehicle()
    vehicle.setpoints_in_air_only, vehicle.offboard_needs_stream, vehicle.offboard_loss_s = True, False, None
    vehicle.offboard()  # GUIDED needs no stream
    vehicle.setpoint(MOVING)
    assert vehicle.setpoints.last is None
