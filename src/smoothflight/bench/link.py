"""The MAVLink vehicle's speed: ``smoothflight serve``'s loop at ``--speedup max`` against ``fly``.

- ``serve_rtf``: simulated seconds per wall second of the served vehicle flying
  ``examples/complex.yaml`` (sr, 1 m/s turning wind, seed 0) from arm and mission start to its
  disarm, streaming its telemetry at PX4's default rates on a ``udpout`` link to a loopback port
  nobody listens on (no client), the links polled after each of the server's runs of ticks (at
  most a simulated second each) and at least once a millisecond; best of the runs after a warm-up.
- ``serve_fly_rtf``: ``sim.loop.fly`` on the same mission and settings, in the same run, the same way.
- ``serve_rtf_share``: the first over the second; the goal is at least half of fly's speed.
"""

from __future__ import annotations

import socket
import time

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.link.links import open_link, parse_link
from smoothflight.link.server import VehicleServer
from smoothflight.link.streams import PX4_SITL_HOME
from smoothflight.mission import Mission
from smoothflight.sim.configurations import configuration
from smoothflight.sim.live import LiveVehicle
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.build import build_plan

__all__ = ["MISSION", "RUNS", "measure"]

MISSION = example("complex")
RUNS = 2


def _unused_port() -> int:
    """A loopback UDP port nobody listens on (the OS's pick for a socket bound and closed)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _serve_once(mission: Mission, settings: SimSettings) -> tuple[float, float]:
    """(simulated s, wall s) of one served flight from arm to disarm."""
    options = configuration("sr").options()
    vehicle = LiveVehicle(settings, mission, options)
    link = open_link(parse_link(f"udpout:127.0.0.1:{_unused_port()}"), 1)
    try:
        server = VehicleServer(vehicle, [link], PX4_SITL_HOME, speedup=None)
        start = time.perf_counter()
        vehicle.arm()
        vehicle.start_mission()
        armed_at = vehicle.time_s
        server.run(once=True)
        return vehicle.time_s - armed_at, time.perf_counter() - start
    finally:
        link.close()


def measure() -> dict[str, float]:
    """serve_rtf, serve_fly_rtf, serve_rtf_share."""
    mission = load_mission(MISSION)
    settings = SimSettings(seed=0)
    plan = build_plan(mission, configuration("sr").options())
    fly(plan, settings)
    _serve_once(mission, settings)
    best_fly = best_serve = 0.0
    for _ in range(RUNS):
        start = time.perf_counter()
        flight = fly(plan, settings)
        best_fly = max(best_fly, flight.duration_s / (time.perf_counter() - start))
        simulated, wall = _serve_once(mission, settings)
        best_serve = max(best_serve, simulated / wall)
    return {"serve_rtf": best_serve, "serve_fly_rtf": best_fly, "serve_rtf_share": best_serve / best_fly}
