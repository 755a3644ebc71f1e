"""Rendering whole plans: the invariants of §6 over random missions, and every example mission."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.fsm.render import render_plan, segment_times, visits
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.render import RenderMode, plan_arrays, scheduled_speeds
from smoothflight.trajectory.segment import SegmentKind, scheduled_speed
from tests.fsm.expectations import expected_states
from tests.fsm.strategies import missions, options

TS = 0.02
EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.yaml"))
SEGMENT_MODES = (Mode.TAKEOFF, Mode.WP_FOLLOW, Mode.WP_LAND)


def check_invariants(rendering):
    """Every property §6 and docs/fsm.md promise for a render with every report met."""
    plan = rendering.plan
    mission = plan.mission
    modes, i, u, dist = rendering.mode, rendering.i, rendering.u, rendering.l
    position, velocity = rendering.position, rendering.velocity

    assert np.all((u >= 0.0) & (u < 1.0))
    for array in (position, velocity, rendering.psi, u, dist):
        assert np.all(np.isfinite(array))
    assert np.all(np.abs(rendering.psi) <= math.pi)

    # Speed references equal the schedule p_v(l / l_i) (ARC_LENGTH: at the new l), never below v_ε.
    flying = np.flatnonzero(np.isin(modes, SEGMENT_MODES))
    arrays = plan_arrays(plan)
    expected = scheduled_speeds(arrays, i[flying], dist[flying] / arrays.lengths[i[flying]])
    np.testing.assert_allclose(np.linalg.norm(velocity[flying], axis=1), expected, rtol=1e-9)
    # ... and the reference never moves against its own velocity.
    step = np.diff(position, axis=0)
    assert np.all(np.einsum("ij,ij->i", step, velocity[1:]) >= -1e-12)

    # Waypoints are reached in order: i never decreases or skips. The first tick of each waypoint's
    # index sits on it (a hover, or End at speed) or, at a knot flown through, the rest of a tick's
    # step past it along the next segment (the tick in which it was passed is carried over).
    assert np.all(np.diff(i) >= 0) and np.all(np.diff(i) <= 1)
    assert i[-1] == plan.n
    for w in range(1, plan.n + 1):
        first = np.flatnonzero(i == w)[0]
        if modes[first] in SEGMENT_MODES:
            peak = max(abs(c) for c in plan.segments[w].v) * 4.0
            assert dist[first] <= TS * peak + 1e-9
            assert math.dist(position[first], mission.waypoints[w].position) <= dist[first] + 1e-9
        else:
            assert position[first] == pytest.approx(mission.waypoints[w].position, abs=1e-9)

    # No time is lost at the waypoints: waypoint w is first shown in the tick after the plan's time
    # to reach it (Eq. 4 times and hovers from the takeoff's start), however many came before.
    takeoff = np.flatnonzero(modes == Mode.TAKEOFF)[0]
    planned = rendering.t[takeoff]
    last_airborne = plan.n - 1 if mission.lands else plan.n
    for w in range(1, last_airborne + 1):
        planned += plan.segments[w - 1].time + (plan.hover_times[w - 1] if w > 1 else 0.0)
        first = np.flatnonzero(i == w)[0]
        assert -1e-6 <= rendering.t[first] - planned <= TS + 1e-6, (w, rendering.t[first] - planned)

    # Each hover lasts t_hi within one T_s; each takeoff and flight segment lasts its Eq. 4 time
    # t_i within one T_s.
    runs = visits(rendering)
    starts = np.concatenate([[0], np.flatnonzero(np.diff(modes) != 0) + 1])
    for run, start in zip(runs, starts, strict=True):
        if run.mode is Mode.HOVER:
            t_hi = plan.hover_times[i[start]]
            assert t_hi - TS - 1e-9 <= run.duration_s <= t_hi + TS + 1e-9
    entries = np.flatnonzero(np.diff(i) == 1) + 1
    for begin, end in zip(np.concatenate([[np.flatnonzero(modes == Mode.TAKEOFF)[0]], entries[:-1]]), entries,
                          strict=True):
        if modes[begin] not in (Mode.TAKEOFF, Mode.WP_FOLLOW):
            continue
        segment = plan.segments[i[begin]]
        if segment.kind is SegmentKind.LAND:
            continue
        duration = rendering.t[end] - rendering.t[begin]
        assert abs(duration - segment.time) <= TS + 1e-9, (i[begin], duration, segment.time)

    # The path ends in End, at rest, having entered End at the last waypoint.
    assert modes[-1] == Mode.END and not np.any(velocity[-1])
    first_end = np.flatnonzero(modes == Mode.END)[0]
    assert position[first_end] == pytest.approx(mission.waypoints[-1].position, abs=1e-9)
    assert [run.mode for run in runs] == expected_states(mission)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mission=missions(), plan_options=options)
def test_random_missions_keep_every_invariant(mission, plan_options):
    check_invariants(render_plan(build_plan(mission, plan_options)))


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mission=missions(max_flight_waypoints=3))
def test_paper_mode_is_l_plus_ts_pv_and_u_equals_l_over_l_i(mission):
    """§6.2 literally: l_{k+1} = l_k + T_s p_v(l_k / l_i), u = l / l_i, v_fsm = p_v(u_k)."""
    plan = build_plan(mission)
    rendering = render_plan(plan, FsmConfig(render=RenderMode.PAPER))
    modes, i, u, dist = rendering.mode, rendering.i, rendering.u, rendering.l
    same = np.flatnonzero(
        np.isin(modes[1:], SEGMENT_MODES) & (modes[1:] == modes[:-1]) & (i[1:] == i[:-1]) & (dist[1:] > 0.0)
    )
    assert same.size > 0
    for k in same:
        segment = plan.segments[i[k]]
        pv = scheduled_speed(segment, dist[k] / segment.length)
        assert dist[k + 1] == dist[k] + TS * pv
        assert u[k + 1] == dist[k + 1] / segment.length
        assert np.linalg.norm(rendering.velocity[k + 1]) == pytest.approx(pv, rel=1e-12)
    assert modes[-1] == Mode.END


def test_paper_mode_lags_a_ramp_from_hover_as_euler_predicts():
    """Euler on dl/dt = v₀ + a l multiplies v by (1 + a T_s) per tick, so reaching v₁ takes
    ⌈ln(v₁/v₀) / ln(1 + a T_s)⌉ ticks against Eq. 4's ln(v₁/v₀)/a: ≈ ln(v₁/v₀) T_s / 2 longer."""
    plan = build_plan(load_mission(EXAMPLES[0].parent / "line-5.yaml"))
    rendering = render_plan(plan, FsmConfig(render=RenderMode.PAPER))
    segment = plan.segments[1]
    assert segment.v[0] == segment.v[1] == 0.0
    v0, v1 = segment.v[3], segment.v[2] + segment.v[3]
    a = (v1 - v0) / segment.length
    rows = np.flatnonzero((rendering.i == 1) & (rendering.mode == Mode.WP_FOLLOW))
    duration = rendering.t[rows[-1] + 1] - rendering.t[rows[0]]
    euler = math.log(v1 / v0) / math.log1p(a * TS) * TS
    assert duration == pytest.approx(euler, abs=2 * TS)
    assert duration - segment.time == pytest.approx(math.log(v1 / v0) * TS / 2, abs=2 * TS)


