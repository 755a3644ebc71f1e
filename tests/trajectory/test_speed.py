"""Speed schedules (§5, §7.1, §8 Fig. 19): step, ramp, Catmull-Rom, Hermite, and the vertical legs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents, PlanOptions, SpeedMode
from smoothflight.trajectory.speed import (
    HOVER_SLOPE_RATIO,
    catmull_rom_schedule,
    flight_schedules,
    hermite_schedule,
    ramp_schedule,
    step_schedule,
    vertical_schedule,
)
from tests.trajectory.missions import example, flight

SIGMA = np.linspace(0.0, 1.0, 401)


def _values(cubic, sigma=SIGMA):
    a, b, c, d = cubic
    return ((a * sigma + b) * sigma + c) * sigma + d


def _slope(cubic, sigma):
    a, b, c, _ = cubic
    return (3 * a * sigma + 2 * b) * sigma + c


def test_step_flies_the_end_speed_or_the_start_speed_into_a_hover():
    speeds = np.array([0.0, 2.0, 3.0, 0.0])
    schedules = step_schedule(speeds)
    assert [tuple(s) for s in schedules] == [(0, 0, 0, 2.0), (0, 0, 0, 3.0), (0, 0, 0, 3.0)]


def test_ramp_is_linear_between_epsilon_substituted_speeds():
    schedules = ramp_schedule(np.array([0.0, 2.0, 1.0]))
    np.testing.assert_allclose(_values(schedules[0], np.array([0.0, 0.5, 1.0])), [V_EPSILON, 1.005, 2.0])
    np.testing.assert_allclose(_values(schedules[1], np.array([0.0, 1.0])), [2.0, 1.0])
    assert schedules[:, :2].tolist() == [[0.0, 0.0], [0.0, 0.0]]


@pytest.mark.parametrize("ends", list(EndTangents))
def test_catmull_rom_uses_neighbour_speeds_and_is_c1_in_sigma(ends):
    speeds = np.array([0.0, 1.0, 3.0, 3.5, 2.0, 0.0])
    q = np.maximum(speeds, V_EPSILON)
    schedules = catmull_rom_schedule(speeds, ends)
    for k in range(1, len(speeds) - 1):
        expected = 0.5 * (q[k + 1] - q[k - 1])
        assert _slope(schedules[k - 1], 1.0) == pytest.approx(expected, abs=1e-12)
        assert _slope(schedules[k], 0.0) == pytest.approx(expected, abs=1e-12)
    first = q[1] - q[0] if ends is EndTangents.EXTRAPOLATE else 0.5 * (q[1] - q[0])
    assert _slope(schedules[0], 0.0) == pytest.approx(first, abs=1e-12)
    np.testing.assert_allclose([_values(s, 0.0) for s in schedules], q[:-1], atol=1e-12)
    np.testing.assert_allclose([_values(s, 1.0) for s in schedules], q[1:], atol=1e-12)


def test_catmull_rom_overshoots_where_the_paper_says_it_does():
    """Fig. 19: the Catmull-Rom speed overshoots at the end of an acceleration onto a plateau."""
    schedule = catmull_rom_schedule(np.array([0.0, 2.0, 2.0, 2.0]), EndTangents.REPEAT)[1]
    assert _values(schedule).max() > 2.0 + 0.05


speed_lists = st.lists(
    st.tuples(st.sampled_from([0.5, 1.0, 2.0, 3.5, 4.0, 6.0]), st.booleans()), min_size=1, max_size=9
).map(lambda moves: ([0.0] + [v for speed, stop in moves for v in ((speed, 0.0) if stop else (speed,))])[:10])
"""Waypoint speeds from a hover, never two hovers in a row: each stop follows a moving waypoint."""


@settings(max_examples=100, deadline=None)
@given(speed_lists, st.data())
def test_step_ramp_and_hermite_never_overshoot_their_end_speeds(speeds, data):
    speeds = np.array(speeds)
    lengths = np.array(data.draw(st.lists(st.floats(1.0, 200.0), min_size=len(speeds) - 1,
                                          max_size=len(speeds) - 1)))
    q = np.maximum(speeds, V_EPSILON)
    for mode in (SpeedMode.STEP, SpeedMode.RAMP, SpeedMode.HERMITE):
        for k, cubic in enumerate(flight_schedules(speeds, lengths, mode, EndTangents.EXTRAPOLATE)):
            values = _values(cubic)
            assert values.min() >= min(q[k], q[k + 1]) - 1e-12
            assert values.max() <= max(q[k], q[k + 1]) + 1e-12


@settings(max_examples=100, deadline=None)
@given(speed_lists, st.data())
def test_hermite_is_c1_against_distance_except_at_hovers(speeds, data):
    """No sharp bends: dv/ds = p_v'(σ)/l_i is continuous at every knot where the vehicle moves."""
    speeds = np.array(speeds)
    lengths = np.array(data.draw(st.lists(st.floats(1.0, 200.0), min_size=len(speeds) - 1,
                                          max_size=len(speeds) - 1)))
    schedules = hermite_schedule(speeds, lengths)
    for k in range(1, len(speeds) - 1):
        if speeds[k] <= V_EPSILON:
            continue
        before = _slope(schedules[k - 1], 1.0) / lengths[k - 1]
        after = _slope(schedules[k], 0.0) / lengths[k]
        assert before == pytest.approx(after, rel=1e-9, abs=1e-12)


moving_speed_lists = st.lists(st.floats(0.5, 12.0), min_size=4, max_size=9)


