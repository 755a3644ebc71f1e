"""Each transition of §6 from a hand-built state, both sides of every guard."""

from __future__ import annotations

import math

import pytest

from smoothflight.fsm import FsmConfig, Mode, initial_state, step
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.render import RenderMode
from tests.fsm.builders import at, line_plan, report

TS = 0.02
PAPER = FsmConfig(render=RenderMode.PAPER)


def test_off_outputs_the_start_at_rest_with_the_first_flight_heading_then_ground():
    plan = line_plan(heading_deg=30.0)
    state = initial_state(plan)
    assert state.mode is Mode.OFF
    out = state.outputs
    assert (out.x, out.y, out.z) == (0.0, 0.0, 0.0)
    assert (out.vx, out.vy, out.vz) == (0.0, 0.0, 0.0)
    assert out.psi == pytest.approx(math.radians(30.0), abs=1e-12)
    assert out.m0 == 0
    new, out = step(state, report(state))
    assert new.mode is Mode.GROUND and out.m0 == 1
    assert (new.i, new.l, new.u, new.v) == (0, 0.0, 0.0, 0.0)
    assert out.psi == state.psi and (out.x, out.y, out.z) == (0.0, 0.0, 0.0)
    assert new.events[-1].source is Mode.OFF and new.events[-1].target is Mode.GROUND
    assert new.events[-1].t_s == pytest.approx(TS)


def test_ground_waits_its_time_then_runup():
    plan = line_plan()
    config = FsmConfig(ground_time_s=1.0)
    ticks = round(1.0 / TS)
    before, _ = step(at(plan, Mode.GROUND, config, ticks=ticks - 1), report(initial_state(plan)))
    assert before.mode is Mode.GROUND and before.ticks == ticks
    after, out = step(at(plan, Mode.GROUND, config, ticks=ticks), report(initial_state(plan)))
    assert after.mode is Mode.RUNUP and out.m0 == 2


def test_ground_after_an_aborted_runup_holds_past_its_time():
    plan = line_plan()
    held, _ = step(at(plan, Mode.GROUND, aborted=True, ticks=10_000), report(initial_state(plan)))
    assert held.mode is Mode.GROUND


@pytest.mark.parametrize("ratio", [0.971, 1.0, 1.029])
def test_runup_goes_to_takeoff_when_the_rotor_is_within_tolerance(ratio):
    plan = line_plan()
    state = at(plan, Mode.RUNUP)
    new, out = step(state, report(state, rotor_speed_ratio=ratio))
    assert new.mode is Mode.TAKEOFF and out.m0 == 3


@pytest.mark.parametrize("ratio", [0.969, 1.031])
def test_runup_waits_while_the_rotor_is_outside_tolerance(ratio):
    plan = line_plan()
    state = at(plan, Mode.RUNUP, ticks=5)
    new, _ = step(state, report(state, rotor_speed_ratio=ratio))
    assert new.mode is Mode.RUNUP and new.ticks == 6


def test_runup_timeout_aborts_to_ground_with_a_reason():
    plan = line_plan()
    config = FsmConfig(runup_timeout_s=2.0)
    state = at(plan, Mode.RUNUP, config, ticks=round(2.0 / TS))
    new, _ = step(state, report(state, rotor_speed_ratio=0.5))
    assert new.mode is Mode.GROUND and new.aborted
    assert "timeout" in new.events[-1].reason and "0.500" in new.events[-1].reason


def test_takeoff_paper_iteration_is_l_plus_ts_pv_and_climbs_at_pv():
    """§6.2: l_{k+1} = l_k + T_s p_v(u_k), u = l / l_i, v_takeoff = (0, 0, −p_v) in NED."""
    plan = line_plan()
    segment = plan.segments[0]
    l0 = 3.0
    state = at(plan, Mode.TAKEOFF, PAPER, l=l0, u=l0 / segment.length, v=1.0, z=-l0, psi=0.7)
    new, out = step(state, report(state))
    pv = V_EPSILON + 1.0 * (l0 / 10.0)
    assert new.l == l0 + TS * pv
    assert new.u == new.l / 10.0
    assert out.z == pytest.approx(-new.l, abs=1e-12)
    assert (out.vx, out.vy) == (0.0, 0.0) and out.vz == pytest.approx(-pv, rel=1e-12)
    assert out.psi == 0.7 and new.mode is Mode.TAKEOFF