def test_arc_length_rendering_moves_at_the_scheduled_speed_along_the_curve():
    """Between ticks the reference covers exactly l_{k+1} − l_k of arc (scipy quad of |p'|,
    < 1e-6 relative), and l_k is the arc from u = 0 (the trajectory's Gauss-Legendre length)."""
    from scipy.integrate import quad

    from smoothflight.trajectory.segment import arc_length, speed_norm

    plan = build_plan(load_mission(EXAMPLES[0].parent / "circle-10.yaml"))
    rendering = render_plan(plan)
    modes, i, u, dist = rendering.mode, rendering.i, rendering.u, rendering.l
    pairs = np.flatnonzero((modes[1:] == Mode.WP_FOLLOW) & (modes[:-1] == Mode.WP_FOLLOW) & (i[1:] == i[:-1]))
    checked = pairs[:: max(1, pairs.size // 400)]
    worst = 0.0
    for k in checked:
        segment = plan.segments[i[k]]
        arc, _ = quad(lambda t, s=segment: speed_norm(s, t), u[k], u[k + 1], epsabs=1e-14, epsrel=1e-13)
        worst = max(worst, abs(arc / (dist[k + 1] - dist[k]) - 1.0))
        assert arc_length(segment, 0.0, u[k + 1]) == pytest.approx(dist[k + 1], rel=1e-9, abs=1e-9)
    assert worst < 1e-6


def test_arc_length_rendering_departs_from_the_paper_on_the_circle():
    """u = l / l_i is exact only where |p'| is constant; on the circle the two renders differ."""
    plan = build_plan(load_mission(EXAMPLES[0].parent / "circle-10.yaml"))
    exact = render_plan(plan)
    paper = render_plan(plan, FsmConfig(render=RenderMode.PAPER))
    k = np.flatnonzero(exact.mode == Mode.WP_FOLLOW)[len(np.flatnonzero(exact.mode == Mode.WP_FOLLOW)) // 2]
    assert exact.i[k] == paper.i[k]
    assert abs(exact.u[k] - exact.l[k] / plan.segments[exact.i[k]].length) > 1e-6


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_example_renders_to_its_last_waypoint_in_the_expected_order(path):
    """Final position = last waypoint, states in the mission's order, and every invariant."""
    check_invariants(render_plan(build_plan(load_mission(path))))


def test_step_is_pure_so_a_flight_replays_bit_for_bit():
    """Stepping twice from the same state gives the same result; two renders are identical."""
    from smoothflight.fsm import initial_state, step
    from smoothflight.fsm.render import met_report

    plan = build_plan(load_mission(EXAMPLES[0].parent / "square-10.yaml"))
    state = initial_state(plan)
    outputs = state.outputs
    for _ in range(3000):
        state, outputs = step(state, met_report(outputs))
    report = met_report(outputs)
    assert step(state, report) == step(state, report)
    first, second = render_plan(plan), render_plan(plan)
    for name in ("t", "mode", "position", "velocity", "psi", "i", "u", "l"):
        np.testing.assert_array_equal(getattr(first, name), getattr(second, name))
    assert first.events == second.events


def test_arc_length_rendering_stays_exact_across_a_vanishing_tangent():
    """Catmull-Rom through unevenly spaced collinear points stops and turns back inside a
    segment (|p'| = 0 there: the plan's ``breaks``); the steps across it keep their arc exact."""
    from scipy.integrate import quad

    from smoothflight.mission import Waypoint, make_mission
    from smoothflight.trajectory.segment import arc_length, speed_norm

    points = [Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0), Waypoint(1, 0, 10, 2), Waypoint(10, 0, 10, 2),
              Waypoint(11, 0, 10, 2), Waypoint(30, 0, 10, 1)]
    plan = build_plan(make_mission("turn-back", points))
    bent = [k for k, s in enumerate(plan.segments) if s.breaks]
    assert bent
    rendering = render_plan(plan)
    modes, i, u, dist = rendering.mode, rendering.i, rendering.u, rendering.l
    for index in bent:
        segment = plan.segments[index]
        rows = np.flatnonzero((modes == Mode.WP_FOLLOW) & (i == index))
        for k in rows[:-1]:
            cuts = [b for b in segment.breaks if u[k] < b < u[k + 1]] or None
            arc, _ = quad(lambda t, s=segment: speed_norm(s, t), u[k], u[k + 1], points=cuts,
                          epsabs=1e-14, epsrel=1e-13)
            assert arc == pytest.approx(dist[k + 1] - dist[k], rel=1e-6, abs=1e-12)
        assert arc_length(segment, 0.0, u[rows[-1]]) == pytest.approx(dist[rows[-1]], abs=1e-9)
    check_invariants(rendering)



def _flight_time(rendering) -> float:
    """From Takeoff's first tick to touchdown's (the first tick on the ground after the takeoff),
    or, for a mission that does not land, to the first tick at its last waypoint plus the hover
    planned there (a hover shorter than a tick is still shown for one, before End)."""
    plan, modes, t = rendering.plan, rendering.mode, rendering.t
    takeoff = np.flatnonzero(modes == Mode.TAKEOFF)[0]
    if plan.mission.lands:
        landing = np.flatnonzero(modes == Mode.WP_LAND)[0]
        end = landing + np.flatnonzero(rendering.position[landing:, 2] >= 0.0)[0]
        return float(t[end] - t[takeoff])
    last = np.flatnonzero(rendering.i == plan.n)[0]
    return float(t[last] - t[takeoff]) + plan.hover_times[plan.n]


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mission=missions(max_flight_waypoints=120), plan_options=options)
def test_the_rendered_total_is_the_plans_within_a_tick_for_any_number_of_segments(mission, plan_options):
    """The tick in which a waypoint is reached is carried into the next state, so the rendered
    total is the plan's (Eq. 4 + hovers + the landing as flown) within one T_s, not one per segment.
    A landing adds its own tick once: WP_land hands over to Descent on the tick after the height is
    reached (the report decides the next tick), and touchdown falls between ticks."""
    plan = build_plan(mission, plan_options)
    rendering = render_plan(plan)
    bound = (2.0 if mission.lands else 1.0) * TS + 1e-6
    assert -bound <= _flight_time(rendering) - plan.total_time_s <= bound


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_plan_json_times_are_the_rendered_times(path, capsys):
    """``plan --json``'s segment times are ``render``'s within one T_s each (the landing
    included: WP_land to the descent height, then Descent), and its total within 1 s."""
    import json

    from smoothflight.cli.main import main

    assert main(["plan", str(path), "--json"]) == 0
    planned = json.loads(capsys.readouterr().out)
    rendering = render_plan(build_plan(load_mission(path)))
    rendered = segment_times(rendering)
    for segment, time in zip(planned["segments"], rendered, strict=True):
        assert abs(time - segment["time_s"]) <= TS + 1e-9, (segment["index"], time, segment["time_s"])
    assert abs(_flight_time(rendering) - planned["total_time_s"]) <= 1.0



def test_a_render_keeps_a_float_per_column_per_tick():
    """The rows live in one float table, sized from the plan's predicted time: a margin of a few
    ticks per segment, never the doubling that an underestimate would cost."""
    for path in EXAMPLES:
        plan = build_plan(load_mission(path))
        rendering = render_plan(plan)
        table = rendering.position.base
        assert table is rendering.t.base and table.dtype == np.float64 and table.shape[1] == 12
        assert rendering.t.size <= table.shape[0] <= rendering.t.size + 4 * plan.n + 16 + round(10.0 / TS)
