"""build_plan: the segment layout, the vertical legs, totals, endurance, determinism."""

from __future__ import annotations

import pytest

from smoothflight.errors import MissionError, SmoothflightError
from smoothflight.mission import V_EPSILON, Settings
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents, PlanOptions, PlanOptionsError, PositionMode, SpeedMode
from smoothflight.trajectory.segment import SegmentKind, point
from smoothflight.trajectory.serialise import plan_to_json
from tests.trajectory.missions import EXAMPLE_NAMES, example, flight


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
@pytest.mark.parametrize("speed", list(SpeedMode))
def test_every_example_plans_within_its_endurance(name, speed):
    mission = example(name)
    plan = build_plan(mission, PlanOptions(speed=speed))
    settings = mission.settings
    assert 0.0 < plan.total_time_s <= settings.endurance_s - settings.reserve_s
    assert plan.n == len(mission.waypoints) - 1


def test_segment_layout_takeoff_flight_land():
    mission = example("square-30")
    plan = build_plan(mission)
    kinds = [s.kind for s in plan.segments]
    assert kinds == [SegmentKind.TAKEOFF] + [SegmentKind.FLIGHT] * 4 + [SegmentKind.LAND]
    assert [s.start for s in plan.segments] == list(range(6))
    assert plan.hover_times == mission.hover_times


def test_takeoff_and_landing_are_vertical_straight_lines():
    mission = example("square-30")
    plan = build_plan(mission)
    takeoff, land = plan.segments[0], plan.segments[-1]
    assert point(takeoff, 0.0) == (0.0, 0.0, 0.0)
    assert point(takeoff, 1.0) == (0.0, 0.0, -10.0)
    assert point(takeoff, 0.25) == (0.0, 0.0, -2.5)
    assert point(land, 0.0) == (0.0, 0.0, -10.0)
    assert point(land, 1.0) == (0.0, 0.0, 0.0)
    assert takeoff.length == pytest.approx(10.0, rel=1e-15)
    assert land.length == pytest.approx(10.0, rel=1e-15)


def test_hover_mission_is_takeoff_then_landing():
    plan = build_plan(example("hover"))
    assert [s.kind for s in plan.segments] == [SegmentKind.TAKEOFF, SegmentKind.LAND]
    assert plan.total_hover_s == 30.0
    assert plan.total_time_s == pytest.approx(plan.segments[0].time + plan.segments[1].time + 30.0)


def test_a_mission_that_does_not_land_ends_in_flight():
    plan = build_plan(example("line-3"))
    assert plan.segments[-1].kind is SegmentKind.FLIGHT
    assert plan.total_length_m == pytest.approx(10.0 + 100.0, rel=1e-13)
    # Step: 100 m at 3 m/s after a takeoff; ramp: the first 20 m from v_ε up to 3 m/s.
    step = build_plan(example("line-3"), PlanOptions(speed=SpeedMode.STEP))
    flight_time = sum(s.time for s in step.segments[1:])
    assert flight_time == pytest.approx(100.0 / 3.0, rel=1e-13)


def test_totals_add_segment_times_and_every_hover():
    mission = flight([(0, 0), (20, 0), (20, 20), (0, 20)], [0, 2, 0, 3], hovers=[4, 0, 7, 0])
    plan = build_plan(mission)
    assert plan.total_hover_s == 11.0
    assert plan.total_time_s == pytest.approx(sum(s.time for s in plan.segments) + 11.0, rel=1e-15)
    assert plan.total_length_m == pytest.approx(sum(plan.lengths), rel=1e-15)


def test_endurance_refusal_names_both_times():
    short = Settings(endurance_s=100.0, reserve_s=20.0)
    mission = flight([(0, 0), (30, 0), (30, 30)], [0, 1, 1], settings=short)
    with pytest.raises(MissionError) as caught:
        build_plan(mission)
    predicted = build_plan(flight([(0, 0), (30, 0), (30, 30)], [0, 1, 1])).total_time_s
    message = str(caught.value)
    assert f"predicted time {predicted:.1f} s" in message
    assert "endurance 100 s less the reserve 20 s = 80 s" in message
    assert "\n" not in message


def test_plans_are_deterministic():
    mission = example("complex")
    options = PlanOptions(speed=SpeedMode.HERMITE, ends=EndTangents.REPEAT)
    assert build_plan(mission, options) == build_plan(mission, options)
    assert plan_to_json(build_plan(mission, options)) == plan_to_json(build_plan(mission, options))


def test_options_accept_values_and_refuse_a_bad_tension():
    options = PlanOptions(position="linear", ends="repeat", speed="hermite")
    assert options.position is PositionMode.LINEAR
    assert options.ends is EndTangents.REPEAT
    assert options.speed is SpeedMode.HERMITE
    with pytest.raises(PlanOptionsError, match="alpha"):
        PlanOptions(alpha=-0.1)
    with pytest.raises(PlanOptionsError, match="alpha"):
        PlanOptions(alpha=float("nan"))
    with pytest.raises(PlanOptionsError, match="alpha"):
        PlanOptions(alpha="0.5")


def test_options_refuse_an_unknown_mode_with_the_project_error_listing_the_modes():
    expected = r"position: unknown value 'spline' \(choose one of linear, cardinal\)"
    with pytest.raises(PlanOptionsError, match=expected):
        PlanOptions(position="spline")
    with pytest.raises(PlanOptionsError, match="speed: unknown value 'fast'"):
        PlanOptions(speed="fast")
    assert issubclass(PlanOptionsError, SmoothflightError)


def test_hover_speeds_enter_the_schedule_as_v_epsilon():
    plan = build_plan(example("square-10"))
    first_flight = plan.segments[1]
    assert first_flight.v[3] == V_EPSILON
