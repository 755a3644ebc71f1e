"""Issue 5 §4: every example mission flies Off → End in the paper's wind under every configuration.

The full matrix (12 missions × 5 configurations × 5 seeds) is ``smoothflight check``
(docs/sim.md gives its figures); here: every mission × configuration with seed 0, and the two
shortest missions (hover, line-5) with seeds 1-4 as well.
"""

from __future__ import annotations

import pytest

from smoothflight.sim.check import flight_problems
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.loop import SimSettings, fly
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
