"""The takeoff in the spline (``TakeoffMode.IN_SPLINE``): the ground start as the first control
point, against the Hermite pieces worked by hand on line-1 (ground (0, 0, 0), top (0, 0, −10),
then (20, 0, −10), (40, 0, −10), … NED)."""

from __future__ import annotations

import dataclasses

import pytest

from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents, PlanOptions, PositionMode, TakeoffMode
from smoothflight.trajectory.segment import SegmentKind, horner, horner_derivative
from tests.trajectory.missions import example

IN_SPLINE = PlanOptions(takeoff=TakeoffMode.IN_SPLINE)


def _tangent(segment, u):
    return tuple(horner_derivative(c, u) for c in (segment.x, segment.y, segment.z))


def test_the_takeoff_leaves_the_ground_vertically_and_arrives_leaning_into_the_first_leg():
    """Catmull-Rom: p'(top) = ½ (x₂ − ground) = (10, 0, −5); with the extrapolated x₋₁ = 2 ground −
    top = (0, 0, 10), p'(ground) = ½ (top − x₋₁) = (0, 0, −10), straight up."""
    plan = build_plan(example("line-1"), IN_SPLINE)
    takeoff, first = plan.segments[0], plan.segments[1]
    assert takeoff.kind is SegmentKind.TAKEOFF and first.kind is SegmentKind.FLIGHT
    assert tuple(horner(c, 0.0) for c in (takeoff.x, takeoff.y, takeoff.z)) == (0.0, 0.0, 0.0)
    top = tuple(horner(c, 1.0) for c in (takeoff.x, takeoff.y, takeoff.z))
    assert top == pytest.approx((0.0, 0.0, -10.0))
    assert _tangent(takeoff, 0.0) == pytest.approx((0.0, 0.0, -10.0))
    assert _tangent(takeoff, 1.0) == pytest.approx((10.0, 0.0, -5.0))
    assert _tangent(first, 0.0) == pytest.approx((10.0, 0.0, -5.0))
    # With the repeated point the ground tangent is ½ (top − ground) instead, still vertical.
    repeated_ends = PlanOptions(takeoff=TakeoffMode.IN_SPLINE, ends=EndTangents.REPEAT)
    repeated = build_plan(example("line-1"), repeated_ends)
    assert _tangent(repeated.segments[0], 0.0) == pytest.approx((0.0, 0.0, -5.0))


def test_the_first_leg_climbs_above_the_hover_and_the_rest_of_the_line_is_straight():
    """z(u) of the first leg: Hermite from −10 to −10 with z' = −5 and 0: z = −5u³ + 10u² − 5u − 10,
    highest at u = 1/3, 20/27 m above the hover (the paper's first-segment curvature, §7.1)."""
    plan = build_plan(example("line-1"), IN_SPLINE)
    first = plan.segments[1]
    assert first.z == pytest.approx((-5.0, 10.0, -5.0, -10.0))
    assert -horner(first.z, 1.0 / 3.0) == pytest.approx(10.0 + 20.0 / 27.0, rel=1e-15)
    segment = build_plan(example("line-1"))
    assert segment.segments[1].z == pytest.approx((0.0, 0.0, 0.0, -10.0))
    # From the second leg on, every tangent is the same as with the separate takeoff.
    assert plan.segments[2:] == segment.segments[2:]
    assert plan.segments[1].length > segment.segments[1].length


@pytest.mark.parametrize(
    ("name", "position"),
    [("line-1", PositionMode.LINEAR), ("square-30", PositionMode.LINEAR), ("hover", PositionMode.CARDINAL)],
)
def test_the_polygon_and_a_mission_without_legs_are_the_same_either_way(name, position):
    """The polygon through the ground start climbs straight up anyway; a mission with no flight leg
    has no spline to put the takeoff in."""
    options = PlanOptions(position=position)
    in_spline = dataclasses.replace(options, takeoff=TakeoffMode.IN_SPLINE)
    assert build_plan(example(name), in_spline).segments == build_plan(example(name), options).segments
