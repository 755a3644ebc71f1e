"""One reading of each sensor from the true kinematics, a bias and unit-normal noise (pure maths).

Noise arrives as standard-normal draws so the caller owns the random stream; each model scales
its draws by the standard deviation its parameters give.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.angles import wrap_pi
from smoothflight.sensors.kinematics import TrueKinematics
from smoothflight.sensors.params import (
    BarometerParams,
    GpsParams,
    ImuParams,
    MagnetometerParams,
    SonarParams,
)


@dataclass(frozen=True)
class ImuSample:
    """Body rate ω_m = ω + b_g + n_g (rad/s) and specific force f_m = f + b_a + n_a (m/s²) at the
    tick, and the increments over the IMU period ending there, as an IMU's delta outputs:
    Δθ_m = Δθ + (b_g + n_g) Δt (rad) and Δv_m = Δv + (b_a + n_a) Δt (m/s), with the same noise."""

    tick: int
    gyro_rad_s: np.ndarray
    accel_m_s2: np.ndarray
    delta_angle_rad: np.ndarray
    delta_velocity_m_s: np.ndarray


@dataclass(frozen=True)
class GpsSample:
    """NED position and velocity valid at ``tick_measured``, delivered ``latency`` ticks later."""

    tick_measured: int
    position_ned_m: np.ndarray
    velocity_ned_m_s: np.ndarray


@dataclass(frozen=True)
class MagnetometerSample:
    tick: int
    heading_rad: float


@dataclass(frozen=True)
class BarometerSample:
    tick: int
    altitude_m: float


@dataclass(frozen=True)
class SonarSample:
    """Slant range along body z; out of its limits a sonar reports its maximum and ``in_range`` False."""

    tick: int
    range_m: float
    in_range: bool


def measure_imu(params: ImuParams, truth: TrueKinematics, delta_angle_rad: np.ndarray,
                delta_velocity_m_s: np.ndarray, gyro_bias_rad_s: np.ndarray, accel_bias_m_s2: np.ndarray,
                gyro_draw: np.ndarray, accel_draw: np.ndarray, tick: int) -> ImuSample:
    """Strapdown IMU at the c.g.: true body rate and specific force plus bias plus white noise, and
    the true increments (``sensors.kinematics.increments``) plus that bias and noise over Δt."""
    gyro_error = gyro_bias_rad_s + params.gyro_noise_std_rad_s * gyro_draw
    accel_error = accel_bias_m_s2 + params.accel_noise_std_m_s2 * accel_draw
    dt = params.period_s
    return ImuSample(tick, truth.body_rate_rad_s + gyro_error, truth.specific_force_body_m_s2 + accel_error,
                     delta_angle_rad + dt * gyro_error, delta_velocity_m_s + dt * accel_error)


def measure_gps(params: GpsParams, truth: TrueKinematics, draw: np.ndarray, tick: int) -> GpsSample:
    """Position and velocity with independent horizontal/vertical white noise; ``draw`` has 6 values."""
    position_std = np.array([params.position_noise_horizontal_m] * 2 + [params.position_noise_vertical_m])
    velocity_std = np.array(
        [params.velocity_noise_horizontal_m_s] * 2 + [params.velocity_noise_vertical_m_s]
    )
    return GpsSample(
        tick,
        truth.position_ned_m + position_std * draw[:3],
        truth.velocity_ned_m_s + velocity_std * draw[3:6],
    )


def measure_heading(params: MagnetometerParams, truth: TrueKinematics, draw: float,
                    tick: int) -> MagnetometerSample:
    """ψ_m = wrap(ψ + n_ψ)."""
    return MagnetometerSample(tick, wrap_pi(truth.euler_rad[2] + params.heading_noise_rad * draw))


def measure_altitude(params: BarometerParams, truth: TrueKinematics, draw: float,
                     tick: int) -> BarometerSample:
    """h_baro = −z + n_h: altitude above the home datum (z = 0)."""
    return BarometerSample(tick, -truth.position_ned_m[2] + params.altitude_noise_m * draw)


def sonar_true_range(truth: TrueKinematics, ground_z_m: float) -> tuple[float, float]:
    """(slant range along body z to flat ground at z = ``ground_z_m``, cos φ cos θ)."""
    phi, theta = truth.euler_rad[0], truth.euler_rad[1]
    cos_tilt = math.cos(phi) * math.cos(theta)
    height = ground_z_m - truth.position_ned_m[2]
    return height / cos_tilt, cos_tilt


def measure_sonar(params: SonarParams, truth: TrueKinematics, ground_z_m: float, draw: float,
                  tick: int) -> SonarSample:
    """r = h / (cos φ cos θ) + n_r while the beam can see the ground within its range limits."""
    slant, cos_tilt = sonar_true_range(truth, ground_z_m)
    reading = slant + params.range_noise_m * draw
    sees_ground = cos_tilt >= math.cos(params.max_tilt_rad)
    if sees_ground and params.range_min_m <= reading <= params.range_max_m:
        return SonarSample(tick, reading, True)
    return SonarSample(tick, params.range_max_m, False)
