"""The live vehicle's GPS receiver: the fix the sensor suite delivers now, for GPS_RAW_INT.

The suite (sensors/suite.py) measures a fix every 1 / ``gps.rate_hz`` at the true c.g. position
and velocity x(t_m), and delivers it ``gps.latency_s`` later; the noise of tick m is a pure function
of the sensor seed and m. So the fix is rebuilt here from the flight's log row m and those draws
(``sensors.suite.gps_measured``): the same fix the EKF is given, bit for bit, with or without the
EKF on board, and nothing is computed at the ticks in between.

- In flight the flight's ticks count (the suite starts at the arm); before its first delivery,
  and while disarmed, the receiver reads the rest position on the boot clock's ticks.
- A GPS outage (``sim.faults.SensorOutage``) loses the fixes delivered in its window: no fix.
- A bias on x, y, u, v or w (``sim.faults.StateBias``, a GPS that reads wrong) is added to the
  state the fix is measured on, from the bias's start.
- Positions are the skids', as every position the vehicle reports (the antenna sits at the c.g.,
  ``cg_height_m`` above them).

Quality figures from the noise model: ``hdop = √2 σ_h / σ_UERE`` and ``vdop = σ_v / σ_UERE`` (the
dilutions of precision that give the model's position errors σ_h per horizontal axis and σ_v for
a user equivalent range error ``GPS_UERE_M``); with the packaged model HDOP 1.41 and VDOP 2.0, and
``SATELLITES`` satellites with a fix (the model has no constellation), 0 without one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.plant import state as st
from smoothflight.sensors import SensorParams
from smoothflight.sensors.plant_state import kinematics_from_plant
from smoothflight.sensors.suite import gps_measured
from smoothflight.sim.faults import Faults, tick_of
from smoothflight.sim.sensor_health import BIASED_SENSOR, SensorFaults

__all__ = ["GPS_UERE_M", "SATELLITES", "GpsReading", "LiveGps"]

GPS_UERE_M = 1.0
"""User equivalent range error (m, 1σ) the dilutions of precision are figured for."""
SATELLITES = 10
"""Satellites reported with a fix."""


@dataclass(frozen=True)
class GpsReading:
    """One fix as a receiver reports it; without a fix the position and velocity are NaN."""

    valid_s: float
    """Boot time (simulated) the fix is valid at."""
    fix: bool
    position_ned_m: tuple[float, float, float]
    velocity_ned_mps: tuple[float, float, float]
    hdop: float
    vdop: float
    horizontal_std_m: float
    vertical_std_m: float
    speed_std_mps: float
    satellites: int


class LiveGps:
    """The receiver of one vehicle: its GPS model, the sensors' seed and the flight's GPS faults."""

    def __init__(self, sensors: SensorParams, seed: int, gravity_m_s2: float, cg_height_m: float,
                 faults: Faults, health: SensorFaults, ts: float) -> None:
        self.sensors = sensors
        self.seed = seed
        self.gravity_m_s2 = gravity_m_s2
        self.cg_height_m = cg_height_m
        self.ts = ts
        self.decimation = sensors.decimation(sensors.gps.rate_hz)
        self.latency_ticks = sensors.gps_latency_ticks
        self._health = health
        bias = faults.bias
        offsets = () if bias is None else bias.offsets
        self._bias = tuple(
            (st.STATE_NAMES.index(name), value) for name, value in offsets if BIASED_SENSOR.get(name) == "gps"
        )
        self._bias_tick = 0 if bias is None else tick_of(bias.start_s, ts)
        gps = sensors.gps
        self._quality = (
            math.sqrt(2.0) * gps.position_noise_horizontal_m / GPS_UERE_M,
            gps.position_noise_vertical_m / GPS_UERE_M,
            math.sqrt(2.0) * gps.position_noise_horizontal_m, gps.position_noise_vertical_m,
            math.sqrt(2.0) * gps.velocity_noise_horizontal_m_s,
        )

    def measured_tick(self, now: int) -> int:
        """The tick of the last fix delivered by tick ``now`` (negative before the first)."""
        return (now - self.latency_ticks) // self.decimation * self.decimation

    def reading(self, tick: int, state: np.ndarray, valid_s: float, in_flight: bool) -> GpsReading:
        """The fix measured at ``tick`` on the plant state ``state`` (x(t_tick)); ``in_flight``: the
        flight's ticks, where its faults act."""
        if in_flight and self._health.out("gps", tick + self.latency_ticks):
            nan = (math.nan, math.nan, math.nan)
            return GpsReading(valid_s, False, nan, nan, *self._quality, 0)
        if in_flight and self._bias and tick >= self._bias_tick:
            state = state.copy()
            for j, value in self._bias:
                state[j] += value
        truth = kinematics_from_plant(state, np.zeros(st.N_STATE), self.gravity_m_s2)
        sample = gps_measured(self.sensors, self.seed, tick, truth)
        x, y, z = (float(c) for c in sample.position_ned_m)
        vx, vy, vz = (float(c) for c in sample.velocity_ned_m_s)
        skids = (x, y, z + self.cg_height_m)
        return GpsReading(valid_s, True, skids, (vx, vy, vz), *self._quality, SATELLITES)
