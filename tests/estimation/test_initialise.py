"""Initialisation at rest (Off/Ground, §6.1) against hand derivations."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from smoothflight.estimation.ekf import EkfConfig, EstimationError
from smoothflight.estimation.initialise import initialise_at_rest, initialise_from, level_attitude
from smoothflight.sensors.models import BarometerSample, GpsSample, ImuSample, MagnetometerSample
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.suite import SensorReadings, sense, start_suite
from smoothflight.sensors.trajectories import Helix

PARAMS = load_sensor_params()
G = 9.81


def resting_readings(accel_m_s2, gyro_rad_s=(0.0, 0.0, 0.0), headings=(0.4,), ticks=50):
    readings = []
    for k in range(ticks):
        heading = headings[k % len(headings)]
        readings.append(SensorReadings(
            tick=k,
            imu=ImuSample(k, np.array(gyro_rad_s, dtype=float), np.array(accel_m_s2, dtype=float),
                          PARAMS.imu.period_s * np.array(gyro_rad_s, dtype=float),
                          PARAMS.imu.period_s * np.array(accel_m_s2, dtype=float)),
            gps=GpsSample(k, np.array([2.0, 3.0, -0.2]), np.zeros(3)) if k % 10 == 0 else None,
            magnetometer=MagnetometerSample(k, heading),
            barometer=BarometerSample(k, 0.2),
        ))
    return readings


def test_nearly_noise_free_sensors_give_the_true_rest_state():
    quiet = PARAMS.scaled_noise(1e-9)
    slope = Helix(start_ned_m=(4.0, -1.0, -0.2), heading_rad=2.0, roll_rad=0.05, pitch_rad=-0.03)
    suite = start_suite(quiet, 1)
    readings = []
    for k in range(100):
        suite, reading = sense(quiet, suite, slope.at(k * quiet.imu.period_s))
        readings.append(reading)
    estimate = initialise_at_rest(EkfConfig(quiet), readings)
    np.testing.assert_allclose(estimate.euler_rad, [0.05, -0.03, 2.0], atol=1e-9)
    np.testing.assert_allclose(estimate.position_ned_m, [4.0, -1.0, -0.2], atol=1e-8)
    np.testing.assert_allclose(estimate.velocity_ned_m_s, np.zeros(3))
    assert estimate.tick == 99 and estimate.last_imu is readings[-1].imu


def test_gyro_bias_is_the_mean_rate_at_rest():
    readings = resting_readings((0, 0, -G), gyro_rad_s=(0.01, -0.02, 0.003))
    estimate = initialise_at_rest(EkfConfig(PARAMS), readings)
    np.testing.assert_allclose(estimate.gyro_bias_rad_s, [0.01, -0.02, 0.003])


def test_accelerometer_bias_shows_as_tilt_with_the_predicted_correlation():
    """A forward bias b_x reads like a nose-up pitch of b_x/g; P must say so: δθ_y = −(b_x + n̄_x)/g,
    so corr(δθ_y, δb_x) = −cos θ σ_b / √(σ_b² + σ_n²/N + K² T/3): only the part of b_x across the
    (pitched) gravity direction tilts the estimate."""
    bias, ticks = 0.1, 50
    estimate = initialise_at_rest(EkfConfig(PARAMS), resting_readings((bias, 0.0, -G), ticks=ticks))
    assert estimate.euler_rad[1] == pytest.approx(math.atan2(bias, G))
    p = estimate.covariance
    imu = PARAMS.imu
    span_s = ticks * imu.period_s
    averaged = imu.accel_noise_std_m_s2**2 / ticks + imu.accel_bias_walk_m_s2_per_rts**2 * span_s / 3
    pitch = math.atan2(bias, G)
    sigma_b = imu.accel_bias_turn_on_m_s2
    expected = -math.cos(pitch) * sigma_b / math.sqrt(sigma_b**2 + averaged)
    assert p[7, 12] / math.sqrt(p[7, 7] * p[12, 12]) == pytest.approx(expected, rel=1e-9)
    assert p[7, 12] / p[12, 12] == pytest.approx(-math.cos(pitch) / G, rel=1e-9)


def test_heading_mean_across_the_wrap():
    readings = resting_readings((0, 0, -G), headings=(math.pi - 0.02, -math.pi + 0.02))
    estimate = initialise_at_rest(EkfConfig(PARAMS), readings)
    assert abs(abs(estimate.euler_rad[2]) - math.pi) < 1e-9


def test_level_attitude_matches_gravity():
    phi, theta = 0.2, -0.1
    gravity_direction = [-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)]
    force = -G * np.array(gravity_direction)
    np.testing.assert_allclose(level_attitude(force, 1.0), [phi, theta, 1.0], atol=1e-12)


@pytest.mark.parametrize("missing", ["gps", "magnetometer", "barometer"])
def test_a_missing_sensor_is_refused(missing):
    readings = [dataclasses.replace(r, **{missing: None}) for r in resting_readings((0, 0, -G))]
    with pytest.raises(EstimationError, match=r"needs at least one (GPS|magnetometer|barometer) reading"):
        initialise_at_rest(EkfConfig(PARAMS), readings)


def test_initialise_from_checks_the_covariance_shape():
    imu = ImuSample(0, np.zeros(3), np.array([0.0, 0.0, -G]), np.zeros(3), np.array([0.0, 0.0, -G * 0.02]))
    with pytest.raises(EstimationError, match="15x15"):
        initialise_from(EkfConfig(PARAMS), imu, np.zeros(3), np.zeros(3), np.array([1.0, 0, 0, 0]),
                        np.zeros(3), np.zeros(3), np.eye(3))
