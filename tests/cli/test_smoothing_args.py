"""The shared smoothing flags: parsing into PlanOptions and RenderMode."""

from __future__ import annotations

import argparse

import pytest
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.cli.smoothing_args import (
    add_render_argument,
    add_smoothing_arguments,
    options_from_args,
    parse_position,
    render_mode_from_args,
)
from smoothflight.errors import UsageError
from smoothflight.trajectory.plan import EndTangents, PlanOptions, PositionMode, SpeedMode
from smoothflight.trajectory.render import RenderMode


def _parse(*argv):
    parser = argparse.ArgumentParser()
    add_smoothing_arguments(parser)
    add_render_argument(parser)
    return parser.parse_args(list(argv))


def test_defaults_are_the_plan_defaults():
    args = _parse()
    assert options_from_args(args) == PlanOptions()
    assert render_mode_from_args(args) is RenderMode.ARC_LENGTH


@pytest.mark.parametrize(
    ("flag", "expected"),
    [
        ("linear", (PositionMode.LINEAR, 0.5)),
        ("catmull-rom", (PositionMode.CARDINAL, 0.5)),
        ("cardinal=0", (PositionMode.CARDINAL, 0.0)),
        ("cardinal=0.25", (PositionMode.CARDINAL, 0.25)),
        ("cardinal=1", (PositionMode.CARDINAL, 1.0)),
    ],
)
def test_position_values(flag, expected):
    options = options_from_args(_parse("--position", flag))
    assert (options.position, options.alpha) == expected


def test_every_choice_parses():
    for ends in EndTangents:
        for speed in SpeedMode:
            options = options_from_args(_parse("--ends", ends.value, "--speed", speed.value))
            assert (options.ends, options.speed) == (ends, speed)
    assert render_mode_from_args(_parse("--render", "paper")) is RenderMode.PAPER


@pytest.mark.parametrize("flag", ["cardinal", "cardinal=", "cardinal=-0.1", "cardinal=inf", "spline"])
def test_bad_positions_raise_usage_errors(flag):
    with pytest.raises(UsageError, match="--position"):
        options_from_args(_parse("--position", flag))


def test_bad_render_mode():
    expected = "--render: unknown value 'exact' \\(choose one of arc-length, paper\\)"
    with pytest.raises(UsageError, match=expected):
        render_mode_from_args(_parse("--render", "exact"))


@pytest.mark.parametrize("command", ["plan", "render", "fly", "campaign"])
def test_every_command_defaults_to_the_plan_defaults(command):
    """One default per flag across the commands, and the help names the value parsed."""
    from smoothflight.cli.fly_cmd import plan_options
    from smoothflight.cli.main import build_parser

    parser = build_parser(command)
    argv = [command] if command == "campaign" else [command, "mission.yaml"]
    args = parser.parse_args(argv)
    defaults = PlanOptions()
    assert args.ends == defaults.ends.value
    if command == "campaign":
        return
    options = plan_options(args) if command == "fly" else options_from_args(args)
    assert options == defaults
    sub = next(a for a in parser._subparsers._group_actions[0].choices.values() if a.prog.endswith(command))
    help_text = " ".join(sub.format_help().split())
    assert f"default {defaults.position_name}" in help_text
    assert f"default {defaults.ends.value}" in help_text


@given(st.sampled_from(list(PositionMode)), st.floats(0.0, 1.0))
def test_the_position_name_is_what_the_flag_reads_back(position, alpha):
    """Output names a plan's position as --position spells it: parsing the name gives it back."""
    options = PlanOptions(position=position, alpha=alpha)
    mode, parsed_alpha = parse_position(options.position_name)
    assert mode is position
    if position is PositionMode.CARDINAL:
        assert parsed_alpha == alpha


def test_variant_paper_sets_all_three_and_a_single_flag_overrides_it():
    from smoothflight.cli.smoothing_args import fsm_config_from_args, variant_from_args
    from smoothflight.fsm import FsmConfig
    from smoothflight.fsm.config import HeadingMode
    from smoothflight.fsm.variant import VARIANTS, Variant
    from smoothflight.trajectory.plan import TakeoffMode

    assert variant_from_args(_parse()) == Variant()
    paper = _parse("--variant", "paper")
    assert variant_from_args(paper) == VARIANTS["paper"]
    assert options_from_args(paper).takeoff is TakeoffMode.IN_SPLINE
    assert fsm_config_from_args(paper, FsmConfig(ts_s=0.01)) == FsmConfig(
        ts_s=0.01, heading=HeadingMode.PAPER, render=RenderMode.PAPER
    )
    assert render_mode_from_args(paper) is RenderMode.PAPER
    mixed = _parse("--variant", "paper", "--render", "arc-length")
    expected = Variant(HeadingMode.PAPER, TakeoffMode.IN_SPLINE, RenderMode.ARC_LENGTH)
    assert variant_from_args(mixed) == expected
    assert variant_from_args(_parse("--heading", "paper")) == Variant(heading=HeadingMode.PAPER)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (("--variant", "papers"), "--variant: unknown value 'papers' (choose one of smoothflight, paper)"),
        (("--heading", "step"), "--heading: unknown value 'step' (choose one of rate-limited, paper)"),
        (("--takeoff", "spline"), "--takeoff: unknown value 'spline' (choose one of segment, in-spline)"),
    ],
)
def test_a_bad_variant_flag_is_one_usage_error(argv, message):
    from smoothflight.cli.smoothing_args import variant_from_args

    with pytest.raises(UsageError) as caught:
        variant_from_args(_parse(*argv))
    assert str(caught.value) == message
