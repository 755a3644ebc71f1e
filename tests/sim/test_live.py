"""The live vehicle: the same flight as fly, each command's effect on the state, events, refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs

from smoothflight.formats import load_mission
from smoothflight.fsm import Mode
from smoothflight.mission import Waypoint, make_mission
from smoothflight.sim.estimator import EstimatorSettings
from smoothflight.sim.live import (
    MANUAL_AUTHORITY,
    STICK_TIMEOUT_S,
    FlightMode,
    LandedState,
    LiveVehicle,
    Refused,
)
from smoothflight.sim.live_reference import POSCTL_CLIMB_MPS, POSCTL_SPEED_MPS, POSCTL_YAW_RATE_RAD_S
from smoothflight.sim.log import INDEX
from smoothflight.sim.loop import EndReason, Envelope, SimSettings, fly
from smoothflight.trajectory.feasibility import flyable_plan
from tests.sim.flights import EXAMPLES

BRAKE_MPS2 = SimSettings().fsm.brake_decel_mps2


def _run(vehicle: LiveVehicle, seconds: float, until=None) -> bool:
    """Step up to ``seconds``; True as soon as ``until(vehicle)`` holds."""
    for _ in range(round(seconds / vehicle.ts)):
        vehicle.step()
        if until is not None and until(vehicle):
            return True
    return False


def _airborne(alt_m: float = 5.0) -> LiveVehicle:
    """A vehicle that has taken off with no mission and holds at ``alt_m``."""
    vehicle = LiveVehicle(SimSettings())
    vehicle.takeoff(alt_m)
    assert _run(vehicle, 40.0, lambda v: v.flight_mode is FlightMode.LOITER)
    _run(vehicle, 3.0)
    return vehicle


def _short_mission():
    """Up 5 m, 16 m north through a waypoint at 2 m/s, land."""
    waypoints = (
        Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(0.0, 0.0, 5.0, 0.0, hover=1.0), Waypoint(8.0, 0.0, 5.0, 2.0),
        Waypoint(16.0, 0.0, 5.0, 0.0), Waypoint(16.0, 0.0, 0.0, 0.0),
    )
    return make_mission("short", waypoints, source="short")


@pytest.mark.parametrize("name", ["hover", "line-1"])
def test_arm_and_start_at_boot_fly_the_fly_log_bit_for_bit(name):
    mission = load_mission(EXAMPLES / f"{name}.yaml")
    reference = fly(flyable_plan(mission), SimSettings())
    vehicle = LiveVehicle(SimSettings(), mission)
    vehicle.arm()
    vehicle.start_mission()
    rows = len(reference.log.data)
    _run(vehicle, rows * vehicle.ts)
    log = vehicle.flights()[-1].log
    assert np.array_equal(log.data[:rows], reference.log.data)
    if reference.log["contact"][-1] == 1:  # hover.yaml lands: the vehicle disarms with the log's end
        assert len(log.data) == rows
        assert not vehicle.armed or vehicle.lost


def test_a_mission_ending_in_the_air_holds_there_and_the_log_grows_past_its_time_limit():
    mission = load_mission(EXAMPLES / "line-1.yaml")
    vehicle = LiveVehicle(SimSettings(), mission)
    vehicle.start_mission()
    limit = flyable_plan(mission).total_time_s + 60.0
    assert _run(vehicle, limit, lambda v: v.flight_mode is FlightMode.LOITER)
    _run(vehicle, 120.0)
    assert vehicle.armed and vehicle.flight_mode is FlightMode.LOITER
    x, y, z = vehicle.position_ned_m
    stop = 100.0 + 1.0**2 / (2.0 * BRAKE_MPS2)  # End brakes from the last waypoint's 1 m/s, north
    assert math.hypot(x - stop, y) < 0.3 and abs(z + 10.0) < 0.3


def test_arming_alone_waits_on_the_ground_at_rotor_speed_behind_the_launch_gate():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.arm()
    _run(vehicle, 30.0)
    assert vehicle.fsm_mode is Mode.RUNUP and vehicle.flight_mode is FlightMode.READY
    assert vehicle.landed_state is LandedState.ON_GROUND
    assert vehicle.position_ned_m[2] == pytest.approx(0.0, abs=1e-3)
    assert vehicle.rotor_speed_rad_s == pytest.approx(167.0, rel=0.03)
    vehicle.start_mission()
    assert _run(vehicle, 5.0, lambda v: v.fsm_mode is Mode.TAKEOFF)


def test_takeoff_climbs_here_and_hovers_at_the_altitude():
    vehicle = _airborne(5.0)
    _run(vehicle, 5.0)
    x, y, z = vehicle.position_ned_m
    assert -z == pytest.approx(5.0, abs=0.2)
    assert math.hypot(x, y) < 0.2
    events = vehicle.events()
    assert "Takeoff → Hover at 5.0 m" in [e.text for e in events if e.kind == "transition"]


def _posctl_forward(vehicle: LiveVehicle, seconds: float) -> None:
    vehicle.pilot(FlightMode.POSCTL)
    for _ in range(round(seconds / vehicle.ts)):
        vehicle.sticks(1.0, 0.0, 0.5, 0.0)
        vehicle.step()


def test_posctl_throttle_up_climbs_at_the_commanded_rate_and_rudder_turns_at_its_rate():
    vehicle = _airborne()
    vehicle.pilot(FlightMode.POSCTL)
    psi0 = vehicle.attitude_rad[2]
    for _ in range(round(6.0 / vehicle.ts)):
        vehicle.sticks(0.0, 0.0, 0.75, 0.5)
        vehicle.step()
    assert vehicle.velocity_ned_mps[2] == pytest.approx(-0.5 * POSCTL_CLIMB_MPS, abs=0.15)
    turned = math.remainder(vehicle.attitude_rad[2] - psi0, 2.0 * math.pi)
    assert turned == pytest.approx(0.5 * POSCTL_YAW_RATE_RAD_S * 6.0, abs=math.radians(10.0))


def test_posctl_full_forward_stick_flies_north_at_the_commanded_speed():
    vehicle = _airborne()
    _posctl_forward(vehicle, 12.0)
    vn, ve, vd = vehicle.velocity_ned_mps
    assert vn == pytest.approx(POSCTL_SPEED_MPS, abs=0.3)
    assert abs(ve) < 0.3 and abs(vd) < 0.3
    assert vehicle.flight_mode is FlightMode.POSCTL


def test_hold_brakes_the_reference_to_a_stop_v2_over_2a_ahead_and_the_vehicle_stops_there():
    vehicle = _airborne()
    armed = next(e.t_s for e in vehicle.events() if e.text == "armed")
    _posctl_forward(vehicle, 8.0)
    k = round((vehicle.time_s - armed) / vehicle.ts)  # the log row of the next tick
    vehicle.hold()
    _run(vehicle, 12.0)
    assert vehicle.flight_mode is FlightMode.LOITER
    log = vehicle.flights()[-1].log.data
    row, before = log[k], log[k - 1]  # the first tick flown on the hold, the last on POSCTL
    v0 = np.array([before[INDEX["vx_fsm"]], before[INDEX["vy_fsm"]]])
    p0 = np.array([before[INDEX["x_fsm"]], before[INDEX["y_fsm"]]])
    speed = float(np.linalg.norm(v0))
    stop = p0 + v0 / speed * speed**2 / (2.0 * BRAKE_MPS2)
    assert row[INDEX["m_a"]] == 1
    final = log[-1]
    assert math.dist(stop, (final[INDEX["x_fsm"]], final[INDEX["y_fsm"]])) < 0.05
    assert math.dist(stop, (final[INDEX["x"]], final[INDEX["y"]])) < 0.5


def test_land_descends_at_the_hold_point_and_disarms_on_the_ground():
    vehicle = _airborne()
    _posctl_forward(vehicle, 4.0)
    vehicle.hold()
    _run(vehicle, 10.0)
    here = vehicle.position_ned_m
    vehicle.land()
    assert vehicle.flight_mode is FlightMode.LAND
    assert _run(vehicle, 60.0, lambda v: not v.armed)
    x, y, z = vehicle.position_ned_m
    assert math.dist((x, y), here[:2]) < 0.5 and z == pytest.approx(0.0, abs=0.01)
    kinds = [e.kind for e in vehicle.events()]
    assert kinds[-2:] == ["landed", "disarmed"]
    assert vehicle.landed_state is LandedState.ON_GROUND and not vehicle.lost
    vehicle.takeoff(3.0)  # a second flight starts where the first one landed
    assert _run(vehicle, 40.0, lambda v: v.flight_mode is FlightMode.LOITER)
    _run(vehicle, 3.0)
    x2, y2, z2 = vehicle.position_ned_m
    assert math.dist((x2, y2), (x, y)) < 0.3 and -z2 == pytest.approx(3.0, abs=0.2)
    assert len(vehicle.flights()) == 2


def test_return_to_launch_lands_at_home():
    vehicle = _airborne()
    _posctl_forward(vehicle, 6.0)
    vehicle.return_to_launch()
    assert vehicle.flight_mode is FlightMode.RTL
    assert _run(vehicle, 150.0, lambda v: not v.armed)
    x, y, z = vehicle.position_ned_m
    assert math.hypot(x, y) < 0.5 and z == pytest.approx(0.0, abs=0.01)


def test_hold_then_resume_reaches_the_remaining_waypoints_and_reports_each():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.start_mission()
    assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
    _run(vehicle, 3.0)
    vehicle.hold()
    _run(vehicle, 4.0)
    assert vehicle.flight_mode is FlightMode.LOITER
    vehicle.start_mission()
    assert _run(vehicle, 120.0, lambda v: not v.armed)
    events = vehicle.events()
    reached = [e.waypoint for e in events if e.kind == "reached"]
    assert reached == [1, 2, 3, 4]
    assert "reached WP 2" in [e.text for e in events]
    assert [e.kind for e in events].count("completed") == 1
    x, y, _ = vehicle.position_ned_m
    assert math.hypot(x - 16.0, y) < 0.5


STEP_LIMIT = 0.01
"""A 'step' in δ: a change within one tick above 0.5 % of the stick's travel (as tests/sim/test_loop.py)."""


