"""The variants: their names, what they change, and the paper's heading as the FSM renders it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba.core.registry import CPUDispatcher

from smoothflight.angles import wrap_pi_array
from smoothflight.errors import UnknownNameError
from smoothflight.fsm import FsmConfig, Mode, initial_state
from smoothflight.fsm.config import HeadingMode
from smoothflight.fsm.render import render_plan
from smoothflight.fsm.segment_tick import segment_tick
from smoothflight.fsm.variant import ABLATION_VARIANTS, VARIANTS, Variant, variant_by_name, variant_of
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents, PlanOptions, PositionMode, SpeedMode, TakeoffMode
from smoothflight.trajectory.render import RenderMode
from tests.trajectory.missions import example


def test_names_are_the_named_variants_or_the_departures_from_the_default():
    assert Variant().name == "smoothflight" and VARIANTS["paper"].name == "paper"
    assert Variant(heading="paper").name == "heading=paper"
    assert Variant(heading=HeadingMode.PAPER, render=RenderMode.PAPER).name == "heading=paper + render=paper"
    assert [v.name for v in ABLATION_VARIANTS.values()] == [
        "smoothflight", "heading=paper", "takeoff=in-spline", "render=paper", "paper",
    ]
    assert variant_by_name("paper") == Variant("paper", "in-spline", "paper")
    with pytest.raises(UnknownNameError, match=r"unknown variant 'pape' \(choose one of smoothflight, paper"):
        variant_by_name("pape")
    with pytest.raises(ValueError, match="'sideways' is not a valid HeadingMode"):
        Variant(heading="sideways")


def test_a_variant_changes_its_three_fields_and_nothing_else():
    options = PlanOptions(position=PositionMode.LINEAR, ends=EndTangents.REPEAT, speed=SpeedMode.STEP)
    config = FsmConfig(ts_s=0.01, yaw_rate_limit_rad_s=1.0)
    paper = VARIANTS["paper"]
    assert paper.plan_options(options) == PlanOptions(
        position=PositionMode.LINEAR, ends=EndTangents.REPEAT, speed=SpeedMode.STEP,
        takeoff=TakeoffMode.IN_SPLINE,
    )
    assert paper.fsm_config(config) == FsmConfig(
        ts_s=0.01, yaw_rate_limit_rad_s=1.0, heading=HeadingMode.PAPER, render=RenderMode.PAPER
    )
    assert variant_of(paper.plan_options(options), paper.fsm_config(config)) == paper
    assert variant_of(options, config) == Variant()


def _follow_steps(heading: HeadingMode):
    """ψ of every WP_follow tick after another WP_follow tick, and the atan2 of that tick's step."""
    plan = build_plan(example("square-10"), PlanOptions(position=PositionMode.LINEAR, speed=SpeedMode.STEP))
    rendering = render_plan(plan, FsmConfig(heading=heading))
    follow = rendering.mode == int(Mode.WP_FOLLOW)
    rows = np.flatnonzero(follow[1:] & follow[:-1]) + 1
    step = rendering.position[rows] - rendering.position[rows - 1]
    return rendering.psi, rows, np.arctan2(step[:, 1], step[:, 0])


def test_the_paper_heading_is_the_step_direction_and_steps_at_a_corner():
    """§6.4: ψ_flw = atan2(Δy, Δx) of each step, with no limit: at a corner of the polygon the
    heading turns 90° within the tick or two that round it (the step across the waypoint points
    between the two legs)."""
    psi, rows, direction = _follow_steps(HeadingMode.PAPER)
    # The same angle, to rounding (ψ may be +π where atan2 gives −π of a leg flown south).
    assert np.abs(wrap_pi_array(psi[rows] - direction)).max() <= 4.0 * np.finfo(float).eps * math.pi
    turns = np.abs(wrap_pi_array(np.diff(psi)))
    assert turns.max() > math.radians(80.0)
    # Three corners, each turned 90° in at most two ticks.
    corners = np.flatnonzero(turns > math.radians(1.0))
    assert len(corners) <= 6 and sum(turns[corners]) == pytest.approx(3 * math.pi / 2, abs=1e-9)


def test_the_default_heading_turns_at_most_the_rate_limit():
    psi, rows, direction = _follow_steps(HeadingMode.RATE_LIMITED)
    turns = np.abs(wrap_pi_array(np.diff(psi)))
    assert turns.max() == pytest.approx(math.radians(45.0) * 0.02, rel=1e-12)
    assert np.abs(psi[rows] - direction).max() > math.radians(45.0)


def test_the_paper_heading_runs_through_the_same_compiled_tick():
    """No Python fallback: the machine hands the compiled segment tick an infinite yaw step."""
    plan = build_plan(example("square-10"))
    assert initial_state(plan, FsmConfig(heading=HeadingMode.PAPER)).machine.yaw_step == math.inf
    assert isinstance(segment_tick, CPUDispatcher)
    assert FsmConfig().yaw_step_rad == math.radians(45.0) * 0.02
