"""OFFBOARD (PX4) and GUIDED (ArduPilot Copter): the live vehicle flies setpoints from outside.

A companion computer streams SET_POSITION_TARGET_LOCAL_NED; the link hands each to
:meth:`Setpoints.take` with the boot time it arrived at. While the mode is on, each tick the newest
setpoint is the autopilot's external reference (``Simulation.external``): the on-board cascade
tracks it as it tracks the FSM's Δ, its gains scheduled as Takeoff on the skids, Hover when the
setpoint is still and WP_follow when it moves, and the FSM follows the vehicle in Pilot_assist.

The two families differ as their autopilots do: PX4 enters OFFBOARD only with a setpoint in the
last second and leaves it for AUTO.LOITER when none has come for COM_OF_LOSS_T (0.5 s); ArduPilot
stays in GUIDED, holds the last position target and drops a velocity target after GUID_TIMEOUT
(3 s), and flies setpoints only once its own NAV_TAKEOFF has lifted the vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from smoothflight.fsm import Mode
from smoothflight.sim.live_reference import Reference

__all__ = [
    "GUIDED_TIMEOUT_S",
    "OFFBOARD_LOSS_S",
    "SETPOINT_FRESH_S",
    "STILL_MPS",
    "Setpoint",
    "Setpoints",
    "setpoint_mode",
]

SETPOINT_FRESH_S = 1.0
"""PX4: OFFBOARD is entered only with a setpoint received within this (s)."""
OFFBOARD_LOSS_S = 0.5
"""PX4's COM_OF_LOSS_T default: no setpoint for this long leaves OFFBOARD for AUTO.LOITER."""
GUIDED_TIMEOUT_S = 3.0
"""ArduPilot's GUID_TIMEOUT: a velocity target older than this is dropped (the position held)."""
STILL_MPS = 0.05
"""A setpoint slower than this schedules the hover gains."""


@dataclass(frozen=True)
class Setpoint:
    """One setpoint: when it arrived (boot time, s) and the reference it asks for."""

    t_s: float
    reference: Reference


class Setpoints:
    """The newest setpoint received."""

    def __init__(self) -> None:
        self.last: Setpoint | None = None

    def take(self, t_s: float, reference: Reference) -> None:
        self.last = Setpoint(t_s, reference)

    def age_s(self, t_s: float) -> float:
        """How long ago the newest setpoint came (inf: none yet)."""
        return math.inf if self.last is None else t_s - self.last.t_s

    def reference(self, t_s: float) -> Reference | None:
        """The reference to fly at ``t_s``: the newest setpoint, its velocity dropped once it is
        older than GUIDED_TIMEOUT_S (PX4 has left OFFBOARD long before)."""
        if self.last is None:
            return None
        reference = self.last.reference
        if self.age_s(t_s) > GUIDED_TIMEOUT_S:
            return reference._replace(vx=0.0, vy=0.0, vz=0.0)
        return reference


def setpoint_mode(reference: Reference, on_skids: bool) -> Mode:
    """The FSM mode whose gains fly ``reference``: Takeoff on the skids, else Hover or WP_follow."""
    if on_skids:
        return Mode.TAKEOFF
    speed = math.sqrt(reference.vx ** 2 + reference.vy ** 2 + reference.vz ** 2)
    return Mode.HOVER if speed < STILL_MPS else Mode.WP_FOLLOW
