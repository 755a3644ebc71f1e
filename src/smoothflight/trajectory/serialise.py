"""A plan as plain data (JSON): P with its coefficients, L, T_h and the totals."""

from __future__ import annotations

import json

from smoothflight.trajectory.plan import Plan


def plan_to_dict(plan: Plan) -> dict:
    """The plan as a JSON-ready mapping; units are in the key names, waypoints are 1-based.

    ``v_start``/``v_end`` are the waypoint speeds the segment joins (0 at a hover), ``hover_s``
    the hover at its end waypoint; ``x``, ``y``, ``z`` (NED, m) and ``v`` (m/s, in σ = s/l_i)
    are the cubic coefficients (a, b, c, d).
    """
    waypoints = plan.mission.waypoints
    segments = []
    for index, segment in enumerate(plan.segments):
        start, end = waypoints[segment.start], waypoints[segment.start + 1]
        segments.append(
            {
                "index": index + 1,
                "kind": segment.kind.value,
                "from_waypoint": segment.start + 1,
                "to_waypoint": segment.start + 2,
                "length_m": segment.length,
                "time_s": segment.time,
                "v_start": start.v,
                "v_end": end.v,
                "hover_s": plan.hover_times[segment.start + 1],
                "x": list(segment.x),
                "y": list(segment.y),
                "z": list(segment.z),
                "v": list(segment.v),
                "gauss_legendre_panels": segment.panels,
            }
        )
    options = plan.options
    return {
        "name": plan.mission.name,
        "source": plan.mission.source,
        "options": {
            "position": options.position_name,
            "alpha": options.alpha,
            "ends": options.ends.value,
            "speed": options.speed.value,
            "takeoff": options.takeoff.value,
        },
        "segments": segments,
        "hover_times_s": list(plan.hover_times),
        "total_length_m": plan.total_length_m,
        "total_hover_s": plan.total_hover_s,
        "total_time_s": plan.total_time_s,
        "endurance_s": plan.mission.settings.endurance_s,
        "reserve_s": plan.mission.settings.reserve_s,
    }


def plan_to_json(plan: Plan) -> str:
    """:func:`plan_to_dict` as indented JSON text (no NaN: every plan value is finite)."""
    return json.dumps(plan_to_dict(plan), indent=2, allow_nan=False)
