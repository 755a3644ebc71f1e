"""Mission model and validation (§5): every rule refuses with a one-line message naming the
source, the item (1-based waypoint, 'settings', 'home', …) and the rule."""

from __future__ import annotations

import math
import re

import pytest

from smoothflight.errors import MissionError
from smoothflight.mission import (
    MAX_COORDINATE_M,
    V_EPSILON,
    Home,
    Settings,
    Waypoint,
    check_turns,
    make_mission,
    mission_from_mapping,
)

SOURCE = "test.yaml"
GROUND = {"x": 0, "y": 0, "alt": 0, "v": 0}
TOP = {"x": 0, "y": 0, "alt": 10, "v": 0, "hover": 5}


def _document(*points, **extra):
    return {"name": "t", "waypoints": [GROUND, TOP, *points], **extra}


def _refused(data, item: str | None, fragment: str):
    with pytest.raises(MissionError) as caught:
        mission_from_mapping(data, SOURCE)
    error = caught.value
    where = f"{SOURCE}: {item}: " if item else f"{SOURCE}: "
    assert str(error).startswith(where), str(error)
    assert re.search(fragment, error.rule), error.rule
    assert "\n" not in str(error)
    return error


def _refused_points(points, item, fragment, settings=None):
    with pytest.raises(MissionError) as caught:
        make_mission("t", [Waypoint(*p) for p in points], settings, source=SOURCE)
    assert str(caught.value).startswith(f"{SOURCE}: {item}: "), str(caught.value)
    assert re.search(fragment, caught.value.rule), caught.value.rule
    return caught.value


def test_a_valid_document_becomes_a_mission():
    data = _document(
        {"x": 30, "y": 0, "alt": 10, "v": 1},
        {"x": 30, "y": 30, "alt": 10, "v": 0, "hover": 2},
        {"x": 30, "y": 30, "alt": 0, "v": 0},
        home={"lat": 6.2, "lon": -75.6, "alt": 1500},
        max_speed=8, endurance=900, reserve=60, takeoff_speed=1.5, landing_speed=0.4,
    )
    mission = mission_from_mapping(data, SOURCE)
    assert mission.name == "t" and mission.source == SOURCE
    assert mission.settings == Settings(8.0, 900.0, 60.0, 1.5, 0.4)
    assert mission.home == Home(6.2, -75.6, 1500.0)
    assert mission.hover_times == (0.0, 5.0, 0.0, 2.0, 0.0)
    assert mission.lands
    assert mission.waypoints[1].position == (0.0, 0.0, -10.0)
    assert mission.waypoints[1].z == -10.0
    assert mission.label(2) == "waypoint 3"


def test_name_defaults_to_the_given_default_and_a_mission_may_end_airborne():
    mission = mission_from_mapping({"waypoints": [GROUND, TOP, {"x": 5, "y": 0, "alt": 10, "v": 2}]},
                                   SOURCE, "fallback")
    assert mission.name == "fallback" and not mission.lands


@pytest.mark.parametrize(
    ("data", "item", "fragment"),
    [
        ([GROUND, TOP], "document", "the document must be a mapping with a 'waypoints' list"),
        ({"waypoints": [GROUND, TOP], "speed": 3}, "document", r"unknown key 'speed' \(known: .*waypoints"),
        ({"name": "", "waypoints": [GROUND, TOP]}, "name", "'name' must be a non-empty string"),
        ({"name": 7, "waypoints": [GROUND, TOP]}, "name", "'name' must be a non-empty string, got 7"),
        ({"waypoints": {"x": 0}}, "waypoints", "'waypoints' must be a list of waypoint mappings"),
        ({"waypoints": [GROUND, [0, 0, 10, 0]]}, "waypoint 2", "must be a mapping with keys x, y, alt, v"),
        ({"waypoints": [GROUND, {**TOP, "speed": 1}]}, "waypoint 2", r"unknown key 'speed' \(known: x, y"),
        ({"waypoints": [GROUND, {"x": 0, "y": 0, "v": 0}]}, "waypoint 2", "missing 'alt'"),
        ({"waypoints": [GROUND, {**TOP, "alt": "ten"}]}, "waypoint 2", "'alt' must be a number, got 'ten'"),
        ({"waypoints": [GROUND, {**TOP, "v": True}]}, "waypoint 2", "'v' must be a number, got True"),
        ({"waypoints": [GROUND, {**TOP, "x": None}]}, "waypoint 2", "'x' must be a number, got None"),
        ({"waypoints": [GROUND, {**TOP, "alt": math.inf}]}, "waypoint 2", "'alt' must be finite, got inf"),
        ({"waypoints": [GROUND, {**TOP, "hover": math.nan}]}, "waypoint 2", "'hover' must be finite"),
        ({"waypoints": [GROUND, {**TOP, "x": 10**400}]}, "waypoint 2", "integer too large for a float"),
        ({"waypoints": [GROUND, TOP], "endurance": "long"}, "settings", "'endurance' must be a number"),
        ({"waypoints": [GROUND, TOP], "reserve": False}, "settings", "'reserve' must be a number, got False"),
    ],
)
def test_document_rules(data, item, fragment):
    _refused(data, item, fragment)


