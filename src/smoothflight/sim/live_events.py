"""What a live vehicle tells its clients: its flight mode, landed state, events and refusals."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum, StrEnum

from smoothflight.errors import SmoothflightError
from smoothflight.fsm import Event, Mode
from smoothflight.mission import Mission

__all__ = ["FlightMode", "LandedState", "LiveEvent", "Refused", "reached_waypoint", "transition_text"]


class FlightMode(StrEnum):
    """What a ground station shows (PX4's names); the link maps it to PX4's custom_mode."""

    READY = "AUTO.READY"
    TAKEOFF = "AUTO.TAKEOFF"
    MISSION = "AUTO.MISSION"
    LOITER = "AUTO.LOITER"
    LAND = "AUTO.LAND"
    RTL = "AUTO.RTL"
    MANUAL = "MANUAL"
    POSCTL = "POSCTL"
    OFFBOARD = "OFFBOARD"
    """Streamed setpoints flown (PX4 OFFBOARD; ArduPilot's GUIDED): sim/live_offboard.py."""


class LandedState(IntEnum):
    """MAV_LANDED_STATE."""

    UNDEFINED = 0
    ON_GROUND = 1
    IN_AIR = 2
    TAKEOFF = 3
    LANDING = 4


class Refused(SmoothflightError):
    """A command known but not allowed now; ``str(error)`` is the one-line reason."""


@dataclass(frozen=True)
class LiveEvent:
    """Something a ground station is told: an FSM transition, a waypoint reached, a landing."""

    t_s: float
    """Boot time (simulated) of the event."""
    kind: str
    """"transition" | "reached" | "completed" | "landed" | "disarmed" | "lost" | "notice", or a
    sensor's health changed: "unhealthy" | "healthy"."""
    text: str
    waypoint: int = -1
    """For "reached": the mission waypoint's index (0 = the ground start)."""


def transition_text(event: Event, alt_m: float) -> str:
    """"Takeoff → Hover at 10.0 m": the paper's state names, the height ``alt_m`` for a Hover."""
    text = f"{event.source.label} → {event.target.label}"
    return text + f" at {alt_m:.1f} m" if event.target is Mode.HOVER else text


def reached_waypoint(event: Event, mission: Mission) -> int:
    """The index of the waypoint of ``mission`` an FSM event says was reached or passed (the
    touchdown of a mission that lands reaches its last one), else −1."""
    for prefix in ("reached ", "passed "):
        if event.reason.startswith(prefix):
            label = event.reason[len(prefix):].removesuffix(", the last waypoint")
            for k in range(len(mission.waypoints)):
                if mission.label(k) == label:
                    return k
    if event.target is Mode.END and event.reason.startswith("touchdown") and mission.lands:
        return len(mission.waypoints) - 1
    return -1
