"""Hand-built plans for the FSM tests: straight segments whose lengths and times are closed forms.

Every segment is a straight line in u (so l_i is the chord and u = l / l_i is exact) with a
constant or linear speed schedule (so t_i = l/v or l ln(v1/v0)/(v1 − v0), Eq. 4).
"""

from __future__ import annotations

import math

from smoothflight.fsm import FsmConfig, FsmState, Mode, VehicleReport, initial_state
from smoothflight.mission import V_EPSILON, Waypoint, make_mission
from smoothflight.trajectory.plan import Plan, PlanOptions
from smoothflight.trajectory.segment import Segment, SegmentKind


def ramp_time(length: float, v0: float, v1: float) -> float:
    """Eq. 4 for a linear schedule from v0 to v1 over ``length``."""
    if v0 == v1:
        return length / v0
    return length * math.log(v1 / v0) / (v1 - v0)


def straight(kind: SegmentKind, start: int, p0, p1, v0: float, v1: float) -> Segment:
    """p(u) = p0 + (p1 − p0) u with p_v(σ) = v0 + (v1 − v0) σ (speeds ≥ v_ε)."""
    length = math.dist(p0, p1)
    axes = [(0.0, 0.0, b - a, a) for a, b in zip(p0, p1, strict=True)]
    return Segment(kind, *axes, (0.0, 0.0, v1 - v0, v0), length, ramp_time(length, v0, v1), start)


def line_plan(
    *, hover_top: float = 1.0, leg_m: float = 10.0, v_leg: float = 2.0, stop_at_end: bool = False,
    land: bool = False, heading_deg: float = 0.0,
) -> Plan:
    """Ground (0, 0) → top (alt 10) → two straight legs along ``heading_deg``; the second ends
    at speed, or in a 1 s hover (``stop_at_end``), optionally followed by a landing."""
    e = (math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg)))
    p = [(0.0, 0.0, 0.0), (0.0, 0.0, -10.0)]
    p.append((leg_m * e[0], leg_m * e[1], -10.0))
    p.append((2 * leg_m * e[0], 2 * leg_m * e[1], -10.0))
    v_end = 0.0 if stop_at_end else v_leg
    points = [
        Waypoint(0.0, 0.0, 0.0, 0.0),
        Waypoint(0.0, 0.0, 10.0, 0.0, hover_top),
        Waypoint(p[2][0], p[2][1], 10.0, v_leg),
        Waypoint(p[3][0], p[3][1], 10.0, v_end, 1.0 if stop_at_end else 0.0),
    ]
    segments = [
        straight(SegmentKind.TAKEOFF, 0, p[0], p[1], V_EPSILON, V_EPSILON + 1.0),
        straight(SegmentKind.FLIGHT, 1, p[1], p[2], V_EPSILON, v_leg),
        straight(SegmentKind.FLIGHT, 2, p[2], p[3], v_leg, max(v_end, V_EPSILON)),
    ]
    if land:
        points.append(Waypoint(p[3][0], p[3][1], 0.0, 0.0))
        ground = (p[3][0], p[3][1], 0.0)
        segments.append(straight(SegmentKind.LAND, 3, p[3], ground, 0.5, 0.5))
    mission = make_mission("hand-built", points)
    return Plan(mission, PlanOptions(), tuple(segments), mission.hover_times)


def at(plan: Plan, mode: Mode, config: FsmConfig | None = None, **fields) -> FsmState:
    """A hand-built state of ``plan`` in ``mode``; ``fields`` override Γ and the held outputs."""
    state = initial_state(plan, config or FsmConfig())
    i = fields.get("i", state.i)
    curve = state.machine.curves[min(i, plan.n - 1)]
    return state._replace(mode=mode, curve=curve, **fields)


def report(state: FsmState, m_a: int = 1, **fields) -> VehicleReport:
    """What a perfect vehicle sitting on ``state``'s outputs reports; ``fields`` override."""
    base = VehicleReport(m_a, state.x, state.y, min(state.z, 0.0), state.vx, state.vy, state.vz, state.psi)
    return base._replace(**fields)
