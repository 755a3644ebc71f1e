"""The compiled segment tick against the curve's own pieces and hand-worked steps (§6.2, §6.4)."""

from __future__ import annotations

import math

import pytest

from smoothflight.fsm.curve import advance_distance, advance_u, make_curve, position, speed
from smoothflight.fsm.heading import rate_limited
from smoothflight.fsm.segment_tick import segment_tick, velocity_heading
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.segment import Segment, SegmentKind

TS = 0.02
YAW_STEP = math.radians(45.0) * TS


def curve(x, y, z=(0.0, 0.0, 0.0, -10.0), v=(0.0, 0.0, 1.0, 0.5), length=5.0):
    return make_curve(Segment(SegmentKind.FLIGHT, x, y, z, v, length, 1.0, 1))


BENT = curve((1.0, -2.0, 4.0, 0.5), (-0.5, 1.5, 2.0, 1.0))


def test_exact_tick_is_the_distance_step_the_arc_solve_and_the_curve_there():
    l0, u0, x0, y0, z0, psi0 = 1.0, 0.25, 0.9, 1.6, -10.0, 0.3
    l1, u, v, x, y, z, vx, vy, vz, psi = segment_tick(
        BENT.packed, l0, u0, 0.7, x0, y0, z0, psi0, TS, True, True, YAW_STEP
    )
    assert l1 == advance_distance(BENT, l0, TS)
    assert u == advance_u(BENT, u0, l1 - l0)
    assert v == speed(BENT, l1 / BENT.length)
    assert (x, y, z) == position(BENT, u)
    # v_fsm along the step, of length p_v; ψ turns towards the step by at most one yaw step.
    dx, dy, dz = x - x0, y - y0, z - z0
    size = math.sqrt(dx * dx + dy * dy + dz * dz)
    assert (vx, vy, vz) == pytest.approx((v * dx / size, v * dy / size, v * dz / size), rel=1e-15)
    assert psi == pytest.approx(rate_limited(psi0, math.atan2(dy, dx), YAW_STEP), abs=1e-15)


def test_paper_tick_steps_l_by_the_speed_at_the_old_sample():
    """PAPER: l ← l + T_s p_v(l / l_i), u = l / l_i (λ(WP_follow) of §6.4 as written)."""
    l0 = 2.0
    l1, u, v, x, y, z, *_ = segment_tick(
        BENT.packed, l0, 0.4, 1.0, 0.0, 0.0, -10.0, 0.0, TS, False, True, YAW_STEP
    )
    v_old = speed(BENT, l0 / BENT.length)
    assert v == v_old
    assert l1 == l0 + TS * v_old
    assert u == l1 / BENT.length
    assert (x, y, z) == position(BENT, u)


def test_takeoff_and_landing_keep_the_heading():
    *_, psi = segment_tick(BENT.packed, 1.0, 0.25, 0.7, 0.0, 0.0, -10.0, 0.3, TS, True, False, YAW_STEP)
    assert psi == 0.3


def test_the_heading_turns_the_short_way_across_south():
    """Flying west (the step's ψ = π − atan 0.01) from ψ = −π + 0.01: the short way is −0.02 rad across
    ±π, more than one yaw step (0.0157 rad), so ψ turns by −YAW_STEP and wraps to π − 0.0057."""
    line = curve((0.0, 0.0, -10.0, 5.0), (0.0, 0.0, 0.1, 0.0), v=(0.0, 0.0, 0.0, 2.0), length=10.0)
    _, u, *_, psi = segment_tick(
        line.packed, 0.0, 0.0, 2.0, 5.0, 0.0, -10.0, -math.pi + 0.01, TS, True, True, YAW_STEP
    )
    x, y, _ = position(line, u)
    assert math.atan2(y, x - 5.0) == pytest.approx(math.pi - math.atan(0.01), abs=1e-12)
    assert psi == pytest.approx(-math.pi + 0.01 - YAW_STEP + 2.0 * math.pi, abs=1e-12)


def test_the_end_test_gives_nan():
    line = curve((0.0, 0.0, 10.0, 0.0), (0.0, 0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0, 2.0), length=10.0)
    for exact in (True, False):
        _, u, *_ = segment_tick(
            line.packed, 9.99, 0.999, 2.0, 9.99, 0.0, -10.0, 0.0, TS, exact, True, YAW_STEP
        )
        assert math.isnan(u)


def test_a_vertical_step_climbs_at_p_v_and_keeps_the_heading():
    """A degenerate horizontal step (straight up): v_fsm = p_v along the step, ψ unchanged."""
    vx, vy, vz, psi = velocity_heading(0.0, 0.0, -0.04, 0.0, 0.0, -2.0, 2.0, 0.7, True, YAW_STEP)
    assert (vx, vy, vz, psi) == (0.0, 0.0, -2.0, 0.7)


def test_a_vanishing_step_takes_the_tangent():
    vx, vy, vz, psi = velocity_heading(0.0, 0.0, 0.0, 3.0, 4.0, 0.0, 1.0, 0.0, True, 10.0)
    assert (vx, vy, vz) == pytest.approx((0.6, 0.8, 0.0), rel=1e-15)
    assert psi == pytest.approx(math.atan2(4.0, 3.0), rel=1e-15)
    assert velocity_heading(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.2, True, 10.0) == (0.0, 0.0, 0.0, 0.2)


def test_the_speed_never_falls_below_v_epsilon():
    stopping = curve((0.0, 0.0, 10.0, 0.0), (0.0, 0.0, 0.0, 0.0), v=(0.0, 0.0, -1.0, 1.0), length=10.0)
    _, _, v, *_ = segment_tick(
        stopping.packed, 9.95, 0.995, V_EPSILON, 9.95, 0.0, -10.0, 0.0, TS, False, True, YAW_STEP
    )
    assert v == V_EPSILON
