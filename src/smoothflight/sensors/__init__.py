"""Sensor models: IMU, GPS, magnetometer, barometer and the Descent state's sonar (§6.5).

``start_suite`` and ``sense`` run them on the IMU clock from ``TrueKinematics``; parameters come
from ``data/sensors.yaml`` through ``load_sensor_params``.
"""

from smoothflight.sensors.kinematics import TrueKinematics
from smoothflight.sensors.params import ParameterFileError, SensorParams, load_sensor_params
from smoothflight.sensors.suite import SensorReadings, SensorSuiteState, sense, start_suite

__all__ = [
    "ParameterFileError",
    "SensorParams",
    "SensorReadings",
    "SensorSuiteState",
    "TrueKinematics",
    "load_sensor_params",
    "sense",
    "start_suite",
]
