"""Each sensor's statistics, rate and latency against its parameters; seeded determinism.

Tolerances: a sample standard deviation from n normal values has a relative standard error of
1/√(2n); the tests allow five of those, so a correct model fails about once in 10⁶ runs (and the
seeds are fixed, so never).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from smoothflight.sensors.kinematics import increments
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.suite import SensorError, gps_measured, sense, start_suite
from smoothflight.sensors.trajectories import Helix, at_rest, climbing_circle, level_turn

PARAMS = load_sensor_params()
DT = PARAMS.imu.period_s


def quiet(**changes):
    """The packaged parameters with some sections replaced field by field."""
    sections = {}
    for name, values in changes.items():
        sections[name] = dataclasses.replace(getattr(PARAMS, name), **values)
    return dataclasses.replace(PARAMS, **sections)


def no_imu_bias(params):
    return dataclasses.replace(params, imu=dataclasses.replace(
        params.imu, gyro_bias_turn_on_rad_s=0.0, gyro_bias_walk_rad_s_per_rts=0.0,
        accel_bias_turn_on_m_s2=0.0, accel_bias_walk_m_s2_per_rts=0.0))


def record(params, helix, ticks, seed=3, start=None):
    state = start if start is not None else start_suite(params, seed)
    states, readings = [], []
    for k in range(ticks):
        states.append(state)
        state, reading = sense(params, state, helix.at(k * DT))
        readings.append(reading)
    return states, readings


def within_std(samples, expected, count=None):
    n = samples.size if count is None else count
    return abs(np.std(samples) / expected - 1.0) < 5.0 / math.sqrt(2 * n)


def test_imu_white_noise_std_and_zero_mean():
    params = no_imu_bias(PARAMS)
    helix = level_turn(5.0, 0.25, 10.0)
    _, readings = record(params, helix, 3000)
    truth = [helix.at(r.tick * DT) for r in readings]
    pairs = list(zip(readings, truth, strict=True))
    gyro_error = np.array([r.imu.gyro_rad_s - t.body_rate_rad_s for r, t in pairs])
    accel_error = np.array([r.imu.accel_m_s2 - t.specific_force_body_m_s2 for r, t in pairs])
    imu = params.imu
    for error, std in ((gyro_error, imu.gyro_noise_std_rad_s), (accel_error, imu.accel_noise_std_m_s2)):
        for axis in range(3):
            assert within_std(error[:, axis], std)
            assert abs(error[:, axis].mean()) < 5 * std / math.sqrt(error.shape[0])
    assert abs(np.corrcoef(gyro_error[1:, 0], gyro_error[:-1, 0])[0, 1]) < 5 / math.sqrt(3000)


def test_imu_increments_carry_the_samples_bias_and_noise_over_the_interval():
    """Δθ_m = Δθ + (b_g + n_g) Δt and Δv_m = Δv + (b_a + n_a) Δt from the truths of the two ticks;
    the first tick, with no earlier truth, holds its rate and specific force over Δt."""
    helix = climbing_circle(4.0, 2.5, 1.0, 5.0, -0.1)
    states, readings = record(PARAMS, helix, 40)
    first = readings[0].imu
    np.testing.assert_allclose(first.delta_angle_rad, DT * first.gyro_rad_s, rtol=1e-14, atol=0)
    np.testing.assert_allclose(first.delta_velocity_m_s, DT * first.accel_m_s2, rtol=1e-14, atol=0)
    for k in (1, 17, 39):
        imu, state = readings[k].imu, states[k]
        truth, previous = helix.at(k * DT), helix.at((k - 1) * DT)
        delta_angle, delta_velocity = increments(previous, truth, DT)
        np.testing.assert_allclose(imu.delta_angle_rad - delta_angle,
                                   DT * (imu.gyro_rad_s - truth.body_rate_rad_s), atol=1e-15)
        np.testing.assert_allclose(imu.delta_velocity_m_s - delta_velocity,
                                   DT * (imu.accel_m_s2 - truth.specific_force_body_m_s2), atol=1e-14)
        noise = imu.gyro_rad_s - truth.body_rate_rad_s - state.gyro_bias_rad_s
        assert np.all(np.abs(noise) < 6 * PARAMS.imu.gyro_noise_std_rad_s) and np.any(noise != 0.0)


def test_turn_on_bias_spread_over_seeds():
    biases = np.array([start_suite(PARAMS, seed).gyro_bias_rad_s for seed in range(400)])
    accel = np.array([start_suite(PARAMS, seed).accel_bias_m_s2 for seed in range(400)])
    assert within_std(biases, PARAMS.imu.gyro_bias_turn_on_rad_s)
    assert within_std(accel, PARAMS.imu.accel_bias_turn_on_m_s2)


def test_bias_random_walk_increments():
    params = quiet(imu={"gyro_noise_density_rad_s_per_rthz": 0.0, "accel_noise_density_m_s2_per_rthz": 0.0})
    helix = at_rest()
    states, readings = record(params, helix, 3000)
    gyro_bias = np.array([s.gyro_bias_rad_s for s in states])
    accel_bias = np.array([s.accel_bias_m_s2 for s in states])
    for bias, walk in ((gyro_bias, params.imu.gyro_bias_walk_rad_s_per_rts),
                       (accel_bias, params.imu.accel_bias_walk_m_s2_per_rts)):
        increments = np.diff(bias, axis=0)
        assert within_std(increments, walk * math.sqrt(DT))
        lag = np.corrcoef(increments[1:, 0], increments[:-1, 0])[0, 1]
        assert abs(lag) < 5 / math.sqrt(increments.shape[0])
    # with no white noise the gyro reads exactly the true rate plus the bias of its tick
    np.testing.assert_array_equal(readings[100].imu.gyro_rad_s, gyro_bias[100])


def test_each_sensor_reports_at_its_rate():
    _, readings = record(PARAMS, at_rest(), 500)
    seconds = 500 * DT
    counts = {
        "gps": sum(r.gps is not None for r in readings),
        "magnetometer": sum(r.magnetometer is not None for r in readings),
        "barometer": sum(r.barometer is not None for r in readings),
        "sonar": sum(r.sonar is not None for r in readings),
    }
    latency_ticks = round(PARAMS.gps.latency_s / DT)
    assert counts["gps"] == math.ceil((500 - latency_ticks) / PARAMS.decimation(PARAMS.gps.rate_hz))
    assert counts["magnetometer"] == seconds * PARAMS.magnetometer.rate_hz
    assert counts["barometer"] == seconds * PARAMS.barometer.rate_hz
    assert counts["sonar"] == seconds * PARAMS.sonar.rate_hz
    assert all(r.imu.tick == r.tick for r in readings)


def test_gps_latency_and_time_of_validity():
    params = quiet(gps={"position_noise_horizontal_m": 0.0, "position_noise_vertical_m": 0.0,
                        "velocity_noise_horizontal_m_s": 0.0, "velocity_noise_vertical_m_s": 0.0})
    helix = level_turn(5.0, 0.25, 10.0)
    _, readings = record(params, helix, 200)
    fixes = [(r.tick, r.gps) for r in readings if r.gps is not None]
    assert fixes[0][0] == round(0.1 / DT)
    for delivered, fix in fixes:
        assert (delivered - fix.tick_measured) * DT == pytest.approx(params.gps.latency_s)
        truth = helix.at(fix.tick_measured * DT)
        np.testing.assert_allclose(fix.position_ned_m, truth.position_ned_m, atol=1e-12)
        np.testing.assert_allclose(fix.velocity_ned_m_s, truth.velocity_ned_m_s, atol=1e-12)
        assert np.linalg.norm(fix.position_ned_m - helix.at(delivered * DT).position_ned_m) > 0.4


def test_gps_noise_std():
    helix = Helix(horizontal_speed_m_s=2.0, heading_rad=0.4)
    _, readings = record(PARAMS, helix, 8000)
    errors = np.array([
        np.concatenate([r.gps.position_ned_m, r.gps.velocity_ned_m_s])
        - np.concatenate([helix.at(r.gps.tick_measured * DT).position_ned_m,
                          helix.at(r.gps.tick_measured * DT).velocity_ned_m_s])
        for r in readings if r.gps is not None
    ])
    gps = PARAMS.gps
    expected = [gps.position_noise_horizontal_m] * 2 + [gps.position_noise_vertical_m] + [
        gps.velocity_noise_horizontal_m_s] * 2 + [gps.velocity_noise_vertical_m_s]
    for column, std in enumerate(expected):
        assert within_std(errors[:, column], std)


def test_magnetometer_heading_noise_and_wrap():
    helix = at_rest(heading_rad=math.pi - 0.01)
    _, readings = record(PARAMS, helix, 4000)
    headings = np.array([r.magnetometer.heading_rad for r in readings if r.magnetometer is not None])
    assert np.all((headings >= -math.pi) & (headings < math.pi))
    assert np.any(headings < 0)
    error = (headings - helix.heading_rad + math.pi) % (2 * math.pi) - math.pi
    assert within_std(error, PARAMS.magnetometer.heading_noise_rad)


def test_barometer_altitude_is_minus_z():
    helix = at_rest((0.0, 0.0, -12.0))
    _, readings = record(PARAMS, helix, 3000)
    altitudes = np.array([r.barometer.altitude_m for r in readings if r.barometer is not None])
    assert abs(altitudes.mean() - 12.0) < 5 * PARAMS.barometer.altitude_noise_m / math.sqrt(altitudes.size)
    assert within_std(altitudes, PARAMS.barometer.altitude_noise_m)


def test_sonar_noise_in_range():
    helix = at_rest((0.0, 0.0, -2.0))
    _, readings = record(PARAMS, helix, 4000)
    ranges = np.array([r.sonar.range_m for r in readings if r.sonar is not None])
    assert all(r.sonar.in_range for r in readings if r.sonar is not None)
    assert within_std(ranges - 2.0, PARAMS.sonar.range_noise_m)


def test_same_seed_same_readings_and_replay_from_any_tick():
    helix = level_turn(5.0, 0.25, 10.0)
    states, first = record(PARAMS, helix, 60, seed=11)
    _, second = record(PARAMS, helix, 60, seed=11)
    _, other = record(PARAMS, helix, 60, seed=12)
    for a, b in zip(first, second, strict=True):
        np.testing.assert_array_equal(a.imu.gyro_rad_s, b.imu.gyro_rad_s)
        assert (a.gps is None) == (b.gps is None)
        if a.gps is not None:
            np.testing.assert_array_equal(a.gps.position_ned_m, b.gps.position_ned_m)
        assert a.magnetometer == b.magnetometer and a.barometer == b.barometer and a.sonar == b.sonar
    assert not np.array_equal(first[5].imu.accel_m_s2, other[5].imu.accel_m_s2)
    _, replayed = sense(PARAMS, states[37], helix.at(37 * DT))
    np.testing.assert_array_equal(replayed.imu.accel_m_s2, first[37].imu.accel_m_s2)


@pytest.mark.parametrize("seed", [-1, 2**64, 1.5, True])
def test_bad_seed_is_refused(seed):
    with pytest.raises(SensorError, match="seed must be an integer"):
        start_suite(PARAMS, seed)


def test_gps_measured_is_the_fix_sense_delivers():
    helix = level_turn(5.0, 0.25, 10.0)
    _, readings = record(PARAMS, helix, 200)
    fixes = [r.gps for r in readings if r.gps is not None]
    # Measured at ticks 0, 10, ... 190, each delivered 5 ticks later.
    assert len(fixes) == 200 // PARAMS.decimation(PARAMS.gps.rate_hz)
    for fix in fixes:
        again = gps_measured(PARAMS, 3, fix.tick_measured, helix.at(fix.tick_measured * DT))
        assert np.array_equal(again.position_ned_m, fix.position_ned_m)
        assert np.array_equal(again.velocity_ned_m_s, fix.velocity_ned_m_s)
