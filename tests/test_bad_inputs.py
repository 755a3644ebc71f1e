"""Every bad input of the catalogue (tests/bad_inputs/manifest.yaml) is refused by every
command that reads missions with one line naming the file, item and rule, exit code 2, no
traceback and no output file; plus the inputs too large or too deep to keep as files."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys
import threading
import time
import tracemalloc
from pathlib import Path

import pytest
import yaml
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from smoothflight.cli.main import main
from smoothflight.errors import MissionError
from smoothflight.formats import import_mission
from smoothflight.formats.document import MAX_YAML_CHARS
from smoothflight.formats.loader import MAX_FILE_BYTES
from smoothflight.mission import Mission, Settings, Waypoint, check_turns, make_mission

CATALOGUE = Path(__file__).parent / "bad_inputs"
MANIFEST = yaml.safe_load((CATALOGUE / "manifest.yaml").read_text(encoding="utf-8"))
FLY_EXISTS = importlib.util.find_spec("smoothflight.cli.fly_cmd") is not None
COMMANDS = ("plan", "render", "convert", "fly") if FLY_EXISTS else ("plan", "render", "convert")
HUGE_FILE_BYTES = 512 * 1024 * 1024
"""The sparse file of the 'several hundred MB' case: 32 times the loader's cap."""
STREAM_BYTES = 300 * 1024 * 1024
"""What the writer of the pipe case would send if the loader kept reading."""
DEPTH = 100_000
REFUSAL_WALL_S = 1.0
"""'Refused quickly' for what is refused from its size alone (measured well under 10 ms)."""
DEEP_REFUSAL_WALL_S = 3.0
"""Deep nesting is parsed up to the parsers' depth limits first: 10–100 ms measured idle, 1 s seen
on the shared 2-core machine under load. The bound catches a parse of the whole depth (pure-Python
PyYAML recursing through 100,000 levels), not a slow machine."""


def _argv(command: str, mission: Path, out: Path) -> list[str]:
    """The command with every output option it has pointed into ``out``."""
    outputs = {
        "plan": ["--plot", str(out / "plan.png"), "--geojson", str(out / "plan.geojson")],
        "render": ["--csv", str(out / "render.csv"), "--plot", str(out / "render.png")],
        "convert": [str(out / "converted.yaml")],
        "fly": ["--log", str(out / "flight.csv"), "--plot", str(out / "flight.png")],
    }
    return [command, str(mission), *outputs[command]]


def _cases() -> list:
    cases = []
    for entry in MANIFEST:
        for command in entry.get("commands", COMMANDS):
            if command in COMMANDS:
                cases.append(pytest.param(entry, command, id=f"{command}-{entry['file']}"))
    return cases


def _refusal(capsys, argv: list[str], out: Path) -> str:
    """Run ``argv``; assert exit 2, one stderr line, nothing on stdout, nothing in ``out``."""
    out.mkdir(exist_ok=True)
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.endswith("\n") and captured.err.count("\n") == 1, captured.err
    assert "Traceback" not in captured.err
    assert sorted(p.name for p in out.iterdir()) == []
    return captured.err.rstrip("\n")


def test_the_catalogue_has_forty_files_and_the_manifest_lists_each_once():
    files = sorted(p.name for p in CATALOGUE.iterdir() if p.name != "manifest.yaml")
    listed = [entry["file"] for entry in MANIFEST]
    assert len(files) >= 40
    assert sorted(listed) == files


def test_the_catalogue_reaches_every_reader():
    """Each reader of loader.import_mission is chosen for some file and refuses it itself."""
    from smoothflight.formats import csv_format, qgc_plan, wpl

    readers = {"wpl": 0, "plan": 0, "csv": 0, "json": 0, "yaml": 0}
    for entry in MANIFEST:
        text = (CATALOGUE / entry["file"]).read_bytes().decode("utf-8", "replace").lstrip()
        if not text or "\x00" in text:
            continue
        if wpl.looks_like_wpl(text):
            readers["wpl"] += 1
        elif qgc_plan.looks_like_plan(text):
            readers["plan"] += 1
        elif csv_format.looks_like_csv(text):
            readers["csv"] += 1
        elif text.startswith(("{", "[")):
            readers["json"] += 1
        else:
            readers["yaml"] += 1
    assert all(count >= 8 for count in readers.values()), readers