def test_takeoff_exact_distance_is_the_ramp_ode_solution():
    """ARC_LENGTH: dl/dt = v0 + a l has l(T) = (l0 + v0/a) e^{aT} − v0/a."""
    plan = line_plan()
    v0, a = V_EPSILON, 1.0 / 10.0
    l0 = 2.0
    state = at(plan, Mode.TAKEOFF, l=l0, u=l0 / 10.0, v=v0 + a * l0, z=-l0)
    new, out = step(state, report(state))
    exact = (l0 + v0 / a) * math.exp(a * TS) - v0 / a
    assert new.l == pytest.approx(exact, rel=1e-12)
    assert out.vz == pytest.approx(-(v0 + a * new.l), rel=1e-12)


def test_takeoff_end_test_both_sides():
    """u ≥ 1 − T_s v / l_i ends the takeoff in Hover at waypoint 2 (i + 1); just below, it flies on.

    The hand-built schedule is p_v = v_ε + σ, so the edge l = l_i − T_s p_v(l / l_i) solves
    l (1 + T_s / l_i) = l_i − T_s v_ε.
    """
    plan = line_plan()
    edge = (10.0 - TS * V_EPSILON) / (1.0 + TS / 10.0)
    v = V_EPSILON + edge / 10.0
    low = edge - 1e-6
    below = at(plan, Mode.TAKEOFF, PAPER, l=low, u=low / 10.0, v=V_EPSILON + low / 10.0, z=-low)
    new, _ = step(below, report(below))
    assert new.mode is Mode.TAKEOFF and 0.0 <= new.u < 1.0
    on = at(plan, Mode.TAKEOFF, PAPER, l=edge, u=edge / 10.0, v=v, z=-edge, psi=0.3)
    new, out = step(on, report(on))
    assert new.mode is Mode.HOVER and new.i == 1
    assert (out.x, out.y, out.z) == (0.0, 0.0, -10.0)
    assert (out.vx, out.vy, out.vz) == (0.0, 0.0, 0.0) and out.psi == 0.3 and out.m0 == 4


def test_hover_counts_t_h_up_to_t_hi_then_wp_follow_on_the_same_segment():
    plan = line_plan(hover_top=1.0)
    ticks = round(1.0 / TS)
    state = at(plan, Mode.HOVER, i=1, ticks=ticks - 1, x=0.0, y=0.0, z=-10.0)
    new, out = step(state, report(state))
    assert new.mode is Mode.HOVER and new.t_h == pytest.approx(1.0)
    assert (out.vx, out.vy, out.vz) == (0.0, 0.0, 0.0)
    state = at(plan, Mode.HOVER, i=1, ticks=ticks, x=0.0, y=0.0, z=-10.0)
    new, out = step(state, report(state))
    assert new.mode is Mode.WP_FOLLOW and new.i == 1 and new.u == 0.0 and new.l == 0.0
    assert (out.x, out.y, out.z) == (0.0, 0.0, -10.0) and out.m0 == 5
    assert math.hypot(out.vx, out.vy) == pytest.approx(V_EPSILON)


def test_hover_at_the_last_waypoint_ends_in_end():
    plan = line_plan(stop_at_end=True)
    state = at(plan, Mode.HOVER, i=3, ticks=round(1.0 / TS), x=20.0, y=0.0, z=-10.0)
    new, out = step(state, report(state))
    assert new.mode is Mode.END and out.m0 == 9 and (out.x, out.z) == (20.0, -10.0)


def test_hover_before_a_landing_segment_goes_to_wp_land():
    plan = line_plan(stop_at_end=True, land=True)
    state = at(plan, Mode.HOVER, i=3, ticks=round(1.0 / TS), x=20.0, y=0.0, z=-10.0)
    new, out = step(state, report(state))
    assert new.mode is Mode.WP_LAND and new.i == 3 and out.m0 == 6


def test_wp_follow_renders_p_of_u_new_with_the_paper_velocity_and_heading():
    """§6.4 with u = l / l_i: x = p(u_new), v = p_v(u) (cos ψ, sin ψ, 0), ψ = atan2(Δy, Δx)."""
    plan = line_plan(heading_deg=30.0)
    l0 = 4.0
    e = (math.cos(math.radians(30.0)), math.sin(math.radians(30.0)))
    state = at(
        plan, Mode.WP_FOLLOW, PAPER, i=1, l=l0, u=l0 / 10.0, v=1.0, x=l0 * e[0], y=l0 * e[1], z=-10.0,
        psi=math.radians(30.0),
    )
    new, out = step(state, report(state))
    pv = V_EPSILON + (2.0 - V_EPSILON) * (l0 / 10.0)
    l1 = l0 + TS * pv
    assert new.l == l1 and new.v == pv
    assert (out.x, out.y) == pytest.approx((l1 * e[0], l1 * e[1]), abs=1e-12)
    assert out.z == -10.0 and out.vz == 0.0
    assert (out.vx, out.vy) == pytest.approx((pv * e[0], pv * e[1]), rel=1e-9)
    assert out.psi == pytest.approx(math.radians(30.0), abs=1e-9)


