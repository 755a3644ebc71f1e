"""MAVSDK (the ``mavsdk`` wheel, its native library) flies the served vehicle: the shipped
script's mission (health, upload, arm, start, progress to the end, landed and disarmed), then a
second flight by ``action.takeoff`` and ``action.land``; SIGTERM then stops the vehicle, which
writes the logs of both flights and the telemetry log first."""

from __future__ import annotations

import asyncio
import importlib.util
import signal

import pytest

from smoothflight.example_missions import examples_dir
from smoothflight.sim.log import read_log
from tests.link.station import free_udp_port, mavutil, serve_process

pytest.importorskip("mavsdk")
from mavsdk.asyncio.plugins.action import ActionAsync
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
