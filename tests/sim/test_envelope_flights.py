"""Every mission the validator accepts flies: fast straight lines under the smooth and the
non-smooth configurations, and random missions (speeds up to max_speed, turns, climbs) that fly to
completion under every configuration or are refused by the plan in one line."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smoothflight.errors import MissionError
from smoothflight.mission import Waypoint, check_turns, make_mission
from smoothflight.sim.check import flight_problems
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.feasibility import check_envelope


def straight(v: float, length_m: float = 300.0):
    """Takeoff, ``length_m`` north reaching v in steps of at most 5 m/s and slowing the same way,
    a hover, landing (a step of the speed schedule must stay within what the autopilot follows)."""
    speeds = [min(v, 5.0), v, v, min(v, 5.0)]
    xs = [length_m * k / 5 for k in range(1, 5)]
    flight = [Waypoint(x, 0, 10, s) for x, s in zip(xs, speeds, strict=True)]
    points = [Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0, 3), *flight, Waypoint(length_m, 0, 10, 0, 3)]
    return make_mission(f"line-{v:g}", [*points, Waypoint(length_m, 0, 0, 0)])


@pytest.mark.parametrize("config", ["sr", "nn"])
@pytest.mark.parametrize("v", [8.0, 10.0])
def test_a_fast_straight_line_flies_to_completion(v, config):
    plan = build_plan(straight(v), configuration(config).options())
    check_envelope(plan)
    flight = fly(plan, SimSettings(seed=0))
    assert flight_problems(flight.log, lands=True, flies=True) == []
    # It flew the speed asked (a step schedule's lag is caught up faster still).
    fastest = max(math.hypot(n, e) for n, e in zip(flight.log["vx_fsm"], flight.log["vy_fsm"], strict=True))
    flown = (flight.log["u"] ** 2 + flight.log["v"] ** 2 + flight.log["w"] ** 2) ** 0.5
    assert fastest == pytest.approx(v) and flown.max() >= 0.95 * v


@st.composite
def missions(draw):
    """Takeoff, two to four flight waypoints (legs 40–160 m turning up to 120°, speeds 1 m/s to
    max_speed, climbs and descents of up to 20 m a leg above 5 m), a stop, a hover, landing."""
    x, y, alt = 0.0, 0.0, draw(st.floats(5.0, 20.0))
    heading = draw(st.floats(-math.pi, math.pi))
    points = [Waypoint(0, 0, 0, 0), Waypoint(0, 0, alt, 0, 2)]
    for _ in range(draw(st.integers(2, 4))):
        heading += math.radians(draw(st.floats(-120.0, 120.0)))
        leg = draw(st.floats(40.0, 160.0))
        x, y = round(x + leg * math.cos(heading), 3), round(y + leg * math.sin(heading), 3)
        alt = round(max(5.0, alt + draw(st.floats(-20.0, 20.0))), 3)
        points.append(Waypoint(x, y, alt, round(draw(st.floats(1.0, 10.0)), 2)))
    heading += math.radians(draw(st.floats(-90.0, 90.0)))
    leg = draw(st.floats(40.0, 120.0))
    x, y = round(x + leg * math.cos(heading), 3), round(y + leg * math.sin(heading), 3)
    points += [Waypoint(x, y, alt, 0, 2), Waypoint(x, y, 0, 0)]
    return points, draw(st.integers(0, 3))


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(missions())
def test_a_random_mission_flies_under_every_configuration_or_is_refused_in_one_line(drawn):
    points, seed = drawn
    try:
        mission = make_mission("random", points, source="random.yaml")
        check_turns(mission)
    except MissionError as error:
        assert "\n" not in str(error) and str(error).startswith("random.yaml: ")
        return
    for name in CONFIGURATIONS:
        try:
            plan = build_plan(mission, configuration(name).options())
            check_envelope(plan)
        except MissionError as error:
            assert "\n" not in str(error) and str(error).startswith("random.yaml: waypoint ")
            continue
        flight = fly(plan, SimSettings(seed=seed))
        assert flight_problems(flight.log, lands=True, flies=True) == [], (name, points)
