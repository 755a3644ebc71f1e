"""The per-flight checks (sim.check) on hand-built logs (each check must fire on its fault)."""

from __future__ import annotations

import numpy as np
import pytest

from smoothflight.sim.check import flight_problems, longest_run_s
from tests.sim.synthetic import TS, synthetic_log

GOOD_META = {"states": ["Off", "Ground", "Runup", "Takeoff", "Hover", "End"]}


def _log(rows):
    log = synthetic_log(rows)
    log.meta.update(GOOD_META)
    return log


def test_longest_run():
    flags = np.array([0, 1, 1, 0, 1, 1, 1, 0], dtype=bool)
    assert longest_run_s(flags, 0.5) == 1.5
    assert longest_run_s(np.zeros(3, dtype=bool), 0.5) == 0.0


def test_a_clean_flight_has_no_problems():
    rows = [{"m0": 4, "z": -10.2, "d_col": 0.5}] * 10
    assert flight_problems(_log(rows), lands=False, flies=False) == []


def test_an_input_at_its_limit_for_more_than_a_second_is_reported():
    ticks = round(1.0 / TS) + 2
    rows = [{"m0": 4, "z": -10.2, "d_lat": -1.0}] * ticks
    assert flight_problems(_log(rows), False, False) == [f"d_lat at its limit for {ticks * TS:.2f} s"]
    short = [{"m0": 4, "z": -10.2, "d_lat": -1.0}] * (ticks - 3)
    assert flight_problems(_log(short), False, False) == []


def test_full_throttle_during_the_runup_is_allowed_but_not_in_flight():
    runup = [{"m0": 2, "z": -0.2, "d_t": 1.0}] * 60
    assert flight_problems(_log([*runup, {"m0": 4, "z": -10.2}]), False, False) == []
    flying = [{"m0": 5, "z": -10.2, "d_t": 1.0}] * 60
    assert flight_problems(_log(flying), False, False) == ["d_t at its limit for 1.20 s"]


def test_below_ground_and_ground_contact_while_airborne_are_reported():
    below = [{"m0": 3, "z": -0.1}]
    expected = "c.g. at z = -0.100 m, below its rest height -0.200 m"
    assert flight_problems(_log(below), False, False) == [expected]
    touching = [{"m0": 5, "z": -0.2, "contact": 1}]
    assert flight_problems(_log(touching), False, False) == ["ground contact while airborne at t = 0.00 s"]


def test_missing_states_nan_and_an_unfinished_run_are_reported():
    log = _log([{"m0": 4, "z": -10.2, "u": float("nan")}])
    log.meta.update(completed=False, end_detail="time limit")
    problems = flight_problems(log, lands=True, flies=True)
    assert problems == [
        "not completed: time limit",
        "never visited WP_follow, WP_land, Descent",
        "non-finite values in the log",
    ]


@pytest.mark.parametrize("name", ["d_col", "d_lon", "d_ped"])
def test_every_paper_input_is_watched(name):
    rows = [{"m0": 4, "z": -10.2, name: 1.0}] * 60
    assert len(flight_problems(_log(rows), False, False)) == 1
