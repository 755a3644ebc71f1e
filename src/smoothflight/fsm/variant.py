"""The three design choices where this implementation and the paper differ, as one value.

- heading: ψ_fsm rate-limited at 45°/s, or the paper's atan2 of each step (§6.4), which steps
  at a non-smooth corner (``FsmConfig.heading``);
- takeoff: a vertical segment of its own, or the ground start as the spline's first control point
  (Fig. 5, §7.1; ``PlanOptions.takeoff``);
- render: arc length, or the paper's u = l / l_i (§6.2; ``FsmConfig.render``).

``VARIANTS["smoothflight"]`` is every command's default; ``VARIANTS["paper"]`` takes all three
from the paper; ``ABLATION_VARIANTS`` adds each single change. A variant is applied to plan
options and a machine configuration, leaving every other field as it was.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from smoothflight.errors import UnknownNameError
from smoothflight.fsm.config import FsmConfig, HeadingMode
from smoothflight.trajectory.plan import PlanOptions, TakeoffMode
from smoothflight.trajectory.render import RenderMode

__all__ = ["ABLATION_VARIANTS", "CHOICES", "VARIANTS", "Variant", "variant_by_name", "variant_of"]


@dataclass(frozen=True)
class Variant:
    """One choice each of heading, takeoff and rendering; the defaults are smoothflight's."""

    heading: HeadingMode = HeadingMode.RATE_LIMITED
    takeoff: TakeoffMode = TakeoffMode.SEGMENT
    render: RenderMode = RenderMode.ARC_LENGTH

    def __post_init__(self) -> None:
        object.__setattr__(self, "heading", HeadingMode(self.heading))
        object.__setattr__(self, "takeoff", TakeoffMode(self.takeoff))
        object.__setattr__(self, "render", RenderMode(self.render))

    @property
    def name(self) -> str:
        """``smoothflight`` or ``paper`` when it is one of those, else its departures from
        smoothflight's, as ``heading=paper + render=paper``."""
        for name, variant in VARIANTS.items():
            if variant == self:
                return name
        default = Variant()
        return " + ".join(
            f"{field.name}={getattr(self, field.name).value}"
            for field in dataclasses.fields(self)
            if getattr(self, field.name) != getattr(default, field.name)
        )

    def plan_options(self, options: PlanOptions) -> PlanOptions:
        """``options`` with this variant's takeoff."""
        return dataclasses.replace(options, takeoff=self.takeoff)

    def fsm_config(self, config: FsmConfig) -> FsmConfig:
        """``config`` with this variant's heading and rendering."""
        return dataclasses.replace(config, heading=self.heading, render=self.render)

    def as_dict(self) -> dict[str, str]:
        """The variant as a log or report records it."""
        return {
            "variant": self.name,
            "heading": self.heading.value,
            "takeoff": self.takeoff.value,
            "render": self.render.value,
        }


VARIANTS = {
    "smoothflight": Variant(),
    "paper": Variant(HeadingMode.PAPER, TakeoffMode.IN_SPLINE, RenderMode.PAPER),
}
"""The two named variants of ``--variant``."""

CHOICES = "|".join(VARIANTS)

ABLATION_VARIANTS = {
    "smoothflight": VARIANTS["smoothflight"],
    "heading": Variant(heading=HeadingMode.PAPER),
    "takeoff": Variant(takeoff=TakeoffMode.IN_SPLINE),
    "render": Variant(render=RenderMode.PAPER),
    "paper": VARIANTS["paper"],
}
"""The default, each single change toward the paper, and all three: what ``campaign --ablation``
compares and ``check`` flies."""


def variant_by_name(name: str) -> Variant:
    """The variant called ``name``; UnknownNameError lists the names."""
    try:
        return VARIANTS[name]
    except KeyError:
        raise UnknownNameError("variant", name, tuple(VARIANTS)) from None


def variant_of(options: PlanOptions, config: FsmConfig) -> Variant:
    """The variant a plan's options and a machine's configuration fly."""
    return Variant(config.heading, options.takeoff, config.render)
