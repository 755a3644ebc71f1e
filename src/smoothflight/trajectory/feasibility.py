"""Whether the autopilot can follow a plan: the reference's velocity jumps and climb rates against
the cascade's limits (``smoothflight.envelope``, docs/control.md "The envelope").

A step speed schedule (§7.1 nn, sn) or a polygon's corner (nn, nr) makes the reference velocity
jump at a waypoint; the vehicle then falls behind (or runs ahead) by ``envelope.follow_lag_m`` of
the jump, and past ``envelope.max_velocity_jump_mps()`` that lag would take it near the health
monitor's distance limit. The altitude loop's climb-rate command is limited, so a segment may not
climb or descend faster than ``envelope.MAX_CLIMB_RATE_MPS``.

Like ``mission.check_turns`` this is a rule for flying, applied by the commands that fly or
render a plan, not by ``build_plan``: a plan is still a plan, and its algebra is tested on any.
"""

from __future__ import annotations

import numpy as np

from smoothflight import envelope
from smoothflight.errors import MissionError
from smoothflight.mission import V_EPSILON, Mission
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import Plan, PlanOptions
from smoothflight.trajectory.segment import Segment, SegmentKind, scheduled_speed, tangent
from smoothflight.trajectory.timing import minimum_speeds

SLOPE_SAMPLES = 17
"""Points of u ∈ [0, 1] at which a flight segment's climb slope |z'| / |p'| is searched for its
peak (exact for the straight segments; a Catmull-Rom segment's slope varies smoothly)."""


def _velocity(segment: Segment, end: float) -> np.ndarray:
    """The reference velocity at u = σ = ``end`` (0 or 1): the schedule's speed along the tangent."""
    direction = np.array(tangent(segment, end))
    norm = float(np.linalg.norm(direction))
    if norm == 0.0:
        return np.zeros(3)
    return scheduled_speed(segment, end) * direction / norm


def check_envelope(plan: Plan) -> None:
    """Refuse a plan the autopilot cannot follow: MissionError naming the waypoint and the limit.

    At a waypoint where the vehicle stops (v ≤ v_ε) the reference arrives and leaves from rest,
    elsewhere it passes from one segment to the next: each change of velocity there must stay
    within the jump the cascade follows. A mission ending airborne is not followed past its end.
    """
    mission = plan.mission
    segments = plan.segments
    jump_max = envelope.max_velocity_jump_mps()
    waypoints = mission.waypoints
    for k, segment in enumerate(segments):
        start = waypoints[segment.start]
        before = _velocity(segments[k - 1], 1.0) if k > 0 and start.v > V_EPSILON else np.zeros(3)
        jumps = [(float(np.linalg.norm(_velocity(segment, 0.0) - before)), segment.start)]
        stops = waypoints[segment.start + 1].v <= V_EPSILON and k + 1 < len(segments)
        if stops:
            jumps.append((float(np.linalg.norm(_velocity(segment, 1.0))), segment.start + 1))
        for jump, index in jumps:
            if jump > jump_max:
                raise MissionError(
                    mission.source,
                    f"the reference velocity jumps by {jump:.3g} m/s here, more than the"
                    f" {jump_max:.3g} m/s the autopilot follows within {envelope.MAX_FOLLOW_LAG_M:g} m"
                    " (lower the speeds there, or smooth the speed and the path: --config sr or ss)",
                    mission.label(index),
                )
    _check_climb_rates(plan)


def _check_climb_rates(plan: Plan) -> None:
    flight = [s for s in plan.segments if s.kind is SegmentKind.FLIGHT]
    if not flight:
        return
    u = np.linspace(0.0, 1.0, SLOPE_SAMPLES)
    powers = np.stack([3.0 * u**2, 2.0 * u, np.ones_like(u)])
    axes = zip(*((s.x, s.y, s.z) for s in flight), strict=True)
    derivatives = [np.array([c[:3] for c in cubics]) @ powers for cubics in axes]
    slope = np.abs(derivatives[2]) / np.maximum(np.sqrt(sum(d * d for d in derivatives)), 1e-300)
    peaks = -minimum_speeds(-np.array([s.v for s in flight])) * slope.max(axis=1)
    over = np.flatnonzero(peaks > envelope.MAX_CLIMB_RATE_MPS)
    if over.size:
        segment = flight[int(over[0])]
        mission = plan.mission
        raise MissionError(
            mission.source,
            f"the reference climbs or descends at up to {peaks[over[0]]:.3g} m/s on the way here, more than"
            f" the {envelope.MAX_CLIMB_RATE_MPS:g} m/s the autopilot follows (a longer leg or a lower speed)",
            mission.label(segment.start + 1),
        )


def flyable_plan(mission: Mission, options: PlanOptions | None = None) -> Plan:
    """``build_plan``'s plan of ``mission``, refused where the autopilot could not follow it
    (:func:`check_envelope`): the plan every command and the API fly or render."""
    plan = build_plan(mission, options or PlanOptions())
    check_envelope(plan)
    return plan
