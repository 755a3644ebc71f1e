"""The sensor suite on one clock: every call is one IMU tick; slower sensors report on their own
decimated ticks and the GPS after its latency. Seeded and replayable.

The noise of tick k is a pure function of (seed, k): a Philox generator keyed by the seed and
counted by the tick, so any tick can be reproduced from the state before it and the sensors'
streams do not depend on which of them happened to report.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.errors import SmoothflightError
from smoothflight.sensors.kinematics import TrueKinematics, increments
from smoothflight.sensors.models import (
    BarometerSample,
    GpsSample,
    ImuSample,
    MagnetometerSample,
    SonarSample,
    measure_altitude,
    measure_gps,
    measure_heading,
    measure_imu,
    measure_sonar,
)
from smoothflight.sensors.params import SensorParams

TICK_STREAM = 0
"""Philox key word for per-tick noise."""
TURN_ON_STREAM = 1
"""Philox key word for the run's turn-on biases."""

GYRO_NOISE = slice(0, 3)
GYRO_WALK = slice(3, 6)
ACCEL_NOISE = slice(6, 9)
ACCEL_WALK = slice(9, 12)
GPS_NOISE = slice(12, 18)
MAG_NOISE = 18
BARO_NOISE = 19
SONAR_NOISE = 20
DRAWS_PER_TICK = 21
SEED_LIMIT = 2**64
"""Seeds are one unsigned 64-bit Philox key word."""


class SensorError(SmoothflightError):
    """A request the sensor suite cannot serve (one line, names the rule)."""


@dataclass(frozen=True)
class SensorReadings:
    """What the sensors deliver at one IMU tick; a sensor that did not report is ``None``."""

    tick: int
    imu: ImuSample
    gps: GpsSample | None = None
    magnetometer: MagnetometerSample | None = None
    barometer: BarometerSample | None = None
    sonar: SonarSample | None = None


@dataclass(frozen=True)
class SensorSuiteState:
    """The suite between ticks: the next tick, the true biases now, GPS fixes still in flight, and
    the truth of the last tick (the start of the IMU's next integration interval; None before the
    first tick)."""

    seed: int
    tick: int
    gyro_bias_rad_s: np.ndarray
    accel_bias_m_s2: np.ndarray
    gps_pending: tuple[GpsSample, ...] = ()
    previous: TrueKinematics | None = None


def standard_normals(seed: int, stream: int, counter: int, count: int) -> np.ndarray:
    """``count`` N(0, 1) draws that depend only on (seed, stream, counter)."""
    key = np.array([seed, stream], dtype=np.uint64)
    generator = np.random.Generator(np.random.Philox(key=key, counter=counter))
    return generator.standard_normal(count)


def start_suite(params: SensorParams, seed: int) -> SensorSuiteState:
    """Tick 0 with this run's turn-on biases drawn from N(0, σ²) per axis."""
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < SEED_LIMIT:
        raise SensorError(f"sensor seed must be an integer in [0, 2**64), got {seed!r}")
    draws = standard_normals(seed, TURN_ON_STREAM, 0, 6)
    return SensorSuiteState(
        seed=seed,
        tick=0,
        gyro_bias_rad_s=params.imu.gyro_bias_turn_on_rad_s * draws[:3],
        accel_bias_m_s2=params.imu.accel_bias_turn_on_m_s2 * draws[3:],
    )


def gps_measured(params: SensorParams, seed: int, tick: int, truth: TrueKinematics) -> GpsSample:
    """The fix :func:`sense` measures at GPS tick ``tick`` from ``truth``: the same draws, without the
    suite's state (a reader of the GPS alone, as the live vehicle's link, need not run the suite)."""
    draws = standard_normals(seed, TICK_STREAM, tick, DRAWS_PER_TICK)
    return measure_gps(params.gps, truth, draws[GPS_NOISE], tick)


def sense(params: SensorParams, state: SensorSuiteState, truth: TrueKinematics,
          ground_z_m: float = 0.0) -> tuple[SensorSuiteState, SensorReadings]:
    """Sample every sensor due at ``state.tick`` from ``truth`` (the truth at t = tick / f_imu).

    The IMU's increments run from the previous tick's truth to this one; at the first tick, with
    no earlier truth, they are the instantaneous rate and specific force held over Δt. Biases then
    take one random-walk step, b ← b + K √Δt n, for the next tick. ``ground_z_m`` is the NED z of
    the flat ground under the sonar.
    """
    k = state.tick
    draws = standard_normals(state.seed, TICK_STREAM, k, DRAWS_PER_TICK)
    dt = params.imu.period_s
    if state.previous is None:
        delta_angle, delta_velocity = dt * truth.body_rate_rad_s, dt * truth.specific_force_body_m_s2
    else:
        delta_angle, delta_velocity = increments(state.previous, truth, dt)
    imu = measure_imu(params.imu, truth, delta_angle, delta_velocity, state.gyro_bias_rad_s,
                      state.accel_bias_m_s2, draws[GYRO_NOISE], draws[ACCEL_NOISE], k)

    def due(rate_hz: float) -> bool:
        return k % params.decimation(rate_hz) == 0

    pending = state.gps_pending
    if due(params.gps.rate_hz):
        pending = (*pending, measure_gps(params.gps, truth, draws[GPS_NOISE], k))
    latency = params.gps_latency_ticks
    delivered = [fix for fix in pending if fix.tick_measured + latency <= k]
    pending = tuple(fix for fix in pending if fix.tick_measured + latency > k)
    readings = SensorReadings(
        tick=k,
        imu=imu,
        gps=delivered[-1] if delivered else None,
        magnetometer=measure_heading(params.magnetometer, truth, draws[MAG_NOISE], k)
        if due(params.magnetometer.rate_hz) else None,
        barometer=measure_altitude(params.barometer, truth, draws[BARO_NOISE], k)
        if due(params.barometer.rate_hz) else None,
        sonar=measure_sonar(params.sonar, truth, ground_z_m, draws[SONAR_NOISE], k)
        if due(params.sonar.rate_hz) else None,
    )
    root_dt = math.sqrt(dt)
    next_state = SensorSuiteState(
        seed=state.seed,
        tick=k + 1,
        gyro_bias_rad_s=state.gyro_bias_rad_s + params.imu.gyro_bias_walk_rad_s_per_rts * root_dt
        * draws[GYRO_WALK],
        accel_bias_m_s2=state.accel_bias_m_s2 + params.imu.accel_bias_walk_m_s2_per_rts * root_dt
        * draws[ACCEL_WALK],
        gps_pending=pending,
        previous=truth,
    )
    return next_state, readings
