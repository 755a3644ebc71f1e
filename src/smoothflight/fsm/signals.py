"""What crosses the machine's boundary every T_s: the vehicle's reports in, Δ out, and the log.

Reports and outputs are NamedTuples, not dataclasses: they are built every tick, and a tuple is
built about five times faster than a frozen dataclass (docs/fsm.md), which keeps the tick cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from smoothflight.fsm.modes import Mode


class VehicleReport(NamedTuple):
    """The per-tick part of Σ: the pilot's m_a and what the vehicle (or simulator) reports.

    ``height_agl_m`` is the height above ground from an independent sensor (a sonar); NaN means
    none, and the machine uses −z (the ground is at z = 0 in NED). ``safe_landing`` non-empty is an
    onboard monitor's command to hold, then land (docs/faults.md).
    """

    m_a: int
    x: float
    y: float
    z: float
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    psi: float = 0.0
    rotor_speed_ratio: float = 1.0
    """Ω / Ω_nominal."""
    touchdown: bool = False
    height_agl_m: float = math.nan
    safe_landing: str = ""
    """A monitor's command to hold, then land where the vehicle is; the text is the reason logged."""
    cannot_hold: bool = False
    """With ``safe_landing``: the vehicle cannot hold its position (a cyclic servo stuck), so the
    safe landing descends as soon as its reference has stopped, without the hold."""
    launch: bool = True
    """The runup gate: Runup waits with the rotor at speed until it opens (a live vehicle armed
    and waiting for a takeoff or mission start command)."""


class Outputs(NamedTuple):
    """Δ = ⟨x_fsm, v_fsm, ψ, m₀⟩ (§6): NED position (m), NED velocity (m/s), heading (rad)."""

    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float
    psi: float
    m0: int


@dataclass(frozen=True)
class Event:
    """One transition of the machine, as the log keeps it."""

    t_s: float
    source: Mode
    target: Mode
    reason: str

    def __str__(self) -> str:
        return f"{self.t_s:9.2f} s  {self.source.label} -> {self.target.label}: {self.reason}"
