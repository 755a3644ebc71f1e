"""The two autopilot families a companion computer talks to, and how each names its modes.

PX4 packs ``HEARTBEAT.custom_mode = main << 16 | sub << 24`` (OFFBOARD is main mode 6, AUTO.LOITER
main 4 sub 3); ArduPilot Copter sends its mode number (GUIDED 4, LOITER 5). Both take
MAV_CMD_DO_SET_MODE with param1 = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED and the mode in param2 (and
PX4's sub-mode in param3).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from pymavlink.dialects.v20 import common as mavlink

__all__ = ["FLAVOURS", "Flavour", "FlavourModes", "flavour_of_autopilot"]

_PX4_MAIN = {1: "MANUAL", 2: "ALTCTL", 3: "POSCTL", 4: "AUTO", 5: "ACRO", 6: "OFFBOARD", 7: "STABILIZED"}
_PX4_AUTO = {1: "READY", 2: "TAKEOFF", 3: "LOITER", 4: "MISSION", 5: "RTL", 6: "LAND"}
_COPTER = {
    0: "STABILIZE", 2: "ALT_HOLD", 3: "AUTO", 4: "GUIDED", 5: "LOITER", 6: "RTL", 9: "LAND", 16: "POSHOLD",
}


class Flavour(StrEnum):
    """``--flavour``: which autopilot family is on the other end."""

    PX4 = "px4"
    ARDUPILOT = "ardupilot"


@dataclass(frozen=True)
class FlavourModes:
    """What the companion asks of one family: its setpoint-following and hold modes, as DO_SET_MODE
    (param2, param3), and whether a NAV_TAKEOFF must lift the vehicle before setpoints are flown."""

    flavour: Flavour
    autopilot: int
    """HEARTBEAT.autopilot of this family (MAV_AUTOPILOT_*)."""
    guided_name: str
    guided: tuple[int, int]
    hold: tuple[int, int]
    takeoff_first: bool

    def custom_mode(self, mode: tuple[int, int]) -> int:
        """HEARTBEAT.custom_mode of a DO_SET_MODE (param2, param3)."""
        main, sub = mode
        return main << 16 | sub << 24 if self.flavour is Flavour.PX4 else main

    def is_guided(self, custom_mode: int) -> bool:
        """The autopilot flies the companion's setpoints (PX4 OFFBOARD, any sub-mode; Copter GUIDED)."""
        if self.flavour is Flavour.PX4:
            return (custom_mode >> 16) & 0xFF == self.guided[0]
        return custom_mode == self.guided[0]

    def mode_name(self, custom_mode: int) -> str:
        """A mode as its ground station shows it (AUTO.LOITER, POSCTL, GUIDED), or its number."""
        if self.flavour is Flavour.PX4:
            main, sub = (custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF
            name = _PX4_MAIN.get(main, f"mode {main}")
            return f"AUTO.{_PX4_AUTO.get(sub, sub)}" if main == 4 else name
        return _COPTER.get(custom_mode, f"mode {custom_mode}")


FLAVOURS = {
    Flavour.PX4: FlavourModes(
        Flavour.PX4, mavlink.MAV_AUTOPILOT_PX4, "OFFBOARD", guided=(6, 0), hold=(4, 3), takeoff_first=False
    ),
    Flavour.ARDUPILOT: FlavourModes(
        Flavour.ARDUPILOT, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, "GUIDED", guided=(4, 0), hold=(5, 0),
        takeoff_first=True,
    ),
}


def flavour_of_autopilot(autopilot: int) -> Flavour | None:
    """The family a HEARTBEAT.autopilot value names, None for any other."""
    return next((f for f, modes in FLAVOURS.items() if modes.autopilot == autopilot), None)
