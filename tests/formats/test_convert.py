"""``smoothflight convert``: every fixture through every format and back, warnings on stderr, and
exit 2 with one line and no output file on every error."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smoothflight.cli.main import main
from smoothflight.errors import MissionError
from smoothflight.formats import import_mission, load_mission
from smoothflight.formats.mavlink import GEODETIC_RESOLUTION_M
from smoothflight.formats.writers import write_mission
from smoothflight.mission import SETTING_KEYS, Settings
from tests.formats.test_writers import missions

FIXTURES = Path(__file__).parent / "fixtures"
FIXTURE_NAMES = ("survey_loop.plan", "nulls_land.plan", "mission_planner.waypoints")
SUFFIXES = (".yaml", ".yml", ".json", ".csv", ".plan", ".waypoints", ".txt")


def _same_flight(a, b) -> None:
    assert len(a.waypoints) == len(b.waypoints)
    for got, want in zip(a.waypoints, b.waypoints, strict=True):
        assert math.dist(got.position, want.position) <= 1e-3
        assert (got.v, got.hover) == (want.v, want.hover)


@pytest.mark.parametrize("fixture", FIXTURE_NAMES)
@pytest.mark.parametrize("suffix", SUFFIXES)
def test_fixture_through_a_format_and_back(tmp_path, capsys, fixture, suffix):
    original = import_mission(FIXTURES / fixture).mission
    stem = Path(fixture).stem
    out = tmp_path / f"{stem}{suffix}"
    home_args = [f"--home={original.home.lat_deg},{original.home.lon_deg},{original.home.alt_amsl_m}"]
    assert main(["convert", str(FIXTURES / fixture), str(out)]) == 0
    (tmp_path / "again").mkdir()
    again = tmp_path / "again" / f"{stem}.plan"
    # A CSV keeps no home: converting it back to a geodetic format needs --home.
    extra = home_args if suffix == ".csv" else []
    assert main(["convert", str(out), str(again), *extra]) == 0
    back = load_mission(again)
    _same_flight(back, original)
    assert (back.home.lat_deg, back.home.lon_deg) == pytest.approx(
        (original.home.lat_deg, original.home.lon_deg), abs=1e-12
    )
    assert f"wrote {again}" in capsys.readouterr().out


def test_unflown_items_are_warnings_on_stderr(tmp_path, capsys):
    assert main(["convert", str(FIXTURES / "survey_loop.plan"), str(tmp_path / "s.yaml")]) == 0
    err = capsys.readouterr().err.splitlines()
    prefix = f"smoothflight convert: warning: {FIXTURES / 'survey_loop.plan'}"
    assert err == [
        f"{prefix}: item 7: DO_SET_CAM_TRIGG_DIST (206) is not flown",
        f"{prefix}: item 8: ComplexItem 'survey' is not flown",
    ]


def test_home_places_a_local_mission_for_a_geodetic_format(tmp_path, capsys):
    local = tmp_path / "local.csv"
    local.write_text("x,y,alt,v,hover\n0,0,0,0,0\n0,0,10,0,2\n60,0,10,3,0\n60,45,12,0,4\n")
    out = tmp_path / "local.plan"
    assert main(["convert", str(local), str(out), "--home=-35.363262,149.165237,584"]) == 0
    back = load_mission(out)
    assert (back.home.lat_deg, back.home.lon_deg, back.home.alt_amsl_m) == (-35.363262, 149.165237, 584.0)
    _same_flight(back, load_mission(local))


def _refused(capsys, argv, out: Path) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("smoothflight convert: error: ")
    assert not out.exists()
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(".")] == []
    return err


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        ("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\n", "line 2: needs 12 fields, got 11"),
        (
            '{"fileType": "Plan", "version": 1, "mission": {"version": 2, "items": []}}',
            "missing 'plannedHomePosition'",
        ),
        ('{"fileType": "Plan", "version": 1, "mission": ', "line 1: not valid JSON"),
        ("x,y,alt,v,hover\n0,0,0,0,0\n0,0,abc,0,0\n", "'alt' must be a number"),
    ],
)
def test_a_malformed_input_exits_2_and_writes_nothing(tmp_path, capsys, content, fragment):
    source = tmp_path / "input.txt"
    source.write_text(content)
    out = tmp_path / "out" / "mission.plan"
    out.parent.mkdir()
    assert fragment in _refused(capsys, ["convert", str(source), str(out)], out)


def test_a_local_mission_to_plan_without_home_exits_2(tmp_path, capsys):
    local = tmp_path / "local.csv"
    local.write_text("x,y,alt,v,hover\n0,0,0,0,0\n0,0,10,0,0\n30,0,10,2,0\n")
    out = tmp_path / "out" / "local.plan"
    out.parent.mkdir()
    assert "no home (give one: convert --home LAT,LON,ALT)" in _refused(
        capsys, ["convert", str(local), str(out)], out
    )


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (["--strict"], "item 7: DO_SET_CAM_TRIGG_DIST (206) is not flown (strict"),
        (["--home", "47.3,nope,400"], "--home: must be LAT,LON,ALT numbers"),
        (["--home", "147.3,8.5,400"], "--home: latitude 147.3 / longitude 8.5 out of range"),
    ],
)
def test_strict_and_bad_home_exit_2_and_write_nothing(tmp_path, capsys, extra, fragment):
    out = tmp_path / "out" / "survey.yaml"
    out.parent.mkdir()
    argv = ["convert", str(FIXTURES / "survey_loop.plan"), str(out), *extra]
    assert fragment in _refused(capsys, argv, out)


def test_an_unknown_output_extension_exits_2(tmp_path, capsys):
    out = tmp_path / "out" / "mission.kml"
    out.parent.mkdir()
    assert "unknown output extension '.kml'" in _refused(
        capsys, ["convert", str(FIXTURES / "nulls_land.plan"), str(out)], out
    )


FORMATS = (".yaml", ".json", ".csv", ".plan", ".waypoints")
GEODETIC = (".plan", ".waypoints")


def _plan_outcome(mission):
    """The plan's numbers (or the rule that refuses it), without the file it came from."""
    from smoothflight.trajectory.build import build_plan
    from smoothflight.trajectory.serialise import plan_to_dict

    try:
        plan = plan_to_dict(build_plan(mission))
    except MissionError as error:
        return ("refused", error.rule)  # the item is named as each format labels it
    del plan["source"]
    return (plan, mission.settings)


