"""m_a = 0 at any tick reaches Pilot_assist; m_a back to 1 rejoins the mission with no jump."""

from __future__ import annotations

import itertools
import math
from functools import cache

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from smoothflight.fsm import FsmConfig, Mode, VehicleReport, initial_state, step
from smoothflight.fsm.heading import wrap
from smoothflight.fsm.render import met_report, render_plan, tick_budget
from smoothflight.mission import V_EPSILON, Settings, Waypoint, make_mission
from smoothflight.trajectory.build import build_plan

TS = 0.02
CONFIG = FsmConfig()
NO_SHRINK = (Phase.explicit, Phase.reuse, Phase.generate)
PILOT_BLEND_S = 2.0
"""The pilot's velocity blends from the reference's to the pilot's own over this long."""


@cache
def plan_and_render():
    """A short mission that visits every state: takeoff to 3 m, two legs at 2 m/s, a hover, a landing."""
    points = [
        Waypoint(0.0, 0.0, 0.0, 0.0),
        Waypoint(0.0, 0.0, 3.0, 0.0, 0.5),
        Waypoint(6.0, 0.0, 3.0, 2.0),
        Waypoint(6.0, 6.0, 3.0, 2.0),
        Waypoint(0.0, 6.0, 3.0, 0.0, 0.5),
        Waypoint(0.0, 6.0, 0.0, 0.0),
    ]
    plan = build_plan(make_mission("pilot-assist", points))
    return plan, render_plan(plan, CONFIG)


def fly(plan, interrupt, hold, pilot_velocity):
    """Render ``plan`` with the pilot holding m_a = 0 for ``hold`` ticks from tick ``interrupt``.

    Meanwhile the vehicle flies on from the reference, its velocity blending towards
    ``pilot_velocity``; it cannot go below the ground, and reports touchdown there.
    """
    state = initial_state(plan, CONFIG)
    out = state.outputs
    rows = [(state.mode, out)]
    position = velocity = start = None
    for k in range(1, tick_budget(plan, CONFIG)):
        if interrupt <= k < interrupt + hold:
            if k == interrupt:
                position, start = np.array(out[:3]), np.array(out[3:6])
            blend = min(1.0, (k - interrupt) * TS / PILOT_BLEND_S)
            velocity = (1.0 - blend) * start + blend * np.asarray(pilot_velocity)
            position = position + TS * velocity
            if position[2] >= 0.0:
                position[2], velocity[2] = 0.0, 0.0
            on_ground = bool(position[2] >= 0.0)
            report = VehicleReport(0, *position.tolist(), *velocity.tolist(), out.psi, 1.0, on_ground)
        else:
            report = met_report(out)
        state, out = step(state, report)
        rows.append((state.mode, out))
        if state.mode is Mode.END and not (out.vx or out.vy or out.vz):
            return state, rows
    raise AssertionError("End not reached")


def largest_velocity_step(outputs):
    v = np.array([o[3:6] for o in outputs])
    return float(np.max(np.linalg.norm(np.diff(v, axis=0), axis=1)))


def short_of_the_floor(out) -> bool:
    """A sinking reference closer to its floor than its gentle braking distance: it must stop at
    the floor (the mission's ``descent_height``, or the ground below it; docs/fsm.md), so its sink rate
    may fall faster than ``brake_decel_mps2`` there."""
    if out.vz <= 0.0:
        return False
    height = Settings().descent_height_m
    floor = -height if out.z < -height else 0.0
    braking = out.vz * math.hypot(out.vx, out.vy, out.vz) / (2.0 * CONFIG.brake_decel_mps2)
    return floor - out.z < braking


def visit_ticks(rendering, mode):
    return np.flatnonzero(rendering.mode == mode)


