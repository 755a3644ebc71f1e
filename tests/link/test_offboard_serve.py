"""``smoothflight offboard`` flying ``smoothflight serve``: two processes on loopback, --speedup 20.

The companion's position error E (Eq. 7) of the served vehicle, computed from what the vehicle
reported, is compared with ``fly``'s for the same mission, configuration and seed (the on-board
FSM and autopilot in one loop): the external chain adds the link and the setpoint stream, and
must stay within twice the on-board error.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

from smoothflight.formats import load_mission
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import flight_metrics
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import PlanOptions
from tests.link.test_companion import MISSION

SRC = Path(__file__).resolve().parents[2] / "src"
EXAMPLES = SRC / "smoothflight" / "examples"
TIMEOUT_S = 240.0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def _command(*args: str) -> list[str]:
    return [sys.executable, "-m", "smoothflight.cli.main", *args]


def _environment() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(SRC)}


def _serve(port: int, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        _command("serve", "--link", f"udpin:127.0.0.1:{port}", "--speedup", "20", "--once", "--quiet",
                 "--max-time", "1200", *extra),
        env=_environment(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )


def _offboard(mission: Path, port: int, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        _command("offboard", str(mission), "--link", f"udpout:127.0.0.1:{port}", "--wait", "60", *extra),
        env=_environment(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def _finish(process: subprocess.Popen, timeout_s: float = TIMEOUT_S) -> tuple[int, str, str]:
    try:
        out, err = process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        pytest.fail(f"still running after {timeout_s} s: {err[-2000:]}")
    return process.returncode, out or "", err or ""


def _fly_position_error(mission: Path) -> float:
    flight = fly(build_plan(load_mission(mission), PlanOptions()), SimSettings(seed=0))
    return flight_metrics(flight.log).position_error_m


@pytest.fixture
def short(tmp_path: Path) -> Path:
    path = tmp_path / "short.yaml"
    path.write_text(MISSION)
    return path


@pytest.mark.parametrize("flavour", ["px4", "ardupilot"])
@pytest.mark.parametrize("name", ["square-30", "complex"])  # complex: hovers, climbs, turns; ~30 s at 20x
def test_an_example_flown_on_serve_tracks_within_twice_the_onboard_error(name, flavour):
    mission = EXAMPLES / f"{name}.yaml"
    port = _free_udp_port()
    served = _serve(port, "--flavour", flavour)
    code, out, err = _finish(_offboard(mission, port, "--json"))
    assert code == 0, err
    assert _finish(served)[0] == 0
    result = json.loads(out)
    assert result["outcome"] == "completed"
    assert f"{flavour} autopilot" in err
    onboard = _fly_position_error(mission)
    assert result["position_error_m"] <= 2.0 * onboard, (result["position_error_m"], onboard)


class Station:
    """A pymavlink ground station on a second link of the served vehicle."""

    def __init__(self) -> None:
        self.conn = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=250, source_component=190)
        self.port = int(self.conn.port.getsockname()[1])
        self.boot_s = 0.0

    def _next(self, kind: str, timeout_s: float = 1.0):
        msg = self.conn.recv_match(type=[kind, "ATTITUDE"], blocking=True, timeout=timeout_s)
        if msg is not None and msg.get_type() == "ATTITUDE":
            self.boot_s = msg.time_boot_ms / 1000.0
        return msg

    def wait_mode(self, custom_mode: int, timeout_s: float = 90.0) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            msg = self._next("HEARTBEAT")
            if msg is not None and msg.get_type() == "HEARTBEAT" and msg.custom_mode == custom_mode:
                return
        pytest.fail(f"mode {custom_mode:#x} not seen within {timeout_s} s")

    def wait_boot(self, t_s: float, timeout_s: float = 60.0) -> None:
        deadline = time.monotonic() + timeout_s
        while self.boot_s < t_s:
            assert time.monotonic() < deadline, "the vehicle's clock stopped"
            self._next("ATTITUDE")

    def set_mode(self, main: int) -> None:
        self.conn.mav.command_long_send(1, 1, mavlink.MAV_CMD_DO_SET_MODE, 0, 1, main, 0, 0, 0, 0, 0)


OFFBOARD = 6 << 16


def test_a_pilot_takes_the_served_vehicle_and_gives_it_back(short):
    port, station = _free_udp_port(), Station()
    served = _serve(port, "--link", f"udpout:127.0.0.1:{station.port}")
    companion = _offboard(short, port)
    try:
        station.wait_mode(OFFBOARD)
        station.wait_boot(station.boot_s + 15.0)  # on the first leg
        station.set_mode(3)  # POSCTL; without sticks it holds after 1 s (AUTO.LOITER)
        station.wait_boot(station.boot_s + 10.0)
        station.set_mode(6)
        station.wait_mode(OFFBOARD)
        code, _, err = _finish(companion)
    finally:
        station.conn.close()
    assert code == 0, err
    assert _finish(served)[0] == 0
    assert "left OFFBOARD for POSCTL: Pilot_assist (m_a = 0)" in err
    assert "back in OFFBOARD: rejoining the plan from" in err


def test_killing_serve_mid_flight_ends_offboard_within_two_seconds(short):
    port, station = _free_udp_port(), Station()
    served = _serve(port, "--link", f"udpout:127.0.0.1:{station.port}")
    companion = _offboard(short, port)
    try:
        station.wait_mode(OFFBOARD)
        station.wait_boot(station.boot_s + 10.0)
    finally:
        station.conn.close()
    assert companion.poll() is None
    served.send_signal(signal.SIGKILL)
    killed = time.monotonic()
    code, _, err = _finish(companion, 10.0)
    assert time.monotonic() - killed < 2.0
    served.wait(5.0)
    assert code == 1
    lines = [line for line in err.splitlines() if "heartbeat lost" in line]
    assert len(lines) == 1, err