def test_hold_resume_posctl_and_land_switch_without_a_step_in_delta():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.start_mission()
    assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
    _run(vehicle, 4.0)
    switches = []

    def switch(command) -> None:
        switches.append(round(vehicle.time_s / vehicle.ts))  # armed at boot: log row = boot tick
        command()

    switch(vehicle.hold)
    _run(vehicle, 4.0)
    switch(vehicle.start_mission)
    _run(vehicle, 6.0)
    switch(lambda: vehicle.pilot(FlightMode.POSCTL))
    for _ in range(200):
        vehicle.sticks(0.5, 0.0, 0.5, 0.0)
        vehicle.step()
    switch(vehicle.start_mission)
    _run(vehicle, 6.0)
    switch(vehicle.land)
    assert _run(vehicle, 60.0, lambda v: not v.armed)
    data = vehicle.flights()[-1].log.data
    delta = data[:, [INDEX[name] for name in ("d_col", "d_lon", "d_lat", "d_ped")]]
    steps = np.abs(np.diff(delta, axis=0)).max(axis=1)
    for k in switches:
        assert steps[k - 5:k + 100].max() < STEP_LIMIT


def test_manual_sticks_move_delta_around_the_takeover_sticks_and_silence_holds():
    vehicle = _airborne()
    vehicle.step()
    vehicle.pilot(FlightMode.MANUAL)
    trim = vehicle.controls
    vehicle.sticks(0.5, -0.25, 0.75, 0.5)
    vehicle.step()
    delta = vehicle.controls
    k = MANUAL_AUTHORITY
    assert delta.lon == pytest.approx(trim.lon - 0.5 * k)
    assert delta.lat == pytest.approx(trim.lat - 0.25 * k)
    assert delta.col == pytest.approx(trim.col + 0.5 * k)
    assert delta.ped == pytest.approx(trim.ped + 0.5 * k)
    assert vehicle.flight_mode is FlightMode.MANUAL
    vehicle.sticks(0.0, 0.0, 0.5, 0.0)
    _run(vehicle, STICK_TIMEOUT_S - 0.1)
    assert vehicle.flight_mode is FlightMode.MANUAL
    _run(vehicle, 0.2)
    assert vehicle.flight_mode is FlightMode.LOITER
    _run(vehicle, 8.0)
    assert all(math.isfinite(value) for value in vehicle.position_ned_m)


