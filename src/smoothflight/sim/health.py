"""The onboard health monitor: when the flight degrades, command the FSM's safe landing (hold, then land).

It runs every tick on what the vehicle knows — the state the FSM and the autopilot fly on (with
any sensor error), the FSM's reference, the autopilot's command and the servo positions the plant
got — and trips on the first of:

- the vehicle more than ``max_distance_m`` from the reference (10 m: 1.6 × the worst excursion of
  any example under any configuration, 6.3 m on complex.yaml nn; half the simulator's envelope);
- |φ| or |θ| above ``max_tilt_rad`` (45°: the worst example reaches 32°; the envelope ends at 60°);
- the rotor below ``min_rotor_speed_ratio`` of nominal for ``persistence_s`` (0.9: flights hold
  it above 0.977);
- a servo more than ``max_actuator_error`` from its command (clipped to [−1, 1]) for ``persistence_s``
  (0.02, 1 % of the travel: a servo following its command is exact here, and no saturation case
  of the fault table leaves one off by anything; with 0.05 a cyclic stuck near trim tripped
  4.9–13.8 s after the fault, 0.02 trips 1.1–2.8 s sooner).

It is armed in Takeoff, Hover and WP_follow, the states a safe landing acts on, and its servo check
in WP_land and Descent as well: the FSM lands on there, but the autopilot must learn of a stuck
servo to fly around it (a δ_lat stuck in the last landing, unseen, drifted 20 m). Once tripped the
loop keeps sending the reason (``VehicleReport.safe_landing``), and what the trip means for the
flight: the servo found stuck and where (``stuck``: the autopilot flies the height on rotor speed
for the collective, spins and steers with the other axis for a cyclic) and, for a cyclic,
``cannot_hold``: the vehicle cannot hold its position, the FSM lands without the hold. The
simulator's ``Envelope`` stays the judge of the true state: it ends a run the monitor could not
save.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

from numba import njit

from smoothflight.control.autopilot import StuckServo
from smoothflight.control.manual import Sticks
from smoothflight.fsm import Mode, Outputs
from smoothflight.plant import state as st

CYCLIC = frozenset({Sticks._fields.index("lon"), Sticks._fields.index("lat")})
ARMED_MODES = frozenset({int(Mode.TAKEOFF), int(Mode.HOVER), int(Mode.WP_FOLLOW)})
SERVO_ARMED_MODES = ARMED_MODES | {int(Mode.WP_LAND), int(Mode.DESCENT)}
_X, _Y, _Z, _PHI, _THETA, _OMEGA = st.X, st.Y, st.Z, st.PHI, st.THETA, st.OMEGA


@dataclass(frozen=True)
class HealthLimits:
    """Where the monitor commands a safe landing (see the module docstring for each value's reason)."""

    max_distance_m: float = 10.0
    max_tilt_rad: float = math.radians(45.0)
    min_rotor_speed_ratio: float = 0.9
    max_actuator_error: float = 0.02
    persistence_s: float = 0.5


class HealthState:
    """Ticks each persistent condition has held so far, and the ticks that make it persistent."""

    __slots__ = ("actuator_ticks", "cannot_hold", "persistent_ticks", "rotor_ticks", "stuck")

    def __init__(self, limits: HealthLimits, ts: float) -> None:
        self.persistent_ticks = math.ceil(limits.persistence_s / ts - 1e-9)
        self.rotor_ticks = 0
        self.actuator_ticks = [0] * len(Sticks._fields)
        self.stuck: StuckServo | None = None
        """The servo the monitor found off its command, and where it was then (the autopilot
        flies around it); None while every servo follows."""
        self.cannot_hold = False
        """A cyclic servo found off its command: the vehicle cannot hold its position, and the
        FSM's safe landing descends without the hold."""


def health_step(
    limits: HealthLimits,
    state: HealthState,
    seen: list[float],
    out: Outputs,
    offset_m: float,
    omega_nom: float,
    commanded: Sticks | None,
    delivered: Sticks | None,
) -> str:
    """One tick: the reason for a safe landing, or "" while the flight is healthy.

    ``commanded`` and ``delivered`` are the autopilot's δ and the servos' positions; None for both
    when no actuator fault is injected (the servos then follow exactly, nothing to compare)."""
    x_fsm, y_fsm, z_fsm, _, _, _, _, m0 = out
    if m0 not in SERVO_ARMED_MODES:
        return ""
    persistent = state.persistent_ticks
    if m0 in ARMED_MODES:
        # Every tick of the flight runs this: the state's indices are module constants, not lookups.
        dx, dy, dz = seen[_X] - x_fsm, seen[_Y] - y_fsm, seen[_Z] + offset_m - z_fsm
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        if distance > limits.max_distance_m:
            return f"{distance:.1f} m from the reference (limit {limits.max_distance_m:g} m)"
        phi, theta = seen[_PHI], seen[_THETA]
        tilt = -phi if phi < 0.0 else phi
        if theta > tilt or -theta > tilt:
            tilt = -theta if theta < 0.0 else theta
        if tilt > limits.max_tilt_rad:
            return f"tilt {math.degrees(tilt):.1f} deg (limit {math.degrees(limits.max_tilt_rad):g} deg)"
        ratio = seen[_OMEGA] / omega_nom
        state.rotor_ticks = state.rotor_ticks + 1 if ratio < limits.min_rotor_speed_ratio else 0
        if state.rotor_ticks >= persistent:
            return (f"rotor speed {ratio:.3f} of nominal for {limits.persistence_s:g} s "
                    f"(limit {limits.min_rotor_speed_ratio:g})")
    if delivered is not commanded:
        # Both are given once either is (an actuator fault is injected).
        for j, (cmd, got) in enumerate(zip(cast(Sticks, commanded), cast(Sticks, delivered), strict=True)):
            error = abs(max(-1.0, min(1.0, cmd)) - got)
            state.actuator_ticks[j] = state.actuator_ticks[j] + 1 if error > limits.max_actuator_error else 0
            if state.actuator_ticks[j] >= persistent:
                state.stuck = StuckServo(Sticks._fields[j], got)
                state.cannot_hold = j in CYCLIC
                return (f"servo d_{Sticks._fields[j]} {error:.2f} from its command for "
                        f"{limits.persistence_s:g} s")
    return ""


_TAKEOFF, _HOVER, _WP_FOLLOW = int(Mode.TAKEOFF), int(Mode.HOVER), int(Mode.WP_FOLLOW)
"""``ARMED_MODES`` as the compiled check reads them."""


@njit(
    "int64(float64[::1], float64, float64, float64, int64, float64, float64, float64, float64, float64, "
    "int64, int64)",
    cache=True,
)
def rotor_ticks_after(
    seen, x_fsm, y_fsm, z_fsm, m0, offset_m, omega_nom, max_distance_m, max_tilt_rad, min_ratio, rotor_ticks,
    persistent,
):
    """:func:`health_step` compiled for a flight without actuator faults, for the closed loop's
    ordinary ticks: the rotor-speed count after this tick, or −1 when the monitor trips (the loop
    then leaves the tick to :func:`health_step`, which words the reason). The same arithmetic."""
    if m0 != _TAKEOFF and m0 != _HOVER and m0 != _WP_FOLLOW:
        return rotor_ticks
    dx, dy, dz = seen[_X] - x_fsm, seen[_Y] - y_fsm, seen[_Z] + offset_m - z_fsm
    if math.sqrt(dx * dx + dy * dy + dz * dz) > max_distance_m:
        return -1
    phi, theta = seen[_PHI], seen[_THETA]
    tilt = -phi if phi < 0.0 else phi
    if theta > tilt or -theta > tilt:
        tilt = -theta if theta < 0.0 else theta
    if tilt > max_tilt_rad:
        return -1
    rotor_ticks = rotor_ticks + 1 if seen[_OMEGA] / omega_nom < min_ratio else 0
    return -1 if rotor_ticks >= persistent else rotor_ticks
