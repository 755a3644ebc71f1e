"""The plan's envelope check: velocity jumps and climb rates against what the autopilot follows."""

from __future__ import annotations

import math

import pytest

from smoothflight import envelope
from smoothflight.errors import MissionError
from smoothflight.mission import Settings, Waypoint, make_mission
from smoothflight.trajectory.build import build_plan as build
from smoothflight.trajectory.feasibility import check_envelope
from smoothflight.trajectory.plan import PlanOptions, PositionMode, SpeedMode

NN = PlanOptions(position=PositionMode.LINEAR, speed=SpeedMode.STEP)
NR = PlanOptions(position=PositionMode.LINEAR, speed=SpeedMode.RAMP)
SR = PlanOptions(position=PositionMode.CARDINAL, speed=SpeedMode.RAMP)
FAST = Settings(max_speed_mps=envelope.MAX_SPEED_MPS)


def build_plan(mission, options):
    plan = build(mission, options)
    check_envelope(plan)
    return plan


def line(v, climb_m=0.0):
    """Takeoff, a 300 m leg north at v (climbing ``climb_m`` on the way), a hover, landing."""
    points = [
        Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0, 3), Waypoint(150, 0, 10 + climb_m / 2, v),
        Waypoint(300, 0, 10 + climb_m, 0, 3), Waypoint(300, 0, 0, 0),
    ]
    return make_mission("line", points, FAST)


def test_the_largest_jump_is_the_root_of_the_lag_model():
    jump = envelope.max_velocity_jump_mps()
    tau, a = envelope.FOLLOW_DELAY_S, envelope.MAX_ACCEL_COMMAND_MPS2
    assert tau * jump + jump**2 / (2 * a) == pytest.approx(envelope.MAX_FOLLOW_LAG_M)
    assert envelope.follow_lag_m(jump) == pytest.approx(envelope.MAX_FOLLOW_LAG_M)


def test_a_step_speed_from_a_hover_is_refused_above_the_jump_the_autopilot_follows():
    # The step schedule leaves the hover at the leg's speed: the jump is v itself.
    jump = envelope.max_velocity_jump_mps()
    build_plan(line(math.floor(jump * 10) / 10), NN)
    with pytest.raises(MissionError) as info:
        build_plan(line(math.ceil(jump * 10) / 10), NN)
    message = str(info.value)
    assert "waypoint 2" in message and f"{jump:.3g} m/s" in message and "\n" not in message
    # A ramp leaves the hover at v_ε: the same mission flies at the envelope's top speed.
    build_plan(line(envelope.MAX_SPEED_MPS), SR)


def test_a_polygon_corner_at_speed_jumps_by_the_chord_of_the_two_velocities():
    # 90° corner at v: |v_out − v_in| = v √2, whatever the speed schedule on the polygon.
    def corner(v):
        points = [
            Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0, 3), Waypoint(100, 0, 10, v),
            Waypoint(100, 100, 10, v), Waypoint(100, 200, 10, 0, 3), Waypoint(100, 200, 0, 0),
        ]
        return make_mission("corner", points, FAST)

    jump = envelope.max_velocity_jump_mps()
    below, above = 0.98 * jump / math.sqrt(2), 1.02 * jump / math.sqrt(2)
    build_plan(corner(below), NR)
    with pytest.raises(MissionError, match=r"waypoint 3: the reference velocity jumps by"):
        build_plan(corner(above), NR)
    build_plan(corner(above), SR)


def test_a_climb_faster_than_the_altitude_loop_follows_is_refused():
    # A straight climbing leg at speed v rises at v sin γ; the ramp peaks at v mid-leg.
    rise = 100.0
    sin_gamma = rise / math.hypot(300.0, rise)
    v_limit = envelope.MAX_CLIMB_RATE_MPS / sin_gamma
    build_plan(line(0.98 * v_limit, rise), NR)
    with pytest.raises(MissionError) as info:
        build_plan(line(1.02 * v_limit, rise), NR)
    assert "waypoint 3" in str(info.value) and f"{envelope.MAX_CLIMB_RATE_MPS:g} m/s" in str(info.value)
