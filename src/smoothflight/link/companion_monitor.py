"""The companion's watches on the autopilot: a silent link, and a vehicle far from its reference.

Each is a small state object stepped with the time it is given: the link watch with the
companion's wall clock (a silent autopilot sends no time of its own), the deviation watch with the
autopilot's boot time (so it holds at any simulation speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["DEVIATION_HOLD_S", "SILENCE_S", "DeviationWatch", "LinkWatch"]

SILENCE_S = 1.0
"""The link is lost when nothing has come from the autopilot for this long (its position streams at
the setpoint rate; its heartbeat alone, at 1 Hz, would put the threshold at its own period)."""
HEARTBEAT_S = 2.5
"""...or when no HEARTBEAT has come for this long: 1 s past its 1 Hz period and a half's jitter."""
DEVIATION_HOLD_S = 2.0
"""The vehicle must stay further than ``--max-deviation`` from the reference this long before the
companion commands a hold: a gust or a step of the reference is not a failure."""


@dataclass
class LinkWatch:
    """Wall-clock times of the last message and last HEARTBEAT from the autopilot."""

    last_message_s: float
    last_heartbeat_s: float

    def heard(self, now_s: float, heartbeat: bool) -> None:
        self.last_message_s = now_s
        if heartbeat:
            self.last_heartbeat_s = now_s

    def lost(self, now_s: float) -> str:
        """"" while the link is alive, else why it is lost (one line)."""
        silent = now_s - self.last_message_s
        if silent > SILENCE_S:
            return f"heartbeat lost: nothing from the autopilot for {silent:.1f} s"
        quiet = now_s - self.last_heartbeat_s
        if quiet > HEARTBEAT_S:
            return f"heartbeat lost: no HEARTBEAT for {quiet:.1f} s"
        return ""


@dataclass
class DeviationWatch:
    """How long the vehicle has been further than ``limit_m`` from its reference."""

    limit_m: float
    since_s: float = field(default=math.nan)

    def step(self, t_s: float, distance_m: float) -> bool:
        """True once the distance has exceeded the limit for more than DEVIATION_HOLD_S."""
        if not distance_m > self.limit_m:
            self.since_s = math.nan
            return False
        if math.isnan(self.since_s):
            self.since_s = t_s
        return t_s - self.since_s > DEVIATION_HOLD_S

    def reset(self) -> None:
        self.since_s = math.nan
