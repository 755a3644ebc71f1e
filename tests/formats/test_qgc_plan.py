"""QGroundControl .plan import: fixtures with the structure of real QGC missions, each checked
against the mission derived by hand, and every malformed-file case."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from smoothflight.errors import MissionError
from smoothflight.formats import import_mission, load_mission, mavlink
from tests.formats.hand_geodesy import HAND_M, east_m, north_m

FIXTURES = Path(__file__).parent / "fixtures"
ZURICH = (47.3977419, 8.545594, 487.989)
"""PX4's simulated home (QGroundControl's plan-file documentation uses it)."""


def assert_mission(mission, expected) -> None:
    """``expected``: (x, y, alt, v, hover) per waypoint; positions to HAND_M, speeds/holds exactly."""
    got = [(w.x, w.y, w.alt, w.v, w.hover) for w in mission.waypoints]
    assert len(got) == len(expected), got
    for index, (g, e) in enumerate(zip(got, expected, strict=True)):
        assert g[:3] == pytest.approx(e[:3], abs=HAND_M), f"waypoint {index}: {g} != {e}"
        assert g[3:] == e[3:], f"waypoint {index}: {g} != {e}"


def test_survey_loop_plan_imports_to_the_hand_derived_mission():
    imported = import_mission(FIXTURES / "survey_loop.plan")
    lat0, _, h0 = ZURICH
    n = north_m(lat0, h0, 0.0009)
    e = east_m(lat0, h0, 0.0014)
    # takeoff to 20 m; item 2 holds 5 s (a hover after the takeoff hover gets a mid-leg pass at
    # hoverSpeed 4); DO_CHANGE_SPEED 3 m/s applies from item 4 on; DO_JUMP to item 2 once more;
    # RTL at the current 25 m, then land.
    expected = [
        (0, 0, 0, 0.0, 0.0),
        (0, 0, 20, 0.0, 0.0),
        (n / 2, 0, 20, 4.0, 0.0),
        (n, 0, 20, 0.0, 5.0),
        (n, e, 25, 3.0, 0.0),
        (0, e, 25, 3.0, 0.0),
        (n, 0, 20, 0.0, 5.0),
        (n, e, 25, 3.0, 0.0),
        (0, e, 25, 3.0, 0.0),
        (0, 0, 25, 0.0, 0.0),
        (0, 0, 0, 0.0, 0.0),
    ]
    assert_mission(imported.mission, expected)
    home = imported.mission.home
    assert (home.lat_deg, home.lon_deg, home.alt_amsl_m) == ZURICH
    assert imported.mission.lands
    assert imported.warnings == (
        "item 7: DO_SET_CAM_TRIGG_DIST (206) is not flown",
        "item 8: ComplexItem 'survey' is not flown",
    )


def test_labels_name_source_items_passes_and_splines():
    labels = import_mission(FIXTURES / "survey_loop.plan").mission.labels
    assert labels[3] == "item 2"
    assert labels[4] == "item 4 (spline)"
    assert labels[6] == "item 2 pass 2"
    assert labels[-1] == "item 9 (touchdown)"


def test_plan_with_null_params_amsl_frame_and_current_position_items():
    imported = import_mission(FIXTURES / "nulls_land.plan")
    lat0, _, h0 = ZURICH
    n = north_m(lat0, h0, 0.0009)
    e = east_m(lat0, h0, 0.0014)
    # item 2 (loiter 10 s at lat = lon = alt = 0: where the vehicle is) merges into the takeoff
    # top; item 3 is AMSL 507.989 = 20 m above home; item 4 climbs in place (lat = lon = 0);
    # airspeed 6 m/s from item 6; item 7 lands 105.7 m west of home after a stop above it.
    expected = [
        (0, 0, 0, 0.0, 0.0),
        (0, 0, 15, 0.0, 10.0),
        (-n, 0, 20, 2.5, 0.0),
        (-n, 0, 30, 2.5, 0.0),
        (-n, -e, 30, 6.0, 0.0),
        (0, -e, 30, 0.0, 0.0),
        (0, -e, 0, 0.0, 0.0),
    ]
    assert_mission(imported.mission, expected)
    assert imported.warnings == ()
    assert imported.mission.labels[1] == "item 1 (top of takeoff) + item 2"


def test_load_mission_reads_plan_by_content_not_extension(tmp_path):
    renamed = tmp_path / "mission.json"
    renamed.write_text((FIXTURES / "nulls_land.plan").read_text())
    assert load_mission(renamed).waypoints == import_mission(FIXTURES / "nulls_land.plan").mission.waypoints


def test_strict_refuses_the_first_unflown_item():
    with pytest.raises(MissionError, match=r"item 7: DO_SET_CAM_TRIGG_DIST \(206\) is not flown \(strict"):
        import_mission(FIXTURES / "survey_loop.plan", strict=True)


def _plan(items, home=ZURICH, **mission) -> dict:
    body = {
        "cruiseSpeed": 15,
        "hoverSpeed": 5,
        "items": items,
        "plannedHomePosition": list(home),
        "vehicleType": 4,
        "version": 2,
    }
    body.update(mission)
    return {"fileType": "Plan", "groundStation": "QGroundControl", "mission": body, "version": 1}


def _item(command, params, frame=3, **extra) -> dict:
    return {
        "autoContinue": True,
        "command": command,
        "frame": frame,
        "params": params,
        "type": "SimpleItem",
        **extra,
    }


TAKEOFF = _item(22, [0, 0, 0, None, 0, 0, 10], doJumpId=1)


def _write(tmp_path, document) -> Path:
    path = tmp_path / "bad.plan"
    path.write_text(document if isinstance(document, str) else json.dumps(document))
    return path


def _one_line_error(path) -> str:
    with pytest.raises(MissionError) as caught:
        import_mission(path)
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(str(path))
    return message


@pytest.mark.parametrize(
    ("document", "fragment"),
    [
        ('{"fileType": "Plan", "version": 1,\n "mission": {', "line 2: not valid JSON"),
        ({**_plan([TAKEOFF]), "fileType": "GeoFence"}, "document: 'fileType' must be 'Plan', got 'GeoFence'"),
        ({**_plan([TAKEOFF]), "version": 2}, "document: unsupported plan version 2"),
        (_plan([TAKEOFF], version=1), "mission: unsupported mission version 1"),
        (
            {**_plan([TAKEOFF]), "mission": {"items": [TAKEOFF], "version": 2}},
            "mission: missing 'plannedHomePosition'",
        ),
        (_plan([TAKEOFF], home=(47.0, 8.0)), "mission.plannedHomePosition: must be [latitude, longitude"),
        (_plan([TAKEOFF, _item(16, [0, 0, 0, None, 47.3, 8.5])]), "item 2: 'params' must be a list of 7"),
        (
            _plan([TAKEOFF, _item(16, [0, 0, 0, "yaw", 47.3, 8.5, 10])]),
            "item 2: param 4 must be a number or null",
        ),
        (
            _plan([TAKEOFF, _item(16, [0, 0, 0, None, 47.3, 8.5, 10**400])]),
            "item 2: param 7 must be a number or null",
        ),
        (_plan([TAKEOFF, _item(16, [0, 0, 0, None, 47.3, 8.5, 10], frame=14)]), "item 2: unknown frame 14"),
        (
            _plan([TAKEOFF, _item(16, [0, 0, 0, None, 47.3, 8.5, 10], frame=10)]),
            "item 2: GLOBAL_TERRAIN_ALT (10)",
        ),
        (
            _plan([TAKEOFF, _item("16", [0, 0, 0, None, 47.3, 8.5, 10])]),
            "item 2: 'command' must be a whole number",
        ),
        (_plan([TAKEOFF, {"type": "Waypoint"}]), "item 2: 'type' must be 'SimpleItem' or 'ComplexItem'"),
        (
            _plan([_item(16, [0, 0, 0, None, 47.3978, 8.5456, 10])]),
            "item 1: NAV_WAYPOINT (16) before any NAV_TAKEOFF",
        ),
        (_plan([_item(22, [0, 0, 0, None, 0, 0, 0])]), "item 1: takeoff altitude must be above home"),
        (
            _plan([TAKEOFF, _item(16, [0, 0, 0, None, 95.0, 8.5, 10])]),
            "item 2: latitude 95.0 / longitude 8.5 out of range",
        ),
        (
            _plan([TAKEOFF, _item(16, [-1, 0, 0, None, 47.3978, 8.5456, 10])]),
            "item 2: hold time (param 1) must not be",
        ),
        (
            _plan([TAKEOFF, _item(178, [1, 0, -1, 0, 0, 0, 0], frame=2)]),
            "item 2: DO_CHANGE_SPEED speed (param 2) must be",
        ),
        (
            _plan([TAKEOFF, _item(177, [9, 1, 0, 0, 0, 0, 0], frame=2)]),
            "item 2: DO_JUMP target 9.0 is not an item",
        ),
        (
            _plan([TAKEOFF, _item(177, [1, -1, 0, 0, 0, 0, 0], frame=2)]),
            "item 2: DO_JUMP repeat -1 repeats forever",
        ),
        (
            _plan([TAKEOFF, _item(16, [0, 0, 0, None, 47.3978, 8.5456, 10], doJumpId=1)]),
            "item 2: doJumpId 1 is used",
        ),
    ],
)
def test_malformed_plans_give_one_line_errors_naming_the_item(tmp_path, document, fragment):
    assert fragment in _one_line_error(_write(tmp_path, document))


def test_validation_messages_name_the_source_item(tmp_path):
    # 12 m/s breaks the default 10 m/s limit: the mission validator names item 3, not a waypoint number.
    items = [
        TAKEOFF,
        _item(178, [1, 12, -1, 0, 0, 0, 0], frame=2),
        _item(16, [0, 0, 0, None, 47.3987, 8.5456, 11]),
    ]
    assert "item 3: speed 12.0 m/s is above the maximum 10.0 m/s" in _one_line_error(
        _write(tmp_path, _plan(items))
    )


def test_absurd_do_jump_expansion_is_refused_naming_the_jump(tmp_path):
    items = [
        TAKEOFF,
        _item(16, [0, 0, 0, None, 47.3987, 8.5456, 11]),
        _item(16, [0, 0, 0, None, 47.3978, 8.5456, 11]),
        _item(177, [2, 1_000_000, 0, 0, 0, 0, 0], frame=2),
    ]
    message = _one_line_error(_write(tmp_path, _plan(items)))
    assert "item 4: DO_JUMP expansion runs past 10000 mission items" in message


def test_do_jump_repeat_count_flies_the_body_one_plus_repeat_times(tmp_path):
    body = [_item(16, [0, 0, 0, None, 47.3987, 8.5456, 11]), _item(16, [0, 0, 0, None, 47.3978, 8.5466, 11])]
    for repeat in (0, 1, 4):
        items = [TAKEOFF, *body, _item(177, [2, repeat, 0, 0, 0, 0, 0], frame=2)]
        mission = import_mission(_write(tmp_path, _plan(items))).mission
        assert len(mission.waypoints) == 2 + 2 * (1 + repeat)


def test_nested_jumps_keep_one_counter_each_for_the_whole_mission(tmp_path):
    # inner: items 2-3 repeated once (item 4); outer: jump to 2 once (item 5). The inner counter is
    # spent on the first outer pass, as ArduPilot's jump tracking and PX4's do_jump_current_count.
    a, b = _item(16, [0, 0, 0, None, 47.3987, 8.5456, 11]), _item(16, [0, 0, 0, None, 47.3978, 8.5466, 11])
    items = [
        TAKEOFF,
        a,
        b,
        _item(177, [2, 1, 0, 0, 0, 0, 0], frame=2),
        _item(177, [2, 1, 0, 0, 0, 0, 0], frame=2),
    ]
    labels = import_mission(_write(tmp_path, _plan(items))).mission.labels
    assert labels[2:] == (
        "item 2",
        "item 3",
        "item 2 pass 2",
        "item 3 pass 2",
        "item 2 pass 3",
        "item 3 pass 3",
    )


def test_local_ned_and_enu_frames_are_metres_about_home(tmp_path):
    # MAV_FRAME_LOCAL_NED (1): x north, y east, z down; MAV_FRAME_LOCAL_ENU (4): x east, y north, z up.
    items = [
        _item(22, [0, 0, 0, None, 0, 0, -12], frame=1),
        _item(16, [0, 0, 0, None, 30, 40, -12], frame=1),
        _item(16, [0, 0, 0, None, 40, 30, 15], frame=4),
    ]
    mission = import_mission(_write(tmp_path, _plan(items))).mission
    assert [(w.x, w.y, w.alt) for w in mission.waypoints] == [
        (0, 0, 0),
        (0, 0, 12),
        (30, 40, 12),
        (30, 40, 15),
    ]


def test_cruise_speed_is_the_default_for_fixed_wing_hover_speed_for_rotorcraft(tmp_path):
    items = [TAKEOFF, _item(16, [0, 0, 0, None, 47.3987, 8.5456, 11])]
    for vehicle, speed in ((1, 7.0), (4, 3.0)):
        plan = _plan(items, vehicleType=vehicle, cruiseSpeed=7.0, hoverSpeed=3.0)
        assert import_mission(_write(tmp_path, plan)).mission.waypoints[2].v == speed


def test_items_after_the_landing_are_reported(tmp_path):
    items = [TAKEOFF, _item(21, [0, 0, 0, None, 0, 0, 0]), _item(16, [0, 0, 0, None, 47.3987, 8.5456, 11])]
    imported = import_mission(_write(tmp_path, _plan(items)))
    assert [w.alt for w in imported.mission.waypoints] == [0, 10, 0]
    assert imported.warnings == ("item 3: NAV_WAYPOINT (16) comes after the landing: not flown",)


def test_each_waypoint_names_the_items_that_placed_it():
    imported = import_mission(FIXTURES / "survey_loop.plan")
    # indices into mission.items (item k is index k - 1): the ground start, the mid-leg pass and
    # the point above the RTL landing come from no item; the jump flies items 2, 4, 5 again
    assert imported.waypoint_items == ((), (0,), (), (1,), (3,), (4,), (1,), (3,), (4,), (), (8,))
    assert len(imported.waypoint_items) == len(imported.mission.waypoints)


def test_a_stop_merged_into_the_takeoff_names_both_items(tmp_path):
    items = [TAKEOFF, _item(19, [4, 0, 0, None, 0, 0, 10]), _item(21, [0, 0, 0, None, 47.3987, 8.5456, 0])]
    imported = import_mission(_write(tmp_path, _plan(items)))
    assert imported.waypoint_items[1] == (0, 1)
    assert imported.waypoint_items[-1] == (2,)


@pytest.mark.parametrize(
    ("item", "param"),
    [
        (_item(16, [-1, 0, 0, None, 47.3987, 8.5456, 10]), 1),
        (_item(178, [1, -3, -1, 0, 0, 0, 0], frame=2), 2),
        (_item(16, [0, 0, 0, None, 91.0, 8.5456, 10]), 5),
        (_item(16, [0, 0, 0, None, 47.3987, 181.0, 10]), 6),
        (_item(177, [9, 1, 0, 0, 0, 0, 0], frame=2), 1),
        (_item(177, [1, 0.5, 0, 0, 0, 0, 0], frame=2), 2),
    ],
)
def test_param_rules_name_the_param(tmp_path, item, param):
    with pytest.raises(mavlink.ItemParamError) as caught:
        import_mission(_write(tmp_path, _plan([TAKEOFF, item])))
    assert caught.value.param == param


def test_a_takeoff_to_the_ground_names_param_7_and_terrain_frames_are_frame_errors(tmp_path):
    with pytest.raises(mavlink.ItemParamError) as caught:
        import_mission(_write(tmp_path, _plan([_item(22, [0, 0, 0, None, 0, 0, 0])])))
    assert caught.value.param == 7
    with pytest.raises(mavlink.ItemFrameError):
        terrain = _item(16, [0, 0, 0, None, 47.3, 8.5, 10], frame=10)
        import_mission(_write(tmp_path, _plan([TAKEOFF, terrain])))
