"""``smoothflight offboard`` against a kinematic PX4-like autopilot on loopback (kinematic_autopilot.py).

The autopilot checks what PX4 checks (OFFBOARD only after a second of setpoints), follows the
setpoints with a known first-order lag, and records what it was sent, so the tests read the
companion's behaviour from the other end of the link: the setpoint fields, the order of the
commands, the frame, and what the companion does when the autopilot changes mode or goes silent.
"""

from __future__ import annotations

import json
import math
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

from smoothflight.cli.main import main
from smoothflight.fsm import Mode
from smoothflight.sim.log import read_log
from tests.link.kinematic_autopilot import ORIGIN_OFFSET, POSCTL, KinematicAutopilot

SPEEDUP = 10.0
FLIGHT_TIMEOUT_S = 60.0
MISSION = """\
name: short
waypoints:
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 3, v: 0, hover: 1}
  - {x: 5, y: 0, alt: 3, v: 1}
  - {x: 10, y: 0, alt: 3, v: 0, hover: 1}
  - {x: 10, y: 0, alt: 0, v: 0}
"""


@pytest.fixture
def mission(tmp_path: Path) -> Path:
    path = tmp_path / "short.yaml"
    path.write_text(MISSION)
    return path


class Run:
    """``smoothflight offboard`` in a thread: its exit code and when it returned."""

    def __init__(self, args: list[str]) -> None:
        self.code: int | None = None
        self.ended_s = math.nan
        self._thread = threading.Thread(target=self._run, args=(args,), daemon=True)
        self._thread.start()

    def _run(self, args: list[str]) -> None:
        self.code = main(["offboard", *args])
        self.ended_s = time.monotonic()

    def join(self, timeout_s: float = FLIGHT_TIMEOUT_S) -> int:
        self._thread.join(timeout_s)
        assert not self._thread.is_alive(), f"offboard still running after {timeout_s} s"
        assert self.code is not None
        return self.code


def _offboard(autopilot: KinematicAutopilot, mission: Path, *extra: str) -> Run:
    return Run([str(mission), "--link", f"udpout:127.0.0.1:{autopilot.port}", *extra])


def _wait_for(predicate, timeout_s: float = 30.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.01)


def _commands(autopilot: KinematicAutopilot, command: int) -> list[tuple[float, object]]:
    return [(t, msg) for t, msg in autopilot.received.commands if msg.command == command]


def test_a_mission_is_flown_through_offboard_and_landed_by_the_autopilot(mission, tmp_path, capsys):
    autopilot = KinematicAutopilot(SPEEDUP).start()
    log = tmp_path / "flight.csv"
    try:
        run = _offboard(autopilot, mission, "--json", "--log", str(log), "--tlog", str(tmp_path / "f.tlog"))
        code = run.join()
    finally:
        autopilot.stop()
    assert code == 0
    setpoints = autopilot.received.setpoints
    assert {msg.type_mask for _, msg in setpoints} == {0x09C0}
    assert {msg.coordinate_frame for _, msg in setpoints} == {mavlink.MAV_FRAME_LOCAL_NED}
    # PX4's rule: OFFBOARD asked only after a second of setpoints; arming after it.
    (asked_s, mode), *_ = _commands(autopilot, mavlink.MAV_CMD_DO_SET_MODE)
    assert (mode.param2, mode.param3) == (6, 0)
    assert round(asked_s - setpoints[0][0], 9) >= 1.0  # times are k × 0.02 s in floats
    (armed_s, _), = _commands(autopilot, mavlink.MAV_CMD_COMPONENT_ARM_DISARM)
    assert armed_s > asked_s
    # The hover over the takeoff point: the mission's (0, 0, alt 3) at home's local position.
    hover = [msg for _, msg in setpoints if abs(msg.z - (ORIGIN_OFFSET[2] - 3.0)) < 1e-9 and msg.vz == 0.0]
    assert hover
    assert (hover[0].x, hover[0].y) == pytest.approx(ORIGIN_OFFSET[:2], abs=1e-9)
    # The landing is the autopilot's below the mission's descent height (1 m); no setpoint after it.
    (land_s, _), = _commands(autopilot, mavlink.MAV_CMD_NAV_LAND)
    assert all(t <= land_s + 0.05 for t, _ in setpoints)
    last = setpoints[-1][1]
    assert ORIGIN_OFFSET[2] - last.z == pytest.approx(1.0, abs=0.05)
    flight = read_log(log)
    m0 = [int(m) for m in flight["m0"]]
    runs = [m for k, m in enumerate(m0) if k == 0 or m != m0[k - 1]]
    assert runs == [Mode.GROUND, Mode.RUNUP, Mode.TAKEOFF, Mode.HOVER, Mode.WP_FOLLOW, Mode.HOVER,
                    Mode.WP_LAND, Mode.DESCENT]
    out = capsys.readouterr()
    result = json.loads(out.out)
    assert result["outcome"] == "completed"
    assert "NAV_LAND" in out.err
    # The same summary fly prints, key for key.
    assert main(["fly", str(mission), "--json"]) == 0
    assert result.keys() == json.loads(capsys.readouterr().out).keys()
    # The tlog reads back with pymavlink and holds every setpoint the autopilot received.
    tlog = mavutil.mavlink_connection(str(tmp_path / "f.tlog"))
    logged = 0
    while tlog.recv_match(type="SET_POSITION_TARGET_LOCAL_NED") is not None:
        logged += 1
    tlog.close()
    assert logged == len(setpoints)


