"""The five smoothing configurations of §7.1, as named plan settings.

    nn  non-smooth trajectory (lines between the waypoints), non-smooth speed (a step at each waypoint)
    nr  non-smooth trajectory, ramp-like speed (linear from one waypoint's speed to the next)
    sn  smooth trajectory (Catmull-Rom, α = ½), non-smooth speed
    sr  smooth trajectory, ramp-like speed
    ss  smooth trajectory, smooth speed

"Smooth speed" is the Catmull-Rom smoothed speed the paper flew (§8 contrasts it, "slow start and
overshoot", with the Hermite shape of Fig. 19 that it proposes for future work), so ss uses
``SpeedMode.CATMULL_ROM``; the Hermite schedule stays available through ``--speed hermite``.
A configuration fixes the position and speed modes only; the end tangents are left to the caller.
"""

from __future__ import annotations

from dataclasses import dataclass

from smoothflight.errors import UnknownNameError
from smoothflight.trajectory.plan import (
    CATMULL_ROM_ALPHA,
    DEFAULT_ENDS,
    EndTangents,
    PlanOptions,
    PositionMode,
    SpeedMode,
)


@dataclass(frozen=True)
class Configuration:
    """One §7.1 configuration: how positions and speeds between the waypoints are shaped."""

    name: str
    position: PositionMode
    speed: SpeedMode
    description: str

    def options(self, ends: EndTangents = DEFAULT_ENDS) -> PlanOptions:
        """The plan options of this configuration."""
        return PlanOptions(position=self.position, alpha=CATMULL_ROM_ALPHA, ends=ends, speed=self.speed)


CONFIGURATIONS = {
    c.name: c
    for c in (
        Configuration("nn", PositionMode.LINEAR, SpeedMode.STEP, "non-smooth trajectory, non-smooth speed"),
        Configuration("nr", PositionMode.LINEAR, SpeedMode.RAMP, "non-smooth trajectory, ramp-like speed"),
        Configuration("sn", PositionMode.CARDINAL, SpeedMode.STEP, "smooth trajectory, non-smooth speed"),
        Configuration("sr", PositionMode.CARDINAL, SpeedMode.RAMP, "smooth trajectory, ramp-like speed"),
        Configuration("ss", PositionMode.CARDINAL, SpeedMode.CATMULL_ROM, "smooth trajectory, smooth speed"),
    )
}
"""nn, nr, sn, sr, ss in the paper's order."""


def configuration(name: str) -> Configuration:
    """The configuration called ``name``; UnknownNameError lists the valid names."""
    try:
        return CONFIGURATIONS[name]
    except KeyError:
        raise UnknownNameError("configuration", name, tuple(CONFIGURATIONS)) from None
