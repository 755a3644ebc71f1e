"""Arc-length rendering (Newton on the Gauss-Legendre length) and the paper's u = l / l_i."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from scipy.integrate import quad

from smoothflight.trajectory import segment as seg
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents, PlanOptions
from smoothflight.trajectory.render import (
    RENDER_BLOCK,
    RenderMode,
    paper_departure,
    plan_arrays,
    sample_distances,
    sample_plan,
    u_at_distances,
)
from smoothflight.trajectory.segment import SegmentKind
from tests.trajectory.missions import example, flight, random_flights


def _kinks(segment, u0: float, u1: float) -> list[float]:
    """Where a component of p'(u) changes sign inside (u0, u1): |p'| has a corner there when the
    curve stops and turns back, and quad's error estimate is not to be trusted across a corner."""
    points = []
    for cubic in (segment.x, segment.y, segment.z):
        a, b, c, _ = cubic
        for root in np.roots([3.0 * a, 2.0 * b, c]) if (a or b) else []:
            if abs(root.imag) < 1e-12 and u0 < root.real < u1:
                points.append(float(root.real))
    return sorted(points)


def _curve_length(segment, u0: float, u1: float, pieces: int = 1) -> float:
    """∫|p'| du by quad. Where quad warns that roundoff kept it from its tolerance (a random
    flight's segment once read 2.7e-8 m short of a 100,000-node Gauss-Legendre sum that agrees
    with the plan to 2e-13 m), the integral is taken again in 64 pieces."""
    edges = np.linspace(u0, u1, pieces + 1)
    total = 0.0
    for a, b in itertools.pairwise(edges):
        value, *_, warning = quad(
            lambda u: seg.speed_norm(segment, u), a, b, epsabs=1e-14, epsrel=1e-13, limit=200,
            points=_kinks(segment, a, b) or None, full_output=1,
        )
        if isinstance(warning, str) and pieces == 1:
            return _curve_length(segment, u0, u1, pieces=64)
        total += value
    return total


@pytest.mark.parametrize("name", ["circle-10", "circle-50", "square-30", "complex"])
def test_arc_length_rendering_moves_at_exactly_the_scheduled_speed(name):
    """Consecutive samples Δs apart are Δs apart along the curve (quad of |p'|): a point whose s
    advances at p_v moves at p_v, |speed along the curve − p_v| < 1e-6 relative."""
    plan = build_plan(example(name))
    samples = sample_plan(plan, spacing_m=0.5)
    worst = 0.0
    for k in range(samples.distance_m.size - 1):
        i = samples.segment[k]
        if samples.segment[k + 1] != i:
            continue
        along = _curve_length(plan.segments[i], samples.u[k], samples.u[k + 1])
        step = samples.distance_m[k + 1] - samples.distance_m[k]
        worst = max(worst, abs(along / step - 1.0))
    assert worst < 1e-6


@pytest.mark.parametrize("name", ["circle-10", "square-30"])
def test_paper_rendering_speed_is_off_by_the_parameter_speed(name):
    """With u = l / l_i a point moves along the curve at p_v |p'(u)| / l_i (chain rule)."""
    plan = build_plan(example(name))
    samples = sample_plan(plan, spacing_m=0.5, mode=RenderMode.PAPER)
    arrays = plan_arrays(plan)
    np.testing.assert_allclose(samples.u, (samples.distance_m - arrays.starts[samples.segment])
                               / arrays.lengths[samples.segment], atol=1e-12)
    for k in range(0, samples.distance_m.size - 1, 7):
        i = samples.segment[k]
        if samples.segment[k + 1] != i or plan.segments[i].kind is not SegmentKind.FLIGHT:
            continue
        u0, u1 = samples.u[k], samples.u[k + 1]
        along = _curve_length(plan.segments[i], u0, u1) / (samples.distance_m[k + 1] - samples.distance_m[k])
        segment = plan.segments[i]
        simpson = (seg.speed_norm(segment, u0) + 4 * seg.speed_norm(segment, 0.5 * (u0 + u1))
                   + seg.speed_norm(segment, u1)) / 6.0
        assert along == pytest.approx(simpson / segment.length, rel=1e-6)


