"""Eq. 3 by 8-point Gauss-Legendre against scipy's adaptive quadrature, and Table 1."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from smoothflight.trajectory import segment as seg
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.length import adaptive_lengths, gl_lengths
from smoothflight.trajectory.plan import EndTangents, PlanOptions, PositionMode
from smoothflight.trajectory.segment import GL8_NODES, GL8_WEIGHTS, SegmentKind
from tests.trajectory.missions import EXAMPLE_NAMES, example

TABLE1_REAL_M = 62.8318530717959
TABLE1_GAUSS_LEGENDRE_M = 62.8318530735243
"""Table 1 of the paper: 2πr for r = 10 m, and its Gauss-Legendre figure for the 360 points."""


def _quad_length(segment) -> float:
    value, _ = quad(lambda u: seg.speed_norm(segment, u), 0.0, 1.0, epsabs=1e-15, epsrel=1e-13, limit=500)
    return value


def test_gauss_legendre_rule_is_numpys_and_exact_to_degree_15():
    nodes, weights = np.polynomial.legendre.leggauss(8)
    assert tuple(nodes) == GL8_NODES and tuple(weights) == GL8_WEIGHTS
    # ∫₀¹ u¹⁵ du = 1/16 exactly for an 8-point rule (degree 2N − 1); u¹⁶ is not exact.
    u = 0.5 * (1.0 + nodes)
    assert 0.5 * weights @ u**15 == pytest.approx(1.0 / 16.0, rel=1e-14)
    assert abs(0.5 * weights @ u**16 - 1.0 / 17.0) > 1e-12


@pytest.mark.parametrize("position", [PositionMode.CARDINAL, PositionMode.LINEAR])
@pytest.mark.parametrize("name", [n for n in EXAMPLE_NAMES if n != "circle-360"])
def test_lengths_agree_with_quad_to_1e_10(name, position):
    plan = build_plan(example(name), PlanOptions(position=position))
    for segment in plan.segments:
        assert segment.length == pytest.approx(_quad_length(segment), rel=1e-10, abs=0.0)


@pytest.mark.parametrize("alpha", [0.0, 0.2, 1.0])
@pytest.mark.parametrize("ends", list(EndTangents))
def test_lengths_agree_with_quad_for_other_tensions(alpha, ends):
    plan = build_plan(example("complex"), PlanOptions(alpha=alpha, ends=ends))
    for segment in plan.segments:
        assert segment.length == pytest.approx(_quad_length(segment), rel=1e-10, abs=0.0)


def test_sharp_segments_take_more_panels_and_one_panel_would_miss():
    """A corner of square-30 is where one 8-point rule errs by ~1e-7; the adaptive panels fix it."""
    plan = build_plan(example("square-30"))
    corner = plan.segments[1]
    assert corner.panels > 1
    single = corner._replace(panels=1)
    exact = _quad_length(corner)
    assert abs(seg.arc_length(single, 0.0, 1.0) - exact) > 1e-9 * exact
    assert corner.length == pytest.approx(exact, rel=1e-12)


def test_scalar_arc_length_matches_the_plan_length():
    """The FSM's per-tick ``arc_length`` integrates with the segment's panels: s(1) = l_i."""
    for segment in build_plan(example("complex")).segments:
        assert seg.arc_length(segment, 0.0, 1.0) == pytest.approx(segment.length, rel=1e-14)


def test_vectorised_lengths_match_scalar_rule_panel_by_panel():
    plan = build_plan(example("circle-10"))
    coefficients = np.array([[s.x, s.y, s.z] for s in plan.segments]).transpose(0, 2, 1)
    _lengths, panels = adaptive_lengths(coefficients)
    assert list(panels) == [s.panels for s in plan.segments]
    for panel_count in (1, 2, 4):
        composite = gl_lengths(coefficients, panel_count)
        for segment, value in zip(plan.segments, composite, strict=True):
            probe = segment._replace(panels=panel_count)
            assert value == pytest.approx(seg.arc_length(probe, 0.0, 1.0), rel=1e-13)


def test_table1_circle_length():
    """Table 1: the 360-point circle of radius 10 m, closed, as shipped in examples/circle-360.yaml.

    Why the three figures differ:
    - a Catmull-Rom spline through N points of a circle is not the circle: between the points it
      runs inside it, each interior piece (equal tangents r sin Δ) being r Δ (1 − Δ⁴/80 + O(Δ⁶))
      long for Δ = 2π/N (series of the Hermite piece, checked below against quad); for N = 360
      the closed periodic spline would be 2πr − 7.3e-8 m;
    - the mission is a path, not a periodic curve: at the start/end waypoint the end tangents
      (extrapolated here) follow the chords, not the circle, and those two pieces lose 2.7e-6 m;
    - the paper's 62.8318530735243 is 1.7e-9 m *above* 2πr, which no spline through these points
      reaches from below: it matches 2πr to 2.8e-11 relative, i.e. the length of the circle itself
      to the rounding of its computation, not the length of the spline.
    """
    plan = build_plan(example("circle-360"))
    flight = [s for s in plan.segments if s.kind is SegmentKind.FLIGHT]
    assert len(flight) == 360
    total = sum(s.length for s in flight)
    # Gauss-Legendre agrees with the adaptive quadrature of the very same curve.
    assert total == pytest.approx(sum(_quad_length(s) for s in flight), rel=1e-13)
    delta = 2.0 * math.pi / 360
    interior = 10.0 * delta * (1.0 - delta**4 / 80.0)
    for segment in flight[1:-1]:
        assert segment.length == pytest.approx(interior, rel=1e-12)
    shortfall = TABLE1_REAL_M - total
    ends_shortfall = 2.0 * interior - (flight[0].length + flight[-1].length)
    assert shortfall == pytest.approx(ends_shortfall + 2.0 * math.pi * 10.0 * delta**4 / 80.0, rel=1e-3)
    assert 2e-6 < shortfall < 3e-6
    # The paper's Gauss-Legendre figure lies within 3 µm above ours.
    assert 0.0 < TABLE1_GAUSS_LEGENDRE_M - total < 3e-6


def test_table1_repeat_ends_differ_only_in_the_two_end_pieces():
    repeat = build_plan(example("circle-360"), PlanOptions(ends=EndTangents.REPEAT))
    extrapolate = build_plan(example("circle-360"))
    for a, b in zip(repeat.segments[2:-2], extrapolate.segments[2:-2], strict=True):
        assert a.length == pytest.approx(b.length, rel=1e-14)
    assert repeat.segments[1].length != pytest.approx(extrapolate.segments[1].length, rel=1e-12)


def test_a_spline_that_turns_back_is_split_where_its_speed_vanishes():
    """Unevenly spaced collinear points make Catmull-Rom stop and run backwards: |p'| = |x'| has
    corners at the zeros of x'(u) (by hand: x' = 10.5u² − 7u + 1 for the points 0, 1, 9), which
    uniform panels cannot integrate; the pieces start there and the length is exact."""
    from tests.trajectory.missions import flight

    plan = build_plan(flight([(0, 0), (1, 0), (9, 0)], [0, 1, 1]))
    turning = plan.segments[1]
    roots = sorted(np.roots([10.5, -7.0, 1.0]).real)
    assert turning.x == pytest.approx((3.5, -3.5, 1.0, 0.0))
    for root in roots:
        assert min(abs(b - root) for b in turning.breaks) < 1e-12
    # ∫|x'| = x(1) − x(0) + 2 (x(r1) − x(r2)): forward, back, forward again.
    x = np.poly1d(turning.x)
    exact = x(1) - x(0) + 2.0 * (x(roots[0]) - x(roots[1]))
    assert turning.length == pytest.approx(exact, rel=1e-12)
    assert seg.arc_length(turning, 0.0, 1.0) == pytest.approx(exact, rel=1e-12)