def _follow_at_end(plan, i, v, start, direction):
    """A WP_follow state on segment i exactly at the end test's edge l = l_i − T_s v."""
    length = plan.segments[i].length
    edge = length - TS * v
    x = start[0] + direction[0] * edge
    y = start[1] + direction[1] * edge
    return at(plan, Mode.WP_FOLLOW, PAPER, i=i, l=edge, u=edge / length, v=v, x=x, y=y, z=-10.0)


def test_wp_follow_end_at_a_speed_waypoint_continues_on_the_next_segment():
    plan = line_plan()
    state = _follow_at_end(plan, 1, 2.0, (0.0, 0.0), (1.0, 0.0))
    new, out = step(state, report(state))
    assert new.mode is Mode.WP_FOLLOW and new.i == 2 and new.u == 0.0
    assert (out.x, out.y, out.z) == (10.0, 0.0, -10.0)
    assert math.hypot(out.vx, out.vy) == pytest.approx(2.0)
    before = at(plan, Mode.WP_FOLLOW, PAPER, i=1, l=state.l - 1e-6, u=(state.l - 1e-6) / 10.0, v=2.0,
                x=state.x - 1e-6, z=-10.0)
    new, _ = step(before, report(before))
    assert new.mode is Mode.WP_FOLLOW and new.i == 1


def test_wp_follow_end_at_the_last_waypoint_at_speed_is_end_and_brakes():
    plan = line_plan()
    state = _follow_at_end(plan, 2, 2.0, (10.0, 0.0), (1.0, 0.0))
    new, out = step(state, report(state))
    assert new.mode is Mode.END and new.i == plan.n
    assert (out.x, out.y, out.z) == (20.0, 0.0, -10.0) and out.vx == pytest.approx(2.0)
    _, out = step(new, report(new))
    assert out.vx == pytest.approx(2.0 - FsmConfig().brake_decel_mps2 * TS)
    assert out.x == pytest.approx(20.0 + TS * out.vx)


def test_wp_follow_end_at_a_zero_speed_waypoint_is_hover_even_at_the_last_one():
    plan = line_plan(stop_at_end=True)
    state = _follow_at_end(plan, 2, 0.011, (10.0, 0.0), (1.0, 0.0))
    new, out = step(state, report(state))
    assert new.mode is Mode.HOVER and new.i == 3
    assert (out.x, out.y, out.z, out.vx, out.vy) == (20.0, 0.0, -10.0, 0.0, 0.0)


def test_wp_land_descends_until_the_descent_height_then_descent():
    plan = line_plan(stop_at_end=True, land=True)
    config = FsmConfig(render=RenderMode.PAPER)
    assert plan.mission.settings.descent_height_m == 1.0
    state = at(plan, Mode.WP_LAND, config, i=3, l=5.0, u=0.5, v=0.5, x=20.0, z=-5.0)
    new, out = step(state, report(state))
    assert new.mode is Mode.WP_LAND and out.vz == pytest.approx(0.5)
    assert out.z == pytest.approx(-5.0 + TS * 0.5)
    low = at(plan, Mode.WP_LAND, config, i=3, l=9.0, u=0.9, v=0.5, x=20.0, z=-1.0)
    new, out = step(low, report(low))
    assert new.mode is Mode.DESCENT and out.m0 == 7


def test_wp_land_prefers_the_sonar_height_when_reported():
    plan = line_plan(stop_at_end=True, land=True)
    state = at(plan, Mode.WP_LAND, PAPER, i=3, l=9.5, u=0.95, v=0.5, x=20.0, z=-0.5)
    new, _ = step(state, report(state, height_agl_m=2.0))
    assert new.mode is Mode.WP_LAND
    new, _ = step(state, report(state, z=-3.0, height_agl_m=0.8))
    assert new.mode is Mode.DESCENT


def test_wp_land_touchdown_ends_where_the_vehicle_sits():
    plan = line_plan(stop_at_end=True, land=True)
    state = at(plan, Mode.WP_LAND, i=3, l=5.0, u=0.5, v=0.5, x=20.0, z=-5.0)
    new, out = step(state, report(state, touchdown=True, z=0.0))
    assert new.mode is Mode.END and (out.z, out.vz) == (0.0, 0.0)