def test_a_forward_manual_stick_pitches_the_nose_down_and_flies_north():
    vehicle = _airborne()
    vehicle.pilot(FlightMode.MANUAL)
    for _ in range(round(1.5 / vehicle.ts)):
        vehicle.sticks(0.3, 0.0, 0.5, 0.0)
        vehicle.step()
    assert vehicle.attitude_rad[1] < -0.05 and vehicle.velocity_ned_mps[0] > 0.5


def test_a_flight_outside_the_envelope_is_lost_and_the_vehicle_refuses_to_arm():
    vehicle = LiveVehicle(SimSettings(envelope=Envelope(max_tilt_rad=math.radians(15.0))))
    vehicle.takeoff(5.0)
    assert _run(vehicle, 40.0, lambda v: v.flight_mode is FlightMode.LOITER)
    vehicle.pilot(FlightMode.MANUAL)
    for _ in range(round(10.0 / vehicle.ts)):
        vehicle.sticks(0.0, 1.0, 0.5, 0.0)
        vehicle.step()
        if vehicle.lost:
            break
    assert "attitude outside the envelope" in vehicle.lost
    assert not vehicle.armed and vehicle.landed_state is LandedState.UNDEFINED
    assert "lost" in [e.kind for e in vehicle.events()]
    assert vehicle.flights()[-1].end is EndReason.ATTITUDE
    with pytest.raises(Refused, match="lost"):
        vehicle.arm()