def test_on_ardupilot_guided_is_entered_armed_and_taken_off_before_the_stream_flies(mission, tmp_path):
    autopilot = KinematicAutopilot(SPEEDUP, flavour="ardupilot").start()
    log = tmp_path / "flight.csv"
    try:
        code = _offboard(autopilot, mission, "--takeoff-alt", "1.5", "--log", str(log)).join()
    finally:
        autopilot.stop()
    assert code == 0
    (mode_s, mode), = _commands(autopilot, mavlink.MAV_CMD_DO_SET_MODE)
    assert mode.param2 == 4
    (armed_s, _), = _commands(autopilot, mavlink.MAV_CMD_COMPONENT_ARM_DISARM)
    (takeoff_s, takeoff), = _commands(autopilot, mavlink.MAV_CMD_NAV_TAKEOFF)
    assert mode_s < armed_s < takeoff_s and takeoff.param7 == 1.5
    # The stream pauses during the autopilot's climb and resumes at 1.5 m, held there until the
    # rendered takeoff passes it.
    resumed_s, resumed = next((t, msg) for t, msg in autopilot.received.setpoints if t > takeoff_s)
    assert ORIGIN_OFFSET[2] - resumed.z == pytest.approx(1.5) and resumed.vz == 0.0
    climb_s = resumed_s - takeoff_s
    # Within TAKEOFF_REACHED_M = 0.2 m of the height, climbing at 1 m/s: 1.3 s.
    assert climb_s == pytest.approx((1.5 - 0.2) / 1.0, abs=0.1)
    flight = read_log(log)
    assert min(-flight["z_fsm"][flight["m0"] == Mode.TAKEOFF]) == pytest.approx(1.5)


def _position_error(log: Path) -> float:
    flight = read_log(log)
    flying = (flight["m0"] >= Mode.TAKEOFF) & (flight["m0"] <= Mode.WP_LAND)
    error = [np.abs(flight[axis] - flight[f"{axis}_fsm"])[flying].mean() for axis in ("x", "y", "z")]
    return float(np.linalg.norm(error))


def test_the_fsm_runs_ahead_by_the_delay_the_autopilots_echo_shows(mission, tmp_path):
    """With setpoints flown 10 ticks late, a companion that did not lead would trail the
    reference by v · 0.2 s (0.2 m at 1 m/s); leading by the echoed delay it tracks as well as
    over a prompt link, and each setpoint is stamped for the time it is flown."""
    errors = {}
    for delay, echo in ((0, True), (10, True), (10, False)):
        autopilot = KinematicAutopilot(SPEEDUP, delay_ticks=delay, echo=echo).start()
        log = tmp_path / f"flight-{delay}-{echo}.csv"
        try:
            assert _offboard(autopilot, mission, "--log", str(log)).join() == 0
        finally:
            autopilot.stop()
        errors[delay, echo] = _position_error(log)
        if delay and echo:
            leads = [msg.time_boot_ms / 1000.0 - t for t, msg in autopilot.received.setpoints[-200:]]
            assert np.median(leads) == pytest.approx(delay * 0.02, abs=0.045)
    assert errors[10, False] > 3.0 * errors[0, True]
    assert errors[10, True] < 1.5 * errors[0, True] + 0.005