def test_descent_ramps_its_sink_rate_until_touchdown():
    plan = line_plan(stop_at_end=True, land=True)
    config = FsmConfig()
    assert (plan.mission.settings.descent_speed_mps, plan.mission.settings.descent_ramp_mps2) == (0.3, 0.5)
    state = at(plan, Mode.DESCENT, config, i=3, v=0.05, x=20.0, z=-0.8)
    new, out = step(state, report(state))
    assert new.mode is Mode.DESCENT and out.vz == pytest.approx(0.05 + 0.5 * TS)
    assert out.z == pytest.approx(-0.8 + TS * out.vz)
    near = at(plan, Mode.DESCENT, config, i=3, v=0.295, x=20.0, z=-0.8)
    _, out = step(near, report(near))
    assert out.vz == pytest.approx(0.3)
    new, out = step(state, report(state, touchdown=True))
    assert new.mode is Mode.END and out.vz == 0.0


@pytest.mark.parametrize(
    "mode", [Mode.OFF, Mode.GROUND, Mode.RUNUP, Mode.TAKEOFF, Mode.HOVER, Mode.WP_FOLLOW, Mode.WP_LAND,
             Mode.DESCENT],
)
def test_m_a_zero_sends_every_state_to_pilot_assist_keeping_gamma(mode):
    """δ_ext(s, m_a = 0) = (Pilot_assist, ⟨i, l, t_h, u, v⟩); λ follows the vehicle."""
    plan = line_plan(stop_at_end=True, land=True)
    state = at(plan, mode, i=2, l=3.0, u=0.3, v=1.5)
    vehicle = report(state, m_a=0, x=1.0, y=2.0, z=-3.0, vx=0.5, vy=-0.5, vz=0.1, psi=4.0)
    new, out = step(state, vehicle)
    assert new.mode is Mode.PILOT_ASSIST and out.m0 == 8
    assert (new.i, new.l, new.u, new.v) == (2, 3.0, 0.3, 1.5)
    assert (out.x, out.y, out.z, out.vx, out.vy, out.vz) == (1.0, 2.0, -3.0, 0.5, -0.5, 0.1)
    assert out.psi == pytest.approx(4.0 - 2.0 * math.pi)
    kept, _ = step(new, vehicle)
    assert kept.mode is Mode.PILOT_ASSIST
    same, _ = step(state, vehicle._replace(m_a=1))
    assert same.mode is not Mode.PILOT_ASSIST


def test_end_is_terminal_even_for_m_a_zero():
    plan = line_plan()
    state = at(plan, Mode.END, i=plan.n, x=20.0, z=-10.0)
    for m_a in (0, 1):
        new, out = step(state, report(state, m_a=m_a))
        assert new.mode is Mode.END and out.m0 == 9


def test_leaving_pilot_assist_in_the_air_holds_the_vehicle_then_brakes_to_a_stop():
    """The first Hover tick repeats the vehicle's state; then v falls by a·T_s per tick and x
    integrates it, so the reference stops v²/(2a) ahead (here 0.5² / 2 = 0.125 m, within a tick)."""
    plan = line_plan()
    config = FsmConfig(brake_decel_mps2=1.0)
    state = at(plan, Mode.PILOT_ASSIST, config, i=2, x=12.0, y=1.0, z=-9.0, vx=0.5)
    vehicle = report(state, x=12.0, y=1.0, z=-9.0, vx=0.5, psi=0.2)
    new, out = step(state, vehicle)
    assert new.mode is Mode.HOVER and new.rejoin and out.m0 == 4
    assert (out.x, out.y, out.z, out.vx, out.vy, out.vz, out.psi) == (12.0, 1.0, -9.0, 0.5, 0.0, 0.0, 0.2)
    new, out = step(new, report(new))
    assert out.vx == pytest.approx(0.5 - TS) and out.x == pytest.approx(12.0 + TS * out.vx)
    while out.vx > 0.0:
        new, out = step(new, report(new))
    assert new.mode is Mode.HOVER
    steps = round(0.5 / TS)
    assert out.x == pytest.approx(12.0 + TS * sum(0.5 - TS * k for k in range(1, steps + 1)), abs=1e-12)
    assert out.x == pytest.approx(12.0 + 0.5**2 / 2.0, abs=TS * 0.5)


