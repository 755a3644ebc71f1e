"""A pymavlink ground station and a ``smoothflight serve`` run in a thread, for the link tests.

The station listens on a loopback port the OS picks (bound to port 0) and the vehicle is started
with ``--link udpout:127.0.0.1:PORT`` to it, so no port is fixed and nothing leaves loopback.
Every wait has a wall-clock timeout: a vehicle that stops answering fails the test.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil

from smoothflight.cli.main import main

STATION_SYSTEM = 255
STATION_COMPONENT = 190
RECEIVE_BUFFER_BYTES = 4 << 20
"""At --speedup max the vehicle sends thousands of messages a second: room for a backlog."""


def station(system: int = STATION_SYSTEM) -> Any:
    """A pymavlink connection listening on a free loopback UDP port."""
    conn = mavutil.mavlink_connection(
        "udpin:127.0.0.1:0", source_system=system, source_component=STATION_COMPONENT
    )
    conn.port.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER_BYTES)
    return conn


def port_of(conn: Any) -> int:
    return int(conn.port.getsockname()[1])


@dataclass
class Served:
    """A ``serve`` run in a thread: its exit code once it has returned."""

    thread: threading.Thread
    result: dict = field(default_factory=dict)

    def join(self, timeout_s: float) -> int:
        self.thread.join(timeout_s)
        assert not self.thread.is_alive(), f"serve still running after {timeout_s} s"
        return int(self.result["code"])


@contextmanager
def serving(args: list[str], stations: list[Any], timeout_s: float = 120.0) -> Iterator[Served]:
    """Run ``smoothflight serve ARGS --link udpout:...`` (one link per station) in a thread; on
    leaving, wait for it to end (it must be bounded by --once or --max-time)."""
    links = [word for conn in stations for word in ("--link", f"udpout:127.0.0.1:{port_of(conn)}")]
    served = Served(threading.Thread(target=lambda: None, daemon=True))

    def run() -> None:
        served.result["code"] = main(["serve", *args, *links, "--quiet"])

    served.thread = threading.Thread(target=run, daemon=True)
    served.thread.start()
    try:
        yield served
    finally:
        served.thread.join(timeout_s)


def free_udp_port() -> int:
    """A loopback UDP port nobody holds now (for a client that opens its own socket, as MAVSDK)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@contextmanager
def serve_process(
    args: list[str], timeout_s: float = 120.0, quiet: bool = True
) -> Iterator[subprocess.Popen]:
    """``smoothflight serve ARGS`` as a process of its own (``--quiet`` unless not ``quiet``: then
    its status lines on stderr); SIGTERM on leaving if still running."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    process = subprocess.Popen(
        [sys.executable, "-m", "smoothflight.cli.main", "serve", *args, *(["--quiet"] if quiet else [])],
        env=env, stderr=subprocess.PIPE, text=True,
    )
    try:
        yield process
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout_s)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise


def heartbeat(conn: Any, timeout_s: float = 60.0) -> Any:
    msg = conn.wait_heartbeat(timeout=timeout_s)
    assert msg is not None, "no heartbeat"
    return msg


def command(conn: Any, cmd: int, *params: float, timeout_s: float = 10.0, retry_s: float = 1.0) -> Any:
    """COMMAND_LONG ``cmd`` to the vehicle's component 1, sent again every ``retry_s`` without an
    answer (as ground stations do); its COMMAND_ACK, or None after ``timeout_s``."""
    values = [*params, *[0.0] * (7 - len(params))]
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        conn.mav.command_long_send(conn.target_system, 1, cmd, 0, *values)
        retry = min(deadline, time.monotonic() + retry_s)
        while time.monotonic() < retry:
            ack = conn.recv_match(type="COMMAND_ACK", blocking=True, timeout=0.2)
            if ack is not None and ack.command == cmd:
                return ack
    return None


def custom_mode(main_mode: int, sub_mode: int = 0) -> int:
    """PX4's custom_mode layout, written out here from the PX4 definition."""
    return (main_mode << 16) | (sub_mode << 24)
