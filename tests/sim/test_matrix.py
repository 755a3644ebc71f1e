"""Every example mission flies Off → End in the paper's wind under every configuration.

The full matrix (12 missions × 5 configurations × 5 variants × 5 seeds) is ``smoothflight check``
(docs/sim.md gives its figures); here: every mission × configuration with seed 0, the two
shortest missions (hover, line-5) with seeds 1-4 as well, and every mission in the paper's variant.
"""

from __future__ import annotations

import pytest

from smoothflight.fsm import FsmConfig
from smoothflight.fsm.variant import ABLATION_VARIANTS
from smoothflight.sim.check import flight_problems
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.segment import SegmentKind
from tests.sim.flights import EXAMPLES, plan_of

MISSIONS = sorted(path.stem for path in EXAMPLES.glob("*.yaml"))
SEEDED = ("hover", "line-5")
CASES = [(m, c, 0) for m in MISSIONS for c in CONFIGURATIONS]
CASES += [(m, c, s) for m in SEEDED for c in CONFIGURATIONS for s in (1, 2, 3, 4)]


def test_the_matrix_covers_every_example():
    assert len(MISSIONS) == 12 and len(CASES) == 60 + 40


@pytest.mark.parametrize(("mission", "config", "seed"), CASES)
def test_flies_from_off_to_end_with_no_fault(mission, config, seed):
    plan = plan_of(mission, config)
    flight = fly(plan, SimSettings(seed=seed))
    flies = any(segment.kind is SegmentKind.FLIGHT for segment in plan.segments)
    assert flight_problems(flight.log, plan.mission.lands, flies) == []


VARIANT_CASES = [
    (mission, tuple(CONFIGURATIONS)[index % len(CONFIGURATIONS)], "paper")
    for index, mission in enumerate(MISSIONS)
]
VARIANT_CASES += [("square-10", "nn", "heading"), ("line-5", "sr", "takeoff"), ("complex", "ss", "render")]
"""The paper's variant on every mission, each under one configuration in turn, and each single change
where it bites hardest (the heading's corners, the takeoff's first leg, the render on complex's
curves); ``smoothflight check`` flies every variant × mission × configuration × seed."""


@pytest.mark.parametrize(("mission", "config", "variant"), VARIANT_CASES)
def test_every_variant_flies_from_off_to_end(mission, config, variant):
    chosen = ABLATION_VARIANTS[variant]
    plan = build_plan(plan_of(mission, config).mission, chosen.plan_options(configuration(config).options()))
    flight = fly(plan, SimSettings(seed=0, fsm=chosen.fsm_config(FsmConfig())))
    flies = any(segment.kind is SegmentKind.FLIGHT for segment in plan.segments)
    assert flight_problems(flight.log, plan.mission.lands, flies) == []