def test_set_current_in_flight_flies_from_here_to_that_waypoint():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.start_mission()
    assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
    vehicle.set_current(3)
    assert vehicle.current_waypoint == 3
    assert _run(vehicle, 120.0, lambda v: not v.armed)
    reached = [e.waypoint for e in vehicle.events() if e.kind == "reached"]
    assert reached == [1, 3, 4]


def test_a_waypoint_set_while_holding_is_where_the_mission_resumes():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.start_mission()
    assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
    vehicle.hold()
    vehicle.set_current(3)
    assert vehicle.flight_mode is FlightMode.LOITER
    vehicle.start_mission()
    assert _run(vehicle, 120.0, lambda v: not v.armed)
    assert [e.waypoint for e in vehicle.events() if e.kind == "reached"] == [1, 3, 4]


def test_set_speed_in_flight_flies_the_rest_faster_on_the_same_path():
    times = []
    for speed in (None, 3.0):
        vehicle = LiveVehicle(SimSettings(), _short_mission())
        vehicle.start_mission()
        assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
        if speed is not None:
            vehicle.set_speed(speed)
        assert _run(vehicle, 120.0, lambda v: not v.armed)
        times.append(vehicle.time_s)
        x, y, _ = vehicle.position_ned_m
        assert math.hypot(x - 16.0, y) < 0.5
    assert times[1] < times[0]


def test_a_mission_uploaded_while_holding_is_flown_from_the_hover_point():
    vehicle = _airborne()
    vehicle.set_mission(_short_mission())
    vehicle.start_mission()
    assert vehicle.flight_mode is FlightMode.MISSION
    assert _run(vehicle, 120.0, lambda v: not v.armed)
    reached = [e.waypoint for e in vehicle.events() if e.kind == "reached"]
    assert reached == [2, 3, 4]  # in the air the takeoff is not flown again


def test_on_the_ekf_the_vehicle_reports_its_estimate():
    vehicle = LiveVehicle(SimSettings(estimator=EstimatorSettings(kind="ekf")), _short_mission())
    assert vehicle.estimate_ned_m is None
    vehicle.start_mission()
    assert _run(vehicle, 60.0, lambda v: v.fsm_mode is Mode.WP_FOLLOW)
    estimate = vehicle.estimate_ned_m
    assert estimate is not None
    assert math.dist(estimate, vehicle.position_ned_m) < 0.5