@pytest.mark.parametrize(("height", "sink"), [(3.0, 5.0), (1.5, 2.0), (0.6, 3.0), (10.0, 6.0), (10.0, 1.0)])
def test_braking_a_fast_descent_stops_the_reference_above_the_ground(height, sink):
    """Braking 5 m/s of sink at 1 m/s² takes 12.5 m: from 3 m up the gentle brake would carry the
    reference 9.5 m into the ground. It stops at the mission's ``descent_height`` instead (or, below
    that height, above the ground), slowing no harder than v_z² / (2 room) requires."""
    plan = line_plan()
    config = FsmConfig(brake_decel_mps2=1.0)
    floor = plan.mission.settings.descent_height_m
    state = at(plan, Mode.PILOT_ASSIST, config, i=2, x=12.0, z=-height, vx=1.0, vz=sink)
    new, out = step(state, report(state, x=12.0, z=-height, vx=1.0, vz=sink))
    assert new.mode is Mode.HOVER
    lowest = floor if height > floor else 0.0
    room = height - lowest
    sinks, heights = [out.vz], [-out.z]
    while out.vx or out.vz:
        new, out = step(new, report(new))
        sinks.append(out.vz)
        heights.append(-out.z)
    assert min(heights) >= lowest - 1e-12
    free = sink * math.hypot(1.0, sink) / 2.0
    if free <= room:  # room enough: the common brake, unchanged
        assert sinks[1] == pytest.approx(sink * (1.0 - TS / math.hypot(1.0, sink)), rel=1e-12)
    else:
        assert sinks[1] == pytest.approx(max(sink - TS * sink**2 / (2.0 * room), 0.0), rel=1e-12)
        assert heights[-1] == pytest.approx(lowest, abs=sink * TS)


def test_leaving_pilot_assist_on_the_ground_before_takeoff_starts_again_at_ground():
    plan = line_plan()
    state = at(plan, Mode.PILOT_ASSIST, i=0)
    new, out = step(state, report(state, touchdown=True, x=1.0, y=1.0, z=0.0))
    assert new.mode is Mode.GROUND and new.rejoin and (out.x, out.y, out.z) == (1.0, 1.0, 0.0)


def test_leaving_pilot_assist_on_the_ground_later_ends_the_mission():
    plan = line_plan()
    state = at(plan, Mode.PILOT_ASSIST, i=2)
    new, _ = step(state, report(state, touchdown=True, x=5.0, z=0.0))
    assert new.mode is Mode.END and "not resumed" in new.events[-1].reason


def _rejoin_from(plan, x, y, config):
    state = at(plan, Mode.HOVER, config, i=1, rejoin=True, ticks=round(1.0 / TS) - 1, x=x, y=y, z=-10.0)
    held, _ = step(state, report(state))
    assert held.mode is Mode.HOVER
    return step(held, report(held))


def _end_point(segment):
    return tuple(sum(axis) for axis in (segment.x, segment.y, segment.z))


def test_hover_after_pilot_assist_rejoins_towards_the_interrupted_segments_end():
    """From (0.5, 3) the rejoin is longer than its 9.96 m chord, so it can reach 2 m/s within
    1 m/s² (v_ε + √(a l / 1.54) > 2.5 m/s): it ends at waypoint 3, the end of segment 1."""
    plan = line_plan()
    config = FsmConfig(rejoin_hold_s=1.0, rejoin_accel_mps2=1.0)
    new, out = _rejoin_from(plan, 0.5, 3.0, config)
    assert new.mode is Mode.WP_FOLLOW and new.i == 1 and not new.rejoin
    segment = new.curve.segment
    assert segment is not plan.segments[1]
    assert (out.x, out.y, out.z) == pytest.approx((0.5, 3.0, -10.0), abs=1e-12)
    assert _end_point(segment) == pytest.approx((10.0, 0.0, -10.0), abs=1e-12)


def test_a_rejoin_too_short_to_reach_the_planned_speed_aims_at_the_next_waypoint():
    """From (8, 1) the 2.2 m chord allows at most about 1.3 m/s at 1 m/s² < 2 m/s planned at
    waypoint 3, so the rejoin flies on to waypoint 4 and Γ's i becomes 2."""
    plan = line_plan()
    config = FsmConfig(rejoin_hold_s=1.0, rejoin_accel_mps2=1.0)
    new, _ = _rejoin_from(plan, 8.0, 1.0, config)
    assert new.mode is Mode.WP_FOLLOW and new.i == 2
    assert _end_point(new.curve.segment) == pytest.approx((20.0, 0.0, -10.0), abs=1e-12)
