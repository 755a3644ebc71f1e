"""What the autopilot can follow: the limits of its cascade, as the mission validator and the plan
check them (docs/control.md, "The envelope").

The autopilot's design (``control.design``) takes its output limits from here, so the validator
and the cascade agree by construction; the closed-loop lag constant is measured (docs/control.md).
"""

from __future__ import annotations

import math

MAX_SPEED_MPS = 14.5
"""The fastest speed the forward gain set is designed at: the X-Cell model's fastest level trim
(``smoothflight trim``). A waypoint or schedule faster than this is beyond the gain schedule."""

MAX_VELOCITY_COMMAND_MPS = 16.0
"""|velocity command| of the position loops: ``MAX_SPEED_MPS`` plus room to catch up."""

MAX_ACCEL_COMMAND_MPS2 = 6.0
"""|horizontal acceleration command| of the velocity loops: a tilt of atan(6 / 9.81) = 31.5° from
trim, whose overshoot stays well inside the health monitor's 45°."""

MAX_CLIMB_COMMAND_MPS = 3.0
"""|climb-rate command| of the altitude loop."""

MAX_CLIMB_RATE_MPS = 2.5
"""The steepest climb or descent a plan may ask: the altitude loop's command limit less 0.5 m/s to
correct an altitude error with."""

FOLLOW_DELAY_S = 0.26
"""τ of the lag model below: the time the cascade takes to tilt to its acceleration limit, as
measured on steps of the reference speed from hover (6, 8 m/s: 4.55 m, 7.40 m of peak lag)."""

MAX_FOLLOW_LAG_M = 7.0
"""The lag a jump of the reference velocity may cost: 70 % of the health monitor's 10 m, the
rest for the wind and for what follows the jump."""


def follow_lag_m(jump_mps: float) -> float:
    """Peak distance behind (or ahead of) a reference whose velocity jumps by ``jump_mps``: the
    cascade reacts after τ, then closes the speed difference at the acceleration limit,
    τ Δv + Δv² / (2 a_max)."""
    return FOLLOW_DELAY_S * jump_mps + jump_mps**2 / (2.0 * MAX_ACCEL_COMMAND_MPS2)


def max_velocity_jump_mps() -> float:
    """The largest jump of the reference velocity whose lag stays within ``MAX_FOLLOW_LAG_M``
    (the positive root of τ Δv + Δv² / (2 a) = L)."""
    a, tau, lag = MAX_ACCEL_COMMAND_MPS2, FOLLOW_DELAY_S, MAX_FOLLOW_LAG_M
    return a * (-tau + math.sqrt(tau * tau + 2.0 * lag / a))
