"""The smoothing flags every command that builds a plan shares (plan, render, fly, campaign).

``add_smoothing_arguments`` gives --position, --ends, --speed, --takeoff and --variant (what the
plan needs), ``add_render_argument`` --render and --heading (what the machine needs); a command
that flies calls both and reads them with :func:`options_from_args` and
:func:`fsm_config_from_args`. ``--variant`` picks the three design choices at once
(``fsm.variant``); a --heading, --takeoff or --render given beside it overrides its choice.

Values are parsed here rather than by argparse ``choices`` so that a bad value is one line on
stderr (exit 2) like every other project error, not argparse's usage block.
"""

from __future__ import annotations

import argparse
from enum import StrEnum
from typing import TypeVar

from smoothflight.cli.values import bounded_float
from smoothflight.errors import UsageError
from smoothflight.fsm.config import FsmConfig, HeadingMode
from smoothflight.fsm.variant import CHOICES as VARIANT_CHOICES
from smoothflight.fsm.variant import VARIANTS, Variant
from smoothflight.trajectory.plan import (
    CATMULL_ROM_ALPHA,
    EndTangents,
    PlanOptions,
    PositionMode,
    SpeedMode,
    TakeoffMode,
)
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
HEADING_CHOICES = "|".join(h.value for h in HeadingMode)
TAKEOFF_CHOICES = "|".join(t.value for t in TakeoffMode)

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
    add_takeoff_arguments(group)


def add_takeoff_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--takeoff and --variant (also for ``campaign``, which fixes the rest of the smoothing)."""
    parser.add_argument(
        "--takeoff", metavar=TAKEOFF_CHOICES,
        help="the takeoff as a vertical segment of its own, or the ground start as the spline's first "
        "control point (the paper's Fig. 5); default: the variant's (segment)",
    )
    parser.add_argument(
        "--variant", default="smoothflight", metavar=VARIANT_CHOICES,
        help="paper: the paper's heading, takeoff and rendering (--heading paper --takeoff in-spline "
        "--render paper); smoothflight (default): rate-limited, segment, arc-length. --heading, "
        "--takeoff or --render given with it override its choice",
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


def add_render_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--render (exact arc-length rendering or the paper's u = l / l_i, §6.2) and --heading
    (ψ_fsm rate-limited or the paper's step direction, §6.4)."""
    parser.add_argument(
        "--render", metavar=RENDER_CHOICES,
        help="map distance to the spline parameter by arc length (exact) or as the paper, "
        "u = l / l_i; default: the variant's (arc-length)",
    )
    parser.add_argument(
        "--heading", metavar=HEADING_CHOICES,
        help="heading reference: turned at most 45°/s, or the paper's atan2 of each step, which steps "
        "at a corner; default: the variant's (rate-limited)",
    )


def add_variant_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--variant, --heading, --takeoff and --render (for a command that fixes the other smoothing)."""
    add_takeoff_arguments(parser)
    add_render_argument(parser)


def variant_from_args(args: argparse.Namespace) -> Variant:
    """The :class:`Variant` --variant names, with --heading, --takeoff and --render given beside it
    in its place; a bad value raises UsageError."""
    name = args.variant
    if name not in VARIANTS:
        raise UsageError(f"--variant: unknown value {name!r} (choose one of {', '.join(VARIANTS)})")
    base = VARIANTS[name]
    heading, render = getattr(args, "heading", None), getattr(args, "render", None)
    return Variant(
        _choice("--heading", heading, HeadingMode) if heading is not None else base.heading,
        _choice("--takeoff", args.takeoff, TakeoffMode) if args.takeoff is not None else base.takeoff,
        _choice("--render", render, RenderMode) if render is not None else base.render,
    )


def fsm_config_from_args(args: argparse.Namespace, base: FsmConfig | None = None) -> FsmConfig:
    """``base`` (default :class:`FsmConfig`'s defaults) with the heading and rendering the flags ask for."""
    return variant_from_args(args).fsm_config(base if base is not None else FsmConfig())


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
    options = PlanOptions(position=position, alpha=alpha, ends=ends, speed=speed)
    return variant_from_args(args).plan_options(options)


def render_mode_from_args(args: argparse.Namespace) -> RenderMode:
    """The :class:`RenderMode` ``--render`` (or ``--variant``) asks for; a bad value raises UsageError."""
    return variant_from_args(args).render
