"""Mission writers: the MISSION_ITEM lists they produce, round trips through every format, the
notes on what a format cannot keep, and refusals that leave no file."""

from __future__ import annotations

import itertools
import json
import math

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from smoothflight.errors import MissionError
from smoothflight.formats import import_mission, load_mission
from smoothflight.formats.writers import FORMAT_BY_SUFFIX, write_mission
from smoothflight.mission import Home, Settings, Waypoint, make_mission

ZURICH = Home(47.3977419, 8.545594, 487.989)


def sample_mission(home=ZURICH, name="sample", settings_=None):
    points = [
        Waypoint(0, 0, 0, 0),
        Waypoint(0, 0, 12, 0, 3.0),
        Waypoint(40, 0, 12, 2.0),
        Waypoint(40, 30, 15, 4.0),
        Waypoint(0, 30, 15, 0.0, 6.0),
        Waypoint(-20, 10, 15, 4.0),
        Waypoint(-20, 40, 15, 0.0),
        Waypoint(-20, 40, 0, 0.0),
    ]
    return make_mission(name, points, settings_, home=home)


def test_plan_items_follow_the_mission_speed_and_hover_rules(tmp_path):
    path = tmp_path / "sample.plan"
    assert write_mission(path, sample_mission()) == ()
    document = json.loads(path.read_text())
    items = document["mission"]["items"]
    commands = [item["command"] for item in items]
    # takeoff, 3 s at its top, A at the declared speed 2, DO_CHANGE_SPEED 4 + B, C holds 6 s, E at
    # 4 m/s needs no change, F stops without a hold (LOITER_TIME 0), land below F.
    assert commands == [22, 19, 16, 178, 16, 16, 16, 19, 21]
    params = [item["params"] for item in items]
    assert params[1][0] == 3.0
    assert params[3][:2] == [1, 4.0]
    assert params[5][0] == 6.0 and params[4][0] == 0.0
    assert params[7][0] == 0.0
    assert document["mission"]["hoverSpeed"] == 2.0
    assert document["mission"]["plannedHomePosition"] == [ZURICH.lat_deg, ZURICH.lon_deg, ZURICH.alt_amsl_m]
    assert all(p[3] is None for p, item in zip(params, items, strict=True) if item["frame"] == 3)
    assert (document["fileType"], document["version"], document["mission"]["version"]) == ("Plan", 1, 2)


def test_wpl_starts_from_qgc_default_speed_so_the_first_speed_gets_a_change(tmp_path):
    path = tmp_path / "sample.waypoints"
    write_mission(path, sample_mission())
    lines = path.read_text().splitlines()
    assert lines[0] == "QGC WPL 110"
    rows = [line.split("\t") for line in lines[1:]]
    assert all(len(row) == 12 for row in rows)
    assert [int(row[0]) for row in rows] == list(range(len(rows)))
    assert [int(row[3]) for row in rows] == [16, 22, 19, 178, 16, 178, 16, 16, 16, 19, 21]
    assert float(rows[3][5]) == 2.0 and float(rows[5][5]) == 4.0
    assert [float(v) for v in rows[0][8:11]] == [ZURICH.lat_deg, ZURICH.lon_deg, ZURICH.alt_amsl_m]


@pytest.mark.parametrize("suffix", FORMAT_BY_SUFFIX)
def test_every_format_reads_back_the_mission(tmp_path, suffix):
    mission = sample_mission(name="trip")
    path = tmp_path / f"trip{suffix}"
    write_mission(path, mission)
    back = load_mission(path)
    assert len(back.waypoints) == len(mission.waypoints)
    for got, want in zip(back.waypoints, mission.waypoints, strict=True):
        assert math.dist(got.position, want.position) <= 1e-3
        assert (got.v, got.hover) == (want.v, want.hover)


@st.composite
def missions(draw):
    """Valid missions by construction: no two successive stops, distinct successive points."""
    coordinate = st.floats(-800, 800, allow_nan=False)
    altitude = st.floats(0.5, 150)
    speed = st.floats(0.05, 10)
    hold = st.one_of(st.just(0.0), st.floats(0.01, 120))
    points = [Waypoint(0, 0, 0, 0), Waypoint(0, 0, draw(altitude), 0, draw(hold))]
    for _ in range(draw(st.integers(0, 7))):
        x, y, alt = draw(coordinate), draw(coordinate), draw(altitude)
        if points[-1].v == 0.0 or draw(st.booleans()):
            points.append(Waypoint(x, y, alt, draw(speed)))
        else:
            points.append(Waypoint(x, y, alt, 0.0, draw(hold)))
    if draw(st.booleans()):
        last = points[-1]
        if last.v != 0.0:
            last = Waypoint(draw(coordinate), draw(coordinate), draw(altitude), 0.0, draw(hold))
            points.append(last)
        points.append(Waypoint(last.x, last.y, 0.0, 0.0))
    for before, after in itertools.pairwise(points[1:]):
        assume(math.dist(before.position, after.position) > 0.01)
    home = Home(draw(st.floats(-70, 70)), draw(st.floats(-179, 179)), draw(st.floats(-50, 3000)))
    assume((home.lat_deg, home.lon_deg) != (0.0, 0.0))
    return make_mission("trip", points, home=home)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mission=missions())