@pytest.mark.parametrize(
    ("home", "fragment"),
    [
        ([6.2, -75.6], "'home' must be a mapping with keys lat, lon, alt"),
        ({"lat": 6.2, "lon": -75.6, "height": 3}, r"unknown key 'height' \(known: lat, lon, alt\)"),
        ({"lon": -75.6}, "missing 'lat'"),
        ({"lat": 6.2}, "missing 'lon'"),
        ({"lat": 91, "lon": 0}, r"'lat' must be within \[-90, 90\] degrees, got 91"),
        ({"lat": 0, "lon": -181}, r"'lon' must be within \[-180, 180\] degrees, got -181"),
        ({"lat": "north", "lon": 0}, "'lat' must be a number"),
    ],
)
def test_home_rules(home, fragment):
    _refused(_document(home=home), "home", fragment)


@pytest.mark.parametrize(
    ("settings", "fragment"),
    [
        ({"max_speed": 0}, "'max_speed' must be positive, got 0"),
        ({"endurance": -5}, "'endurance' must be positive, got -5"),
        ({"takeoff_speed": 0}, "'takeoff_speed' must be positive"),
        ({"landing_speed": -1}, "'landing_speed' must be positive"),
        ({"reserve": -1}, "'reserve' must not be negative, got -1"),
        ({"reserve": 600, "endurance": 600}, r"'reserve' \(600.0 s\) must be below 'endurance' \(600.0 s\)"),
        ({"takeoff_speed": 3, "max_speed": 2}, "'takeoff_speed' 3.0 m/s is above 'max_speed' 2.0 m/s"),
        ({"landing_speed": 3, "max_speed": 2}, "'landing_speed' 3.0 m/s is above 'max_speed' 2.0 m/s"),
        ({"max_lateral_accel": 0}, "'max_lateral_accel' must be positive"),
        ({"max_speed": 14.6}, "'max_speed' 14.6 m/s is above the 14.5 m/s the autopilot's gains"),
    ],
)
def test_settings_rules(settings, fragment):
    _refused(_document(**settings), "settings", fragment)


def test_max_speed_may_reach_the_autopilots_envelope():
    assert mission_from_mapping(_document(max_speed=14.5), "m.yaml").settings.max_speed_mps == 14.5


def test_settings_must_be_finite_when_built_in_code():
    with pytest.raises(MissionError, match="settings: 'max_speed' must be finite, got nan"):
        make_mission("t", [Waypoint(0, 0, 0, 0), Waypoint(0, 0, 10, 0)], Settings(max_speed_mps=math.nan))


G, T = (0, 0, 0, 0), (0, 0, 10, 0, 5)


@pytest.mark.parametrize(
    ("points", "item", "fragment"),
    [
        ([G], "waypoints", r"a flight needs at least 2 waypoints \(ground start and top of takeoff\), got 1"),
        ([G, (0, 0, 10, 0, math.inf)], "waypoint 2", "'hover' must be finite"),
        ([G, T, (2 * MAX_COORDINATE_M, 0, 10, 1)], "waypoint 3", "'x' 2e\\+07 m is beyond ±1e\\+07 m"),
        ([G, T, (10, 0, 10, -1)], "waypoint 3", "speed v must not be negative, got -1"),
        ([G, T, (10, 0, 10, 0, -2)], "waypoint 3", "hover time must not be negative, got -2"),
        ([G, T, (10, 0, 10, 0.005)], "waypoint 3", "speed v = 0.005 m/s is neither 0 \\(a stop\\) nor above"),
        ([G, T, (10, 0, 10, V_EPSILON)], "waypoint 3", "speed v = 0.01 m/s is neither 0"),
        ([G, T, (10, 0, 10, 2, 3)], "waypoint 3", "a hover time needs speed v = 0, got v = 2 with hover 3"),
        ([G, T, (10, 0, 10, 11)], "waypoint 3", "speed 11 m/s is above the maximum 10.0 m/s"),
        ([G, T, (10, 0, -1, 1)], "waypoint 3", "altitude -1 m is below the ground"),
        ([(0, 0, 2, 0), T], "waypoint 1", "the first waypoint is the ground start and needs alt 0, got 2"),
        ([(0, 0, 0, 1), T], "waypoint 1", "the ground start needs v 0 and no hover time"),
        ([(0, 0, 0, 0, 3), T], "waypoint 1", "the ground start needs v 0 and no hover time"),
        ([G, (1, 0, 10, 0)], "waypoint 2", "takeoff is vertical: the second waypoint must be straight"),
        ([G, (0, 0, 0, 0)], "waypoint 2", "the takeoff is vertical"),
        ([G, (0, 0, 10, 2)], "waypoint 2", "takeoff ends in a hover: the second waypoint needs v 0, got 2"),
        ([G, T, (10, 0, 10, 1), (10, 0, 10, 2)], "waypoint 4", "same position as waypoint 3: a segment"),
        ([G, T, (10, 0, 0, 0), (20, 0, 10, 1)], "waypoint 3", "only the last waypoint may be on the ground"),
        ([G, T, (10, 0, 10, 1), (20, 0, 10, 0, 1), (22, 0, 0, 0)], "waypoint 5", "the landing is vertical"),
        ([G, T, (10, 0, 10, 2), (10, 0, 0, 0)], "waypoint 4", "the landing is vertical"),
        ([G, T, (10, 0, 10, 1), (20, 0, 10, 0), (20, 0, 0, 0, 2)], "waypoint 5", "landing waypoint needs v"),
        ([G, T, (10, 0, 10, 0, 1)], "waypoint 3", r"two successive zero-speed flight waypoints \(waypoint 2"),
        ([G, T, (10, 0, 10, 1), (20, 0, 10, 0), (30, 0, 10, 0)], "waypoint 5", "two successive zero-speed"),
        ([G, T, (10, 0, 10, 0, 1)], "waypoint 3", r"\(§5\): merge them into one waypoint with `hover: T`"),
        ([G, T, (10, 0, 10, 1), (20, 0, 10, 0, 2), (20, 0, 10, 0, 3)], "waypoint 5",
         r"same position as waypoint 4: a segment needs length \(two stops in one place: merge them"),
    ],
)
def test_waypoint_rules(points, item, fragment):
    _refused_points(points, item, fragment)