@pytest.mark.parametrize(("entry", "command"), _cases())
def test_every_bad_input_is_one_line_naming_file_item_and_rule(tmp_path, capsys, entry, command):
    mission = CATALOGUE / entry["file"]
    out = tmp_path / "out"
    err = _refusal(capsys, _argv(command, mission, out) + entry.get("args", []), out)
    prefix = f"smoothflight {command}: error: {mission}: "
    assert err.startswith(prefix), err
    rest = err[len(prefix):]
    if entry["item"] is None:
        assert rest.startswith(entry["rule"]), err
    else:
        assert rest.startswith(f"{entry['item']}: "), err
        assert entry["rule"] in rest[len(entry["item"]) + 2:], err


SUBPROCESS_FILES = ("yaml_alias_bomb.yaml", "fly_short_leg_turn.yaml")
"""A few of the catalogue through real processes (each one imports the whole package)."""


def test_the_real_command_exits_2_without_traceback(tmp_path):
    """The same refusals through a real process: exit status, stderr, no file."""
    processes = []
    for name in SUBPROCESS_FILES:
        out = tmp_path / name
        out.mkdir()
        argv = [sys.executable, "-m", "smoothflight.cli.main", *_argv("plan", CATALOGUE / name, out)]
        processes.append((name, out, subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)))
    for name, out, process in processes:
        stdout, stderr = process.communicate(timeout=120)
        err = stderr.decode()
        assert process.returncode == 2, (name, err)
        assert stdout == b""
        assert err.count("\n") == 1 and err.startswith(f"smoothflight plan: error: {CATALOGUE / name}: "), err
        assert list(out.iterdir()) == []


def _timed_refusal(capsys, argv: list[str], out: Path) -> tuple[str, float]:
    """(stderr line, wall time) of a refusal."""
    start = time.perf_counter()
    err = _refusal(capsys, argv, out)
    return err, time.perf_counter() - start


def _traced_refusal(capsys, argv: list[str], out: Path) -> tuple[str, int]:
    """(stderr line, peak traced allocation in bytes) of a refusal; tracing slows it, so no timing."""
    tracemalloc.start()
    try:
        err = _refusal(capsys, argv, out)
        return err, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_a_huge_file_is_refused_from_its_size_without_reading(tmp_path, capsys):
    huge = tmp_path / "huge.yaml"
    with huge.open("wb") as handle:
        handle.truncate(HUGE_FILE_BYTES)
    argv = _argv("plan", huge, tmp_path / "out")
    err, wall = _timed_refusal(capsys, argv, tmp_path / "out")
    limit = f"mission files are limited to {MAX_FILE_BYTES} bytes"
    assert err.endswith(f"file is {HUGE_FILE_BYTES} bytes; {limit}")
    assert wall < REFUSAL_WALL_S
    assert _traced_refusal(capsys, argv, tmp_path / "out")[1] < 1024 * 1024


def test_a_stream_of_unknown_size_is_cut_at_the_cap(tmp_path, capsys):
    """A pipe announces no size: the loader reads one byte past the cap, then refuses."""
    fifo = tmp_path / "stream.yaml"
    os.mkfifo(fifo)
    line = b"  - {x: 1, y: 2, alt: 3, v: 4}\n" * 4096
    sent = []

    def feed() -> None:
        # Unbuffered, so that closing after the reader has gone raises nothing more.
        with fifo.open("wb", buffering=0) as pipe:
            try:
                pipe.write(b"waypoints:\n")
                while sum(sent) < STREAM_BYTES:
                    sent.append(pipe.write(line))
            except BrokenPipeError:
                pass

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    err, peak = _traced_refusal(capsys, _argv("plan", fifo, tmp_path / "out"), tmp_path / "out")
    writer.join(timeout=30)
    assert not writer.is_alive()
    assert err.endswith(f"more than {MAX_FILE_BYTES} bytes; mission files are limited to that")
    assert sum(sent) < STREAM_BYTES
    assert peak < 3 * MAX_FILE_BYTES


def _deep_documents() -> dict[str, str]:
    plan_head = '{"fileType": "Plan", "version": 1, "mission": '
    return {
        "flow.yaml": "waypoints: " + "[" * DEPTH + "]" * DEPTH + "\n",
        "mapping.yaml": "waypoints: " + "{a: " * DEPTH + "1" + "}" * DEPTH + "\n",
        "block.yaml": "- " * DEPTH + "x\n",
        "array.json": "[" * DEPTH + "]" * DEPTH,
        "object.json": '{"a": ' * DEPTH + "1" + "}" * DEPTH,
        "nested.plan": plan_head + '{"a": ' * DEPTH + "1" + "}" * DEPTH + "}",
    }


