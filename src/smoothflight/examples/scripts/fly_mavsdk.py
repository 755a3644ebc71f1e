"""Fly the vehicle of ``smoothflight serve`` from MAVSDK: upload a mission, arm, start it, follow it.

Start the vehicle, then this script (``serve`` sends to 14540 by default, MAVSDK's port):

    smoothflight serve --speedup 20 --once
    python fly_mavsdk.py

It waits for the vehicle's health (global position and home), uploads a short mission about the
home it reports (north 15 m at 5 m height, then east 10 m, land there), arms, starts it, prints
the mission progress and exits 0 once the vehicle has landed and disarmed (1 on a timeout).
"""

from __future__ import annotations

import argparse
import asyncio
import math
import sys

from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.action import ActionAsync
from mavsdk.asyncio.plugins.mission import MissionAsync
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk.plugins.mission import MissionItem, MissionPlan

EARTH_RADIUS_M = 6_378_137.0
LEGS_M = ((15.0, 0.0), (15.0, 10.0))
"""The mission's waypoints, metres north and east of home; the last one is where it lands."""
HEIGHT_M = 5.0
SPEED_MPS = 2.0


def offset(lat_deg: float, lon_deg: float, north_m: float, east_m: float) -> tuple[float, float]:
    """A point ``north_m``, ``east_m`` from (lat, lon), on a sphere: good to millimetres at this range."""
    lat = lat_deg + math.degrees(north_m / EARTH_RADIUS_M)
    lon = lon_deg + math.degrees(east_m / (EARTH_RADIUS_M * math.cos(math.radians(lat_deg))))
    return lat, lon


def mission_plan(home_lat: float, home_lon: float) -> MissionPlan:
    items = []
    for k, (north, east) in enumerate(LEGS_M):
        lat, lon = offset(home_lat, home_lon, north, east)
        last = k == len(LEGS_M) - 1
        items.append(MissionItem(
            latitude_deg=lat, longitude_deg=lon, relative_altitude_m=HEIGHT_M, speed_m_s=SPEED_MPS,
            is_fly_through=False,
            vehicle_action=MissionItem.VehicleAction.LAND if last else MissionItem.VehicleAction.NONE,
        ))
    return MissionPlan(items)


async def wait_healthy(telemetry: TelemetryAsync) -> None:
    async for health in telemetry.subscribe_health():
        if health.is_global_position_ok and health.is_home_position_ok:
            return


async def back_on_ground(telemetry: TelemetryAsync) -> None:
    """Returns once the vehicle has been in the air and is on the ground again."""
    flown = False
    async for in_air in telemetry.subscribe_in_air():
        flown = flown or in_air
        if flown and not in_air:
            return


async def disarmed(telemetry: TelemetryAsync) -> None:
    """Returns once the vehicle has been armed and is disarmed again."""
    was_armed = False
    async for armed in telemetry.subscribe_armed():
        was_armed = was_armed or armed
        if was_armed and not armed:
            return


async def fly(url: str) -> None:
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as mavsdk:
        await mavsdk.add_any_connection(url)
        system = await mavsdk.first_autopilot(timeout_s=60.0)
        if system is None:
            raise TimeoutError(f"no autopilot on {url}")
        telemetry, action, mission = TelemetryAsync(system), ActionAsync(system), MissionAsync(system)
        await wait_healthy(telemetry)
        home = await telemetry.home()
        print(f"home {home.latitude_deg:.7f}, {home.longitude_deg:.7f}")
        await mission.upload_mission(mission_plan(home.latitude_deg, home.longitude_deg))
        print("mission uploaded")
        # Watch from before the flight: the vehicle may land and disarm before the last progress.
        landing = asyncio.gather(back_on_ground(telemetry), disarmed(telemetry))
        await action.arm()
        await mission.start_mission()
        print("armed, mission started")
        async for progress in mission.subscribe_mission_progress():
            print(f"mission progress {progress.current}/{progress.total}")
            if progress.total and progress.current == progress.total:
                break
        await landing
        print("landed and disarmed")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="udpin://0.0.0.0:14540", help="MAVSDK connection URL")
    parser.add_argument("--timeout", type=float, default=600.0, help="give up after this many seconds")
    args = parser.parse_args(argv)
    try:
        asyncio.run(asyncio.wait_for(fly(args.url), args.timeout))
    except TimeoutError as error:
        print(f"gave up after {args.timeout:g} s {error}".rstrip(), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
