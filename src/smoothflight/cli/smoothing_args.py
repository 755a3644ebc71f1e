"""The smoothing flags every command that builds a plan shares (plan, render, fly, campaign).

Values are parsed here rather than by argparse ``choices`` so that a bad value is one line on
stderr (exit 2) like every other project error, not argparse's usage block.
"""

from __future__ import annotations

import argparse
from enum import StrEnum
from typing import TypeVar

from smoothflight.cli.values import bounded_float
from smoothflight.errors import UsageError
from smoothflight.trajectory.plan import CATMULL_ROM_ALPHA, EndTangents, PlanOptions, PositionMode, SpeedMode
from smoothflight.trajectory.render import RenderMode

DEFAULTS = PlanOptions()
"""Every command's smoothing defaults are those of :class:`PlanOptions`."""

ALPHA_RANGE = (0.0, 1.0)
"""``cardinal=ALPHA`` accepts α in this closed range: 0 is the polygon's limit, above 1 the
curve loops at the knots."""

POSITION_CHOICES = "linear|catmull-rom|cardinal=ALPHA"
ENDS_CHOICES = "|".join(e.value for e in EndTangents)
SPEED_CHOICES = "|".join(s.value for s in SpeedMode)
RENDER_CHOICES = "|".join(r.value for r in RenderMode)

Choice = TypeVar("Choice", bound=StrEnum)


def add_smoothing_arguments(parser: argparse.ArgumentParser) -> None:
    """--position, --ends and --speed, with the defaults of :class:`PlanOptions`."""
    group = parser.add_argument_group("smoothing (§5)")
    group.add_argument(
        "--position", default=DEFAULTS.position_name, metavar=POSITION_CHOICES,
        help="straight lines (§7.1 non smooth), Catmull-Rom, or a cardinal spline of tension "
        f"ALPHA in [0, 1] (Eq. 2); default {DEFAULTS.position_name}",
    )
    add_ends_argument(group)
    group.add_argument(
        "--speed", default=DEFAULTS.speed.value, metavar=SPEED_CHOICES,
        help=f"speed schedule per segment; default {DEFAULTS.speed.value}",
    )


def add_ends_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--ends, with the default of :class:`PlanOptions` (also for ``campaign``, which fixes the rest)."""
    parser.add_argument(
        "--ends", default=DEFAULTS.ends.value, metavar=ENDS_CHOICES,
        help="end tangents: the paper's §7 repeated first point [x1 x1 x2 x3], or the extrapolated "
        f"auxiliary point of §8; default {DEFAULTS.ends.value}",
    )


def ends_from_args(args: argparse.Namespace) -> EndTangents:
    """The :class:`EndTangents` ``--ends`` asks for; a bad value raises UsageError."""
    return _choice("--ends", args.ends, EndTangents)


def add_render_argument(parser: argparse.ArgumentParser) -> None:
    """--render: exact arc-length rendering or the paper's u = l / l_i (§6.2)."""
    parser.add_argument(
        "--render", default=RenderMode.ARC_LENGTH.value, metavar=RENDER_CHOICES,
        help="map distance to the spline parameter by arc length (exact) or as the paper, "
        "u = l / l_i; default arc-length",
    )


def _choice(option: str, text: str, choices: type[Choice]) -> Choice:
    try:
        return choices(text)
    except ValueError:
        allowed = ", ".join(c.value for c in choices)
        raise UsageError(f"{option}: unknown value {text!r} (choose one of {allowed})") from None


def parse_position(text: str) -> tuple[PositionMode, float]:
    """``linear``, ``catmull-rom`` or ``cardinal=ALPHA`` → (mode, α)."""
    if text == "linear":
        return PositionMode.LINEAR, CATMULL_ROM_ALPHA
    if text == "catmull-rom":
        return PositionMode.CARDINAL, CATMULL_ROM_ALPHA
    name, sep, value = text.partition("=")
    if name != "cardinal" or not sep:
        raise UsageError(f"--position: unknown value {text!r} (choose one of {POSITION_CHOICES})")
    return PositionMode.CARDINAL, bounded_float(value, "--position: ALPHA", *ALPHA_RANGE)


def options_from_args(args: argparse.Namespace) -> PlanOptions:
    """The :class:`PlanOptions` the smoothing flags ask for; a bad value raises UsageError."""
    position, alpha = parse_position(args.position)
    ends = ends_from_args(args)
    speed = _choice("--speed", args.speed, SpeedMode)
    return PlanOptions(position=position, alpha=alpha, ends=ends, speed=speed)


def render_mode_from_args(args: argparse.Namespace) -> RenderMode:
    """The :class:`RenderMode` ``--render`` asks for; a bad value raises UsageError."""
    return _choice("--render", args.render, RenderMode)
