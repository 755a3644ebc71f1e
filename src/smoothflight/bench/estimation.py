"""Cost of the estimator per IMU tick: one EKF ``step`` (prediction plus whatever
aiding sensors reported that tick), and the sensor suite's ``sense`` beside it.

The readings come from a 3 m hover on the closed-form trajectory, so the sonar is in range and
every update type is in the sample; the readings are made before the filter is timed.
"""

from __future__ import annotations

import statistics
import time

from smoothflight.estimation.ekf import EkfConfig, step
from smoothflight.estimation.initialise import initialise_at_rest
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.suite import sense, start_suite
from smoothflight.sensors.trajectories import at_rest

TICKS = 5_000
REST_TICKS = 100
SEED = 1


def measure() -> dict[str, float]:
    """ekf_step_us_median, ekf_step_us_p99, sensors_sense_us_median (µs per IMU tick)."""
    params = load_sensor_params()
    config = EkfConfig(params)
    hover = at_rest((0.0, 0.0, -3.0))
    suite = start_suite(params, SEED)
    clock = time.perf_counter_ns
    readings, sense_us = [], []
    for k in range(REST_TICKS + TICKS):
        truth = hover.at(k * params.imu.period_s)
        t0 = clock()
        suite, reading = sense(params, suite, truth)
        sense_us.append((clock() - t0) / 1000.0)
        readings.append(reading)
    estimate = initialise_at_rest(config, readings[:REST_TICKS])
    step_us = []
    for reading in readings[REST_TICKS:]:
        t0 = clock()
        estimate = step(config, estimate, reading)
        step_us.append((clock() - t0) / 1000.0)
    step_us.sort()
    return {
        "ekf_step_us_median": statistics.median(step_us),
        "ekf_step_us_p99": step_us[int(0.99 * (len(step_us) - 1))],
        "sensors_sense_us_median": statistics.median(sense_us),
    }
