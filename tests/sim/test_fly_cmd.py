"""``smoothflight fly``: the JSON contract, output files, and one-line refusals of bad input."""

from __future__ import annotations

import json

import pytest

from smoothflight.cli.fly_cmd import summary, summary_text
from smoothflight.cli.main import main
from smoothflight.fsm import FsmConfig
from smoothflight.sim.log import read_log
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import flight_metrics
from smoothflight.sim.touchdown import touchdown_speeds_mps
from tests.sim.flights import EXAMPLES, plan_of

HOVER = str(EXAMPLES / "hover.yaml")


def test_json_has_the_issue_keys_and_the_log_recomputes_them(tmp_path, capsys):
    log_path, plot_path = tmp_path / "f.csv", tmp_path / "f.png"
    code = main(["fly", HOVER, "--config", "nn", "--seed", "2", "--json", "--log", str(log_path),
                 "--plot", str(plot_path)])
    result = json.loads(capsys.readouterr().out)
    assert code == 0
    assert result["states"][0] == "Off" and result["states"][-1] == "End"
    assert result["completed"] is True and result["configuration"] == "nn" and result["seed"] == 2
    assert set(result["E"]) == {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz"}
    assert set(result["effort"]) == {"col", "lon", "lat", "ped"}
    assert all(set(v) == {"std", "max"} for v in result["effort"].values())
    log = read_log(log_path)
    assert result["duration_s"] == log["t"][-1]
    again = flight_metrics(log)
    for key, value in result["E"].items():
        assert abs(again.E[key] - value) <= 1e-12
    assert plot_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_text_summary_names_states_and_errors(capsys):
    assert main(["fly", HOVER, "--wind", "0"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("hover: completed: End reached at t = ")
    assert "Off -> Ground -> Runup -> Takeoff -> Hover -> WP_land -> Descent -> End" in out
    assert "wind 0 m/s turning, seed 0; flown on the true state (no estimator); faults: none" in out
    assert "position error" in out and "touchdown (soft): " in out


def test_a_safe_landing_leads_with_why_and_names_the_fault_and_the_touchdown(tmp_path, capsys):
    log_path = tmp_path / "f.npz"
    code = main(["fly", HOVER, "--stuck-actuator", "channel=lat,t=25", "--json", "--log", str(log_path)])
    result = json.loads(capsys.readouterr().out)
    assert code == 1
    log = read_log(log_path)
    landing = log.meta["safe_landing"]
    assert landing["reason"].startswith("servo d_lat ")
    assert result["outcome"] == "safe landing"
    assert result["why"].startswith(f"{landing['reason']} at t = {landing['t_s']:.2f} s; End reached")
    stuck = "δ_lat servo stuck where it was from 25 s"
    assert result["faults"] == [{"kind": "stuck", "start_s": 25.0, "text": stuck}]
    assert result["estimator"] == "none"
    sink, across = touchdown_speeds_mps(log)
    assert result["touchdown"] == {"sink_mps": sink, "ground_speed_mps": across, "hard": False}
    lines = summary_text(result).splitlines()
    assert lines[0] == f"hover: safe landing: {result['why']}"
    assert f"faults: {stuck}" in lines[1]
    assert lines[2].startswith(f"touchdown (soft): {sink:.2f} m/s down (limit 1), {across:.2f} m/s across")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--config", "xy"], "--config: unknown configuration 'xy'"),
        (["--config", "sr", "--speed", "step"], "--config: sets the position and speed modes"),
        (["--wind", "-1"], "--wind: must be finite and >= 0"),
        (["--seed", "1.5"], "--seed: must be an integer >= 0"),
        (["--manual", "10"], "--manual: must read T0:T1"),
        (["--manual", "5:3"], "--manual: needs 0 <= T0 < T1"),
        (["--log", "out.txt"], "--log: out.txt: the file must end in .csv or .npz"),
        (["--plot", "out.jpg"], "--plot: out.jpg: the file must end in .png, .svg or .pdf"),
        (["--sensor-outage", "sensor=imu,t=5"],
         "--sensor-outage: unknown sensor 'imu' (choose from gps, mag, baro)"),
        (["--sensor-outage", "sensor=gps"], "--sensor-outage: 'sensor=gps': missing t"),
        (["--sensor-outage", "sensor=gps,t=5,duration=0"],
         "--sensor-outage: sensor outage: duration_s: must be > 0"),
        (["--sensor-outage", "sensor=baro,t=1", "--estimator", "ekf"],
         "estimator: a baro outage at 1 s starts before the readings at rest are taken: start it at 2.02 s"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, args, message):
    code = main(["fly", HOVER, *args])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err
    assert list(tmp_path.iterdir()) == []


def test_a_missing_mission_file_is_one_line(tmp_path, capsys):
    assert main(["fly", str(tmp_path / "none.yaml"), "--log", str(tmp_path / "x.csv")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_json_is_strict_when_nothing_was_flown():
    # A 0.5 s runup timeout with a standing rotor: Ground holds and the time limit ends the run.
    settings = SimSettings(fsm=FsmConfig(runup_timeout_s=0.5), time_margin_s=0.0, time_margin_ratio=0.0)
    result = summary(fly(plan_of("hover"), settings))
    text = json.dumps(result, allow_nan=False)
    assert json.loads(text)["completed"] is False
    assert result["samples"] == 0 and result["E"]["x"] is None and result["effort"]["col"]["std"] is None
    assert "n/a" in summary_text(result)
