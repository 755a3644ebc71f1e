"""The plan as JSON: the keys the issue lists, values equal to the plan's."""

from __future__ import annotations

import json

import pytest

from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import PlanOptions, SpeedMode
from smoothflight.trajectory.serialise import plan_to_dict, plan_to_json
from tests.trajectory.missions import example


def test_json_holds_segments_and_totals():
    mission = example("complex")
    plan = build_plan(mission, PlanOptions(speed=SpeedMode.HERMITE))
    data = json.loads(plan_to_json(plan))
    assert data == plan_to_dict(plan)
    assert data["total_length_m"] == pytest.approx(plan.total_length_m, rel=1e-15)
    assert data["total_time_s"] == pytest.approx(plan.total_time_s, rel=1e-15)
    options = {
        "position": "catmull-rom", "alpha": 0.5, "ends": "extrapolate", "speed": "hermite",
        "takeoff": "segment",
    }
    assert data["options"] == options
    assert len(data["segments"]) == plan.n
    for row, segment in zip(data["segments"], plan.segments, strict=True):
        assert {"length_m", "time_s", "v_start", "v_end", "hover_s"} <= set(row)
        assert row["length_m"] == segment.length and row["time_s"] == segment.time
        assert row["v_start"] == mission.waypoints[segment.start].v
        assert row["v_end"] == mission.waypoints[segment.start + 1].v
        assert row["hover_s"] == mission.waypoints[segment.start + 1].hover
        assert tuple(row["x"]) == segment.x and tuple(row["v"]) == segment.v
    assert sum(r["time_s"] for r in data["segments"]) + sum(data["hover_times_s"]) == pytest.approx(
        data["total_time_s"], rel=1e-14
    )
