"""Property-based fuzzing of every mission reader and of mission validation. Whatever
the input, the only exception that may come out is the project's own SmoothflightError (and
then its message is one line naming the file), and an accepted mission keeps every rule."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smoothflight.errors import MissionError, SmoothflightError
from smoothflight.formats import import_mission, load_mission, qgc_plan, wpl
from smoothflight.formats.writers import csv_text, mission_mapping
from smoothflight.mission import (
    MAX_COORDINATE_M,
    SETTING_KEYS,
    Home,
    Settings,
    Waypoint,
    check_turns,
    make_mission,
)
from smoothflight.trajectory.build import build_plan

FUZZ = settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
HOME = Home(47.397742, 8.545594, 488.0)
VALID = make_mission(
    "fuzz",
    [
        Waypoint(0.0, 0.0, 0.0, 0.0),
        Waypoint(0.0, 0.0, 10.0, 0.0, 2.0),
        Waypoint(30.0, 0.0, 10.0, 2.0),
        Waypoint(30.0, 30.0, 12.0, 0.0, 3.0),
        Waypoint(30.0, 30.0, 0.0, 0.0),
    ],
    home=HOME,
)
"""The near-valid documents are this mission in every format, then damaged."""

odd_numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e308, -1e308, 1e400, 5e-324, 0.0, -0.0, 2**63, -(2**63), 10**400]),
    st.integers(),
)
odd_values = st.recursive(
    st.one_of(odd_numbers, st.text(max_size=8), st.none(), st.booleans()),
    lambda inner: st.one_of(
        st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=6,
)
"""What a damaged field may hold: NaN, inf, huge and tiny numbers, text, nulls, containers."""


def _read(path: Path, text: bytes | str) -> None:
    """Write the file and read it both ways; only a one-line SmoothflightError may escape."""
    if isinstance(text, str):
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(text)
    for reader in (import_mission, load_mission):
        try:
            reader(path)
        except SmoothflightError as error:
            message = str(error)
            assert message.startswith(f"{path}: ") and "\n" not in message, message


def _paths(document: object) -> list[tuple]:
    """Every key/index path into a JSON-like document, the root excluded."""
    found = []
    if isinstance(document, dict):
        for key, value in document.items():
            found.append((key,))
            found += [(key, *rest) for rest in _paths(value)]
    elif isinstance(document, list):
        for index, value in enumerate(document):
            found.append((index,))
            found += [(index, *rest) for rest in _paths(value)]
    return found


@st.composite
def damaged(draw, document: object) -> object:
    """``document`` with one to three places replaced by an odd value, deleted, or given an extra key."""
    result = copy.deepcopy(document)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(result)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = result
        for step in path[:-1]:
            parent = parent[step]
        action = draw(st.sampled_from(["replace", "delete", "extra"]))
        if action == "replace":
            parent[path[-1]] = draw(odd_values)
        elif action == "delete":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=6))] = draw(odd_values)
        else:
            parent.append(draw(odd_values))
    return result


def _yaml_text(document: object) -> str:
    try:
        return yaml.safe_dump(document, sort_keys=False)
    except yaml.representer.RepresenterError:
        return json.dumps(document)


@FUZZ
@given(document=damaged(mission_mapping(VALID)))
def test_damaged_yaml_missions(tmp_path, document):
    _read(tmp_path / "mission.yaml", _yaml_text(document))


@FUZZ
@given(document=damaged(mission_mapping(VALID)))
def test_damaged_json_missions(tmp_path, document):
    _read(tmp_path / "mission.json", json.dumps(document))


@FUZZ
@given(document=damaged(qgc_plan.document(VALID, HOME)))
def test_damaged_plan_files(tmp_path, document):
    _read(tmp_path / "mission.plan", json.dumps(document, indent=4))


cell_text = st.one_of(
    st.sampled_from(["nan", "NaN", "inf", "-Infinity", "1e999", "-1e400", "1_0", "", " ", "0x10", "1e308"]),
    st.text(max_size=6),
    odd_numbers.map(repr),
)


@st.composite
def damaged_lines(draw, text: str, separator: str) -> str:
    """``text`` with up to three fields replaced, a line cut short or dropped."""
    lines = [line.split(separator) for line in text.splitlines()]
    for _ in range(draw(st.integers(1, 3))):
        row = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["replace", "replace", "cut", "drop"]))
        if action == "replace" and lines[row]:
            lines[row][draw(st.integers(0, len(lines[row]) - 1))] = draw(cell_text)
        elif action == "cut":
            lines[row] = lines[row][: draw(st.integers(0, len(lines[row])))]
        elif len(lines) > 1:
            del lines[row]
    return "\n".join(separator.join(fields) for fields in lines) + "\n"


@FUZZ
@given(text=damaged_lines(csv_text(VALID), ","))
def test_damaged_csv_missions(tmp_path, text):
    _read(tmp_path / "mission.csv", text)


@FUZZ
@given(text=damaged_lines(wpl.dumps(VALID, HOME), "\t"))
def test_damaged_wpl_files(tmp_path, text):
    _read(tmp_path / "mission.waypoints", text)


READER_PREFIXES = (
    "", "QGC WPL 110\n", '{"fileType": "Plan", ', "x,y,alt,v,hover\n", "{", "[", "waypoints:\n",
)
"""Each steers the content sniffing of the loader to one reader before the noise."""


@FUZZ
@given(prefix=st.sampled_from(READER_PREFIXES), noise=st.binary(max_size=300))
def test_raw_bytes_after_each_reader_prefix(tmp_path, prefix, noise):
    _read(tmp_path / "noise", prefix.encode() + noise)


@FUZZ
@given(prefix=st.sampled_from(READER_PREFIXES), noise=st.text(max_size=300))
def test_raw_text_after_each_reader_prefix(tmp_path, prefix, noise):
    _read(tmp_path / "noise", prefix + noise)


@FUZZ
@given(noise=st.text(alphabet="[]{}:,-&*!? \n\t\"'#|>0123456789.eE+abxyv", max_size=400))
def test_yaml_punctuation_soup(tmp_path, noise):
    _read(tmp_path / "soup.yaml", noise)


coordinates = st.one_of(
    st.floats(-50.0, 50.0), st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([1e308, -1e308])
)
speeds = st.one_of(st.floats(0.0, 12.0), st.floats(allow_nan=True, allow_infinity=True), st.just(0.0))
waypoints = st.builds(
    Waypoint, coordinates, coordinates, st.one_of(st.floats(-1.0, 20.0), coordinates), speeds,
    st.one_of(st.just(0.0), st.floats(-1.0, 1e4), st.floats(allow_nan=True, allow_infinity=True)),
)
limits = st.builds(
    Settings,
    **{
        field: st.one_of(st.floats(-1.0, 1e4), st.floats(allow_nan=True, allow_infinity=True), st.just(1e308))
        for field in SETTING_KEYS.values()
    },
)


@st.composite
def near_valid_waypoints(draw) -> list[Waypoint]:
    """Mostly keeping the takeoff rules, so validation gets past them to the later rules."""
    points = draw(st.lists(waypoints, min_size=0, max_size=7))
    if len(points) >= 2 and draw(st.booleans()):
        first = points[0]
        points[0] = Waypoint(first.x, first.y, 0.0, 0.0)
        points[1] = Waypoint(first.x, first.y, abs(points[1].alt) + 1.0, 0.0, points[1].hover)
    return points


stations = st.floats(-40.0, 40.0)
heights = st.floats(1.0, 20.0)
cruise_speeds = st.floats(0.5, 3.0)
hovers = st.one_of(st.just(0.0), st.floats(0.0, 10.0))


@st.composite
def valid_waypoints(draw) -> list[Waypoint]:
    """Built to keep every rule under the default settings: a ground start, a vertical takeoff,
    no two successive stops, hovers only at stops, optionally a vertical landing below a stop, and
    legs of 10–60 m that turn by at most 80° (climbing at most 3 m) flown at up to 3 m/s. Every
    turn then fits: its angle stays under 86°, so it takes at most v²/a_lat · tan(43°) = 4.2 m of
    a leg, which gives at least half its 10 m."""
    x, y, alt = draw(stations), draw(stations), draw(heights)
    points = [Waypoint(x, y, 0.0, 0.0), Waypoint(x, y, alt, 0.0, draw(hovers))]
    heading = draw(st.floats(-math.pi, math.pi))

    def leg(stop: bool) -> Waypoint:
        nonlocal x, y, alt, heading
        heading += math.radians(draw(st.floats(-80.0, 80.0)))
        length = draw(st.floats(10.0, 60.0))
        x, y = x + length * math.cos(heading), y + length * math.sin(heading)
        alt = min(20.0, max(1.0, alt + draw(st.floats(-3.0, 3.0))))
        return Waypoint(x, y, alt, 0.0 if stop else draw(cruise_speeds), draw(hovers) if stop else 0.0)

    for _ in range(draw(st.integers(1, 5))):
        points.append(leg(stop=points[-1].v != 0.0 and draw(st.booleans())))
    if draw(st.booleans()):
        if points[-1].v != 0.0:
            points.append(leg(stop=True))
        points.append(Waypoint(points[-1].x, points[-1].y, 0.0, 0.0))
    return points


@st.composite
def mostly_valid_missions(draw) -> tuple[list[Waypoint], Settings, bool]:
    """(waypoints, settings, built valid). Seven draws in eight keep every rule, so that acceptance
    is exercised; the eighth is a near-valid draw with fuzzed settings, so that the refusals are."""
    if draw(st.integers(0, 7)) < 7:
        return draw(valid_waypoints()), Settings(), True
    return draw(near_valid_waypoints()), draw(st.one_of(st.just(Settings()), limits)), False


def test_validation_raises_only_mission_errors_and_accepts_only_valid_missions():
    @settings(max_examples=200, deadline=None)
    @given(drawn=mostly_valid_missions())
    def check(counts, drawn):
        points, limits, built_valid = drawn
        counts["examples"] += 1
        try:
            mission = make_mission("fuzz", points, limits)
            check_turns(mission)
        except MissionError as error:
            assert not built_valid, error
            assert "\n" not in str(error)
            return
        counts["accepted"] += 1
        # Accepted: the rules §5 and this project state hold (independent re-check of the main ones).
        assert len(mission.waypoints) >= 2 and mission.waypoints[0].alt == 0.0
        for point in mission.waypoints:
            values = (point.x, point.y, point.alt, point.v, point.hover)
            assert all(math.isfinite(value) for value in values)
            assert max(abs(point.x), abs(point.y), point.alt) <= MAX_COORDINATE_M
            assert 0.0 <= point.v <= mission.settings.max_speed_mps and point.alt >= 0.0

    counts = {"examples": 0, "accepted": 0}
    check(counts)
    assert counts["accepted"] >= counts["examples"] // 2, counts


def test_a_valid_mission_plans_or_is_refused_by_a_mission_error():
    """A mission built valid plans; the plan builder's own refusals (speed schedule, endurance) of
    the others are MissionErrors too, and a plan it returns holds only finite lengths and times."""

    @settings(max_examples=40, deadline=None)
    @given(drawn=mostly_valid_missions())
    def check(counts, drawn):
        points, limits, built_valid = drawn
        counts["examples"] += 1
        try:
            mission = make_mission("fuzz", points, limits)
            check_turns(mission)
            plan = build_plan(mission)
        except MissionError as error:
            assert not built_valid, error
            return
        counts["accepted"] += 1
        assert all(math.isfinite(s.length) and math.isfinite(s.time) for s in plan.segments)
        assert len(plan.segments) == len(mission.waypoints) - 1

    counts = {"examples": 0, "accepted": 0}
    check(counts)
    assert counts["accepted"] >= counts["examples"] // 2, counts
