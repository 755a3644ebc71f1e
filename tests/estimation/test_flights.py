"""What the filter does in flight: errors shrink with the sensor noise, a 5 s GPS
outage in hover stays bounded and recovers, the sonar counts only in range, runs are repeatable."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.trajectories import at_rest, level_turn

from .flying import PRIOR_STD, without_gps

PARAMS = load_sensor_params()
DT = PARAMS.imu.period_s
HOVER_10_M = at_rest((0.0, 0.0, -10.0), heading_rad=0.7)


def rms(errors: np.ndarray, states: slice, after: int = 100) -> float:
    return float(np.sqrt((errors[:, after:, states] ** 2).sum(axis=2).mean()))


def test_errors_scale_with_sensor_noise(fly):
    """With every noise, bias, drift and the prior scaled by k, a linear Kalman filter's gain is
    unchanged and its errors scale by exactly k; the EKF must come close (here k = 1/4)."""
    factor = 0.25
    turn = level_turn(5.0, 0.25, 10.0)
    nominal = np.array([fly(turn, seed, 500).errors for seed in range(4)])
    quiet = np.array([
        fly(turn, seed, 500, params=PARAMS.scaled_noise(factor), prior_std=factor * PRIOR_STD).errors
        for seed in range(4)
    ])
    for states in (slice(0, 3), slice(3, 6), slice(6, 9)):
        assert rms(quiet, states) / rms(nominal, states) == pytest.approx(factor, rel=0.05)


def test_gps_outage_in_hover_is_bounded_and_recovers(fly):
    start_s, end_s = 15.0, 20.0
    times = np.arange(1, 1501) * DT
    before = (times > start_s - 5) & (times < start_s)
    during = (times >= start_s) & (times < end_s)
    late = times > end_s + 8
    for seed in range(5):
        flight = fly(HOVER_10_M, seed, 1500, edit=without_gps(start_s, end_s))
        horizontal = flight.errors[:, :2]
        sigma = flight.sigmas[:, :2]
        assert np.all(np.abs(horizontal) < 4 * sigma)
        sigma_before = sigma[before].max()
        sigma_end = sigma[during][-1].max()
        assert sigma_end > 2 * sigma_before, "without GPS the position must become less certain"
        assert sigma_end < 1.0
        assert np.linalg.norm(horizontal[during], axis=1).max() < 2.0
        assert sigma[late].max() < 1.1 * sigma_before
        assert np.linalg.norm(horizontal[late], axis=1).max() < 3 * np.linalg.norm(sigma_before)


def without_sonar(readings, t):
    return dataclasses.replace(readings, sonar=None)


def test_sonar_sharpens_height_in_range(fly):
    low = at_rest((0.0, 0.0, -1.5), heading_rad=0.7)
    with_sonar = np.array([fly(low, seed, 400).errors for seed in range(3)])
    baro_only = np.array([fly(low, seed, 400, edit=without_sonar).errors for seed in range(3)])
    assert rms(with_sonar, slice(2, 3)) < 0.25 * rms(baro_only, slice(2, 3))


def test_sonar_out_of_range_is_ignored(fly):
    """At 10 m every reading is beyond the 5 m range: the run is bit-identical to one without sonar."""
    with_sonar = fly(HOVER_10_M, 2, 300)
    without = fly(HOVER_10_M, 2, 300, edit=without_sonar)
    np.testing.assert_array_equal(with_sonar.errors, without.errors)
    np.testing.assert_array_equal(with_sonar.last.covariance, without.last.covariance)


def test_same_seed_same_estimate(fly):
    turn = level_turn(5.0, 0.25, 10.0)
    first, second = fly(turn, 7, 200), fly(turn, 7, 200)
    np.testing.assert_array_equal(first.errors, second.errors)
    np.testing.assert_array_equal(first.last.covariance, second.last.covariance)
    assert not np.array_equal(first.errors, fly(turn, 8, 200).errors)
