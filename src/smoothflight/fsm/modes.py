"""The set S of §6 and the flight-mode code m₀ each state reports (docs/architecture.md)."""

from __future__ import annotations

from enum import IntEnum


class Mode(IntEnum):
    """A state of the machine; its integer value is the m₀ of the output Δ."""

    OFF = 0
    GROUND = 1
    RUNUP = 2
    TAKEOFF = 3
    HOVER = 4
    WP_FOLLOW = 5
    WP_LAND = 6
    DESCENT = 7
    PILOT_ASSIST = 8
    END = 9

    @property
    def label(self) -> str:
        """The paper's name of the state (Fig. 5)."""
        return LABELS[self]


LABELS = {
    Mode.OFF: "Off",
    Mode.GROUND: "Ground",
    Mode.RUNUP: "Runup",
    Mode.TAKEOFF: "Takeoff",
    Mode.HOVER: "Hover",
    Mode.WP_FOLLOW: "WP_follow",
    Mode.WP_LAND: "WP_land",
    Mode.DESCENT: "Descent",
    Mode.PILOT_ASSIST: "Pilot_assist",
    Mode.END: "End",
}
