"""The filter's parts against independent values: its Jacobians against central differences of
its own nominal equations, dead reckoning against the closed-form trajectory (with its order of
convergence), the updates against the scalar Kalman formulas."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smoothflight.estimation import ekf
from smoothflight.estimation import quaternion as quat
from smoothflight.estimation.ekf import EkfConfig, EstimationError
from smoothflight.estimation.initialise import initialise_from
from smoothflight.sensors.kinematics import increments
from smoothflight.sensors.models import BarometerSample, GpsSample, ImuSample, MagnetometerSample, SonarSample
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.suite import SensorReadings
from smoothflight.sensors.trajectories import climbing_circle

PARAMS = load_sensor_params()
CONFIG = EkfConfig(PARAMS)
DT = PARAMS.imu.period_s
STEP = 1e-6
PRIOR_DIAGONAL = [0.25] * 3 + [0.04] * 3 + [4e-4] * 3 + [4e-6] * 3 + [2.5e-3] * 3


def held_sample(tick, gyro_rad_s, accel_m_s2, dt=DT):
    """An IMU sample whose increments are its rate and specific force held over dt."""
    gyro, accel = np.asarray(gyro_rad_s, dtype=float), np.asarray(accel_m_s2, dtype=float)
    return ImuSample(tick, gyro, accel, dt * gyro, dt * accel)


def some_state(covariance=None, tick=0):
    imu = held_sample(tick, [0.3, -0.5, 0.4], [1.5, -0.8, -9.5])
    return initialise_from(
        CONFIG, imu, np.array([1.0, -2.0, -7.0]), np.array([3.0, 1.0, -0.5]),
        quat.from_euler(0.2, -0.3, 1.1), np.array([0.01, -0.02, 0.005]), np.array([0.05, 0.1, -0.08]),
        np.eye(15) if covariance is None else covariance,
    )


def inject(state, delta):
    return dataclasses.replace(
        state,
        position_ned_m=state.position_ned_m + delta[0:3],
        velocity_ned_m_s=state.velocity_ned_m_s + delta[3:6],
        attitude=quat.multiply(state.attitude, quat.exp_map(delta[6:9])),
        gyro_bias_rad_s=state.gyro_bias_rad_s + delta[9:12],
        accel_bias_m_s2=state.accel_bias_m_s2 + delta[12:15],
    )


def difference(truth, estimate):
    """δx of ``truth`` relative to ``estimate`` (the filter's error-state definition)."""
    return np.concatenate([
        truth.position_ned_m - estimate.position_ned_m,
        truth.velocity_ned_m_s - estimate.velocity_ned_m_s,
        quat.log_map(quat.multiply(quat.conjugate(estimate.attitude), truth.attitude)),
        truth.gyro_bias_rad_s - estimate.gyro_bias_rad_s,
        truth.accel_bias_m_s2 - estimate.accel_bias_m_s2,
    ])


def test_transition_matches_central_differences():
    state = some_state(np.zeros((15, 15)))
    imu = state.last_imu
    nominal = ekf.predict(CONFIG, state, imu, DT)
    numeric = np.empty((15, 15))
    for column in range(15):
        delta = np.zeros(15)
        delta[column] = STEP
        ahead = difference(ekf.predict(CONFIG, inject(state, delta), imu, DT), nominal)
        behind = difference(ekf.predict(CONFIG, inject(state, -delta), imu, DT), nominal)
        numeric[:, column] = (ahead - behind) / (2 * STEP)
    # the filter's F, recovered from P⁺ = F I Fᵀ + Q with the IMU noise switched off
    silent_imu = dataclasses.replace(PARAMS.imu, gyro_noise_density_rad_s_per_rthz=0.0,
                                     accel_noise_density_m_s2_per_rthz=0.0, gyro_bias_walk_rad_s_per_rts=0.0,
                                     accel_bias_walk_m_s2_per_rts=0.0)
    silent = EkfConfig(dataclasses.replace(PARAMS, imu=silent_imu))
    propagated = ekf.predict(silent, some_state(np.eye(15)), imu, DT).covariance
    # J_r is kept to second order in Δθ; what it drops is below 1e-7
    np.testing.assert_allclose(propagated, numeric @ numeric.T, atol=1e-7)
    delta_angle = imu.delta_angle_rad - DT * state.gyro_bias_rad_s
    delta_velocity = imu.delta_velocity_m_s - DT * state.accel_bias_m_s2
    full = quat.rotation(quat.exp_map(delta_angle))
    transition = ekf.error_transition(state.rotation, full, delta_velocity, delta_angle, DT)
    np.testing.assert_allclose(transition, numeric, atol=1e-7)


def dead_reckoning_error(rate_hz, seconds=10.0):
    helix = climbing_circle(4.0, 0.3, 1.0, 5.0, -0.1)
    dt = 1.0 / rate_hz
    truth = helix.at(0.0)
    state = initialise_from(CONFIG, held_sample(0, truth.body_rate_rad_s, truth.specific_force_body_m_s2, dt),
                            truth.position_ned_m, truth.velocity_ned_m_s, quat.from_euler(*truth.euler_rad),
                            np.zeros(3), np.zeros(3), np.eye(15))
    for k in range(1, round(seconds * rate_hz) + 1):
        previous, truth = truth, helix.at(k * dt)
        delta_angle, delta_velocity = increments(previous, truth, dt)
        sample = ImuSample(k, truth.body_rate_rad_s, truth.specific_force_body_m_s2, delta_angle,
                           delta_velocity)
        state = ekf.predict(CONFIG, state, sample, dt)
    return np.linalg.norm(state.position_ned_m - truth.position_ned_m), state, truth


def test_dead_reckoning_on_exact_increments_keeps_attitude_and_velocity_and_the_position_to_second_order():
    coarse, state, end = dead_reckoning_error(50.0)
    fine, _, _ = dead_reckoning_error(100.0)
    # the increments hold the whole rotation and specific force of each interval: attitude and
    # velocity stay exact; the position's trapezoidal step errs to second order in dt
    np.testing.assert_allclose(state.euler_rad, end.euler_rad, atol=1e-9)
    np.testing.assert_allclose(state.velocity_ned_m_s, end.velocity_ned_m_s, atol=1e-9)
    assert coarse < 5e-3
    assert coarse / fine == pytest.approx(4.0, rel=0.1)


def test_barometer_update_is_the_scalar_kalman_formula():
    prior_var = 4.0
    state = some_state(prior_var * np.eye(15))
    noise_var = PARAMS.barometer.altitude_noise_m ** 2
    measured = 7.5
    updated = ekf.update_altitude(CONFIG, state, BarometerSample(0, measured))
    gain = prior_var / (prior_var + noise_var)
    assert updated.position_ned_m[2] == pytest.approx(-7.0 + gain * (-measured + 7.0))
    assert updated.covariance[2, 2] == pytest.approx(prior_var * noise_var / (prior_var + noise_var))
    assert updated.covariance[0, 0] == pytest.approx(prior_var)


def test_gps_fix_is_compared_with_the_estimate_of_its_time_of_validity():
    state = some_state(np.eye(15), tick=20)
    latency = PARAMS.gps_latency_ticks
    history = state.history.copy()
    past = np.array([0.5, -2.5, -7.2, 2.9, 1.1, -0.4])
    history[(20 - latency) % CONFIG.history_ticks] = past
    state = dataclasses.replace(state, history=history)
    fix = GpsSample(20 - latency, past[:3] + np.array([1.0, 0.0, 0.0]), past[3:])
    updated = ekf.update_gps(CONFIG, state, fix)
    gps = PARAMS.gps
    gain = 1.0 / (1.0 + gps.position_noise_horizontal_m ** 2)
    assert updated.position_ned_m[0] == pytest.approx(1.0 + gain * 1.0)
    np.testing.assert_allclose(updated.position_ned_m[1:], state.position_ned_m[1:], atol=1e-12)
    with pytest.raises(EstimationError, match="age"):
        ekf.update_gps(CONFIG, state, dataclasses.replace(fix, tick_measured=20 - latency - 1))


def test_heading_jacobian_by_differences():
    state = some_state()
    rotation = state.rotation
    numeric = np.empty(3)
    for axis in range(3):
        delta = np.zeros(3)
        delta[axis] = STEP
        ahead = rotation @ quat.rotation(quat.exp_map(delta))
        behind = rotation @ quat.rotation(quat.exp_map(-delta))
        change = math.atan2(ahead[1, 0], ahead[0, 0]) - math.atan2(behind[1, 0], behind[0, 0])
        numeric[axis] = change / (2 * STEP)
    np.testing.assert_allclose(ekf.heading_jacobian(rotation), numeric, atol=1e-7)


def test_heading_innovation_wraps():
    state = some_state(0.01 * np.eye(15))
    near_pi = dataclasses.replace(state, attitude=quat.from_euler(0.0, 0.0, math.pi - 0.01))
    across = ekf.update_heading(CONFIG, near_pi, MagnetometerSample(0, -math.pi + 0.01))
    # the 0.02 rad innovation across ±π moves ψ̂ a little towards the reading, not by −2π + 0.02
    moved = (across.euler_rad[2] - (math.pi - 0.01) + math.pi) % (2 * math.pi) - math.pi
    assert 0.0 < moved < 0.02


def test_sonar_jacobian_by_differences():
    config = dataclasses.replace(CONFIG, ground_z_m=0.4)
    state = some_state()
    _, jacobian, _ = ekf.sonar_prediction(config, state)
    numeric = np.empty(15)
    for column in range(15):
        delta = np.zeros(15)
        delta[column] = STEP
        ahead = ekf.sonar_prediction(config, inject(state, delta))[0]
        behind = ekf.sonar_prediction(config, inject(state, -delta))[0]
        numeric[column] = (ahead - behind) / (2 * STEP)
    np.testing.assert_allclose(jacobian, numeric, atol=1e-6)


def test_out_of_range_sonar_changes_nothing():
    state = some_state(0.1 * np.eye(15))
    assert ekf.update_sonar(CONFIG, state, SonarSample(0, PARAMS.sonar.range_max_m, False)) is state
    tilted = dataclasses.replace(state, attitude=quat.from_euler(PARAMS.sonar.max_tilt_rad + 0.1, 0.0, 0.0))
    assert ekf.update_sonar(CONFIG, tilted, SonarSample(0, 3.0, True)) is tilted
    level = dataclasses.replace(state, attitude=quat.from_euler(0.0, 0.0, 0.0))
    assert ekf.update_sonar(CONFIG, level, SonarSample(0, 3.0, True)).covariance[2, 2] < 0.1


def test_step_needs_consecutive_ticks():
    state = some_state(tick=4)
    readings = SensorReadings(tick=6, imu=held_sample(6, np.zeros(3), [0.0, 0.0, -9.81]))
    with pytest.raises(EstimationError, match="consecutive"):
        ekf.step(CONFIG, state, readings)
    following = SensorReadings(tick=5, imu=dataclasses.replace(readings.imu, tick=5))
    stepped = ekf.step(CONFIG, state, following)
    assert stepped.tick == 5 and stepped.last_imu.tick == 5


def test_exact_aiding_sensors_are_refused():
    barometer = dataclasses.replace(PARAMS.barometer, altitude_noise_m=0.0)
    exact_baro = dataclasses.replace(PARAMS, barometer=barometer)
    with pytest.raises(EstimationError, match=r"barometer\.altitude_noise_m must be > 0"):
        EkfConfig(exact_baro)


updates = st.lists(
    st.sampled_from(["predict", "gps", "heading", "altitude", "sonar"]), min_size=1, max_size=30
)


@settings(max_examples=40, deadline=None)
@given(updates, st.floats(-0.3, 0.3), st.floats(0.5, 4.0))
def test_covariance_stays_symmetric_positive_definite(sequence, roll, height):
    """Any order of predictions and updates keeps P a covariance (Joseph form, reset, symmetrising)."""
    state = dataclasses.replace(some_state(np.diag(PRIOR_DIAGONAL)), attitude=quat.from_euler(roll, 0.1, 2.0),
                                position_ned_m=np.array([1.0, -2.0, -height]))
    for name in sequence:
        if name == "predict":
            state = ekf.predict(CONFIG, state, state.last_imu, DT)
        elif name == "gps":
            state = ekf.update_gps(CONFIG, state, GpsSample(0, np.array([1.5, -2.0, -height]), np.zeros(3)))
        elif name == "heading":
            state = ekf.update_heading(CONFIG, state, MagnetometerSample(0, 2.1))
        elif name == "altitude":
            state = ekf.update_altitude(CONFIG, state, BarometerSample(0, height + 0.1))
        else:
            state = ekf.update_sonar(CONFIG, state, SonarSample(0, height / math.cos(roll), True))
        np.testing.assert_array_equal(state.covariance, state.covariance.T)
        assert np.linalg.eigvalsh(state.covariance).min() > 0.0
