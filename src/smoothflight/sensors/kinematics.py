"""The true motion a sensor sees: position, velocity, attitude, body rates and specific force.

Frames as docs/architecture.md: NED world, body x forward / y right / z down, Euler angles (φ, θ, ψ)
in the Z-Y-X order, so a body vector b maps to the world as ``R(φ, θ, ψ) @ b``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SMALL_SINE = 1e-12
"""Below this |sin θ| the rotation vector is its first-order value s (exact to rounding)."""


@dataclass(frozen=True)
class TrueKinematics:
    """Everything the sensor models need at one instant; arrays are length 3."""

    position_ned_m: np.ndarray
    velocity_ned_m_s: np.ndarray
    euler_rad: np.ndarray
    body_rate_rad_s: np.ndarray
    specific_force_body_m_s2: np.ndarray
    gravity_m_s2: float

    @property
    def rotation(self) -> np.ndarray:
        return rotation_from_euler(*self.euler_rad)


def rotation_vector(rotation: np.ndarray) -> np.ndarray:
    """The rotation vector θ (|θ| < π) with R = Exp([θ]×): angle atan2(|s|, (tr R − 1)/2) about
    s = ½ (R₂₁ − R₁₂, R₀₂ − R₂₀, R₁₀ − R₀₁), whose norm is sin |θ|."""
    s = 0.5 * np.array(
        [rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]]
    )
    sine = math.sqrt(float(s @ s))
    angle = math.atan2(sine, 0.5 * (rotation[0, 0] + rotation[1, 1] + rotation[2, 2] - 1.0))
    return s if sine < SMALL_SINE else angle / sine * s


def increments(previous: TrueKinematics, current: TrueKinematics,
               dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """What a coning- and sculling-compensated IMU integrates over (t − dt, t], exactly:

    Δθ = Log(R₀ᵀ R₁), the body's rotation over the interval in the body axes at its start, and
    Δv = R₀ᵀ (v₁ − v₀ − g e_z dt) = ∫ R₀ᵀ R(t) f(t) dt, the specific force integrated in those axes.
    Both need only the two ends, so they hold whatever happened between (turns, ground contact).
    """
    start = previous.rotation
    delta_angle = rotation_vector(start.T @ current.rotation)
    gravity_step = np.array([0.0, 0.0, current.gravity_m_s2 * dt_s])
    delta_velocity = start.T @ (current.velocity_ned_m_s - previous.velocity_ned_m_s - gravity_step)
    return delta_angle, delta_velocity


def rotation_from_euler(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body → NED rotation R = R_z(ψ) R_y(θ) R_x(φ)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array(
        [
            [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct],
        ]
    )


def euler_from_rotation(rotation: np.ndarray) -> np.ndarray:
    """(φ, θ, ψ) of a body → NED rotation; ψ = atan2(R₁₀, R₀₀) as the paper's heading."""
    phi = math.atan2(rotation[2, 1], rotation[2, 2])
    theta = -math.asin(max(-1.0, min(1.0, rotation[2, 0])))
    psi = math.atan2(rotation[1, 0], rotation[0, 0])
    return np.array([phi, theta, psi])


def gravity_body(euler_rad: np.ndarray, gravity_m_s2: float) -> np.ndarray:
    """Gravity in body axes, g·(−sinθ, sinφ cosθ, cosφ cosθ), as in the rigid-body equations."""
    phi, theta = euler_rad[0], euler_rad[1]
    return gravity_m_s2 * np.array(
        [-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)]
    )


def specific_force_from_body_motion(
    body_velocity_m_s: np.ndarray,
    body_velocity_rate_m_s2: np.ndarray,
    body_rate_rad_s: np.ndarray,
    euler_rad: np.ndarray,
    gravity_m_s2: float,
) -> np.ndarray:
    """What an accelerometer at the c.g. reads: f = (V̇_b + ω × V_b) − g_b.

    ``body_velocity_rate_m_s2`` is (u̇, v̇, ẇ) from the plant derivative; ω × V_b turns it into the
    inertial acceleration in body axes. At rest f = (0, 0, −g): the sensor feels the ground push up.
    """
    (p, q, r), (u, v, w) = body_rate_rad_s, body_velocity_m_s
    # ω × V_b written out: np.cross costs ~25× more on 3-vectors, and this runs every tick in the loop.
    inertial = body_velocity_rate_m_s2 + np.array([q * w - r * v, r * u - p * w, p * v - q * u])
    return inertial - gravity_body(euler_rad, gravity_m_s2)