def test_paper_departure_on_a_straight_line_with_the_papers_ends():
    """line-1 with [x1 x1 x2 x3]: p'(0) = ½ (x2 − x1) is half the chord, so u = l / l_i starts at
    half speed (−50 %); with the extrapolated ends the line is uniform and the departure is 0."""
    repeat = paper_departure(build_plan(example("line-1"), PlanOptions(ends=EndTangents.REPEAT)))
    assert repeat.max_speed_error == pytest.approx(0.5, abs=1e-12)
    extrapolate = paper_departure(build_plan(example("line-1")))
    assert extrapolate.max_speed_error < 1e-12
    assert extrapolate.max_offset_m < 1e-9


def test_paper_departure_shrinks_with_finer_circle_points():
    """The 360-point circle is nearly uniform in u; 12 points are not (interior pieces of a
    Catmull-Rom circle have |p'| varying by O(Δ²))."""
    coarse = paper_departure(build_plan(example("circle-10")))
    fine = paper_departure(build_plan(example("circle-360")))
    assert fine.max_speed_error < coarse.max_speed_error / 100
    assert coarse.max_offset_m > 0.01 > fine.max_offset_m


@pytest.mark.parametrize("name", ["complex", "circle-30"])
def test_vectorised_inverse_matches_the_fsm_scalar_inverse(name):
    plan = build_plan(example(name))
    samples = sample_plan(plan, spacing_m=3.0)
    arrays = plan_arrays(plan)
    for k in range(samples.distance_m.size):
        i = samples.segment[k]
        s = samples.distance_m[k] - arrays.starts[i]
        assert samples.u[k] == pytest.approx(seg.u_at_distance(plan.segments[i], s), abs=1e-10)


@settings(max_examples=30, deadline=None)
@given(random_flights(min_points=3))
def test_inverse_length_is_exact_on_random_flights(mission):
    plan = build_plan(mission)
    arrays = plan_arrays(plan)
    segments = np.repeat(np.arange(plan.n), 5)
    fractions = np.tile([0.0, 0.13, 0.5, 0.87, 1.0], plan.n)
    u = u_at_distances(arrays, segments, fractions * arrays.lengths[segments])
    for i, fraction, value in zip(segments, fractions, u, strict=True):
        segment = plan.segments[i]
        assert _curve_length(segment, 0.0, value) == pytest.approx(fraction * segment.length,
                                                                   rel=1e-9, abs=1e-9)


def test_distances_are_clipped_to_the_plan():
    plan = build_plan(example("square-10"))
    total = plan.total_length_m
    samples = sample_distances(plan, np.array([-5.0, 0.0, total, total + 5.0]))
    start, end = plan.mission.waypoints[0].position, plan.mission.waypoints[-1].position
    np.testing.assert_allclose(samples.position_ned_m[:2], [start, start], atol=1e-12)
    np.testing.assert_allclose(samples.position_ned_m[2:], [end, end], atol=1e-9)
    assert samples.u[0] == 0.0 and samples.u[-1] == 1.0


def test_rendering_in_blocks_changes_nothing():
    """sample_distances works RENDER_BLOCK samples at a time: any other split gives the same bits."""
    plan = build_plan(example("complex"))
    distance = np.linspace(0.0, plan.total_length_m, 2 * RENDER_BLOCK + 123)
    whole = sample_distances(plan, distance)
    parts = [sample_distances(plan, part) for part in np.split(distance, [7, RENDER_BLOCK + 5000])]
    for field in ("segment", "u", "position_ned_m", "speed_mps"):
        joined = np.concatenate([getattr(part, field) for part in parts])
        assert np.array_equal(getattr(whole, field), joined), field


def test_sample_plan_passes_through_every_waypoint_at_the_spacing():
    mission = flight([(0, 0), (25, 0), (25, 25), (0, 25)], [0, 2, 3, 0], hovers=[1, 0, 0, 1])
    plan = build_plan(mission)
    samples = sample_plan(plan, spacing_m=0.7)
    assert np.diff(samples.distance_m).max() <= 0.7 + 1e-12
    for waypoint in mission.waypoints:
        nearest = np.linalg.norm(samples.position_ned_m - np.array(waypoint.position), axis=1).min()
        assert nearest < 1e-9
    # The scheduled speed at a waypoint is its speed (v_ε for a hover).
    starts = plan_arrays(plan).starts
    for i, s in enumerate(starts[1:], start=1):
        k = int(np.searchsorted(samples.distance_m, s))
        assert samples.speed_mps[k] == pytest.approx(max(mission.waypoints[i].v, 0.01), abs=1e-12)


def test_sample_plan_refuses_a_non_positive_spacing():
    with pytest.raises(ValueError, match="spacing_m must be positive"):
        sample_plan(build_plan(example("hover")), spacing_m=0.0)
