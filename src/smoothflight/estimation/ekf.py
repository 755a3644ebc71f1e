"""The Kalman filter of Fig. 2 [21]: an error-state (multiplicative) extended Kalman filter.

Nominal state x̂ = (p, v, q, b_g, b_a): NED position and velocity, the body → NED attitude
quaternion, gyro and accelerometer biases. The filter's 15 error states are
δx = (δp, δv, δθ, δb_g, δb_a) with the true attitude q = q̂ ⊗ Exp(δθ): δθ is a small rotation in
body axes (Solà 2017, "local" error), so the covariance never meets the quaternion's unit-norm
constraint. The IMU's delta-angle and delta-velocity drive the prediction once per IMU tick;
GPS, magnetometer, barometer and sonar correct it at their own rates. Every function is pure: it
takes an ``EstimatorState`` and returns a new one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from smoothflight.angles import wrap_pi
from smoothflight.errors import SmoothflightError
from smoothflight.estimation import quaternion as quat
from smoothflight.sensors.models import (
    BarometerSample,
    GpsSample,
    ImuSample,
    MagnetometerSample,
    SonarSample,
)
from smoothflight.sensors.params import SensorParams
from smoothflight.sensors.suite import SensorReadings

POSITION = slice(0, 3)
VELOCITY = slice(3, 6)
ATTITUDE = slice(6, 9)
GYRO_BIAS = slice(9, 12)
ACCEL_BIAS = slice(12, 15)
ERROR_STATES = 15
IDENTITY_3 = np.eye(3)
IDENTITY_15 = np.eye(ERROR_STATES)
GRAVITY_AXIS = np.array([0.0, 0.0, 1.0])


class EstimationError(SmoothflightError):
    """The estimator was asked for something its inputs cannot support (one line, names the rule)."""


@dataclass(frozen=True)
class EkfConfig:
    """What the filter assumes: the sensors' datasheet (the same ``SensorParams`` the simulator's
    sensors use), gravity (must equal the plant's), the ground under the sonar, how still "at
    rest" is."""

    sensors: SensorParams
    gravity_m_s2: float = 9.81
    ground_z_m: float = 0.0
    rest_velocity_std_m_s: float = 0.01

    def __post_init__(self) -> None:
        sensors = self.sensors
        aiding = {
            "gps.position_noise_horizontal_m": sensors.gps.position_noise_horizontal_m,
            "gps.position_noise_vertical_m": sensors.gps.position_noise_vertical_m,
            "gps.velocity_noise_horizontal_m_s": sensors.gps.velocity_noise_horizontal_m_s,
            "gps.velocity_noise_vertical_m_s": sensors.gps.velocity_noise_vertical_m_s,
            "magnetometer.heading_noise_rad": sensors.magnetometer.heading_noise_rad,
            "barometer.altitude_noise_m": sensors.barometer.altitude_noise_m,
            "sonar.range_noise_m": sensors.sonar.range_noise_m,
            "rest_velocity_std_m_s": self.rest_velocity_std_m_s,
        }
        for name, value in aiding.items():
            if not value > 0:
                raise EstimationError(f"{name} must be > 0 for the filter (a measurement cannot be exact)")

    @property
    def history_ticks(self) -> int:
        """Length of the (p, v) history the delayed GPS fixes are compared against."""
        return self.sensors.gps_latency_ticks + 1


@dataclass(frozen=True)
class EstimatorState:
    """x̂ and P at IMU tick ``tick``, the IMU sample of that tick (its rate gives the body rates),
    and the recent estimates (p̂, v̂) as rows ``tick % history_ticks`` of ``history``."""

    tick: int
    position_ned_m: np.ndarray
    velocity_ned_m_s: np.ndarray
    attitude: np.ndarray
    gyro_bias_rad_s: np.ndarray
    accel_bias_m_s2: np.ndarray
    covariance: np.ndarray
    last_imu: ImuSample
    history: np.ndarray

    @property
    def rotation(self) -> np.ndarray:
        return quat.rotation(self.attitude)

    @property
    def euler_rad(self) -> np.ndarray:
        return quat.to_euler(self.attitude)

    @property
    def body_rate_rad_s(self) -> np.ndarray:
        """ω̂ = ω_m − b̂_g of the latest gyro sample: rates are measured, not filter states."""
        return self.last_imu.gyro_rad_s - self.gyro_bias_rad_s

    @property
    def body_velocity_m_s(self) -> np.ndarray:
        """(û, v̂, ŵ) = R̂ᵀ v̂."""
        return self.rotation.T @ self.velocity_ned_m_s


def right_jacobian(rotation_vector: np.ndarray) -> np.ndarray:
    """J_r(φ) ≈ I − ½[φ]× + ⅙[φ]×²: Exp(φ + δφ) ≈ Exp(φ) Exp(J_r(φ) δφ) for the small φ = Δθ."""
    cross = quat.skew(rotation_vector)
    return IDENTITY_3 - 0.5 * cross + cross @ cross / 6.0


def error_transition(rotation: np.ndarray, full_step: np.ndarray, delta_velocity: np.ndarray,
                     delta_angle: np.ndarray, dt_s: float) -> np.ndarray:
    """F = ∂δx⁺/∂δx of the discrete propagation in ``predict`` (first order in δx), with
    R = R(q̂) at the interval's start, R_Δ = R(Exp(Δθ)) = ``full_step`` and the bias-corrected
    increments Δv, Δθ:

    δp⁺ = δp + δv dt − ½ dt R [Δv]× δθ − ½ dt² R δb_a
    δv⁺ = δv − R [Δv]× δθ − dt R δb_a
    δθ⁺ = R_Δᵀ δθ − J_r(Δθ) dt δb_g,  δb⁺ = δb,
    with the right Jacobian of SO(3) to second order, J_r(φ) = I − ½[φ]× + ⅙[φ]×².
    """
    tilt = -rotation @ quat.skew(delta_velocity)
    transition = IDENTITY_15.copy()
    transition[POSITION, VELOCITY] = dt_s * IDENTITY_3
    transition[POSITION, ATTITUDE] = 0.5 * dt_s * tilt
    transition[POSITION, ACCEL_BIAS] = -0.5 * dt_s**2 * rotation
    transition[VELOCITY, ATTITUDE] = tilt
    transition[VELOCITY, ACCEL_BIAS] = -dt_s * rotation
    transition[ATTITUDE, ATTITUDE] = full_step.T
    transition[ATTITUDE, GYRO_BIAS] = -dt_s * right_jacobian(delta_angle)
    return transition


def predict(config: EkfConfig, state: EstimatorState, imu: ImuSample, dt_s: float) -> EstimatorState:
    """Strapdown propagation over the IMU interval that ends at ``imu.tick``, from its delta outputs
    (coning and sculling are the IMU's, so the increments hold whatever rotation happened between):

    Δθ = Δθ_m − b̂_g dt,  Δv = Δv_m − b̂_a dt,  Δv_n = R(q̂) Δv + (0, 0, g) dt,
    p̂ ← p̂ + (v̂ + ½ Δv_n) dt,  v̂ ← v̂ + Δv_n,  q̂ ← q̂ ⊗ Exp(Δθ),  b̂ unchanged;
    P ← F P Fᵀ + Q with F from ``error_transition``. Q carries the IMU densities N and the bias
    random-walk intensities K: the velocity noise N_a² dt also enters the position through the
    ½ dt of its update (Q_pp = ¼ dt² N_a² dt, Q_pv = ½ dt N_a² dt), Q_θθ = N_g² dt,
    Q_bg = K_g² dt, Q_ba = K_a² dt.
    """
    delta_angle = imu.delta_angle_rad - dt_s * state.gyro_bias_rad_s
    delta_velocity = imu.delta_velocity_m_s - dt_s * state.accel_bias_m_s2
    rotation = quat.rotation(state.attitude)
    step = quat.exp_map(delta_angle)
    velocity_step = rotation @ delta_velocity + config.gravity_m_s2 * dt_s * GRAVITY_AXIS
    attitude = quat.multiply(state.attitude, step)
    attitude = attitude / math.sqrt(float(attitude @ attitude))
    transition = error_transition(rotation, quat.rotation(step), delta_velocity, delta_angle, dt_s)
    imu_params = config.sensors.imu
    velocity_var = imu_params.accel_noise_density_m_s2_per_rthz ** 2 * dt_s
    process = np.zeros((ERROR_STATES, ERROR_STATES))
    process[POSITION, POSITION] = 0.25 * dt_s**2 * velocity_var * IDENTITY_3
    process[POSITION, VELOCITY] = process[VELOCITY, POSITION] = 0.5 * dt_s * velocity_var * IDENTITY_3
    process[VELOCITY, VELOCITY] = velocity_var * IDENTITY_3
    process[ATTITUDE, ATTITUDE] = imu_params.gyro_noise_density_rad_s_per_rthz ** 2 * dt_s * IDENTITY_3
    process[GYRO_BIAS, GYRO_BIAS] = imu_params.gyro_bias_walk_rad_s_per_rts ** 2 * dt_s * IDENTITY_3
    process[ACCEL_BIAS, ACCEL_BIAS] = imu_params.accel_bias_walk_m_s2_per_rts ** 2 * dt_s * IDENTITY_3
    covariance = transition @ state.covariance @ transition.T + process
    return EstimatorState(
        tick=state.tick,
        position_ned_m=state.position_ned_m + dt_s * (state.velocity_ned_m_s + 0.5 * velocity_step),
        velocity_ned_m_s=state.velocity_ned_m_s + velocity_step,
        attitude=attitude,
        gyro_bias_rad_s=state.gyro_bias_rad_s,
        accel_bias_m_s2=state.accel_bias_m_s2,
        covariance=0.5 * (covariance + covariance.T),
        last_imu=state.last_imu,
        history=state.history,
    )


def correct(state: EstimatorState, residual: np.ndarray, jacobian: np.ndarray,
            noise_covariance: np.ndarray) -> EstimatorState:
    """One EKF measurement update with innovation y = z − h(x̂) and H = ∂h/∂δx:

    S = H P Hᵀ + R,  K = P Hᵀ S⁻¹,  δx = K y,
    P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ (Joseph form),
    then injection p̂ += δp, v̂ += δv, q̂ ← q̂ ⊗ Exp(δθ), b̂ += δb and the error reset
    P ← G P Gᵀ with G = I except G_θθ = I − [½ δθ]× (Solà §7.2). The stored (p̂, v̂) rows take
    the same (δp, δv), so a delayed GPS fix compares against corrected values.
    """
    covariance = state.covariance
    cross = covariance @ jacobian.T
    innovation_covariance = jacobian @ cross + noise_covariance
    if residual.shape == (1,):
        gain = cross / innovation_covariance[0, 0]
    else:
        gain = np.linalg.solve(innovation_covariance, cross.T).T
    correction = gain @ residual
    keep = IDENTITY_15 - gain @ jacobian
    covariance = keep @ covariance @ keep.T + gain @ noise_covariance @ gain.T
    reset = IDENTITY_15.copy()
    reset[ATTITUDE, ATTITUDE] -= quat.skew(0.5 * correction[ATTITUDE])
    covariance = reset @ covariance @ reset.T
    attitude = quat.multiply(state.attitude, quat.exp_map(correction[ATTITUDE]))
    return EstimatorState(
        tick=state.tick,
        position_ned_m=state.position_ned_m + correction[POSITION],
        velocity_ned_m_s=state.velocity_ned_m_s + correction[VELOCITY],
        attitude=attitude / math.sqrt(float(attitude @ attitude)),
        gyro_bias_rad_s=state.gyro_bias_rad_s + correction[GYRO_BIAS],
        accel_bias_m_s2=state.accel_bias_m_s2 + correction[ACCEL_BIAS],
        covariance=0.5 * (covariance + covariance.T),
        last_imu=state.last_imu,
        history=state.history + correction[0:6],
    )


def update_gps(config: EkfConfig, state: EstimatorState, fix: GpsSample) -> EstimatorState:
    """z = (p, v) at the fix's time of validity m, delivered at tick k ≥ m (latency).

    h is the (p̂, v̂) stored for tick m, H = [I 0 0 0 0; 0 I 0 0 0], R the GPS variances. The
    correction is applied at tick k with P_k: the usual approximation for a latency much shorter
    than the filter's error time constants.
    """
    age = state.tick - fix.tick_measured
    if not 0 <= age < config.history_ticks:
        raise EstimationError(
            f"GPS fix valid at tick {fix.tick_measured} cannot be fused at tick {state.tick}: "
            f"its age must be 0 to {config.history_ticks - 1} ticks (the GPS latency)"
        )
    stored = state.history[fix.tick_measured % config.history_ticks]
    residual = np.concatenate([fix.position_ned_m, fix.velocity_ned_m_s]) - stored
    jacobian = np.zeros((6, ERROR_STATES))
    jacobian[0:3, POSITION] = IDENTITY_3
    jacobian[3:6, VELOCITY] = IDENTITY_3
    gps = config.sensors.gps
    variances = np.array(
        [gps.position_noise_horizontal_m] * 2 + [gps.position_noise_vertical_m]
        + [gps.velocity_noise_horizontal_m_s] * 2 + [gps.velocity_noise_vertical_m_s]
    ) ** 2
    return correct(state, residual, jacobian, np.diag(variances))


def heading_jacobian(rotation: np.ndarray) -> np.ndarray:
    """∂ψ/∂δθ for ψ = atan2(R₁₀, R₀₀) and R = R̂ (I + [δθ]×):
    (0, R₁₀R₀₂ − R₀₀R₁₂, R₀₀R₁₁ − R₁₀R₀₁) / (R₀₀² + R₁₀²)."""
    r = rotation
    norm = r[0, 0] ** 2 + r[1, 0] ** 2
    pitch_axis = r[1, 0] * r[0, 2] - r[0, 0] * r[1, 2]
    yaw_axis = r[0, 0] * r[1, 1] - r[1, 0] * r[0, 1]
    return np.array([0.0, pitch_axis, yaw_axis]) / norm


def update_heading(config: EkfConfig, state: EstimatorState, sample: MagnetometerSample) -> EstimatorState:
    """z = ψ_m, h = ψ(q̂), innovation wrapped to [−π, π), R = σ_ψ²."""
    rotation = state.rotation
    predicted = math.atan2(rotation[1, 0], rotation[0, 0])
    jacobian = np.zeros((1, ERROR_STATES))
    jacobian[0, ATTITUDE] = heading_jacobian(rotation)
    residual = np.array([wrap_pi(sample.heading_rad - predicted)])
    noise = np.array([[config.sensors.magnetometer.heading_noise_rad ** 2]])
    return correct(state, residual, jacobian, noise)


def update_altitude(config: EkfConfig, state: EstimatorState, sample: BarometerSample) -> EstimatorState:
    """z = h_baro, h = −p̂_z, H = −e_z on δp, R = σ_h²."""
    jacobian = np.zeros((1, ERROR_STATES))
    jacobian[0, 2] = -1.0
    residual = np.array([sample.altitude_m + state.position_ned_m[2]])
    noise = np.array([[config.sensors.barometer.altitude_noise_m ** 2]])
    return correct(state, residual, jacobian, noise)


def sonar_prediction(config: EkfConfig, state: EstimatorState) -> tuple[float, np.ndarray, float]:
    """(r̂, ∂r/∂δx, cos φ̂ cos θ̂) for r = (z_ground − p_z) / R₂₂ with R₂₂ = cos φ cos θ:
    ∂r/∂δp_z = −1/R₂₂, ∂r/∂δθ = −(h/R₂₂²) (−R₂₁, R₂₀, 0)."""
    rotation = state.rotation
    cos_tilt = rotation[2, 2]
    height = config.ground_z_m - state.position_ned_m[2]
    jacobian = np.zeros(ERROR_STATES)
    jacobian[2] = -1.0 / cos_tilt
    jacobian[ATTITUDE] = -height / cos_tilt**2 * np.array([-rotation[2, 1], rotation[2, 0], 0.0])
    return height / cos_tilt, jacobian, cos_tilt


def update_sonar(config: EkfConfig, state: EstimatorState, sample: SonarSample) -> EstimatorState:
    """z = r_m only while the sonar reports in range and the estimated tilt lets it see the ground
    (the independent height sensor of the Descent state, §6.5); otherwise the state is unchanged."""
    if not sample.in_range:
        return state
    predicted, jacobian, cos_tilt = sonar_prediction(config, state)
    if cos_tilt < math.cos(config.sensors.sonar.max_tilt_rad):
        return state
    residual = np.array([sample.range_m - predicted])
    noise = np.array([[config.sensors.sonar.range_noise_m ** 2]])
    return correct(state, residual, jacobian[np.newaxis, :], noise)


def remember(config: EkfConfig, state: EstimatorState) -> EstimatorState:
    """Store (p̂, v̂) of this tick in its history row; later corrections of the tick shift it too."""
    history = state.history.copy()
    row = state.tick % config.history_ticks
    history[row] = np.concatenate([state.position_ned_m, state.velocity_ned_m_s])
    return replace(state, history=history)


def step(config: EkfConfig, state: EstimatorState, readings: SensorReadings) -> EstimatorState:
    """One IMU tick k: predict from k−1 to k with the IMU's increments over that interval, fuse
    every aiding sensor that reported at k, keep the IMU sample of k (its rate gives ω̂). The
    result is the posterior x̂(t_k)."""
    if readings.tick != state.tick + 1:
        raise EstimationError(
            f"readings of tick {readings.tick} follow an estimate of tick {state.tick}: "
            "ticks must be consecutive"
        )
    predicted = predict(config, state, readings.imu, config.sensors.imu.period_s)
    predicted = remember(config, replace(predicted, tick=readings.tick, last_imu=readings.imu))
    if readings.gps is not None:
        predicted = update_gps(config, predicted, readings.gps)
    if readings.magnetometer is not None:
        predicted = update_heading(config, predicted, readings.magnetometer)
    if readings.barometer is not None:
        predicted = update_altitude(config, predicted, readings.barometer)
    if readings.sonar is not None:
        predicted = update_sonar(config, predicted, readings.sonar)
    return predicted
