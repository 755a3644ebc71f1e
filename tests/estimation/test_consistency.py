"""The filter is consistent: over seeded Monte-Carlo runs the average NEES stays in
its two-sided 95 % χ² band.

If the filter is consistent, each run's NEES ε_k ~ χ²(15) and the M-run average ε̄_k satisfies
M ε̄_k ~ χ²(15 M) (Bar-Shalom, Li & Kirubarajan 2001, §5.4.2). M = 20 runs give the band
[12.7, 17.5] around 15: narrow enough that a covariance 25 % too large or too small (ε̄ ≈ 12 or
18.75) falls outside it, while 20 runs × 6 s of flight stay within a few seconds of test time. The
band is per epoch and errors are correlated in time, so the test asks for 90 % of the epochs
inside it (95 % expected) and the time-averaged ε̄ within 10 % of 15.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.trajectories import at_rest, climbing_circle, level_turn

PARAMS = load_sensor_params()
RUNS = 20
TICKS = 300
STATES = 15
LOW, HIGH = chi2.ppf([0.025, 0.975], RUNS * STATES) / RUNS

TRAJECTORIES = {
    "hover": at_rest((0.0, 0.0, -10.0), heading_rad=0.7),
    "level turn": level_turn(5.0, 0.25, 10.0),
    "climbing circle": climbing_circle(4.0, 0.3, 1.0, 5.0, -0.1),
}


def check_band(average_nees: np.ndarray) -> None:
    inside = np.mean((average_nees > LOW) & (average_nees < HIGH))
    assert inside >= 0.9, f"only {inside:.0%} of epochs inside [{LOW:.1f}, {HIGH:.1f}]"
    assert abs(average_nees.mean() / STATES - 1.0) < 0.1, f"time-averaged NEES {average_nees.mean():.2f}"


@pytest.mark.parametrize("name", list(TRAJECTORIES))
def test_nees_in_band_from_in_flight_start(fly, name):
    helix = TRAJECTORIES[name]
    average = np.mean([fly(helix, seed, TICKS).nees for seed in range(RUNS)], axis=0)
    check_band(average)


def test_nees_in_band_from_ground_initialisation(fly):
    """Initialised from 2 s at rest on the ground (§6.1), with its tilt/accelerometer-bias correlation."""
    ground = at_rest((3.0, -2.0, -0.25), heading_rad=-2.0)
    average = np.mean([fly(ground, seed, TICKS, rest_ticks=100).nees for seed in range(RUNS)], axis=0)
    check_band(average)


def test_an_overconfident_filter_fails_the_band(fly):
    """The check has power: a filter that believes its sensors twice as good is caught."""
    helix = TRAJECTORIES["hover"]
    flights = [fly(helix, seed, TICKS // 2, filter_params=PARAMS.scaled_noise(0.5)) for seed in range(RUNS)]
    average = np.mean([flight.nees for flight in flights], axis=0)
    with pytest.raises(AssertionError):
        check_band(average)
    assert average[-50:].mean() > HIGH
