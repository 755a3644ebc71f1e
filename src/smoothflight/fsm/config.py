"""Parameters of the machine: data with units in their names, defaults as docs/fsm.md."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from smoothflight.errors import SmoothflightError
from smoothflight.trajectory.render import RenderMode


class FsmConfigError(SmoothflightError):
    """A machine parameter outside its range; the message names the field and the rule."""


class HeadingMode(StrEnum):
    """ψ_fsm in WP_follow (§6.4): rate-limited to ``yaw_rate_limit_rad_s``, or the paper's
    ψ_flw = atan2(Δy, Δx) of each step, which steps at a non-smooth corner."""

    RATE_LIMITED = "rate-limited"
    PAPER = "paper"


@dataclass(frozen=True)
class FsmConfig:
    """Everything §6 leaves to the implementer, with the defaults a small helicopter flies with."""

    ts_s: float = 0.02
    """T_s, the sample time and t_a(s) of every state (§6)."""
    render: RenderMode = RenderMode.ARC_LENGTH
    """ARC_LENGTH: exact distance and arc-length u; PAPER: §6.2's l + T_s p_v(u) and u = l / l_i."""
    ground_time_s: float = 2.0
    """How long Ground lasts before Runup (engine warm-up on the ground)."""
    runup_timeout_s: float = 20.0
    """Runup aborts to Ground when the rotor is not near nominal after this long."""
    rotor_tolerance: float = 0.03
    """Runup is done when |Ω/Ω_nominal − 1| ≤ this."""
    heading: HeadingMode = HeadingMode.RATE_LIMITED
    """RATE_LIMITED: ψ_fsm turns towards the step's direction at most ``yaw_rate_limit_rad_s``;
    PAPER: ψ_fsm is the step's direction every tick (no limit)."""
    yaw_rate_limit_rad_s: float = math.radians(45.0)
    """The heading reference turns at most this fast (PX4's MPC_YAWRAUTO_MAX default)."""
    brake_decel_mps2: float = 1.0
    """Deceleration of the speed reference when the vehicle must stop without a planned stop:
    the hold after Pilot_assist and the End of a mission whose last waypoint has speed."""
    rejoin_accel_mps2: float = 1.0
    """Largest acceleration v dv/ds of the rejoin segment's speed schedule."""
    rejoin_hold_s: float = 2.0
    """Hover time, once stopped, after Pilot_assist before the rejoin segment starts."""
    safe_hold_s: float = 2.0
    """Hover time, once stopped, after a safe-landing command before the descent starts."""
    safe_descent_speed_mps: float = 1.0
    """A safe landing's sink rate until it slows to the mission's ``descent_speed`` for the last
    ``descent_height`` (the landing's own settings, ``mission.Settings``: the plan times the
    landing with them)."""
    descent_lead_m: float = 0.1
    """Descent's reference stays at most this far below the vehicle (fault-free it leads by less
    than 0.03 m, 0.042 m on the EKF's estimate): a vehicle held up by an updraft is asked to sink at
    the descent speed, not at a rate that grows with the time it is held (docs/faults.md)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "render", RenderMode(self.render))
        object.__setattr__(self, "heading", HeadingMode(self.heading))
        for name in (
            "ts_s", "runup_timeout_s", "rotor_tolerance", "yaw_rate_limit_rad_s", "brake_decel_mps2",
            "rejoin_accel_mps2", "safe_descent_speed_mps",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise FsmConfigError(f"FsmConfig: {name} must be finite and positive, got {value}")
        for name in (
            "ground_time_s", "rejoin_hold_s", "safe_hold_s", "descent_lead_m",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise FsmConfigError(f"FsmConfig: {name} must be finite and not negative, got {value}")

    @property
    def yaw_step_rad(self) -> float:
        """Largest turn of ψ_fsm per tick: infinite for the paper's heading (§6.4)."""
        if self.heading is HeadingMode.PAPER:
            return math.inf
        return self.yaw_rate_limit_rad_s * self.ts_s