def test_pilot_takeover_goes_to_pilot_assist_and_the_plan_is_rejoined(mission, capsys):
    autopilot = KinematicAutopilot(SPEEDUP).start()
    try:
        run = _offboard(autopilot, mission)
        _wait_for(lambda: any(mode == 6 << 16 for _, mode in autopilot.received.modes))
        flying_from = autopilot.t_s
        _wait_for(lambda: autopilot.t_s > flying_from + 20.0)
        autopilot.set_mode(POSCTL)
        taken = autopilot.t_s
        _wait_for(lambda: autopilot.t_s > taken + 10.0)
        autopilot.set_mode(6 << 16)
        code = run.join()
    finally:
        autopilot.stop()
    err = capsys.readouterr().err
    assert code == 0, err
    assert "left OFFBOARD for POSCTL: Pilot_assist (m_a = 0)" in err
    assert "back in OFFBOARD: rejoining the plan from" in err


def test_a_silent_autopilot_ends_the_flight_within_two_seconds(mission, capsys):
    autopilot = KinematicAutopilot(SPEEDUP).start()
    try:
        run = _offboard(autopilot, mission)
        _wait_for(lambda: autopilot.armed)
    finally:
        autopilot.stop()
    silent_from = time.monotonic()
    assert run.join() == 1
    assert run.ended_s - silent_from < 2.0
    lines = [line for line in capsys.readouterr().err.splitlines() if "heartbeat lost" in line]
    assert len(lines) == 1


def test_a_vehicle_that_does_not_follow_is_held_then_landed(mission, capsys):
    autopilot = KinematicAutopilot(SPEEDUP)
    autopilot.frozen = True
    autopilot.start()
    try:
        code = _offboard(autopilot, mission, "--max-deviation", "1", "--json").join()
    finally:
        autopilot.stop()
    assert code == 1
    (hold_s, hold), = _commands(autopilot, mavlink.MAV_CMD_DO_SET_MODE)[1:]
    assert (hold.param2, hold.param3) == (4, 3)
    (land_s, _), = _commands(autopilot, mavlink.MAV_CMD_NAV_LAND)
    assert land_s - hold_s >= 2.0
    out = capsys.readouterr()
    assert '"outcome": "safe landing"' in out.out
    assert "--max-deviation 1 m" in out.err


def test_an_autopilot_without_a_position_is_refused_after_the_wait(mission, capsys):
    autopilot = KinematicAutopilot(SPEEDUP, position=False).start()
    try:
        code = _offboard(autopilot, mission, "--wait", "1").join()
    finally:
        autopilot.stop()
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["smoothflight offboard: error: no position (LOCAL_POSITION_NED) from system 1 within 1 s"]


def test_a_refused_mission_exits_before_connecting(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(MISSION.replace("alt: 3, v: 1", "alt: 3, v: -1"))
    autopilot = KinematicAutopilot(SPEEDUP).start()
    try:
        code = _offboard(autopilot, bad).join()
        time.sleep(0.2)
    finally:
        autopilot.stop()
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0]
    assert not autopilot.received.commands and not autopilot.received.setpoints


def test_a_mission_whose_home_is_elsewhere_is_refused(tmp_path, capsys):
    away = tmp_path / "away.yaml"
    away.write_text(MISSION + "home: {lat: 47.398742, lon: 8.545594, alt: 488}\n")  # 111 m north
    autopilot = KinematicAutopilot(SPEEDUP).start()
    try:
        code = _offboard(autopilot, away, "--home-tolerance", "50").join()
    finally:
        autopilot.stop()
    assert code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "home: 111.2 m from the autopilot's home" in line
    assert not autopilot.received.setpoints