@pytest.mark.parametrize("name", sorted(_deep_documents()))
def test_nesting_100000_deep_is_refused_quickly(tmp_path, capsys, name):
    path = tmp_path / name
    path.write_text(_deep_documents()[name])
    err, wall = _timed_refusal(capsys, _argv("plan", path, tmp_path / "out"), tmp_path / "out")
    assert "nest" in err and "Recursion" not in err
    assert wall < DEEP_REFUSAL_WALL_S


def test_a_yaml_mission_over_its_cap_is_refused_before_parsing(tmp_path, capsys):
    path = tmp_path / "long.yaml"
    path.write_text("waypoints:\n" + "  - {x: 1, y: 2, alt: 3, v: 4}\n" * (MAX_YAML_CHARS // 30 + 1))
    err, wall = _timed_refusal(capsys, _argv("plan", path, tmp_path / "out"), tmp_path / "out")
    assert f"a YAML mission is limited to {MAX_YAML_CHARS} characters" in err
    assert wall < REFUSAL_WALL_S


def test_the_yaml_cap_is_no_cap_on_json(tmp_path):
    """The YAML cap bounds parse time, not mission size: JSON past it is read (a long name here)."""
    from smoothflight.formats import load_mission

    points = [{"x": 0, "y": 0, "alt": 0, "v": 0}, {"x": 0, "y": 0, "alt": 10, "v": 0, "hover": 1}]
    path = tmp_path / "long.json"
    path.write_text(json.dumps({"name": "n" * (MAX_YAML_CHARS + 1), "waypoints": points}))
    assert len(load_mission(path).name) == MAX_YAML_CHARS + 1


@pytest.mark.parametrize("kind", ["missing", "directory"])
def test_a_path_that_is_no_mission_file(tmp_path, capsys, kind):
    path = tmp_path / "mission.yaml"
    if kind == "directory":
        path.mkdir()
    err = _refusal(capsys, _argv("plan", path, tmp_path / "out"), tmp_path / "out")
    rule = "no such file" if kind == "missing" else "is a directory, not a mission file"
    assert err == f"smoothflight plan: error: {path}: {rule}"



# The rules a mission can break while valid in form, against their closed forms.

LONG = {"endurance_s": 1e6, "reserve_s": 0.0}


def _turn(turn_deg: float, leg_m: float, v_mps: float, stops: bool) -> Mission:
    """A turn of ``turn_deg`` at speed v between legs of ``leg_m``. With ``stops`` both neighbours
    are stops (each leg is the turn's own); else they fly at v too (each leg is shared)."""
    heading = math.radians(turn_deg)
    step = (leg_m * math.cos(heading), leg_m * math.sin(heading))
    start = 0.0 if stops else -leg_m
    points = [Waypoint(start, 0.0, 0.0, 0.0), Waypoint(start, 0.0, 10.0, 0.0)]
    if not stops:
        points.append(Waypoint(0.0, 0.0, 10.0, v_mps))
    points.append(Waypoint(leg_m, 0.0, 10.0, v_mps))
    after = (leg_m + step[0], step[1])
    points.append(Waypoint(*after, 10.0, 0.0 if stops else v_mps))
    if not stops:
        points.append(Waypoint(after[0] + step[0], after[1] + step[1], 10.0, 0.0))
    return make_mission("turn", points, Settings(**LONG))


@pytest.mark.parametrize(("v_mps", "refused"), [(5.0, True), (4.0, False)])
def test_the_right_angle_of_the_catalogue_by_hand(v_mps, refused):
    """90° between 10 m legs ending in stops, a_lat 2 m/s²: R = v²/2 must fit tan(45°) R <= 10 m,
    so 5 m/s (R = 12.5 m) is refused and 4 m/s (R = 8 m) flies."""
    mission = _turn(90.0, 10.0, v_mps, stops=True)
    if refused:
        with pytest.raises(MissionError, match=r"waypoint 3: leg too short to turn: turning 90\.0° at 5 m/s"):
            check_turns(mission)
    else:
        check_turns(mission)


@settings(max_examples=60, deadline=None)
@given(
    turn_deg=st.floats(1.0, 179.0), leg_m=st.floats(1.0, 100.0), v_mps=st.floats(0.1, 10.0),
    stops=st.booleans(),
)
def test_the_turn_rule_is_the_tangent_length_of_the_tightest_arc(turn_deg, leg_m, v_mps, stops):
    """Refused exactly when (v²/a_lat)·tan(θ/2) exceeds the leg (stops) or half of it (shared)."""
    need = v_mps**2 / Settings().max_lateral_accel_mps2 * math.tan(math.radians(turn_deg) / 2.0)
    room = leg_m if stops else leg_m / 2.0
    assume(abs(need - room) > 1e-6 * room)
    mission = _turn(turn_deg, leg_m, v_mps, stops)
    if need > room:
        with pytest.raises(MissionError, match="leg too short to turn"):
            check_turns(mission)
    else:
        check_turns(mission)


@pytest.mark.parametrize(
    ("hover_s", "item"), [(1600.0, None), (1677.0, "waypoint 3"), (1680.0, "waypoint 2")]
)
def test_the_endurance_bound_adds_chords_at_max_speed_to_the_hovers(hover_s, item):
    """Climb 10 m (1 s at 10 m/s), hover, 30 m (3 s): 1600 s fits 1680 s; 1677 s runs out on the
    leg to waypoint 3 (1681 s); 1680 s already at the top (1681 s)."""
    points = [
        Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(0.0, 0.0, 10.0, 0.0, hover_s), Waypoint(30.0, 0.0, 10.0, 2.0)
    ]
    if item is None:
        make_mission("long hover", points)
        return
    with pytest.raises(MissionError, match=f"^<mission>: {item}: the endurance runs out here"):
        make_mission("long hover", points)


def test_the_planned_time_runs_out_at_the_waypoint_eq4_says():
    """fly_endurance_plan.yaml by hand (Eq. 4): the takeoff's parabola ε + 4(1 − ε)σ(1 − σ) over
    10 m takes 10/(2√Δ)·ln((1 + √Δ)/(1 − √Δ)) with Δ = 1 − ε; the ramp ε → 1 m/s over 200 m takes
    200/Δ·ln(1/ε); each further 200 m at 1 m/s 200 s. 1680 s is passed on the way to waypoint 7."""
    from smoothflight.mission import V_EPSILON
    from smoothflight.trajectory.build import build_plan

    delta = 1.0 - V_EPSILON
    climb = 10.0 / (2.0 * math.sqrt(delta)) * math.log((1 + math.sqrt(delta)) / (1 - math.sqrt(delta)))
    ramp = 200.0 / delta * math.log(1.0 / V_EPSILON)
    arrivals = [climb + ramp + 200.0 * k for k in range(6)]
    assert arrivals[3] < 1680.0 < arrivals[4]
    mission = import_mission(CATALOGUE / "fly_endurance_plan.yaml").mission
    with pytest.raises(MissionError, match=r"waypoint 7: predicted time (\d+\.\d) s") as caught:
        build_plan(mission)
    predicted = float(str(caught.value).split("predicted time ")[1].split(" s")[0])
    assert predicted == pytest.approx(arrivals[-1], abs=0.05)


def test_the_catmull_rom_speed_overshoot_by_hand():
    """Knots ε, 10, 10, ε: the middle Hermite segment has slopes ±(10 − ε)/2 and peaks at
    10 + (10 − ε)/8 = 11.249 m/s at σ = ½; the ramp and Hermite schedules stay at 10 m/s."""
    from smoothflight.mission import V_EPSILON
    from smoothflight.trajectory.build import build_plan
    from smoothflight.trajectory.plan import PlanOptions, SpeedMode

    mission = import_mission(CATALOGUE / "fly_speed_schedule_overshoot.yaml").mission
    peak = 10.0 + (10.0 - V_EPSILON) / 8.0
    with pytest.raises(MissionError, match=f"waypoint 4: the speed schedule peaks at {peak:.3f} m/s"):
        build_plan(mission, PlanOptions(speed=SpeedMode.CATMULL_ROM))
    sigma = [k / 200 for k in range(201)]
    for speed in (SpeedMode.RAMP, SpeedMode.HERMITE):
        plan = build_plan(mission, PlanOptions(speed=speed))
        top = max(((a * u + b) * u + c) * u + d for a, b, c, d in (s.v for s in plan.segments) for u in sigma)
        assert top == pytest.approx(mission.settings.max_speed_mps, rel=1e-12)
