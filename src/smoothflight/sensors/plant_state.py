"""The plant's state vector → the kinematics the sensors see (only the plant's index constants are used).

The plant's body velocities (u, v, w) are inertial velocities in body axes and (x, y, z) the NED
position of the c.g., where the IMU is assumed to sit.
"""

from __future__ import annotations

import numpy as np

from smoothflight.plant.state import PHI, PSI, U, W, X, Z
from smoothflight.plant.state import P as P_RATE
from smoothflight.plant.state import R as R_RATE
from smoothflight.sensors.kinematics import (
    TrueKinematics,
    rotation_from_euler,
    specific_force_from_body_motion,
)


def kinematics_from_plant(state: np.ndarray, state_derivative: np.ndarray,
                          gravity_m_s2: float) -> TrueKinematics:
    """TrueKinematics of a plant state and the derivative of the motion it actually follows.

    ``state_derivative`` supplies (u̇, v̇, ẇ) for the specific force; while the plant holds the
    vehicle resting on its skids, pass zeros there (the ground carries the weight), not the
    free-flight derivative.
    """
    euler = np.array(state[PHI:PSI + 1], dtype=float)
    body_velocity = np.array(state[U:W + 1], dtype=float)
    body_rate = np.array(state[P_RATE:R_RATE + 1], dtype=float)
    specific_force = specific_force_from_body_motion(
        body_velocity, np.array(state_derivative[U:W + 1], dtype=float), body_rate, euler, gravity_m_s2
    )
    return TrueKinematics(
        position_ned_m=np.array(state[X:Z + 1], dtype=float),
        velocity_ned_m_s=rotation_from_euler(*euler) @ body_velocity,
        euler_rad=euler,
        body_rate_rad_s=body_rate,
        specific_force_body_m_s2=specific_force,
        gravity_m_s2=gravity_m_s2,
    )
