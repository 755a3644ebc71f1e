"""Fly the vehicle of ``smoothflight serve`` from pymavlink: arm it, start its mission, follow it.

Start the vehicle with a mission, then this script (``serve`` sends to 14540 by default, where
the script listens):

    smoothflight serve examples/square-30.yaml --speedup 20 --once
    python fly_pymavlink.py

It waits for the heartbeat, arms, starts the mission (MAV_CMD_MISSION_START), prints the
vehicle's STATUSTEXT and each MISSION_ITEM_REACHED with the position the vehicle reported then,
and exits 0 once the vehicle is on the ground and disarmed again (1 on a timeout or a refusal).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("MAVLINK20", "1")  # before pymavlink is imported: speak MAVLink 2

from pymavlink import mavutil

LANDED_ON_GROUND = mavutil.mavlink.MAV_LANDED_STATE_ON_GROUND
WATCHED = ["HEARTBEAT", "EXTENDED_SYS_STATE", "STATUSTEXT", "MISSION_ITEM_REACHED", "GLOBAL_POSITION_INT"]


def command(conn, cmd: int, *params: float, timeout_s: float = 5.0) -> int:
    """Send COMMAND_LONG ``cmd`` (retried every second) and return its COMMAND_ACK result."""
    values = list(params) + [0.0] * (7 - len(params))
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        conn.mav.command_long_send(conn.target_system, conn.target_component, cmd, 0, *values)
        ack = conn.recv_match(type="COMMAND_ACK", blocking=True, timeout=1.0)
        while ack is not None and ack.command != cmd:
            ack = conn.recv_match(type="COMMAND_ACK", blocking=True, timeout=1.0)
        if ack is not None:
            return int(ack.result)
    raise TimeoutError(f"no COMMAND_ACK for command {cmd} in {timeout_s} s")


def fly(url: str, timeout_s: float) -> int:
    conn = mavutil.mavlink_connection(url, source_system=255, source_component=190)
    heartbeat = conn.wait_heartbeat(timeout=timeout_s)
    if heartbeat is None:
        print(f"no heartbeat on {url} in {timeout_s} s", file=sys.stderr)
        return 1
    print(f"vehicle {heartbeat.get_srcSystem()}/{heartbeat.get_srcComponent()}: "
          f"{mavutil.mode_string_v10(heartbeat)}")
    for name, cmd, params in (
        ("arm", mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, (1.0,)),
        ("start the mission", mavutil.mavlink.MAV_CMD_MISSION_START, (0.0, 0.0)),
    ):
        result = command(conn, cmd, *params)
        if result != mavutil.mavlink.MAV_RESULT_ACCEPTED:
            print(f"{name}: refused (MAV_RESULT {result})", file=sys.stderr)
            return 1
        print(f"{name}: accepted")
    armed, landed, position = True, False, None
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        msg = conn.recv_match(
            type=WATCHED, blocking=True, timeout=1.0)
        if msg is None or msg.get_srcSystem() != conn.target_system:
            continue
        kind = msg.get_type()
        if kind == "GLOBAL_POSITION_INT":
            position = msg
        elif kind == "STATUSTEXT":
            # pymavlink decodes the text as ASCII; MAVLink sends UTF-8 ("Takeoff → Hover").
            text = msg._text_raw.split(b"\0", 1)[0].decode("utf-8", "replace")
            print(f"vehicle: {text}")
        elif kind == "MISSION_ITEM_REACHED" and position is not None:
            print(f"reached item {msg.seq} at {position.lat * 1e-7:.7f}, {position.lon * 1e-7:.7f}, "
                  f"{position.relative_alt * 1e-3:.2f} m above home")
        elif kind == "EXTENDED_SYS_STATE":
            landed = msg.landed_state == LANDED_ON_GROUND
        elif kind == "HEARTBEAT":
            armed = bool(msg.base_mode & mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
        if landed and not armed:
            print("landed and disarmed")
            return 0
    print(f"the flight did not end in {timeout_s} s", file=sys.stderr)
    return 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="udpin:127.0.0.1:14540", help="pymavlink connection string")
    parser.add_argument("--timeout", type=float, default=600.0, help="give up after this many seconds")
    args = parser.parse_args(argv)
    return fly(args.url, args.timeout)


if __name__ == "__main__":
    sys.exit(main())
