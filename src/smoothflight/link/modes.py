"""The vehicle's flight modes in PX4's ``custom_mode`` layout (HEARTBEAT, DO_SET_MODE).

PX4 packs ``custom_mode = main_mode << 16 | sub_mode << 24``; the sub-mode is used only by the
AUTO main mode. Clients that know PX4 (QGroundControl, MAVSDK) read and command modes this way.
"""

from __future__ import annotations

from enum import IntEnum

from smoothflight.sim.live import FlightMode

__all__ = ["COPTER_MODES", "AutoSub", "MainMode", "copter_flight_mode", "custom_mode", "flight_mode"]


class MainMode(IntEnum):
    """PX4's main modes."""

    MANUAL = 1
    ALTCTL = 2
    POSCTL = 3
    AUTO = 4
    ACRO = 5
    OFFBOARD = 6
    STABILIZED = 7


class AutoSub(IntEnum):
    """PX4's AUTO sub-modes."""

    READY = 1
    TAKEOFF = 2
    LOITER = 3
    MISSION = 4
    RTL = 5
    LAND = 6


_PACKED = {
    FlightMode.READY: (MainMode.AUTO, AutoSub.READY),
    FlightMode.TAKEOFF: (MainMode.AUTO, AutoSub.TAKEOFF),
    FlightMode.MISSION: (MainMode.AUTO, AutoSub.MISSION),
    FlightMode.LOITER: (MainMode.AUTO, AutoSub.LOITER),
    FlightMode.LAND: (MainMode.AUTO, AutoSub.LAND),
    FlightMode.RTL: (MainMode.AUTO, AutoSub.RTL),
    FlightMode.MANUAL: (MainMode.MANUAL, 0),
    FlightMode.POSCTL: (MainMode.POSCTL, 0),
    FlightMode.OFFBOARD: (MainMode.OFFBOARD, 0),
}


def custom_mode(mode: FlightMode) -> int:
    """HEARTBEAT.custom_mode of ``mode``."""
    main, sub = _PACKED[mode]
    return int(main) << 16 | int(sub) << 24


def flight_mode(main: int, sub: int) -> FlightMode | None:
    """The mode a DO_SET_MODE (main, sub) asks for, or None when the vehicle has no such mode."""
    for mode, (m, s) in _PACKED.items():
        if m == main and (s == sub or m != MainMode.AUTO):
            return mode
    return None


COPTER_MODES = {
    FlightMode.READY: 0,
    FlightMode.MANUAL: 0,
    FlightMode.MISSION: 3,
    FlightMode.TAKEOFF: 4,
    FlightMode.OFFBOARD: 4,
    FlightMode.LOITER: 5,
    FlightMode.POSCTL: 5,
    FlightMode.RTL: 6,
    FlightMode.LAND: 9,
}
"""``serve --flavour ardupilot``: ArduPilot Copter's mode numbers (STABILIZE 0, AUTO 3, GUIDED 4,
LOITER 5, RTL 6, LAND 9). Copter takes off in GUIDED and its LOITER is the pilot's position hold,
so two of the vehicle's modes share a number each way."""

_COPTER_COMMANDED = {
    0: FlightMode.MANUAL, 3: FlightMode.MISSION, 4: FlightMode.OFFBOARD, 5: FlightMode.LOITER,
    6: FlightMode.RTL, 9: FlightMode.LAND,
}


def copter_flight_mode(number: int) -> FlightMode | None:
    """The mode a Copter DO_SET_MODE (param2) asks for, or None when the vehicle has no such mode."""
    return _COPTER_COMMANDED.get(number)
