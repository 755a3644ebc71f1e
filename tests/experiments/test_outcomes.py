"""A run's figures from its log, on hand-built logs whose distances are worked out by hand: the
largest deviation and the waypoints' closest approaches count the flight samples only."""

from __future__ import annotations

import math
from types import SimpleNamespace

from smoothflight.experiments.outcomes import log_figures
from tests.sim.synthetic import synthetic_log

GROUND, WP_FOLLOW, END = 1, 5, 9
OFFSET_M = 0.2


def _mission(*positions):
    return SimpleNamespace(waypoints=[SimpleNamespace(position=p) for p in positions])


def _log():
    # z is the c.g.'s, 0.2 m above the skids the reference and the waypoints place.
    return synthetic_log([
        {"m0": GROUND, "x": 100.0, "z": -OFFSET_M, "phi": 1.0},  # not a flight sample
        {"m0": WP_FOLLOW, "x": 3.0, "y": 4.0, "z": -OFFSET_M},  # 5 m from the reference at 0
        {"m0": WP_FOLLOW, "z": -10.0 - OFFSET_M, "z_fsm": -10.0, "phi": -0.3, "theta": 0.1},
        {"m0": END, "x": -50.0, "z": -OFFSET_M, "theta": 1.0},  # not a flight sample
    ], offset_m=OFFSET_M)


def test_deviation_attitude_and_waypoint_gaps_over_the_flight_samples():
    # Closest approaches: (0, 0, -10) is flown through; (6, 8, 0) is 5 m from (3, 4, 0); (3, 4, -1)
    # is 1 m above it, a miss only beyond 1 m.
    figures = log_figures(_log(), _mission((0.0, 0.0, -10.0), (6.0, 8.0, 0.0), (3.0, 4.0, -1.0)))
    assert figures["max_deviation_m"] == 5.0
    assert figures["max_roll_rad"] == 0.3
    assert figures["max_pitch_rad"] == 0.1
    assert figures["wp_gap_max_m"] == 5.0
    assert figures["wp_misses"] == 1.0
    assert math.isnan(figures["touchdown_sink_mps"])


def test_a_log_without_flight_samples_has_no_deviation_and_misses_every_waypoint():
    log = synthetic_log([{"m0": GROUND}, {"m0": END}], offset_m=OFFSET_M)
    figures = log_figures(log, _mission((0.0, 0.0, -10.0), (6.0, 8.0, 0.0)))
    assert math.isnan(figures["max_deviation_m"]) and math.isnan(figures["wp_gap_max_m"])
    assert figures["wp_misses"] == 2.0