@pytest.mark.parametrize("max_speed", [10.0, 8.0, 2.5])
def test_a_speed_equal_to_max_speed_is_accepted_and_one_just_above_refused(max_speed):
    """The rule is v ≤ max_speed: the boundary itself flies, the next float above it does not."""
    settings = Settings(max_speed_mps=max_speed)
    mission = make_mission("t", [Waypoint(*G), Waypoint(*T), Waypoint(40, 0, 10, max_speed)], settings)
    assert mission.waypoints[2].v == max_speed
    document = _document({"x": 40, "y": 0, "alt": 10, "v": max_speed}, max_speed=max_speed)
    assert mission_from_mapping(document, SOURCE).waypoints[2].v == max_speed
    above = math.nextafter(max_speed, math.inf)
    _refused_points([G, T, (40, 0, 10, above)], "waypoint 3", "is above the maximum", settings)


def test_rules_name_source_labels_when_given():
    with pytest.raises(MissionError, match=r"^test.yaml: line 7: speed v must not be negative"):
        make_mission("t", [Waypoint(*G), Waypoint(*T), Waypoint(10, 0, 10, -1)], source=SOURCE,
                     labels=["line 5", "line 6", "line 7"])
    with pytest.raises(ValueError, match="labels must name every waypoint"):
        make_mission("t", [Waypoint(*G), Waypoint(*T)], labels=["one"])


def test_endurance_bound_from_straight_legs_at_max_speed():
    """Chords / max_speed + hovers underestimate any plan's time, so beyond it no plan fits."""
    settings = Settings(max_speed_mps=2.0, endurance_s=100.0, reserve_s=10.0)
    # 5 s of hover, then 0.5 s up (10 m at 2 m/s... no: 10 m / 2 m/s = 5 s), 200 m / 2 = 100 s.
    error = _refused_points([G, T, (200, 0, 10, 1)], "waypoint 3", "the endurance runs out here", settings)
    assert "take 110 s, more than endurance 100 s less reserve 10 s" in error.rule


def test_turn_room_rule():
    """R = v²/a_lat; the turn takes R tan(θ/2) of each leg (θ the turn angle)."""
    # 90° at 4 m/s with a_lat 2: R = 8 m, needs 8 m; the outgoing 10 m leg ends at speed: gives 5 m.
    tight = make_mission("t", [Waypoint(*G), Waypoint(*T), Waypoint(30, 0, 10, 4), Waypoint(30, 10, 10, 4),
                               Waypoint(30, 40, 10, 0)], source=SOURCE)
    with pytest.raises(MissionError) as caught:
        check_turns(tight)
    assert str(caught.value).startswith(f"{SOURCE}: waypoint 3: leg too short to turn: turning 90.0° at 4")
    assert "takes 8 m of each leg, a leg gives 5 m" in caught.value.rule
    roomy = make_mission("t", [Waypoint(*G), Waypoint(*T), Waypoint(30, 0, 10, 4), Waypoint(30, 30, 10, 0)])
    check_turns(roomy)
