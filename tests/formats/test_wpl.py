"""QGC WPL 110 import: a Mission Planner style fixture against its hand-derived mission, and every
malformed-line case with a one-line error naming the line."""

from __future__ import annotations

from pathlib import Path

import pytest

from smoothflight.errors import MissionError
from smoothflight.formats import import_mission, load_mission
from tests.formats.hand_geodesy import HAND_M, east_m, north_m

FIXTURES = Path(__file__).parent / "fixtures"
CMAC = (-35.363262, 149.165237, 584.0)
"""ArduPilot SITL's default home (Canberra Model Aircraft Club)."""


def test_mission_planner_file_imports_to_the_hand_derived_mission():
    imported = import_mission(FIXTURES / "mission_planner.waypoints")
    lat0, _, h0 = CMAC
    n = north_m(lat0, h0, 0.0009)
    e = east_m(lat0, h0, 0.0011)
    # Default speed 5 m/s (no speed in WPL); DO_CHANGE_SPEED 2 m/s after item 4; DO_JUMP to item 2
    # repeat 2 flies items 2-6 three times; LAND at lat = lon = 0 lands where the vehicle is, so item 6
    # becomes a stop, and the leg from item 4's hold to it gets a mid-leg pass at 2 m/s (§5).
    body_first = [(n, 0, 10, 5.0, 0.0), (n, e, 12, 5.0, 0.0), (0, e, 12, 0.0, 3.0), (0, 0, 12, 2.0, 0.0)]
    body_again = [(n, 0, 10, 2.0, 0.0), (n, e, 12, 2.0, 0.0), (0, e, 12, 0.0, 3.0)]
    expected = [
        (0, 0, 0, 0.0, 0.0),
        (0, 0, 10, 0.0, 0.0),
        *body_first,
        *body_again,
        (0, 0, 12, 2.0, 0.0),
        *body_again,
        (0, e / 2, 12, 2.0, 0.0),
        (0, 0, 12, 0.0, 0.0),
        (0, 0, 0, 0.0, 0.0),
    ]
    got = [(w.x, w.y, w.alt, w.v, w.hover) for w in imported.mission.waypoints]
    assert len(got) == len(expected)
    for g, want in zip(got, expected, strict=True):
        assert g[:3] == pytest.approx(want[:3], abs=HAND_M)
        assert g[3:] == want[3:]
    assert imported.warnings == ()
    home = imported.mission.home
    assert (home.lat_deg, home.lon_deg, home.alt_amsl_m) == CMAC
    assert imported.mission.labels[3] == "item 3 (line 5) (spline)"


def test_spaces_instead_of_tabs_and_any_extension(tmp_path):
    text = (FIXTURES / "mission_planner.waypoints").read_text().replace("\t", "  ")
    path = tmp_path / "mission.txt"
    path.write_text(text)
    assert load_mission(path).waypoints == load_mission(FIXTURES / "mission_planner.waypoints").waypoints


HOME = "0\t1\t0\t16\t0\t0\t0\t0\t-35.363262\t149.165237\t584.0\t1"
TAKEOFF = "1\t0\t3\t22\t0\t0\t0\t0\t0\t0\t10\t1"
WAYPOINT = "2\t0\t3\t16\t0\t0\t0\t0\t-35.3623\t149.1652\t10\t1"


def _error(tmp_path, lines) -> str:
    path = tmp_path / "bad.waypoints"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(MissionError) as caught:
        import_mission(path)
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: ")
    return message


@pytest.mark.parametrize(
    ("lines", "fragment"),
    [
        (["QGC WPL 120", HOME, TAKEOFF], "line 1: the header must be 'QGC WPL 110', got 'QGC WPL 120'"),
        (["QGC WPL 110", HOME, TAKEOFF + "\t7"], "line 3: needs 12 fields, got 13"),
        (["QGC WPL 110", HOME, "1\t0\t3\t22\t0\t0\t0\t0\t0\t0\t1"], "line 3: needs 12 fields, got 11"),
        (
            ["QGC WPL 110", HOME, TAKEOFF.replace("\t10\t", "\tten\t")],
            "line 3: PARAM7 (field 11) must be a number",
        ),
        (
            ["QGC WPL 110", HOME, TAKEOFF.replace("\t22\t", "\t2x\t")],
            "line 3: COMMAND (field 4) must be a whole",
        ),
        (
            ["QGC WPL 110", HOME, TAKEOFF.replace("\t10\t", "\tnan\t")],
            "line 3: PARAM7 (field 11) must be finite",
        ),
        (
            ["QGC WPL 110", HOME, TAKEOFF, WAYPOINT.replace("\t3\t16", "\t17\t16")],
            "item 2 (line 4): unknown frame 17",
        ),
        (
            ["QGC WPL 110", HOME, TAKEOFF, WAYPOINT.replace("\t3\t16", "\t7\t16")],
            "item 2 (line 4): LOCAL_OFFSET_NED",
        ),
        (["QGC WPL 110", TAKEOFF], "line 2: the first item must be the home position (index 0), got index 1"),
        (["QGC WPL 110"], "line 2: no home line (index 0)"),
        (
            ["QGC WPL 110", HOME.replace("\t0\t16", "\t3\t16", 1), TAKEOFF],
            "line 2: the home position must be in frame 0",
        ),
        (
            ["QGC WPL 110", HOME, TAKEOFF, WAYPOINT.replace("2\t", "3\t", 1)],
            "line 4: INDEX 3 is out of sequence",
        ),
        (
            ["QGC WPL 110", HOME.replace("-35.363262\t149.165237", "0\t0"), TAKEOFF],
            "item 1 (line 3): GLOBAL_RELATIVE_ALT (3) is geodetic but the file has no home",
        ),
        (
            ["QGC WPL 110", HOME, WAYPOINT.replace("2\t", "1\t", 1)],
            "item 1 (line 3): NAV_WAYPOINT (16) before any",
        ),
    ],
)
def test_malformed_wpl_gives_one_line_error_naming_the_line(tmp_path, lines, fragment):
    assert fragment in _error(tmp_path, lines)


def test_a_local_frame_mission_needs_no_home(tmp_path):
    path = tmp_path / "local.waypoints"
    lines = [
        "QGC WPL 110",
        "0\t1\t0\t16\t0\t0\t0\t0\t0\t0\t0\t1",
        "1\t0\t1\t22\t0\t0\t0\t0\t0\t0\t-8\t1",
        "2\t0\t1\t16\t0\t0\t0\t0\t25\t-5\t-8\t1",
        "3\t0\t1\t21\t0\t0\t0\t0\t25\t-5\t0\t1",
    ]
    path.write_text("\n".join(lines))
    mission = load_mission(path)
    assert mission.home is None
    # LOCAL_NED z = -8 is 8 m up; the landing stops item 2, so the leg from the takeoff hover to it
    # passes its middle at the default 5 m/s.
    assert [(w.x, w.y, w.alt, w.v) for w in mission.waypoints] == [
        (0, 0, 0, 0),
        (0, 0, 8, 0),
        (12.5, -2.5, 8, 5.0),
        (25, -5, 8, 0),
        (25, -5, 0, 0),
    ]
