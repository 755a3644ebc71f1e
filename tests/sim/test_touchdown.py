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

REST_Z = -0.2
"""The c.g.'s height at rest on the skids of ``synthetic_log``'s default offset (0.2 m)."""


def test_touchdown_speeds_are_those_before_the_last_touchdown_even_if_the_skids_lift_off_after():
    # Level attitude, heading north: NED velocity = body velocity. The touchdown is tick 2 → 3;
    # the run's last tick (4) is airborne again (a bounce), which must not hide the touchdown.
    rows = [
        {"w": 0.3, "u": 0.1, "z": REST_Z - 0.1}, {"w": 0.6, "u": 0.4, "v": 0.3, "z": REST_Z - 0.05},
        {"w": 0.8, "u": 1.2, "v": 0.5, "z": REST_Z - 0.015}, {"contact": 1.0, "z": REST_Z},
        {"w": -0.1, "z": REST_Z - 0.002},
    ]
    sink, across = touchdown_speeds_mps(synthetic_log(rows))
    assert sink == pytest.approx(0.8) and across == pytest.approx(1.3)
    assert touchdown_speeds_mps(synthetic_log(rows[:3])) is None  # never touched down


def test_a_touchdown_the_rotor_lifts_by_a_millimetre_is_read_before_it_not_at_the_next_contact():
    # Tick 2 → 3 meets the ground at 0.45 m/s down: the plant sets the vehicle at rest (contact),
    # the rotor lifts it by 1.3 mm (contact 0 at tick 4), and it settles again at tick 5, from
    # rest. The touchdown is the meeting before tick 3, not the settling from rest.
    rows = [
        {"w": 0.45, "u": 0.8, "z": REST_Z - 0.03}, {"w": 0.45, "u": 0.8, "z": REST_Z - 0.012},
        {"w": 0.45, "u": 0.6, "v": 0.8, "z": REST_Z - 0.002}, {"contact": 1.0, "z": REST_Z},
        {"w": -0.002, "v": -0.009, "z": REST_Z - 0.0013}, {"contact": 1.0, "z": REST_Z},
    ]
    sink, across = touchdown_speeds_mps(synthetic_log(rows))
    assert sink == pytest.approx(0.45) and across == pytest.approx(1.0)
    # Lifted by more than HOP_M it had flown again: the later touchdown, from its own approach, counts.
    hopped = [*rows[:5], {"w": 0.1, "u": 0.2, "z": REST_Z - 0.02}, {"w": 0.2, "z": REST_Z - 0.004},
              {"contact": 1.0, "z": REST_Z}]
    assert touchdown_speeds_mps(synthetic_log(hopped)) == pytest.approx((0.2, 0.0))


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
