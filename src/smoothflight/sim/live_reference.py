"""References a live vehicle supplies to the autopilot from outside the FSM: a hold and POSCTL.

Each is a pure step function on a :class:`Reference` (NED position, velocity, heading): the
loop's ``Simulation.external`` hook flies it while the FSM follows the vehicle in Pilot_assist,
so leaving it is the FSM's bumpless rejoin (§6.5). A hold brakes the speed at the FSM's
``brake_decel_mps2`` and stops; POSCTL slews the velocity towards the sticks' command at
``POSCTL_ACCEL_MPS2`` and integrates it. Neither sinks below ``FLOOR_M`` above the ground (or
where it already is, if lower): landing is the FSM's.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from smoothflight.angles import wrap_pi
from smoothflight.envelope import MAX_CLIMB_RATE_MPS
from smoothflight.fsm import Mode, Outputs

__all__ = [
    "FLOOR_M",
    "POSCTL_ACCEL_MPS2",
    "POSCTL_CLIMB_MPS",
    "POSCTL_SPEED_MPS",
    "POSCTL_YAW_RATE_RAD_S",
    "Reference",
    "brake_step",
    "outputs",
    "posctl_step",
]

FLOOR_M = 1.0
"""The lowest height (m) an external reference sinks to: the mission's default descent height."""
POSCTL_SPEED_MPS = 5.0
"""Horizontal speed at full stick in POSCTL (PX4's MPC_VEL_MANUAL is 10 m/s; half for the X-Cell)."""
POSCTL_CLIMB_MPS = MAX_CLIMB_RATE_MPS
"""Climb or sink rate at full throttle stick travel from its centre."""
POSCTL_YAW_RATE_RAD_S = math.radians(45.0)
"""Yaw rate at full rudder stick: the FSM's heading rate limit."""
POSCTL_ACCEL_MPS2 = 1.0
"""How fast the velocity reference follows the sticks: the rejoin's acceleration."""


class Reference(NamedTuple):
    """An external Δ without m₀: NED position (m, skids), NED velocity (m/s), heading ψ (rad)."""

    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float
    psi: float


def outputs(reference: Reference, mode: Mode) -> Outputs:
    """Δ for the autopilot, its gains scheduled as in FSM state ``mode``."""
    return Outputs(*reference, int(mode))


def _floored(z: float, vz: float, start_z: float) -> tuple[float, float]:
    """z and v_z held at the floor: ``FLOOR_M`` up, or ``start_z`` if that is lower."""
    floor = max(-FLOOR_M, start_z)
    if vz > 0.0 and z >= floor:
        return floor, 0.0
    return z, vz


def brake_step(reference: Reference, ts_s: float, decel_mps2: float) -> Reference:
    """One T_s of a hold: the speed falls by ``decel_mps2`` T_s along the velocity, then 0; the
    stop lies v² / (2 a) from where the braking began."""
    x, y, z, vx, vy, vz, psi = reference
    size = math.sqrt(vx * vx + vy * vy + vz * vz)
    if size == 0.0:
        return reference
    remaining = size - decel_mps2 * ts_s
    scale = remaining / size if remaining > 0.0 else 0.0
    vx, vy, vz = vx * scale, vy * scale, vz * scale
    # The trapezoid rule: the position moves by the mean velocity over the tick, so the total is
    # v² / (2 a) to within the last tick's share.
    x += 0.5 * ts_s * (reference.vx + vx)
    y += 0.5 * ts_s * (reference.vy + vy)
    z_new, vz = _floored(z + 0.5 * ts_s * (reference.vz + vz), vz, z)
    return Reference(x, y, z_new, vx, vy, vz, psi)


def posctl_step(
    reference: Reference, forward: float, right: float, climb: float, yaw: float, ts_s: float
) -> Reference:
    """One T_s of POSCTL: sticks in [−1, 1] (``forward`` along the heading, ``right`` across it,
    ``climb`` up, ``yaw`` clockwise) command the velocity and yaw rate; the velocity follows at
    ``POSCTL_ACCEL_MPS2``, the position integrates it, the heading turns at the commanded rate."""
    x, y, z, vx, vy, vz, psi = reference
    c, s = math.cos(psi), math.sin(psi)
    target = (
        POSCTL_SPEED_MPS * (forward * c - right * s),
        POSCTL_SPEED_MPS * (forward * s + right * c),
        -POSCTL_CLIMB_MPS * climb,
    )
    dv = tuple(t - v for t, v in zip(target, (vx, vy, vz), strict=True))
    size = math.sqrt(sum(d * d for d in dv))
    step = POSCTL_ACCEL_MPS2 * ts_s
    scale = 1.0 if size <= step else step / size
    nvx, nvy, nvz = vx + scale * dv[0], vy + scale * dv[1], vz + scale * dv[2]
    z_new, nvz = _floored(z + 0.5 * ts_s * (vz + nvz), nvz, z)
    return Reference(
        x + 0.5 * ts_s * (vx + nvx), y + 0.5 * ts_s * (vy + nvy), z_new, nvx, nvy, nvz,
        wrap_pi(psi + POSCTL_YAW_RATE_RAD_S * yaw * ts_s),
    )
