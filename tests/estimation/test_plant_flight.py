"""The filter on the real X-Cell plant (without the simulator): open loop from
the trimmed hover, with a lateral-cyclic doublet that rolls the vehicle and sets it drifting,
the sensors reading the plant's state and state derivative."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from smoothflight.estimation import quaternion as quat
from smoothflight.estimation.consistency import error_state, nees
from smoothflight.estimation.ekf import EkfConfig, step
from smoothflight.estimation.initialise import initialise_from
from smoothflight.plant import dynamics, integrate
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.trim import trim
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.plant_state import kinematics_from_plant
from smoothflight.sensors.suite import sense, start_suite

from .flying import PRIOR_STD

RUNS = 4
TICKS = 500
SUBSTEPS = 10
DOUBLET = 0.05
"""Lateral cyclic step (normalised), +0.05 for 0.5 s at t = 2 s, then −0.05 for 0.5 s."""


def fly_plant(seed: int, hover, plant, sensors, config):
    gravity = float(plant[prm.GRAVITY])
    wind = np.zeros(3)
    x = hover.state.copy()
    suite = start_suite(sensors, seed)
    xdot, _ = dynamics.evaluate(x, hover.controls, wind, plant)
    truth = kinematics_from_plant(x, xdot, gravity)
    before = suite
    suite, readings = sense(sensors, suite, truth)
    offset = PRIOR_STD * np.random.default_rng(seed).standard_normal(15)
    estimate = initialise_from(
        config, readings.imu, truth.position_ned_m - offset[:3], truth.velocity_ned_m_s - offset[3:6],
        quat.multiply(quat.from_euler(*truth.euler_rad), quat.exp_map(-offset[6:9])),
        before.gyro_bias_rad_s - offset[9:12], before.accel_bias_m_s2 - offset[12:], np.diag(PRIOR_STD**2),
    )
    dt = sensors.imu.period_s
    errors, scores, rolls = [], [], []
    for k in range(1, TICKS + 1):
        controls = hover.controls.copy()
        t = k * dt
        if 2.0 <= t < 2.5:
            controls[st.LAT] += DOUBLET
        elif 2.5 <= t < 3.0:
            controls[st.LAT] -= DOUBLET
        x, _ = integrate.step(x, controls, wind, dt, SUBSTEPS, plant)
        xdot, _ = dynamics.evaluate(x, controls, wind, plant)
        truth = kinematics_from_plant(x, xdot, gravity)
        before = suite
        suite, readings = sense(sensors, suite, truth)
        estimate = step(config, estimate, readings)
        error = error_state(estimate, truth, before)
        errors.append(error)
        scores.append(nees(estimate, error))
        rolls.append(x[st.PHI])
    return np.array(errors), np.array(scores), np.array(rolls)


@pytest.fixture(scope="module")
def flights():
    plant = prm.to_array(prm.load_params())
    sensors = load_sensor_params()
    config = EkfConfig(sensors, gravity_m_s2=float(plant[prm.GRAVITY]))
    hover = trim(0.0, plant)
    return [fly_plant(seed, hover, plant, sensors, config) for seed in range(RUNS)]


def test_the_doublet_really_moves_the_vehicle(flights):
    _, _, rolls = flights[0]
    assert np.ptp(rolls) > math.radians(3.0)


def test_filter_tracks_the_plant(flights):
    for errors, _, _ in flights:
        assert np.sqrt((errors[50:, 0:3] ** 2).sum(axis=1).mean()) < 0.6
        assert np.sqrt((errors[50:, 3:6] ** 2).sum(axis=1).mean()) < 0.15
        assert math.degrees(np.sqrt((errors[50:, 6:9] ** 2).sum(axis=1).mean())) < 1.5


def test_filter_is_consistent_on_the_plant(flights):
    average = np.mean([scores for _, scores, _ in flights], axis=0)
    low, high = chi2.ppf([0.025, 0.975], RUNS * 15) / RUNS
    assert np.mean((average > low) & (average < high)) >= 0.8
    assert abs(average.mean() / 15 - 1.0) < 0.25
