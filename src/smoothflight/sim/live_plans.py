"""The plans a live vehicle makes for itself: a takeoff here, a return to launch, a speed change.

Each is a :class:`Mission` planned by ``trajectory.feasibility.flyable_plan`` like a user's, so
it passes every rule a mission file passes (§5, the envelope). The FSM flies them from where the
vehicle is through the rejoin of fsm/rejoin.py (sim/live.py): a takeoff from its ground start,
a return from a hover point at waypoint 1.
"""

from __future__ import annotations

import math
from dataclasses import replace

from smoothflight.errors import SmoothflightError
from smoothflight.mission import V_EPSILON, Mission, Settings, Waypoint, make_mission
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan, PlanOptions

__all__ = ["MIN_RETURN_LEG_M", "return_plan", "speed_plan", "takeoff_plan"]

MIN_RETURN_LEG_M = 4.0
"""Horizontal distance from home below which a return climbs and lands with no leg between."""


def takeoff_plan(x_m: float, y_m: float, alt_m: float, settings: Settings, options: PlanOptions) -> Plan:
    """Climb straight up from (x, y) on the ground to ``alt_m`` (the plan's one segment)."""
    waypoints = (Waypoint(x_m, y_m, 0.0, 0.0), Waypoint(x_m, y_m, alt_m, 0.0))
    return flyable_plan(make_mission("takeoff", waypoints, settings, source="takeoff"), options)


def return_plan(
    start: tuple[float, float, float],
    alt_m: float,
    cruise_mps: float,
    settings: Settings,
    options: PlanOptions,
) -> Plan:
    """From ``start`` (NED, in the air): up to ``alt_m`` (if higher), to above home (0, 0) at
    ``cruise_mps``, land there. Waypoint 1 is above ``start``, so the vehicle rejoins it at once.

    Two zero-speed flight waypoints in a row break §5's rule, so the leg home passes its midpoint
    at the cruise speed; a start within ``MIN_RETURN_LEG_M`` of home (or a leg the envelope
    refuses at that speed) climbs above home and lands with no leg.
    """
    x, y, z = start
    top = max(-z, alt_m)
    name, source = "return to launch", "return to launch"
    if math.hypot(x, y) >= MIN_RETURN_LEG_M and cruise_mps > V_EPSILON:
        waypoints: tuple[Waypoint, ...] = (
            Waypoint(x, y, 0.0, 0.0), Waypoint(x, y, top, 0.0),
            Waypoint(x / 2.0, y / 2.0, top, min(cruise_mps, settings.max_speed_mps)),
            Waypoint(0.0, 0.0, top, 0.0), Waypoint(0.0, 0.0, 0.0, 0.0),
        )
        try:
            return flyable_plan(make_mission(name, waypoints, settings, source=source), options)
        except SmoothflightError:
            pass
    waypoints = (Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(0.0, 0.0, top, 0.0), Waypoint(0.0, 0.0, 0.0, 0.0))
    return flyable_plan(make_mission(name, waypoints, settings, source=source), options)


def speed_plan(mission: Mission, first: int, v_mps: float, options: PlanOptions) -> Plan:
    """``mission`` with every moving waypoint from index ``first`` on flown at ``v_mps`` (stops
    stay stops), planned and checked as any mission; raises the planner's error when refused."""
    waypoints = tuple(
        replace(w, v=v_mps) if k >= first and w.v > 0.0 else w for k, w in enumerate(mission.waypoints)
    )
    changed = make_mission(
        mission.name, waypoints, mission.settings, home=mission.home, source=mission.source,
        labels=mission.labels,
    )
    return flyable_plan(changed, options)