@settings(max_examples=100, deadline=None)
@given(moving_speed_lists, st.data())
def test_hermite_matches_scipy_pchip_between_interior_knots(speeds, data):
    """Away from hovers and the two end knots the schedule is PCHIP in distance (Fritsch-Butland
    slopes, length-weighted): scipy's PchipInterpolator through (s_k, v_k) is the oracle for the
    knot slopes and for the values in between."""
    speeds = np.array(speeds)
    lengths = np.array(data.draw(st.lists(st.floats(1.0, 200.0), min_size=len(speeds) - 1,
                                          max_size=len(speeds) - 1)))
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    pchip = PchipInterpolator(knots, speeds)
    oracle_slopes = pchip.derivative()(knots)
    schedules = hermite_schedule(speeds, lengths)
    for k in range(1, len(speeds) - 1):
        arriving = _slope(schedules[k - 1], 1.0) / lengths[k - 1]
        leaving = _slope(schedules[k], 0.0) / lengths[k]
        scale = np.max(np.abs(np.diff(speeds) / lengths))
        # The slopes are differences of speeds: rounding leaves a few ulp of the speeds themselves
        # over the shortest leg, however flat the schedule.
        rounding = 16.0 * np.finfo(float).eps * np.max(np.abs(speeds)) / np.min(lengths)
        assert arriving == pytest.approx(oracle_slopes[k], rel=1e-9, abs=1e-12 * scale + rounding)
        assert leaving == pytest.approx(oracle_slopes[k], rel=1e-9, abs=1e-12 * scale + rounding)
    for k in range(1, len(speeds) - 2):
        expected = pchip(knots[k] + SIGMA * lengths[k])
        np.testing.assert_allclose(_values(schedules[k]), expected, rtol=1e-9, atol=1e-9)


def test_hermite_interior_slope_weights_by_hand():
    """The weights of Fritsch-Butland by hand: lengths 10 and 30, chord slopes 0.1 and 0.2 (m/s per
    m); w₁ = 2·30 + 10 = 70 on the slope before, w₂ = 30 + 2·10 = 50 on the slope after, so
    m = 120 / (70/0.1 + 50/0.2) = 120/950. Swapping the weights gives 120/850."""
    speeds = np.array([1.0, 2.0, 8.0])
    lengths = np.array([10.0, 30.0])
    first, second = hermite_schedule(speeds, lengths)
    assert _slope(first, 1.0) / 10.0 == pytest.approx(120.0 / 950.0, rel=1e-12)
    assert _slope(second, 0.0) / 30.0 == pytest.approx(120.0 / 950.0, rel=1e-12)


def test_hermite_shape_between_two_hovers():
    """Hover → 4 m/s → hover: steep start (2× the chord), flat at the peak, steep stop."""
    speeds = np.array([0.0, 4.0, 0.0])
    lengths = np.array([40.0, 40.0])
    up, down = hermite_schedule(speeds, lengths)
    chord = 4.0 - V_EPSILON
    assert _slope(up, 0.0) == pytest.approx(HOVER_SLOPE_RATIO * chord)
    assert _slope(up, 1.0) == pytest.approx(0.0, abs=1e-12)
    assert _slope(down, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert _slope(down, 1.0) == pytest.approx(-HOVER_SLOPE_RATIO * chord)
    # The parabola v_ε + Δ(2σ − σ²): near linear, never more than Δ/4 above the ramp.
    np.testing.assert_allclose(_values(up), V_EPSILON + chord * (2 * SIGMA - SIGMA**2), atol=1e-12)


def test_hermite_is_faster_than_ramp_and_catmull_rom():
    """§8: the ideal shape "grows faster (reducing traversal time)" than the ramp and Catmull-Rom."""
    for name in ("square-30", "circle-30", "complex", "line-3"):
        times = {mode: build_plan(example(name), PlanOptions(speed=mode)).total_time_s for mode in SpeedMode}
        assert times[SpeedMode.HERMITE] < times[SpeedMode.RAMP]
        assert times[SpeedMode.HERMITE] < times[SpeedMode.CATMULL_ROM]


def test_vertical_schedule_rises_to_the_takeoff_speed_and_back():
    cubic = vertical_schedule(1.5)
    assert _values(cubic, np.array([0.0, 0.5, 1.0])).tolist() == pytest.approx([V_EPSILON, 1.5, V_EPSILON])
    assert _values(cubic).min() >= V_EPSILON - 1e-15
    assert _values(cubic).max() == pytest.approx(1.5)


def test_plan_uses_the_mission_takeoff_and_landing_speeds():
    mission = example("hover")
    plan = build_plan(mission)
    takeoff, land = plan.segments
    assert _values(takeoff.v, 0.5) == pytest.approx(mission.settings.takeoff_speed_mps)
    assert _values(land.v, 0.5) == pytest.approx(mission.settings.landing_speed_mps)


def test_schedules_follow_the_waypoint_speeds_in_a_plan():
    mission = flight([(0, 0), (20, 0), (20, 20), (0, 20)], [0, 1.5, 3.0, 0], hovers=[2, 0, 0, 2])
    for mode in (SpeedMode.RAMP, SpeedMode.CATMULL_ROM, SpeedMode.HERMITE):
        plan = build_plan(mission, PlanOptions(speed=mode))
        for segment in plan.segments[1:]:
            v0 = max(mission.waypoints[segment.start].v, V_EPSILON)
            v1 = max(mission.waypoints[segment.start + 1].v, V_EPSILON)
            assert _values(segment.v, 0.0) == pytest.approx(v0, abs=1e-12)
            assert _values(segment.v, 1.0) == pytest.approx(v1, abs=1e-12)