@pytest.mark.parametrize(
    "mode",
    [Mode.OFF, Mode.GROUND, Mode.RUNUP, Mode.TAKEOFF, Mode.HOVER, Mode.WP_FOLLOW, Mode.WP_LAND, Mode.DESCENT],
)
# No shrinking: each example flies a whole mission, and shrinking one failure took minutes.
@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow], phases=NO_SHRINK)
@given(
    data=st.data(),
    hold=st.integers(1, 400),
    pilot=st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), st.floats(-0.5, 0.5)),
)
def test_pilot_assist_from_every_state_and_a_bumpless_rejoin(mode, data, hold, pilot):
    plan, rendering = plan_and_render()
    ticks = visit_ticks(rendering, mode)
    # Row k is the state after step k; interrupting step k + 1 leaves that state for Pilot_assist.
    interrupt = int(data.draw(st.sampled_from(ticks.tolist()))) + 1
    state, rows = fly(plan, interrupt, hold, pilot)
    modes = [row[0] for row in rows]
    outputs = [row[1] for row in rows]
    assert modes[interrupt] is Mode.PILOT_ASSIST
    assert all(m is Mode.PILOT_ASSIST for m in modes[interrupt : interrupt + hold])
    back = interrupt + hold
    assert modes[back] in (Mode.HOVER, Mode.GROUND, Mode.END)

    # After m_a = 1 no output jumps: v changes no faster than the uninterrupted mission's own
    # references do, or than the brake and rejoin accelerations allow (3 a_rejoin: the tangential
    # limit plus the bend of the rejoin cubic); x moves at most one tick of its speed, plus what
    # that acceleration adds within the tick; ψ at most one tick of the yaw-rate limit.
    after = outputs[back - 1 :]
    natural = largest_velocity_step(rendering_outputs(rendering))
    allowed = max(natural, CONFIG.brake_decel_mps2 * TS, 3.0 * CONFIG.rejoin_accel_mps2 * TS, V_EPSILON)
    gentle = [
        (a, b if not short_of_the_floor(a) else b._replace(vz=a.vz)) for a, b in itertools.pairwise(after)
    ]
    assert max(largest_velocity_step(pair) for pair in gentle) <= allowed + 1e-9
    for a, b in itertools.pairwise(after):
        moved = math.dist(a[:3], b[:3])
        speed = max(math.hypot(*a[3:6]), math.hypot(*b[3:6]))
        assert moved <= TS * (speed + allowed) + 1e-9
        assert abs(wrap(b.psi - a.psi)) <= CONFIG.yaw_rate_limit_rad_s * TS + 1e-12

    assert modes[-1] is Mode.END
    if modes[back] is not Mode.END:
        landed = outputs[-1]
        assert landed[:3] == pytest.approx(plan.mission.waypoints[-1].position, abs=1e-9)
        i_after = [s for s in state.events if s.t_s >= back * TS]
        assert i_after[-1].target is Mode.END


def rendering_outputs(rendering):
    return [tuple(p) + tuple(v) for p, v in zip(rendering.position, rendering.velocity, strict=True)]


def test_interrupting_a_hover_rejoins_towards_the_next_waypoint_and_passes_it_smoothly():
    """Pushed east for 3 s while hovering at the top of the takeoff, the vehicle rejoins segment 1,
    passes waypoint 3 (the tick after it lies on segment 2, the rest of a tick's 2 m/s step past it)
    and goes on at the planned 2 m/s, its velocity changing across the knot by no more than the
    plan's own references do."""
    plan, rendering = plan_and_render()
    k = int(visit_ticks(rendering, Mode.HOVER)[0]) + 1
    state, rows = fly(plan, k, 150, (0.0, 1.0, 0.0))
    rejoin = next(e for e in state.events if "rejoining" in e.reason)
    assert "towards waypoint 3" in rejoin.reason
    passed = next(e for e in state.events if e.t_s > rejoin.t_s and e.source is Mode.WP_FOLLOW)
    assert passed.reason == "passed waypoint 3"
    index = round(passed.t_s / TS)
    before, at = rows[index - 1][1], rows[index][1]
    waypoint = plan.mission.waypoints[2].position
    assert math.dist(at[:3], waypoint) <= TS * 2.0 + 1e-9
    # The tick's 2 m/s step runs up to the waypoint and on past it (chords of the curves: 1e-5 m).
    assert math.dist(before[:3], waypoint) + math.dist(waypoint, at[:3]) == pytest.approx(TS * 2.0, abs=1e-5)
    assert math.hypot(*at[3:6]) == pytest.approx(2.0, rel=1e-9)
    natural = largest_velocity_step(rendering_outputs(rendering))
    assert math.dist(before[3:6], at[3:6]) <= natural