def test_set_speed_replans_the_legs_not_flown_or_refuses_with_the_planner_s_reason():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    vehicle.set_speed(3.0)
    assert vehicle.plan is not None and vehicle.plan.mission.waypoints[2].v == 3.0
    assert vehicle.mission is not None and vehicle.mission.waypoints[2].v == 2.0  # the user's mission kept
    with pytest.raises(Refused, match="above the maximum"):
        vehicle.set_speed(50.0)
    assert vehicle.plan.mission.waypoints[2].v == 3.0


def test_refusals_say_why():
    vehicle = LiveVehicle(SimSettings())
    with pytest.raises(Refused, match="no mission"):
        vehicle.start_mission()
    with pytest.raises(Refused, match="on the ground"):
        vehicle.arm() or vehicle.hold()
    with pytest.raises(Refused, match="sticks: z"):
        vehicle.sticks(0.0, 0.0, 1.5, 0.0)
    with pytest.raises(Refused, match="takeoff altitude"):
        vehicle.takeoff(-1.0)
    with pytest.raises(Refused, match="cruise speed"):
        vehicle.cruise_speed_mps = 20.0
    with pytest.raises(Refused, match="takeoff altitude"):
        vehicle.takeoff_alt_m = math.nan
    vehicle = _airborne()
    with pytest.raises(Refused, match="already flying"):
        vehicle.takeoff()
    with pytest.raises(Refused, match="needs force"):
        vehicle.disarm()
    vehicle.set_mission(_short_mission())  # holding: accepted
    vehicle.start_mission()
    with pytest.raises(Refused, match="being flown"):
        vehicle.set_mission(_short_mission())
    with pytest.raises(Refused, match="waypoints 0 to 4"):
        vehicle.set_current(9)
    vehicle.disarm(force=True)
    assert vehicle.lost and not vehicle.armed
    with pytest.raises(Refused, match="lost"):
        vehicle.arm()
    assert vehicle.flights()[-1].end is EndReason.INTERRUPTED


def test_the_boot_clock_runs_disarmed_and_event_times_are_boot_times():
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    _run(vehicle, 3.0)
    assert vehicle.time_s == pytest.approx(3.0) and not vehicle.armed
    vehicle.start_mission()
    assert _run(vehicle, 10.0, lambda v: v.fsm_mode is Mode.RUNUP)
    runup = [e for e in vehicle.events() if e.text == "Ground → Runup"]
    assert runup and runup[0].t_s == pytest.approx(3.0 + SimSettings().fsm.ground_time_s + 0.02)


_COMMANDS = ("arm", "disarm", "start_mission", "takeoff", "land", "return_to_launch", "hold", "manual",
             "posctl", "sticks", "set_speed", "set_current", "force", "set_mission", "clear_mission")


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hs.lists(hs.tuples(hs.sampled_from(_COMMANDS), hs.floats(-2.0, 2.0), hs.integers(0, 400)),
                min_size=1, max_size=8))
def test_random_commands_raise_only_refused_and_keep_the_state_finite(sequence):
    vehicle = LiveVehicle(SimSettings(), _short_mission())
    for command, value, ticks in sequence:
        try:
            if command == "manual":
                vehicle.pilot(FlightMode.MANUAL)
            elif command == "posctl":
                vehicle.pilot(FlightMode.POSCTL)
            elif command == "sticks":
                vehicle.sticks(value, -value, abs(value) / 2.0, value / 2.0)
            elif command == "set_speed":
                vehicle.set_speed(abs(value) * 3.0)
            elif command == "set_current":
                vehicle.set_current(int(abs(value) * 3))
            elif command == "force":
                vehicle.disarm(force=True)
            elif command == "takeoff":
                vehicle.takeoff(2.0 + abs(value))
            elif command == "set_mission":
                vehicle.set_mission(_short_mission())
            else:
                getattr(vehicle, command)()
        except Refused as refused:
            assert str(refused) and "\n" not in str(refused)
        for _ in range(ticks):
            vehicle.step()
        state = (*vehicle.position_ned_m, *vehicle.velocity_ned_mps, *vehicle.attitude_rad)
        assert vehicle.lost or all(math.isfinite(value) for value in state)
