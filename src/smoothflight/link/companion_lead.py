"""How far ahead of the autopilot's clock the companion renders: the setpoint's delay, measured.

A setpoint computed for the autopilot's boot time t reaches its controller some ticks later (the
link, the two processes' scheduling; at a simulated speedup, many ticks per wall millisecond), and
a vehicle that tracks a late reference perfectly still trails it by v times the delay. PX4 (and
``serve``) report the target they fly in POSITION_TARGET_LOCAL_NED: the companion looks each echoed
position up among the setpoints it sent, and the boot time of the echo less the boot time the
setpoint was sent at is one sample of the delay. The FSM then runs that many ticks ahead, so each
setpoint arrives for the time it is flown at. Only setpoints of a moving reference are sampled (a
hover repeats one position, which would match the newest copy and read as no delay).
"""

from __future__ import annotations

import statistics
from collections import OrderedDict, deque

__all__ = ["MAX_LEAD_S", "MOVING_MPS", "SAMPLES", "LeadEstimate"]

SAMPLES = 25
"""The delay is the median of this many latest samples."""
MAX_LEAD_S = 0.5
"""The lead never exceeds this (s): a longer delay is the link's problem, not one to hide."""
MOVING_MPS = 0.1
"""A setpoint is sampled when its reference speed is above this."""
_SENT = 512


class LeadEstimate:
    """Setpoints sent by position, and the delays their echoes showed."""

    def __init__(self, ts_s: float) -> None:
        self.ts_s = ts_s
        self._sent: OrderedDict[tuple[float, float, float], float] = OrderedDict()
        self._delays: deque[float] = deque(maxlen=SAMPLES)

    def sent(self, t_s: float, position: tuple[float, float, float], speed_mps: float) -> None:
        """A setpoint with ``position`` (as sent, float32) left at boot time ``t_s``."""
        if speed_mps <= MOVING_MPS:
            return
        self._sent[position] = t_s
        self._sent.move_to_end(position)
        while len(self._sent) > _SENT:
            self._sent.popitem(last=False)

    def echoed(self, t_s: float, position: tuple[float, float, float]) -> None:
        """The autopilot reported at boot time ``t_s`` that it flies ``position``."""
        sent = self._sent.pop(position, None)
        if sent is not None and t_s >= sent:
            self._delays.append(t_s - sent)

    @property
    def delay_s(self) -> float:
        """The median delay measured (0 before any echo)."""
        return statistics.median(self._delays) if self._delays else 0.0

    @property
    def ticks(self) -> int:
        """The lead in whole ticks, within MAX_LEAD_S."""
        return min(round(self.delay_s / self.ts_s), round(MAX_LEAD_S / self.ts_s))
