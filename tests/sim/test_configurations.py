"""The five §7.1 configurations as plan settings."""

from __future__ import annotations

import pytest

from smoothflight.errors import UnknownNameError
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.loop import configuration_name
from smoothflight.trajectory.plan import EndTangents, PositionMode, SpeedMode
from tests.sim.flights import plan_of

EXPECTED = {
    "nn": (PositionMode.LINEAR, SpeedMode.STEP),
    "nr": (PositionMode.LINEAR, SpeedMode.RAMP),
    "sn": (PositionMode.CARDINAL, SpeedMode.STEP),
    "sr": (PositionMode.CARDINAL, SpeedMode.RAMP),
    "ss": (PositionMode.CARDINAL, SpeedMode.CATMULL_ROM),
}


def test_the_five_configurations_in_the_papers_order():
    assert tuple(CONFIGURATIONS) == ("nn", "nr", "sn", "sr", "ss")
    for name, (position, speed) in EXPECTED.items():
        options = configuration(name).options(EndTangents.REPEAT)
        assert (options.position, options.speed, options.ends) == (position, speed, EndTangents.REPEAT)
        assert options.alpha == 0.5


@pytest.mark.parametrize("name", list(EXPECTED))
def test_a_plan_built_with_a_configuration_is_recognised_by_its_name(name):
    plan = plan_of("square-10", name)
    assert configuration_name(plan) == name


def test_non_smooth_trajectories_are_straight_between_the_waypoints():
    plan = plan_of("square-10", "nn")
    for segment in plan.segments:
        # A straight segment has no curvature terms in u: a = b = 0 in every axis.
        for axis in (segment.x, segment.y, segment.z):
            assert axis[0] == pytest.approx(0.0, abs=1e-12) and axis[1] == pytest.approx(0.0, abs=1e-12)


def test_an_unknown_configuration_lists_the_names():
    expected = r"^unknown configuration 'xx' \(choose one of nn, nr, sn, sr, ss\)"
    with pytest.raises(UnknownNameError, match=expected):
        configuration("xx")
