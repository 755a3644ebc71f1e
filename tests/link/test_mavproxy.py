"""MAVProxy, scripted on its command line (stdin), flies ``serve``: a parameter set, a mode
change, an arm, a takeoff and a landing, each checked on the vehicle's side by a second client
(pymavlink): the parameter's value read back, the HEARTBEAT's mode and arming, the altitude.

MAVProxy runs headless (no console, map or GUI module; only its param, mode, arm and cmdlong
modules) on a loopback port chosen free at run time. It reads its commands from a pipe once it
has the vehicle's parameters; ``--cmd`` would run them before it is connected. The full flight is
flown on the ArduPilot Copter flavour, the autopilot MAVProxy's ``mode`` command is written for: on
PX4 the command passes pymavlink's (base, main, sub) mode tuple as one COMMAND_LONG parameter and
fails before anything is sent (MAVProxy 1.8.75, pymavlink 2.4.50), so there the mode is changed
with MAVProxy's generic ``long DO_SET_MODE``."""

from __future__ import annotations

import queue
import re
import subprocess
import sys
import threading
import time

import pytest

from tests.link.station import custom_mode, free_udp_port, heartbeat, mavutil, serving, station

pytest.importorskip("MAVProxy")

M = mavutil.mavlink
GUIDED, LAND = 4, 9
"""ArduPilot Copter's mode numbers."""
TIMEOUT_S = 60.0
PARAMETERS_FETCHED = r"Received \d+ parameters"
"""What MAVProxy prints once it holds the vehicle's parameter list (its param set needs it)."""


class Proxy:
    """``mavproxy.py`` listening on ``port``: commands written to its stdin, its output read by a thread."""

    def __init__(self, port: int) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-m", "MAVProxy.mavproxy", f"--master=udpin:127.0.0.1:{port}", "--no-state",
             "--default-modules=param,mode,arm,cmdlong"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        )
        self.lines: queue.Queue[str] = queue.Queue()
        assert self.process.stdout is not None
        out = self.process.stdout
        threading.Thread(target=lambda: [self.lines.put(line) for line in out], daemon=True).start()
        self.seen: list[str] = []

    def wait_for(self, text: str, timeout_s: float = TIMEOUT_S) -> None:
        """Until MAVProxy prints a line ``text`` (a regular expression) matches."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.2)
            except queue.Empty:
                continue
            self.seen.append(line)
            if re.search(text, line):
                return
        raise AssertionError(f"MAVProxy never printed /{text}/: {''.join(self.seen[-20:])}")

    def printed(self) -> list[str]:
        """Every line MAVProxy has printed so far."""
        while not self.lines.empty():
            self.seen.append(self.lines.get())
        return self.seen

    def send(self, line: str) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write(line + "\n")
        self.process.stdin.flush()

    def close(self) -> None:
        self.process.terminate()
        try:
            self.process.wait(10.0)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


def wait_heartbeat(conn, predicate, timeout_s: float = TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        msg = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
        if msg is not None and msg.get_srcSystem() == 1 and predicate(msg):
            return msg
    raise AssertionError("no such HEARTBEAT")


def read_parameter(conn, name: str) -> float:
    conn.mav.param_request_read_send(1, 1, name.encode(), -1)
    msg = conn.recv_match(type="PARAM_VALUE", blocking=True, timeout=10)
    assert msg is not None and msg.param_id == name
    return float(msg.param_value)


def test_mavproxy_sets_a_parameter_changes_modes_and_flies_a_takeoff_and_landing():
    gcs = station()
    port = free_udp_port()
    args = ["--flavour", "ardupilot", "--speedup", "5", "--once", "--max-time", "600",
            "--link", f"udpout:127.0.0.1:{port}"]
    proxy = Proxy(port)
    try:
        with serving(args, [gcs], TIMEOUT_S) as served:
            heartbeat(gcs)
            assert read_parameter(gcs, "MIS_TAKEOFF_ALT") == 2.5
            proxy.wait_for(PARAMETERS_FETCHED)
            proxy.send("param set MIS_TAKEOFF_ALT 7")
            deadline = time.monotonic() + 10.0
            while read_parameter(gcs, "MIS_TAKEOFF_ALT") != 7.0:
                assert time.monotonic() < deadline, "the parameter never reached the vehicle"
                time.sleep(0.2)
            proxy.send("mode GUIDED")
            wait_heartbeat(gcs, lambda hb: hb.custom_mode == GUIDED)
            proxy.send("arm throttle")
            wait_heartbeat(gcs, lambda hb: hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
            proxy.send("takeoff 4")
            deadline = time.monotonic() + TIMEOUT_S
            while True:
                position = gcs.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=0.5)
                if position is not None and position.relative_alt > 3800:
                    break
                assert time.monotonic() < deadline, "the vehicle never climbed to 4 m"
            proxy.send("mode LAND")
            wait_heartbeat(gcs, lambda hb: hb.custom_mode == LAND)
            wait_heartbeat(gcs, lambda hb: not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
            assert served.join(TIMEOUT_S) == 0  # --once: landed and disarmed
        # MAVProxy's own view: its commands were acknowledged as accepted.
        acks = [line for line in proxy.printed() if "COMMAND_ACK" in line]
        assert any("DO_SET_MODE: ACCEPTED" in line for line in acks)
        assert any("NAV_TAKEOFF: ACCEPTED" in line for line in acks)
    finally:
        proxy.close()
        gcs.close()


def test_on_px4_mavproxy_sets_a_parameter_arms_and_changes_the_mode_by_command_long():
    """PX4's mode by MAVProxy's ``long DO_SET_MODE base main sub`` (its ``mode`` command fails,
    module docstring): AUTO.TAKEOFF climbs to the MIS_TAKEOFF_ALT set before."""
    gcs = station()
    port = free_udp_port()
    proxy = Proxy(port)
    try:
        args = ["--speedup", "5", "--max-time", "60", "--link", f"udpout:127.0.0.1:{port}"]
        with serving(args, [gcs], TIMEOUT_S):
            heartbeat(gcs)
            proxy.wait_for(PARAMETERS_FETCHED)
            proxy.send("param set MIS_TAKEOFF_ALT 6")
            deadline = time.monotonic() + 10.0
            while read_parameter(gcs, "MIS_TAKEOFF_ALT") != 6.0:
                assert time.monotonic() < deadline, "the parameter never reached the vehicle"
                time.sleep(0.2)
            proxy.send("arm throttle")
            wait_heartbeat(gcs, lambda hb: hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
            proxy.send(f"long DO_SET_MODE {M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED} 4 2")  # AUTO.TAKEOFF
            wait_heartbeat(gcs, lambda hb: hb.custom_mode == custom_mode(4, 2))
            deadline = time.monotonic() + TIMEOUT_S
            while True:
                position = gcs.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=0.5)
                if position is not None and position.relative_alt > 5800:
                    break
                assert time.monotonic() < deadline, "the vehicle never climbed to the 6 m set"
            wait_heartbeat(gcs, lambda hb: hb.custom_mode == custom_mode(4, 3))  # holds at the top
    finally:
        proxy.close()
        gcs.close()
