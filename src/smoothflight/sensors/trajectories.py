"""Closed-form kinematic trajectories: the exact truth the sensors and the filter are checked on.

Each is a helix: horizontal speed V_h along heading ψ(t) = ψ₀ + ω t, a constant climb rate and
constant roll and pitch. Euler rates are (0, 0, ω), so the body rates and the specific force are
constant in body axes and every quantity below is exact, not integrated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.sensors.kinematics import TrueKinematics, rotation_from_euler


@dataclass(frozen=True)
class Helix:
    """x = c_x + (V_h/ω) sin ψ, y = c_y − (V_h/ω) cos ψ, z = z₀ − climb·t (ω = 0: a straight line)."""

    start_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    horizontal_speed_m_s: float = 0.0
    turn_rate_rad_s: float = 0.0
    climb_rate_m_s: float = 0.0
    heading_rad: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    gravity_m_s2: float = 9.81

    def at(self, t_s: float) -> TrueKinematics:
        """The exact kinematics at time ``t_s``."""
        speed, omega = self.horizontal_speed_m_s, self.turn_rate_rad_s
        psi = self.heading_rad + omega * t_s
        x0, y0, z0 = self.start_ned_m
        if omega == 0.0:
            north = x0 + speed * math.cos(psi) * t_s
            east = y0 + speed * math.sin(psi) * t_s
        else:
            radius = speed / omega
            north = x0 + radius * (math.sin(psi) - math.sin(self.heading_rad))
            east = y0 - radius * (math.cos(psi) - math.cos(self.heading_rad))
        position = np.array([north, east, z0 - self.climb_rate_m_s * t_s])
        velocity = np.array([speed * math.cos(psi), speed * math.sin(psi), -self.climb_rate_m_s])
        acceleration = speed * omega * np.array([-math.sin(psi), math.cos(psi), 0.0])
        phi, theta = self.roll_rad, self.pitch_rad
        euler = np.array([phi, theta, math.atan2(math.sin(psi), math.cos(psi))])
        body_rate = omega * np.array(
            [-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)]
        )
        rotation = rotation_from_euler(*euler)
        specific_force = rotation.T @ (acceleration - np.array([0.0, 0.0, self.gravity_m_s2]))
        return TrueKinematics(position, velocity, euler, body_rate, specific_force, self.gravity_m_s2)


def at_rest(position_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0), heading_rad: float = 0.0,
            gravity_m_s2: float = 9.81) -> Helix:
    """On the ground (Off/Ground, §6.1) or in a still hover: no motion at all."""
    return Helix(start_ned_m=position_ned_m, heading_rad=heading_rad, gravity_m_s2=gravity_m_s2)


def level_turn(speed_m_s: float, turn_rate_rad_s: float, altitude_m: float,
               gravity_m_s2: float = 9.81) -> Helix:
    """A coordinated level turn: bank φ = atan(V ω / g) so the specific force stays in body x-z."""
    bank = math.atan(speed_m_s * turn_rate_rad_s / gravity_m_s2)
    return Helix(start_ned_m=(0.0, 0.0, -altitude_m), horizontal_speed_m_s=speed_m_s,
                 turn_rate_rad_s=turn_rate_rad_s, roll_rad=bank, gravity_m_s2=gravity_m_s2)


def climbing_circle(speed_m_s: float, turn_rate_rad_s: float, climb_rate_m_s: float, altitude_m: float,
                    pitch_rad: float, gravity_m_s2: float = 9.81) -> Helix:
    """A coordinated climbing circle flown nose-down by ``pitch_rad`` (a helicopter leans into speed)."""
    bank = math.atan(speed_m_s * turn_rate_rad_s / gravity_m_s2)
    return Helix(start_ned_m=(0.0, 0.0, -altitude_m), horizontal_speed_m_s=speed_m_s,
                 turn_rate_rad_s=turn_rate_rad_s, climb_rate_m_s=climb_rate_m_s, roll_rad=bank,
                 pitch_rad=pitch_rad, gravity_m_s2=gravity_m_s2)
