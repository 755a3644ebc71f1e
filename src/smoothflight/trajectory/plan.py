"""The plan handed to the FSM (§5, §6 Σ): the set P, the lengths L, the hover times T_h."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from smoothflight.errors import SmoothflightError
from smoothflight.mission import Mission
from smoothflight.trajectory.segment import Segment

CATMULL_ROM_ALPHA = 0.5
"""§5: Catmull-Rom splines are the cardinal splines with α = ½."""


class PlanOptionsError(SmoothflightError):
    """Plan options that name no mode or give a tension outside its range."""


class PositionMode(StrEnum):
    """Trajectory through the waypoints: straight lines (§7.1 "non smooth") or a cardinal spline."""

    LINEAR = "linear"
    CARDINAL = "cardinal"


class EndTangents(StrEnum):
    """First/last tangent of the spline: the paper's repeated point or §8's extrapolated x₋₁."""

    REPEAT = "repeat"
    EXTRAPOLATE = "extrapolate"


DEFAULT_ENDS = EndTangents.EXTRAPOLATE
"""Every command's ``--ends``: §8's extrapolated point, not §7's repeated one (docs/trajectory.md)."""


class TakeoffMode(StrEnum):
    """Where the takeoff's curve comes from: a vertical segment of its own, or the spline through
    the ground start and the flight waypoints (the paper's Fig. 5, §7.1)."""

    SEGMENT = "segment"
    IN_SPLINE = "in-spline"


class SpeedMode(StrEnum):
    """Speed schedule per segment (§5, §7.1, §8 Fig. 19)."""

    STEP = "step"
    RAMP = "ramp"
    CATMULL_ROM = "catmull-rom"
    HERMITE = "hermite"


@dataclass(frozen=True)
class PlanOptions:
    """How a mission is smoothed. Defaults: Catmull-Rom (α = ½), extrapolated ends, ramp speeds.

    Extrapolated ends (§8's x₋₁ = 2 x1 − x2) rather than §7's repeated first point: the first
    tangent then continues the first chord instead of being half of it (docs/trajectory.md)."""

    position: PositionMode = PositionMode.CARDINAL
    alpha: float = CATMULL_ROM_ALPHA
    ends: EndTangents = DEFAULT_ENDS
    speed: SpeedMode = SpeedMode.RAMP
    takeoff: TakeoffMode = TakeoffMode.SEGMENT
    """SEGMENT: the takeoff is a vertical line of its own and the spline starts at its top;
    IN_SPLINE: the ground start is the spline's first control point, so the takeoff bends towards
    the first leg and the first leg's tangent leans up (with the polygon both are the same)."""

    def __post_init__(self) -> None:
        # Accept the enums' string values too, so options read from files compare by identity.
        for name, kind in (
            ("position", PositionMode), ("ends", EndTangents), ("speed", SpeedMode), ("takeoff", TakeoffMode),
        ):
            value = getattr(self, name)
            try:
                object.__setattr__(self, name, kind(value))
            except ValueError:
                allowed = ", ".join(member.value for member in kind)
                raise PlanOptionsError(f"{name}: unknown value {value!r} (choose one of {allowed})") from None
        alpha = self.alpha
        if isinstance(alpha, bool) or not isinstance(alpha, int | float) or not (
            math.isfinite(alpha) and alpha >= 0.0
        ):
            raise PlanOptionsError(f"alpha: the tension must be a finite number >= 0, got {alpha!r}")

    @property
    def position_name(self) -> str:
        """The position mode as ``--position`` spells it: linear, catmull-rom or cardinal=ALPHA."""
        if self.position is PositionMode.LINEAR:
            return "linear"
        if self.alpha == CATMULL_ROM_ALPHA:
            return "catmull-rom"
        return f"cardinal={float(self.alpha)!r}"


@dataclass(frozen=True)
class Plan:
    """P = {p_x1 … p_xn}, L = {l_1 … l_n} and T_h = {t_h1 … t_h(n+1)}.

    ``segments[i]`` joins waypoint i to waypoint i + 1 (0-based); ``hover_times[i]`` is the hover
    at waypoint i, so the hover that ends segment i is ``hover_times[i + 1]``.
    """

    mission: Mission
    options: PlanOptions
    segments: tuple[Segment, ...]
    hover_times: tuple[float, ...]

    @property
    def n(self) -> int:
        """Cardinality of P."""
        return len(self.segments)

    @property
    def lengths(self) -> tuple[float, ...]:
        """L = {l_i}."""
        return tuple(segment.length for segment in self.segments)

    @property
    def total_length_m(self) -> float:
        return sum(self.lengths)

    @property
    def total_hover_s(self) -> float:
        return sum(self.hover_times)

    @property
    def total_time_s(self) -> float:
        """Predicted mission time: Σ t_i (Eq. 4) plus every hover."""
        return sum(segment.time for segment in self.segments) + self.total_hover_s
