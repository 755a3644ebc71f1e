"""The touchdown judge: speeds before the last contact, and what counts as a landing."""

from __future__ import annotations

import dataclasses

import pytest

from smoothflight.sim.touchdown import (
    MAX_GROUND_SPEED_MPS,
    MAX_SINK_MPS,
    hard_touchdown,
    touchdown_speeds_mps,
)
from tests.sim.flights import flight_of
from tests.sim.synthetic import synthetic_log


def test_touchdown_speeds_are_those_before_the_last_touchdown_even_if_the_skids_lift_off_after():
    # Level attitude, heading north: NED velocity = body velocity. The touchdown is tick 2 → 3;
    # the run's last tick (4) is airborne again (a bounce), which must not hide the touchdown.
    rows = [
        {"w": 0.3, "u": 0.1}, {"w": 0.6, "u": 0.4, "v": 0.3}, {"w": 0.8, "u": 1.2, "v": 0.5},
        {"contact": 1.0}, {"w": -0.1},
    ]
    sink, across = touchdown_speeds_mps(synthetic_log(rows))
    assert sink == pytest.approx(0.8) and across == pytest.approx(1.3)
    assert touchdown_speeds_mps(synthetic_log(rows[:3])) is None  # never touched down


@pytest.mark.parametrize(
    ("speeds", "hard"),
    [
        (None, False),
        ((0.3, 0.1), False),
        ((MAX_SINK_MPS, MAX_GROUND_SPEED_MPS), False),
        ((MAX_SINK_MPS + 0.01, 0.0), True),
        ((0.2, MAX_GROUND_SPEED_MPS + 0.01), True),
        ((5.9, 0.4), True),
    ],
)
def test_a_touchdown_is_hard_beyond_either_limit(speeds, hard):
    reason = hard_touchdown(speeds)
    assert bool(reason) is hard
    if hard:
        assert reason.startswith("hard touchdown: ") and "\n" not in reason


def test_a_landed_flight_records_its_touchdown_and_a_hard_one_is_not_completed():
    flight = flight_of("hover", "sr", 0)
    assert flight.completed and not flight.hard_touchdown
    recorded = flight.log.meta["touchdown"]
    assert (recorded["sink_mps"], recorded["ground_speed_mps"]) == touchdown_speeds_mps(flight.log)
    assert recorded["sink_mps"] <= 0.5  # the Descent's 0.3 m/s, not a fall
    # The same flight, had it met the ground at 6 m/s, would not have completed.
    meta = {**flight.log.meta, "touchdown": {"sink_mps": 6.0, "ground_speed_mps": 0.0}}
    crashed = dataclasses.replace(flight, log=dataclasses.replace(flight.log, meta=meta))
    assert not crashed.completed and crashed.hard_touchdown.startswith("hard touchdown: 6.00 m/s down")
