"""``smoothflight plan``: the table, --json, --plot, and one-line refusals with exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from smoothflight.cli.main import main
from smoothflight.cli.plan_plot import plan_figure
from smoothflight.formats import load_mission
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import PlanOptions, PositionMode, SpeedMode

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SQUARE = str(EXAMPLES / "square-30.yaml")


def _run(capsys, *argv):
    code = main(["plan", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_table_lists_every_segment_and_the_totals(capsys):
    code, out, err = _run(capsys, SQUARE)
    assert code == 0 and err == ""
    plan = build_plan(load_mission(SQUARE))
    lines = out.splitlines()
    rows = [line for line in lines if line.split()[:1] and line.split()[0].isdigit()]
    assert len(rows) == plan.n
    for row, segment in zip(rows, plan.segments, strict=True):
        fields = row.split()
        assert fields[1] == segment.kind.value
        assert float(fields[4]) == pytest.approx(segment.length, abs=5e-4)
        assert float(fields[5]) == pytest.approx(segment.time, abs=5e-4)
    assert f"= {plan.total_time_s:.3f} s" in out
    assert f"length {plan.total_length_m:.3f} m" in out


def test_json_output_has_the_issue_keys(capsys):
    code, out, _ = _run(capsys, SQUARE, "--json", "--speed", "hermite", "--position", "cardinal=0.3",
                        "--ends", "repeat")
    assert code == 0
    data = json.loads(out)
    expected = build_plan(
        load_mission(SQUARE), PlanOptions(position=PositionMode.CARDINAL, alpha=0.3, ends="repeat",
                                          speed=SpeedMode.HERMITE)
    )
    assert data["total_time_s"] == expected.total_time_s
    assert data["total_length_m"] == expected.total_length_m
    assert data["options"]["alpha"] == 0.3
    for row in data["segments"]:
        assert {"length_m", "time_s", "v_start", "v_end", "hover_s"} <= set(row)


def test_plot_writes_a_png(capsys, tmp_path):
    target = tmp_path / "figures" / "square.png"
    target.parent.mkdir()
    code, _, err = _run(capsys, SQUARE, "--plot", str(target))
    assert code == 0 and err == ""
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in target.parent.iterdir()] == ["square.png"]


CLIMB = """name: climb
waypoints:
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 10, v: 0, hover: 3}
  - {x: 40, y: 0, alt: 10, v: 3}
  - {x: 80, y: 20, alt: 25, v: 3}
  - {x: 120, y: 20, alt: 25, v: 0, hover: 2}
  - {x: 120, y: 20, alt: 0, v: 0}
"""


def test_the_plot_shows_the_altitude_along_the_path(tmp_path):
    path = tmp_path / "climb.yaml"
    path.write_text(CLIMB)
    mission = load_mission(path)
    plan = build_plan(mission, PlanOptions(position=PositionMode.LINEAR, speed=SpeedMode.RAMP))
    panels = {axes.get_ylabel(): axes for axes in plan_figure(plan).axes}
    path_line, knots = panels["altitude (m)"].lines
    # Straight legs: the altitude along s is the waypoints' altitudes interpolated at their distances.
    waypoints = np.array([w.position for w in mission.waypoints])
    distances = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(waypoints, axis=0), axis=1))])
    assert knots.get_xdata() == pytest.approx(distances)
    assert knots.get_ydata() == pytest.approx([0.0, 10.0, 10.0, 25.0, 25.0, 0.0])
    s, altitude = path_line.get_xdata(), path_line.get_ydata()
    assert altitude == pytest.approx(np.interp(s, distances, -waypoints[:, 2]), abs=1e-9)
    assert s[0] == 0.0 and s[-1] == pytest.approx(distances[-1])


@pytest.mark.parametrize(
    ("flags", "fragment"),
    [
        (["--speed", "fast"], "--speed: unknown value 'fast'"),
        (["--ends", "mirror"], "--ends: unknown value 'mirror'"),
        (["--position", "bezier"], "--position: unknown value 'bezier'"),
        (["--position", "cardinal=x"], "ALPHA must be a number"),
        (["--position", "cardinal=1.5"], "ALPHA must be within [0, 1]"),
        (["--position", "cardinal=nan"], "ALPHA must be within [0, 1]"),
        (["--plot", "out.jpg"], "the file must end in .png, .svg or .pdf"),
    ],
)
def test_bad_flags_are_one_line_and_exit_2(capsys, tmp_path, flags, fragment):
    code, out, err = _run(capsys, SQUARE, *flags)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and fragment in err and "Traceback" not in err


def test_a_bad_mission_is_one_line_and_writes_no_plot(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("waypoints:\n  - {x: 0, y: 0, alt: 0, v: -1}\n  - {x: 0, y: 0, alt: 10, v: 0}\n")
    target = tmp_path / "plan.png"
    code, out, err = _run(capsys, str(bad), "--plot", str(target))
    assert code == 2 and out == ""
    assert err.startswith("smoothflight plan: error: ") and str(bad) in err and err.count("\n") == 1
    assert not target.exists() and list(tmp_path.iterdir()) == [bad]


def test_endurance_refusal_is_one_line(capsys, tmp_path):
    text = (EXAMPLES / "square-50.yaml").read_text().replace("name: square-50", "name: short\nendurance: 300")
    mission = tmp_path / "short.yaml"
    mission.write_text(text)
    code, _, err = _run(capsys, str(mission))
    assert code == 2 and "exceeds the endurance 300 s" in err and err.count("\n") == 1