def test_round_trip_through_every_format_keeps_positions_to_1mm_speeds_and_holds_exactly(tmp_path, mission):
    for suffix in (".yaml", ".json", ".csv", ".plan", ".waypoints"):
        path = tmp_path / f"trip{suffix}"
        write_mission(path, mission)
        back = import_mission(path)
        assert back.warnings == ()
        assert len(back.mission.waypoints) == len(mission.waypoints), suffix
        for got, want in zip(back.mission.waypoints, mission.waypoints, strict=True):
            assert math.dist(got.position, want.position) <= 1e-3, suffix
            assert (got.v, got.hover) == (want.v, want.hover), suffix
        if suffix in (".yaml", ".json"):
            assert back.mission.waypoints == mission.waypoints
            assert (back.mission.home, back.mission.settings) == (mission.home, mission.settings)
        if suffix in (".plan", ".waypoints"):
            assert back.mission.home == mission.home


@pytest.mark.parametrize("suffix", [".csv", ".plan", ".waypoints"])
def test_a_name_or_setting_the_format_cannot_carry_is_refused_and_nothing_written(tmp_path, suffix):
    """CSV, .plan and WPL hold no name (a mission read from them is named after the file) and no
    settings (it flies the defaults): converting what they would lose is refused, naming it."""
    with pytest.raises(MissionError, match=r"named after the file, so the name 'survey' would be lost"):
        write_mission(tmp_path / f"other{suffix}", sample_mission(name="survey"))
    with pytest.raises(MissionError, match=r"cannot carry 'max_speed' 12: it would load with the default 10"):
        write_mission(tmp_path / f"survey{suffix}", sample_mission(name="survey", settings_=Settings(12.0)))
    assert list(tmp_path.iterdir()) == []


def test_notes_name_what_a_format_keeps_differently(tmp_path):
    mission = sample_mission(name="survey")
    assert write_mission(tmp_path / "survey.csv", mission) == ("the geodetic home is not kept by csv files",)
    assert write_mission(tmp_path / "survey.yaml", mission) == ()


def test_a_ground_start_off_the_origin_becomes_the_exported_home(tmp_path):
    points = [Waypoint(30, -20, 0, 0), Waypoint(30, -20, 10, 0), Waypoint(80, -20, 10, 3.0)]
    mission = make_mission("shifted", points, home=ZURICH)
    notes = write_mission(tmp_path / "shifted.plan", mission)
    assert any("ground start" in note for note in notes)
    back = load_mission(tmp_path / "shifted.plan")
    # Positions come back relative to the ground start: 50 m north of it at 10 m.
    assert back.waypoints[2].position == pytest.approx((50.0, 0.0, -10.0), abs=1e-3)
    north, east = back.home.lat_deg - ZURICH.lat_deg, back.home.lon_deg - ZURICH.lon_deg
    assert north > 0 and east < 0


@pytest.mark.parametrize("suffix", [".plan", ".waypoints", ".txt"])
def test_geodetic_formats_refuse_a_mission_without_home_and_write_nothing(tmp_path, suffix):
    path = tmp_path / f"sample{suffix}"
    with pytest.raises(MissionError, match="geodetic and the mission has no home"):
        write_mission(path, sample_mission(home=None))
    assert list(tmp_path.iterdir()) == []


def test_unknown_extension_is_refused(tmp_path):
    with pytest.raises(MissionError, match=r"unknown output extension '\.kml'"):
        write_mission(tmp_path / "x.kml", sample_mission())
    assert list(tmp_path.iterdir()) == []


def test_a_waypoint_that_would_sit_at_lat_lon_zero_is_refused(tmp_path):
    points = [Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0), Waypoint(50, 0, 10, 3.0), Waypoint(0, 0, 12, 3.0)]
    mission = make_mission("null_island", points, home=Home(0.0, 0.0, 0.0))
    with pytest.raises(MissionError, match="waypoint 4: sits at lat = lon = 0"):
        write_mission(tmp_path / "null_island.plan", mission)
    assert list(tmp_path.iterdir()) == []


def test_wpl_refuses_a_home_at_lat_lon_zero_which_it_reads_as_no_home(tmp_path):
    with pytest.raises(MissionError, match="WPL reads a home at lat = lon = 0"):
        write_mission(tmp_path / "sample.waypoints", sample_mission(home=Home(0.0, 0.0, 0.0)))
    assert list(tmp_path.iterdir()) == []
