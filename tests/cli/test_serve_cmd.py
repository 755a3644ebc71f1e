"""``smoothflight serve``: bad options refused in one line with exit 2 before any socket opens;
the warning for a link off loopback; the shipped pymavlink script flies a mission to landing."""

from __future__ import annotations

import importlib.util
import threading

import pytest

from smoothflight.cli.main import main
from smoothflight.example_missions import example, examples_dir
from tests.link.station import free_udp_port, port_of, station


@pytest.mark.parametrize(("args", "message"), [
    (["--link", "udp:127.0.0.1:14550"], "--link: 'udp:127.0.0.1:14550': must read udpout:HOST:PORT"),
    (["--speedup", "0"], "--speedup: must be > 0 or max"),
    (["--speedup", "fast"], "--speedup: must be a number"),
    (["--home", "47.4,8.5"], "--home: must read LAT,LON,ALT"),
    (["--home", "95,8.5,400"], "--home: LAT must be within [-90, 90]"),
    (["--sysid", "0"], "--sysid: must be an integer >= 1"),
    (["--sysid", "256"], "--sysid: must be within 1 to 255"),
    (["--max-time", "-1"], "--max-time: must be finite and >= 0"),
    (["--log", "out.txt"], "--log: out.txt: the file must end in .csv or .npz"),
    (["--sensor-outage", "sensor=gps,t=x"], "--sensor-outage: t must be a number, got 'x'"),
    (["--sensor-outage", "sensor=mag,t=0.5", "--estimator", "ekf"],
     "estimator: a mag outage at 0.5 s starts"),
    (["--flavour", "inav"], "--flavour: unknown value 'inav' (choose one of px4, ardupilot)"),
])
def test_bad_options_are_one_line_and_exit_2(args, message, capsys):
    assert main(["serve", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_a_signing_key_that_is_not_32_hex_bytes_is_refused(tmp_path, capsys):
    key = tmp_path / "key.hex"
    key.write_text("00ff" * 8)
    assert main(["serve", "--signing-key", str(key)]) == 2
    assert f"{key}: must hold 64 hex digits (a 32-byte secret key)" in capsys.readouterr().err


def test_a_home_other_than_the_missions_own_is_refused(tmp_path, capsys):
    mission = tmp_path / "m.yaml"
    mission.write_text("name: m\nhome: {lat: 47.0, lon: 8.0, alt: 400}\nwaypoints:\n"
                       "  - {x: 0, y: 0, alt: 0, v: 0}\n  - {x: 0, y: 0, alt: 5, v: 0, hover: 1}\n"
                       "  - {x: 0, y: 0, alt: 0, v: 0}\n")
    assert main(["serve", str(mission), "--home", "47.1,8.0,400"]) == 2
    assert "--home: the mission has its own home" in capsys.readouterr().err


def test_a_link_off_loopback_is_warned_about(capsys):
    args = ["--link", "udpin:0.0.0.0:0", "--speedup", "max", "--max-time", "0.1", "--quiet"]
    assert main(["serve", *args]) == 0
    err = capsys.readouterr().err
    assert "--link udpin:0.0.0.0:0 is not a loopback address: anyone who can reach it can command" in err


def test_the_shipped_pymavlink_script_flies_a_mission_to_landing(capsys):
    path = examples_dir() / "scripts" / "fly_pymavlink.py"
    spec = importlib.util.spec_from_file_location("fly_pymavlink", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    gcs = station()
    port = port_of(gcs)
    gcs.close()  # the script listens on that port itself
    result: dict = {}
    served = threading.Thread(target=lambda: result.update(code=main([
        "serve", str(example("hover")), "--link", f"udpout:127.0.0.1:{port}", "--speedup", "max",
        "--once", "--max-time", "600", "--quiet"])), daemon=True)
    served.start()
    assert script.main(["--url", f"udpin:127.0.0.1:{port}", "--timeout", "120"]) == 0
    served.join(60.0)
    assert result == {"code": 0}
    out = capsys.readouterr().out
    assert "Takeoff → Hover" in out and "arm: accepted" in out and "reached item" in out
    assert out.rstrip().endswith("landed and disarmed")


def test_a_vehicle_that_raises_mid_flight_still_leaves_its_logs(tmp_path, monkeypatch):
    from pymavlink import mavutil

    from smoothflight.sim.live import LiveVehicle
    from smoothflight.sim.log import read_log

    step = LiveVehicle.step
    broke_at: list[float] = []

    def failing_step(vehicle: LiveVehicle) -> None:
        if vehicle.time_s == 0.0:
            vehicle.start_mission()  # arm and go, as a client's mission start does
        if vehicle.time_s >= 3.0:
            broke_at.append(vehicle.time_s)
            raise RuntimeError("the vehicle broke")
        step(vehicle)

    monkeypatch.setattr(LiveVehicle, "step", failing_step)
    port = free_udp_port()
    log, tlog = tmp_path / "flight.csv", tmp_path / "served.tlog"
    args = [str(example("hover")), "--link", f"udpout:127.0.0.1:{port}", "--speedup", "max",
            "--max-time", "60", "--quiet", "--log", str(log), "--tlog", str(tlog)]
    with pytest.raises(RuntimeError, match="the vehicle broke"):
        main(["serve", *args])
    flight = read_log(log)
    # Every tick flown until the fault (the first tick after 3 s that is not one of a compiled run).
    assert flight["t"][-1] == pytest.approx(broke_at[0] - 0.02, abs=1e-9)
    replay = mavutil.mavlink_connection(str(tlog))
    heartbeats = 0
    while (msg := replay.recv_msg()) is not None:
        heartbeats += msg.get_type() == "HEARTBEAT"
    assert heartbeats >= 3
