"""Traversal times (Eq. 4) against closed forms and an independent time-domain integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import PlanOptions, SpeedMode
from smoothflight.trajectory.speed import vertical_schedule
from smoothflight.trajectory.timing import cubic_time, linear_times, traversal_times
from tests.trajectory.missions import flight

MICROSECOND = 1e-6


def _inverse_integral_by_roots(cubic) -> float:
    """∫₀¹ dσ / p(σ) by partial fractions over the roots r_k of p (distinct, none in [0, 1]):
    Σ_k [Log(1 − r_k) − Log(−r_k)] / p'(r_k). For complex r_k the path σ − r_k has constant
    non-zero imaginary part, so the principal logarithm never jumps."""
    coefficients = np.trim_zeros(np.asarray(cubic, dtype=float), "f")
    roots = np.roots(coefficients)
    derivative = np.polyder(coefficients)
    total = sum(
        (np.log(1.0 - r + 0j) - np.log(-r + 0j)) / np.polyval(derivative, r) for r in roots
    )
    return float(np.real(total))


def test_ramp_from_a_hover_takes_the_closed_form_of_section_5():
    """A ramp from a hover to v₁ over l takes l ln(v₁/v_ε)/(v₁ − v_ε) (§5)."""
    length, v1 = 10.0, 1.0
    expected = length * math.log(v1 / V_EPSILON) / (v1 - V_EPSILON)
    (time,) = linear_times(np.array([length]), np.array([V_EPSILON]), np.array([v1]))
    assert time == pytest.approx(expected, rel=1e-15)
    plan = build_plan(flight([(0, 0), (6, 8)], [0, v1]), PlanOptions(speed=SpeedMode.RAMP))
    assert plan.segments[1].time == pytest.approx(expected, rel=1e-14)


def test_equal_and_nearly_equal_speeds_tend_to_l_over_v():
    lengths = np.array([12.0, 12.0, 12.0])
    v0 = np.array([3.0, 3.0, 3.0])
    v1 = np.array([3.0, 3.0 * (1 + 1e-13), 3.0 * (1 + 1e-7)])
    times = linear_times(lengths, v0, v1)
    assert times[0] == 4.0
    assert times[1] == pytest.approx(4.0, rel=1e-12)
    # l ln(1 + x)/(v0 x) = (l/v0)(1 − x/2 + …)
    assert times[2] == pytest.approx(4.0 * (1 - 0.5e-7), rel=1e-12)


def test_takeoff_time_matches_the_closed_form_of_its_parabola():
    """p = ε + B σ (1 − σ), B = 4 (v_peak − ε): with roots r₁ = ½ + √(¼ + ε/B) and r₂ = 1 − r₁,
    ∫₀¹ dσ/p = 2 ln(r₁ / (r₁ − 1)) / (B (r₁ − r₂))."""
    peak, length = 1.0, 10.0
    b = 4.0 * (peak - V_EPSILON)
    r1 = 0.5 + math.sqrt(0.25 + V_EPSILON / b)
    r2 = 1.0 - r1
    expected = length * 2.0 * math.log(r1 / (r1 - 1.0)) / (b * (r1 - r2))
    (time,) = traversal_times(np.array([length]), np.array([vertical_schedule(peak)]))
    assert abs(time - expected) < MICROSECOND


outside_real = st.one_of(st.floats(-5.0, -0.05), st.floats(1.05, 6.0))


@st.composite
def cubics_above_epsilon(draw) -> np.ndarray:
    """k (σ − r₁)(σ − r₂)(σ − r₃) with no root in [0, 1]: a real root and a complex pair, or three
    real roots, all at least 0.3 apart (partial fractions are ill-conditioned for close roots);
    the sign of k makes it positive on [0, 1]."""
    if draw(st.booleans()):
        centre, spread = draw(st.floats(-3.0, 4.0)), draw(st.floats(0.15, 3.0))
        roots = [draw(outside_real), complex(centre, spread), complex(centre, -spread)]
    else:
        roots = draw(st.lists(outside_real, min_size=3, max_size=3))
    assume(min(abs(a - b) for i, a in enumerate(roots) for b in roots[i + 1:]) > 0.3)
    coefficients = np.real(np.poly(roots)) * draw(st.floats(0.05, 5.0))
    if np.polyval(coefficients, 0.5) < 0.0:
        coefficients = -coefficients
    assume(np.polyval(coefficients, np.linspace(0.0, 1.0, 401)).min() > 0.02)
    return coefficients


@settings(max_examples=150, deadline=None)
@given(cubics_above_epsilon(), st.floats(1.0, 300.0))
def test_cubic_times_match_partial_fractions_to_a_microsecond(cubic, length):
    expected = length * _inverse_integral_by_roots(cubic)
    (vectorised,) = traversal_times(np.array([length]), cubic[None, :])
    assert abs(vectorised - expected) < MICROSECOND
    assert abs(cubic_time(length, cubic) - expected) < MICROSECOND


def test_a_schedule_clamped_at_epsilon_crawls_at_epsilon():
    """Where p_v < v_ε the schedule is v_ε (§5): that stretch costs its length / v_ε."""
    # p = (σ − ½)² − 0.04 is below v_ε on |σ − ½| < √0.05; above it, partial fractions.
    cubic = np.array([0.0, 1.0, -1.0, 0.25 - 0.04])
    half_width = math.sqrt(0.04 + V_EPSILON)
    length = 20.0
    shifted = cubic.copy()
    clamp = 2 * half_width * length / V_EPSILON
    # ∫ over [0, ½ − w] and [½ + w, 1] of 1/p: by symmetry twice the first; p has roots ½ ± 0.2.
    r_low, r_high = 0.3, 0.7

    def antiderivative(s):
        return math.log(abs((s - r_high) / (s - r_low))) / (r_high - r_low)

    outside = 2.0 * (antiderivative(0.5 - half_width) - antiderivative(0.0))
    expected = clamp + length * outside
    assert abs(cubic_time(length, shifted) - expected) < MICROSECOND
    (vectorised,) = traversal_times(np.array([length]), cubic[None, :])
    assert abs(vectorised - expected) < MICROSECOND


def _flown_time(segment) -> float:
    """Fly the schedule in time: ds/dt = p_v(s / l), until s = l (an independent integration)."""
    a, b, c, d = segment.v
    length = segment.length

    def speed(_t, s):
        sigma = s[0] / length
        return [max(((a * sigma + b) * sigma + c) * sigma + d, V_EPSILON)]

    def arrived(_t, s):
        return s[0] - length

    arrived.terminal = True
    horizon = 10.0 * length / V_EPSILON
    result = solve_ivp(speed, (0.0, horizon), [0.0], method="DOP853", rtol=1e-12, atol=1e-12,
                       events=arrived)
    return float(result.t_events[0][0])


def _fifteen_minute_mission():
    """A 2.6 km zig-zag at 2–8 m/s with hovers at its middle and end: 901 s predicted with ramp
    speeds (most of it the ramps out of and into the hovers, near v_ε)."""
    rng = np.random.default_rng(7)
    points, speeds, hovers = [(0.0, 0.0)], [0.0], [5.0]
    for k in range(1, 31):
        x, y = points[-1]
        points.append((x + 80.0, y + (40.0 if k % 2 else -40.0) * rng.uniform(0.5, 1.0)))
        stop = k % 15 == 0
        speeds.append(0.0 if stop else round(float(rng.uniform(2.0, 8.0)), 1))
        hovers.append(10.0 if stop else 0.0)
    return flight(points, speeds, hovers)


@pytest.mark.parametrize("mode", [SpeedMode.RAMP, SpeedMode.HERMITE, SpeedMode.CATMULL_ROM])
def test_fifteen_minute_mission_time_matches_a_flown_integration_to_a_millisecond(mode):
    """Catmull-Rom dips below v_ε next to the hovers and crawls there (1793 s): the hardest case."""
    plan = build_plan(_fifteen_minute_mission(), PlanOptions(speed=mode))
    if mode is SpeedMode.RAMP:
        assert 14.5 * 60 < plan.total_time_s < 15.5 * 60
    flown = [_flown_time(segment) for segment in plan.segments]
    for segment, time in zip(plan.segments, flown, strict=True):
        assert abs(segment.time - time) < MICROSECOND
    assert abs(plan.total_time_s - (sum(flown) + plan.total_hover_s)) < 1e-3
