"""The rejoin segment after Pilot_assist: geometry, speed schedule and which waypoint it aims at."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from smoothflight.fsm.rejoin import (
    PEAK_ACCEL_FACTOR,
    peak_speed_schedule,
    reachable_speed,
    rejoin_segment,
    rejoin_time_bound_s,
)
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.segment import SegmentKind, horner, point, scheduled_speed, speed_norm, tangent
from tests.fsm.builders import line_plan

SIGMA = np.linspace(0.0, 1.0, 20001)


@pytest.mark.parametrize("v_end", [V_EPSILON, 0.5, 1.7, 3.0])
def test_peak_schedule_starts_at_v_eps_ends_at_v_end_and_peaks_exactly(v_end):
    v_peak = 3.0
    cubic = peak_speed_schedule(v_end, v_peak)
    values = np.polyval(cubic, SIGMA)
    assert values[0] == pytest.approx(V_EPSILON, abs=1e-15)
    assert values[-1] == pytest.approx(v_end, rel=1e-12)
    assert values.max() == pytest.approx(v_peak, rel=1e-7)
    assert values.min() >= V_EPSILON - 1e-15


def test_peak_acceleration_factor_is_the_worst_shape():
    """max over σ of w dw/dσ / w_p² for every end ratio r: 16 √3/18 = 1.5396 at r = 0."""
    worst = 0.0
    for ratio in np.linspace(0.0, 1.0, 101):
        a, b, c, _ = peak_speed_schedule(V_EPSILON + ratio * 1.0, V_EPSILON + 1.0)
        w = np.polyval((a, b, c, 0.0), SIGMA)
        dw = np.polyval((3 * a, 2 * b, c), SIGMA)
        worst = max(worst, float(np.max(w * dw)))
    assert worst == pytest.approx(16.0 * math.sqrt(3.0) / 18.0, rel=1e-6)
    assert worst <= PEAK_ACCEL_FACTOR


def _end(segment):
    return point(segment, 1.0)


def test_rejoin_runs_from_the_vehicle_to_the_waypoint_along_the_plan_tangent():
    plan = line_plan(heading_deg=30.0)
    start = (1.0, 4.0, -8.0)
    segment = rejoin_segment(plan, 1, start, 1.0)
    assert segment.kind is SegmentKind.FLIGHT and segment.start == 1
    assert point(segment, 0.0) == pytest.approx(start, abs=1e-12)
    assert _end(segment) == pytest.approx(plan.mission.waypoints[2].position, abs=1e-12)
    arrive = np.array(tangent(segment, 1.0))
    planned = np.array(tangent(plan.segments[1], 1.0))
    sizes = np.linalg.norm(arrive) * np.linalg.norm(planned)
    assert np.linalg.norm(np.cross(arrive, planned)) <= 1e-12 * sizes
    assert arrive @ planned > 0.0
    length, _ = quad(lambda u: speed_norm(segment, u), 0.0, 1.0, epsabs=1e-13, epsrel=1e-13)
    assert segment.length == pytest.approx(length, rel=1e-10)
    time, _ = quad(lambda s: 1.0 / scheduled_speed(segment, s / length), 0.0, length, limit=200, epsrel=1e-11)
    assert segment.time == pytest.approx(time, rel=1e-7)
    assert horner(segment.v, 1.0) == pytest.approx(2.0, rel=1e-12)


def test_rejoin_keeps_the_reference_acceleration_within_the_limit():
    """v dv/ds ≤ a up to the v_ε offset the factor leaves out (v_ε · w'/l)."""
    plan = line_plan()
    accel = 0.7
    segment = rejoin_segment(plan, 1, (0.0, 2.0, -10.0), accel)
    v = np.polyval(segment.v, SIGMA)
    dv = np.polyval(np.polyder(np.array(segment.v)), SIGMA) / segment.length
    assert np.max(v * dv) <= accel + V_EPSILON * np.max(np.abs(dv)) + 1e-12
    assert v.max() <= reachable_speed(segment.length, accel) + 1e-12


def test_a_waypoint_too_close_for_its_speed_is_skipped_for_the_next():
    plan = line_plan()
    near = rejoin_segment(plan, 1, (9.0, 0.5, -10.0), 1.0)
    assert near.start == 2 and _end(near) == pytest.approx((20.0, 0.0, -10.0), abs=1e-12)
    far = rejoin_segment(plan, 1, (0.0, 1.0, -10.0), 1.0)
    assert far.start == 1 and _end(far) == pytest.approx((10.0, 0.0, -10.0), abs=1e-12)


def test_an_interrupted_landing_rejoins_the_hover_waypoint_above_the_landing_point():
    plan = line_plan(stop_at_end=True, land=True)
    segment = rejoin_segment(plan, 3, (18.0, 2.0, -4.0), 1.0)
    assert segment.start == 2 and segment.kind is SegmentKind.FLIGHT
    assert _end(segment) == pytest.approx((20.0, 0.0, -10.0), abs=1e-12)
    assert horner(segment.v, 1.0) == pytest.approx(V_EPSILON, abs=1e-12)


def test_a_climb_from_the_ground_leaves_straight_up():
    plan = line_plan()
    segment = rejoin_segment(plan, 0, (0.5, 0.0, 0.0), 1.0, climb=True)
    dx, dy, dz = tangent(segment, 0.0)
    assert (dx, dy) == (0.0, 0.0) and dz < 0.0
    assert segment.kind is SegmentKind.TAKEOFF
    assert _end(segment) == pytest.approx((0.0, 0.0, -10.0), abs=1e-12)


def test_no_rejoin_when_already_on_the_waypoint():
    plan = line_plan()
    assert rejoin_segment(plan, 1, (10.0, 0.0, -10.0), 1.0) is None


def test_a_waypoint_behind_the_vehicle_along_its_tangent_is_skipped():
    """Past waypoint 3 (flown east at 2 m/s), rejoining it would mean turning back: aim at 4."""
    plan = line_plan()
    segment = rejoin_segment(plan, 1, (12.0, 0.5, -10.0), 1.0)
    assert segment.start == 2 and _end(segment) == pytest.approx((20.0, 0.0, -10.0), abs=1e-12)


def test_a_zero_speed_waypoint_is_approached_along_the_chord():
    plan = line_plan(stop_at_end=True)
    start = (12.0, 5.0, -10.0)
    segment = rejoin_segment(plan, 2, start, 1.0)
    chord = np.subtract((20.0, 0.0, -10.0), start)
    arrive = np.array(tangent(segment, 1.0))
    assert arrive / np.linalg.norm(arrive) == pytest.approx(chord / np.linalg.norm(chord), abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    index=st.integers(0, 3),
    offset=st.tuples(*[st.floats(-40.0, 40.0)] * 3),
    climb=st.booleans(),
)
def test_the_time_bound_exceeds_every_rejoin_from_within_its_chord(index, offset, climb):
    """The simulator's time limit after a manual window (sim/loop.py) rests on this bound: any
    rejoin from a start at most ``chord`` from its target takes no longer than the bound."""
    plan = line_plan(heading_deg=30.0)
    index = min(index, len(plan.segments) - 1)
    target = plan.mission.waypoints[index + 1].position
    start = tuple(t + o for t, o in zip(target, offset, strict=True))
    segment = rejoin_segment(plan, index, start, 1.0, climb=climb)
    if segment is None:
        return
    chord = math.dist(start, plan.mission.waypoints[segment.start + 1].position)
    # The path is the Hermite's length, at most (1 + 16/27) × chord (triangle inequality on p').
    assert segment.length <= (1.0 + 16.0 / 27.0) * chord * (1.0 + 1e-12)
    assert segment.time <= rejoin_time_bound_s(plan, chord, 1.0)


def test_the_time_bound_is_the_slow_parabola_over_twice_the_chord():
    # The schedule ending in a hover is v = v_ε + 4 w σ(1 − σ), w = v_p − v_ε; over a path L the
    # time is L ∫ dσ / v(σ), here by scipy's quad instead of the plan's Eq. 4 closed forms.
    plan = line_plan(heading_deg=0.0)
    slowest = min(
        max(scheduled_speed(s, k / 64) for k in range(65)) for s in plan.segments
    )
    chord = 200.0
    length = 2.0 * chord
    peak = min(slowest, reachable_speed(length, 1.0))
    w = peak - V_EPSILON
    expected = length * quad(lambda s: 1.0 / (V_EPSILON + 4.0 * w * s * (1.0 - s)), 0.0, 1.0, limit=200)[0]
    assert rejoin_time_bound_s(plan, chord, 1.0) == pytest.approx(expected, rel=1e-9)
