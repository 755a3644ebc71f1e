"""What the companion knows of the autopilot: the latest of each message it listens to.

Positions stay in the autopilot's LOCAL_NED; the companion moves them to the mission's frame
(``companion_frame``). Boot time is the newest ``time_boot_ms`` seen, the clock the FSM runs on.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import NamedTuple

from pymavlink.dialects.v20 import common as mavlink

from smoothflight.mission import Home

__all__ = ["AUTOPILOT_COMPONENT", "HISTORY", "AutopilotView", "Sample"]

AUTOPILOT_COMPONENT = mavlink.MAV_COMP_ID_AUTOPILOT1
"""The autopilot speaks from component 1 (MAVSDK and QGroundControl look only there)."""
_NOT_AUTOPILOTS = frozenset({
    mavlink.MAV_TYPE_GCS, mavlink.MAV_TYPE_GIMBAL, mavlink.MAV_TYPE_ADSB, mavlink.MAV_TYPE_ONBOARD_CONTROLLER,
})


HISTORY = 64
"""Samples of position and attitude kept, by boot time: a second at 50 Hz and more."""


class Sample(NamedTuple):
    """One reported value and the autopilot's boot time (s) it was taken at."""

    t_s: float
    value: tuple[float, ...]


def _latest(samples: deque[Sample], t_s: float) -> Sample | None:
    """The newest sample taken at or before ``t_s`` (None if all are later or there are none)."""
    for sample in reversed(samples):
        if sample.t_s <= t_s + 1e-9:
            return sample
    return None


@dataclass
class AutopilotView:
    """The latest state of one autopilot (system ``system``, component 1)."""

    system: int = 0
    autopilot: int = -1
    custom_mode: int = 0
    armed: bool = False
    heartbeats: int = 0
    boot_s: float = math.nan
    position: tuple[float, float, float] | None = None
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    attitude: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    rates: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    landed_state: int = mavlink.MAV_LANDED_STATE_UNDEFINED
    home: Home | None = None
    home_local: tuple[float, float, float] = (0.0, 0.0, 0.0)
    positions: deque[Sample] = field(default_factory=lambda: deque(maxlen=HISTORY))
    """(x, y, z, vx, vy, vz) of each LOCAL_POSITION_NED, by its time_boot_ms."""
    attitudes: deque[Sample] = field(default_factory=lambda: deque(maxlen=HISTORY))
    """(φ, θ, ψ, p, q, r) of each ATTITUDE, by its time_boot_ms."""

    def take(self, msg) -> bool:
        """Take one message in; True when it came from the autopilot (its system, component 1)."""
        kind = msg.get_type()
        if msg.get_srcComponent() != AUTOPILOT_COMPONENT:
            return False
        if self.system == 0:
            if kind != "HEARTBEAT" or msg.type in _NOT_AUTOPILOTS:
                return False
            if msg.autopilot == mavlink.MAV_AUTOPILOT_INVALID:
                return False
            self.system = msg.get_srcSystem()
        if msg.get_srcSystem() != self.system:
            return False
        boot_ms = getattr(msg, "time_boot_ms", None)
        if boot_ms is not None and not boot_ms / 1000.0 <= self.boot_s:
            self.boot_s = boot_ms / 1000.0
        if kind == "HEARTBEAT":
            self.autopilot = msg.autopilot
            self.custom_mode = msg.custom_mode
            self.armed = bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
            self.heartbeats += 1
        elif kind == "LOCAL_POSITION_NED":
            self.position = (msg.x, msg.y, msg.z)
            self.velocity = (msg.vx, msg.vy, msg.vz)
            self.positions.append(Sample(msg.time_boot_ms / 1000.0, (*self.position, *self.velocity)))
        elif kind == "ATTITUDE":
            self.attitude = (msg.roll, msg.pitch, msg.yaw)
            self.rates = (msg.rollspeed, msg.pitchspeed, msg.yawspeed)
            self.attitudes.append(Sample(msg.time_boot_ms / 1000.0, (*self.attitude, *self.rates)))
        elif kind == "EXTENDED_SYS_STATE":
            self.landed_state = msg.landed_state
        elif kind == "HOME_POSITION":
            self.home = Home(msg.latitude * 1e-7, msg.longitude * 1e-7, msg.altitude * 1e-3)
            self.home_local = (msg.x, msg.y, msg.z)
        return True

    def state_at(self, t_s: float) -> tuple[tuple[float, ...], tuple[float, ...]] | None:
        """(x, y, z, vx, vy, vz) and (φ, θ, ψ, p, q, r) as reported for boot time ``t_s``: the
        newest of each taken at or before it (the latest when all are later); None before any."""
        position = _latest(self.positions, t_s) or (self.positions[-1] if self.positions else None)
        attitude = _latest(self.attitudes, t_s) or (self.attitudes[-1] if self.attitudes else None)
        if position is None:
            return None
        nan = (math.nan,) * 6
        return position.value, attitude.value if attitude is not None else nan

    @property
    def on_ground(self) -> bool:
        return self.landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND
