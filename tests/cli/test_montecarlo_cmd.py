"""``smoothflight montecarlo``: bad options refused in one line (exit 2, nothing written), and the
printed replay command of the worst run flies that run again to the figures of its row."""

from __future__ import annotations

import csv
import json
import math
import shlex
from pathlib import Path

import pytest

from smoothflight.cli.main import main
from smoothflight.experiments.outcomes import FIGURES, log_figures
from smoothflight.formats import load_mission
from smoothflight.sim.log import read_log
from smoothflight.sim.metrics import EFFORT_KEYS, ERROR_KEYS

HOVER = str(Path(__file__).resolve().parents[2] / "examples" / "hover.yaml")


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--runs", "0"], "--runs: must be an integer >= 1, got 0"),
        (["--runs", "ten"], "--runs: must be an integer >= 1, got 'ten'"),
        (["--runs", "2", "--vary", "mass=normal(0,-1)"], "--vary: mass=normal(0,-1): normal(mean,sd) needs"),
        (["--runs", "2", "--vary", "wingspan=uniform(0,1)"], "--vary: wingspan=uniform(0,1): unknown"),
        (["--runs", "2", "--vary", "gps.noise=uniform(0.5,2)"], "a sensor parameter needs --estimator ekf"),
        (["--runs", "2", "--turbulence", "gale"], "--turbulence: must be light, moderate, severe"),
        (["--runs", "2", "--config", "xx"], "--config: unknown configuration 'xx'"),
        (["--runs", "2", "--vary", "mass=uniform(-3,-2)"], "run 0 (seed 0): mass=uniform(-3.0,-2.0): draws"),
    ],
)
def test_bad_options_are_refused_in_one_line_with_exit_2(tmp_path, capsys, words, message):
    out = tmp_path / "study"
    code = main(["montecarlo", HOVER, "--out", str(out), "--workers", "1", *words])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("smoothflight montecarlo: error: ") and message in err
    assert not out.exists()


def test_an_output_folder_in_a_missing_folder_is_refused_before_anything_runs(tmp_path, capsys):
    out = tmp_path / "out" / "mc"
    code = main(["montecarlo", HOVER, "--runs", "2", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    reason = f"cannot write: the folder {out.parent} does not exist"
    assert err == f"smoothflight montecarlo: error: {out}: {reason}\n"
    assert list(tmp_path.iterdir()) == []


def _row(path: Path, run: str) -> dict[str, str]:
    with path.open(newline="") as handle:
        return next(row for row in csv.DictReader(handle) if row["run"] == run)


def test_the_printed_replay_of_the_worst_run_reproduces_its_row(tmp_path, capsys):
    out = tmp_path / "study"
    code = main([
        "montecarlo", HOVER, "--runs", "3", "--seed0", "11", "--workers", "1", "--out", str(out),
        "--vary", "mass=normal(0,0.05)", "--gust", "speed=3,t=40,from=90",
    ])
    printed, _ = capsys.readouterr()
    assert code == 0
    replay = printed.split("replay:\n", 1)[1].splitlines()[0].strip()
    words = shlex.split(replay)
    assert words[:2] == ["smoothflight", "fly"] and "--params" in words and "--gust" in words
    run = printed.split("worst: run ", 1)[1].split(" ", 1)[0]
    row = _row(out / "runs.csv", run)
    assert words[words.index("--seed") + 1] == row["seed"] == str(11 + int(run))

    log = tmp_path / "replay.npz"
    assert main([*words[1:], "--json", "--log", str(log)]) in (0, 1)
    summary = json.loads(capsys.readouterr()[0])
    assert summary["completed"] == (row["completed"] == "1") and summary["end_reason"] == row["end_reason"]
    assert summary["outcome"] == row["outcome"]
    for key in ERROR_KEYS:
        assert summary["E"][key] == float(row[f"E_{key}"])
    for key in EFFORT_KEYS:
        assert summary["effort"][key] == {"std": float(row[f"std_{key}"]), "max": float(row[f"max_{key}"])}
    assert summary["duration_s"] == float(row["flight_time_s"])
    figures = log_figures(read_log(log), load_mission(HOVER))
    for name in FIGURES[1:]:
        assert figures[name] == float(row[name]) or (math.isnan(figures[name]) and row[name] == "nan")


def test_ctrl_c_keeps_the_finished_runs_exits_130_and_the_same_command_resumes(tmp_path, capsys, monkeypatch):
    from smoothflight.experiments import montecarlo
    from tests.experiments.test_montecarlo import StopAfter

    out = tmp_path / "study"
    command = ["montecarlo", HOVER, "--runs", "3", "--workers", "1", "--out", str(out)]
    monkeypatch.setattr(montecarlo, "fly_job", StopAfter(1))
    assert main(command) == 130
    _, err = capsys.readouterr()
    assert err.rstrip().endswith(f"the finished runs are in {out / 'runs.csv'}, the same command resumes")
    assert len((out / "runs.csv").read_text().splitlines()) == 2
    monkeypatch.undo()
    assert main(command) == 0
    printed, _ = capsys.readouterr()
    assert printed.startswith(f"3 runs (2 flown, 1 from {out / 'runs.csv'})")
