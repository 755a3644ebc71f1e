"""The mission's local frame in the autopilot's: its origin at the autopilot's home.

The mission flies in NED about its ground start (alt 0 on the skids); the autopilot's
LOCAL_POSITION_NED is about its EKF origin, and HOME_POSITION gives home in both frames (x, y, z
and lat, lon, alt). The companion places the mission's origin at home: a setpoint is the mission's
point plus home's local position. A mission with its own geodetic ``home`` must agree with the
autopilot's within ``--home-tolerance``, or it would be flown somewhere else than it was drawn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from smoothflight.errors import MissionError
from smoothflight.formats.geodesy import to_local
from smoothflight.mission import Home, Mission

__all__ = ["LocalFrame", "frame_at_home", "home_distance_m"]


@dataclass(frozen=True)
class LocalFrame:
    """The mission's origin in the autopilot's LOCAL_NED (m), and home's geodetic position."""

    origin_ned_m: tuple[float, float, float]
    home: Home

    def to_autopilot(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        ox, oy, oz = self.origin_ned_m
        return x + ox, y + oy, z + oz

    def to_mission(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        ox, oy, oz = self.origin_ned_m
        return x - ox, y - oy, z - oz


def home_distance_m(mission_home: Home, autopilot_home: Home) -> float:
    """Straight-line distance (m) of the autopilot's home from the mission's, in the mission's frame."""
    north, east, up = to_local(
        mission_home, autopilot_home.lat_deg, autopilot_home.lon_deg, autopilot_home.alt_amsl_m
    )
    return math.sqrt(float(north) ** 2 + float(east) ** 2 + float(up) ** 2)


def frame_at_home(
    mission: Mission, home: Home, home_local_ned_m: tuple[float, float, float], tolerance_m: float
) -> LocalFrame:
    """The frame of ``mission`` at the autopilot's home; a mission home further than ``tolerance_m``
    from it is refused (MissionError naming the mission, its home and both positions)."""
    if mission.home is not None:
        distance = home_distance_m(mission.home, home)
        if distance > tolerance_m:
            raise MissionError(
                str(mission.source),
                f"{distance:.1f} m from the autopilot's home ({home.lat_deg:.7f}, {home.lon_deg:.7f}, "
                f"{home.alt_amsl_m:.1f} m), more than --home-tolerance {tolerance_m:g} m",
                "home",
            )
    return LocalFrame(home_local_ned_m, home)
