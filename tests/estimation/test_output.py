"""x̂ in the plant's state order, and the sonar height for the Descent state (§6.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.estimation import quaternion as quat
from smoothflight.estimation.ekf import EkfConfig
from smoothflight.estimation.initialise import initialise_from
from smoothflight.estimation.output import estimate_as_plant_state, sonar_height
from smoothflight.plant import state as st
from smoothflight.sensors.kinematics import rotation_from_euler
from smoothflight.sensors.models import ImuSample, SonarSample
from smoothflight.sensors.params import load_sensor_params

CONFIG = EkfConfig(load_sensor_params())
EULER = (0.1, -0.2, 2.5)


def estimate():
    imu = ImuSample(3, np.array([0.2, -0.1, 0.05]), np.array([0.0, 0.0, -9.81]),
                    np.array([0.004, -0.002, 0.001]), np.array([0.0, 0.0, -0.1962]))
    return initialise_from(
        CONFIG, imu, np.array([5.0, 6.0, -7.0]), np.array([2.0, -1.0, 0.5]), quat.from_euler(*EULER),
        np.array([0.01, 0.02, -0.03]), np.zeros(3), np.eye(15),
    )


def test_fields_in_plant_order_and_passthrough_kept():
    truth = np.arange(st.N_STATE, dtype=float) + 100.0
    truth[st.PSI] = 2.4
    out = estimate_as_plant_state(estimate(), truth)
    expected_body = rotation_from_euler(*EULER).T @ np.array([2.0, -1.0, 0.5])
    np.testing.assert_allclose(out[[st.U, st.V, st.W]], expected_body, atol=1e-12)
    np.testing.assert_allclose(out[[st.P, st.Q, st.R]], [0.19, -0.12, 0.08], atol=1e-12)
    np.testing.assert_allclose(out[[st.PHI, st.THETA, st.PSI]], EULER, atol=1e-12)
    np.testing.assert_allclose(out[[st.X, st.Y, st.Z]], [5.0, 6.0, -7.0])
    for index in (st.A1, st.B1, st.OMEGA, st.OMEGA_I, st.FUEL):
        assert out[index] == truth[index]
    assert truth[st.U] == 100.0, "the passed state is not modified"


@pytest.mark.parametrize("turns", [-2, 0, 3])
def test_heading_joins_the_unwrapped_branch(turns):
    truth = np.zeros(st.N_STATE)
    truth[st.PSI] = 2.45 + 2 * math.pi * turns
    out = estimate_as_plant_state(estimate(), truth)
    assert out[st.PSI] == pytest.approx(2.5 + 2 * math.pi * turns)


def test_sonar_height_only_in_range():
    slant = 2.0
    height = sonar_height(estimate(), SonarSample(3, slant, True))
    assert height == pytest.approx(slant * math.cos(EULER[0]) * math.cos(EULER[1]))
    assert sonar_height(estimate(), SonarSample(3, 5.0, False)) is None
    assert sonar_height(estimate(), None) is None
