"""MAVSDK (the ``mavsdk`` wheel, its native library) flies the served vehicle: the shipped
script's mission (health, upload, arm, start, progress to the end, landed and disarmed), then a
second flight by ``action.takeoff`` and ``action.land``; SIGTERM then stops the vehicle, which
writes the logs of both flights and the telemetry log first."""

from __future__ import annotations

import asyncio
import importlib.util
import signal

import numpy as np
import pytest

from smoothflight.example_missions import examples_dir
from smoothflight.sim.log import read_log
from tests.link.station import free_udp_port, mavutil, serve_process

pytest.importorskip("mavsdk")
from mavsdk.asyncio.plugins.action import ActionAsync
from mavsdk.asyncio.plugins.mission import MissionAsync
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk.plugins.telemetry import FlightMode

TIMEOUT_S = 120.0


def script(name: str):
    """A shipped example script, imported from the package data."""
    path = examples_dir() / "scripts" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


async def takeoff_and_land(url: str, fly_mavsdk) -> list[float]:
    """Arm, take off to the default height and wait for the hold there (PX4: HOLD after TAKEOFF),
    land; the heights seen (m above home) until then."""
    config = fly_mavsdk.Configuration.create_with_component_type(fly_mavsdk.ComponentType.GROUND_STATION)
    heights: list[float] = []
    async with fly_mavsdk.Mavsdk(config) as sdk:
        await sdk.add_any_connection(url)
        system = await sdk.first_autopilot(timeout_s=30.0)
        assert system is not None
        telemetry, action = TelemetryAsync(system), ActionAsync(system)
        await fly_mavsdk.wait_healthy(telemetry)
        landing = asyncio.gather(fly_mavsdk.back_on_ground(telemetry), fly_mavsdk.disarmed(telemetry))
        await action.arm()
        await action.takeoff()
        async for mode in telemetry.subscribe_flight_mode():
            heights.append((await telemetry.position()).relative_altitude_m)
            if mode == FlightMode.HOLD:
                break
        await action.land()
        await landing
    return heights


# PX4 only, as MAVSDK's Mission plugin is: it does not send ArduPilot's home as item 0, so on
# ArduPilot its first item would be taken for home (the ArduPilot flight: test_flight_ardupilot.py).
def test_mavsdk_flies_a_mission_then_takes_off_and_lands(tmp_path):
    port = free_udp_port()
    url = f"udpin://127.0.0.1:{port}"
    fly_mavsdk = script("fly_mavsdk")
    log, tlog = tmp_path / "flight.csv", tmp_path / "served.tlog"
    args = ["--link", f"udpout:127.0.0.1:{port}", "--speedup", "20", "--max-time", "2000",
            "--log", str(log), "--tlog", str(tlog)]
    with serve_process(args, TIMEOUT_S) as process:
        asyncio.run(asyncio.wait_for(fly_mavsdk.fly(url), TIMEOUT_S))
        heights = asyncio.run(asyncio.wait_for(takeoff_and_land(url, fly_mavsdk), TIMEOUT_S))
        process.send_signal(signal.SIGTERM)
        assert process.wait(30.0) == 143
        report = process.stderr.read()
    assert max(heights) > 2.0
    assert "stopped (terminated)" in report
    first, second = read_log(log), read_log(tmp_path / "flight-2.csv")
    # The mission went 15 m north, then 10 m east, and landed there; the takeoff flight climbed
    # from that spot and came down on it.
    assert abs(first["x"].max() - 15.0) < 1.0 and abs(first["y"].max() - 10.0) < 1.0
    for name, end in (("x", 15.0), ("y", 10.0)):
        assert abs(second[name] - end).max() < 1.0
    assert -second["z"].min() > 2.0
    replay = mavutil.mavlink_connection(str(tlog))
    commands = set()
    while (msg := replay.recv_msg()) is not None:
        if msg.get_type() == "COMMAND_LONG":
            commands.add(msg.command)
    assert {400, 22, 21} <= commands  # ARM_DISARM, NAV_TAKEOFF, NAV_LAND as MAVSDK sent them


LOITER_S = 5.0


async def fly_with_loiter(url: str, fly_mavsdk) -> None:
    """The shipped script's mission with ``loiter_time_s`` at its first waypoint (MAVSDK sends it
    as a NAV_DELAY item after that waypoint), flown to the landing."""
    config = fly_mavsdk.Configuration.create_with_component_type(fly_mavsdk.ComponentType.GROUND_STATION)
    async with fly_mavsdk.Mavsdk(config) as sdk:
        await sdk.add_any_connection(url)
        system = await sdk.first_autopilot(timeout_s=30.0)
        assert system is not None
        telemetry, action, mission = TelemetryAsync(system), ActionAsync(system), MissionAsync(system)
        await fly_mavsdk.wait_healthy(telemetry)
        home = await telemetry.home()
        plan = fly_mavsdk.mission_plan(home.latitude_deg, home.longitude_deg)
        plan.mission_items[0].loiter_time_s = LOITER_S
        await mission.upload_mission(plan)
        landing = asyncio.gather(fly_mavsdk.back_on_ground(telemetry), fly_mavsdk.disarmed(telemetry))
        await action.arm()
        await mission.start_mission()
        await landing


def test_a_mavsdk_loiter_time_hovers_that_long_at_its_waypoint(tmp_path):
    port = free_udp_port()
    fly_mavsdk = script("fly_mavsdk")
    log = tmp_path / "flight.csv"
    args = ["--link", f"udpout:127.0.0.1:{port}", "--speedup", "20", "--once", "--max-time", "600",
            "--log", str(log)]
    with serve_process(args, TIMEOUT_S) as process:
        asyncio.run(asyncio.wait_for(fly_with_loiter(f"udpin://127.0.0.1:{port}", fly_mavsdk), TIMEOUT_S))
        assert process.wait(30.0) == 0
    flight = read_log(log)
    # Held still within 0.3 m of the first waypoint (15 m north): the loiter time plus the
    # waypoint's own 0.5 s hold (MAVSDK's for a waypoint that is not flown through).
    ts = float(flight["t"][1] - flight["t"][0])
    speed = np.hypot(np.diff(flight["x"]), np.diff(flight["y"])) / ts
    near = np.hypot(flight["x"][1:] - 15.0, flight["y"][1:]) < 0.3
    still = near & (speed < 0.2)
    longest = run = 0
    for flag in still:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    assert longest * ts >= LOITER_S