def _same_outcome(got, want, tolerance):
    if want[0] == "refused" or got[0] == "refused":
        assert got == want
        return
    (plan, settings), (expected, expected_settings) = got, want
    assert settings == expected_settings
    assert (plan["name"], plan["options"], plan["hover_times_s"]) == (
        expected["name"], expected["options"], expected["hover_times_s"]
    )
    assert plan["total_time_s"] == pytest.approx(expected["total_time_s"], rel=tolerance, abs=tolerance)
    for a, b in zip(plan["segments"], expected["segments"], strict=True):
        for key in ("x", "y", "z", "v"):
            assert a[key] == pytest.approx(b[key], abs=tolerance)
        assert a["time_s"] == pytest.approx(b["time_s"], rel=tolerance, abs=tolerance)


@st.composite
def named_missions(draw):
    """The writers' random missions, with a name and the default settings or not."""
    mission = draw(missions())
    settings = draw(st.sampled_from([Settings(), Settings(endurance_s=1e6, reserve_s=0.0), Settings(12.0)]))
    return dataclasses.replace(mission, name=draw(st.sampled_from(["trip", "Survey 2"])), settings=settings)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mission=named_missions(), file_named_after_the_mission=st.booleans())
def test_every_conversion_loads_back_as_the_same_plan_or_is_refused(
    tmp_path_factory, capsys, mission, file_named_after_the_mission
):
    """For every pair of formats, ``convert`` → load gives the source's plan (positions from a
    geodetic file to its micrometre), or exit 2 naming the name or setting the format cannot carry,
    with no file written."""
    root = tmp_path_factory.mktemp("pairs")
    for source_suffix in FORMATS:
        source = root / "source" / f"{mission.name}{source_suffix}"
        source.parent.mkdir(exist_ok=True)
        try:
            write_mission(source, mission)
        except MissionError:
            continue  # this format cannot hold the mission at all: there is nothing to convert from
        original = import_mission(source).mission
        want = _plan_outcome(original)
        for target_suffix in FORMATS:
            folder = root / f"{source_suffix[1:]}-{target_suffix[1:]}"
            folder.mkdir()
            target = folder / f"{mission.name if file_named_after_the_mission else 'other'}{target_suffix}"
            home = original.home
            extra = ["--home=47.1,8.2,400"] if home is None and target_suffix in GEODETIC else []
            code = main(["convert", str(source), str(target), *extra])
            err = capsys.readouterr().err
            lost = []
            if target_suffix in (".csv", *GEODETIC):
                lost = [f"the name {original.name!r}"] if target.stem != original.name else []
                lost += [
                    f"'{key}'" for key, name in SETTING_KEYS.items()
                    if getattr(original.settings, name) != getattr(Settings(), name)
                ]
            if lost:
                assert code == 2 and not target.exists(), (source_suffix, target_suffix)
                assert err.count("\n") == 1 and lost[0] in err
                continue
            assert code == 0, (source_suffix, target_suffix, err)
            geodetic = source_suffix in GEODETIC or target_suffix in GEODETIC
            tolerance = 100 * GEODETIC_RESOLUTION_M if geodetic else 0.0
            _same_outcome(_plan_outcome(import_mission(target).mission), want, tolerance)
