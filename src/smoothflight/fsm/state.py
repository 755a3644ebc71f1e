"""S × Γ of the machine (Eq. 5): the mode, Γ = ⟨i, l, t_h, u, v⟩ and what the outputs hold.

``FsmState`` is an immutable value that ``step`` takes and returns, so any tick can be replayed.
It is a NamedTuple because one is built every tick (see ``signals``). What never changes during a
flight — the plan, the configuration, the unpacked segments — sits in one ``Machine`` that every
state refers to.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from smoothflight.fsm.config import FsmConfig
from smoothflight.fsm.curve import Curve, make_curve
from smoothflight.fsm.heading import initial_heading
from smoothflight.fsm.modes import Mode
from smoothflight.fsm.signals import Event, Outputs
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.plan import Plan
from smoothflight.trajectory.render import RenderMode


@dataclass(frozen=True, slots=True)
class Machine:
    """The static part of Σ (p_xi, n, l_i, t_hi) and the configuration, prepared once."""

    plan: Plan
    config: FsmConfig
    curves: tuple[Curve, ...]
    waypoints: tuple[tuple[float, float, float], ...]
    stops: tuple[bool, ...]
    """Per waypoint: its planned speed is zero (≤ v_ε), so the vehicle hovers there."""
    hover_times: tuple[float, ...]
    n: int
    psi0: float
    ts: float
    exact: bool
    yaw_step: float
    brake_step: float
    descent_height: float
    """The mission's ``descent_height``: WP_land → Descent; braked sinking stops there."""
    descent_speed: float
    """The mission's ``descent_speed``: Descent's sink rate."""
    descent_ramp: float
    descent_step: float


def make_machine(plan: Plan, config: FsmConfig) -> Machine:
    """Unpack ``plan`` for the tick."""
    return Machine(
        plan=plan,
        config=config,
        curves=tuple(make_curve(segment) for segment in plan.segments),
        waypoints=tuple(w.position for w in plan.mission.waypoints),
        stops=tuple(w.v <= V_EPSILON for w in plan.mission.waypoints),
        hover_times=tuple(plan.hover_times),
        n=plan.n,
        psi0=initial_heading(plan),
        ts=config.ts_s,
        exact=config.render is RenderMode.ARC_LENGTH,
        yaw_step=config.yaw_step_rad,
        brake_step=config.brake_decel_mps2 * config.ts_s,
        descent_height=plan.mission.settings.descent_height_m,
        descent_speed=plan.mission.settings.descent_speed_mps,
        descent_ramp=plan.mission.settings.descent_ramp_mps2,
        descent_step=plan.mission.settings.descent_ramp_mps2 * config.ts_s,
    )


class FsmState(NamedTuple):
    """One point of S × Γ, plus the outputs it holds (x … psi) and the event log."""

    machine: Machine
    mode: Mode
    k: int
    """Tick index: this state's outputs are those of t = k T_s."""
    i: int
    """Segment index (0-based, ``plan.segments[i]``); in Hover the waypoint held, in End n."""
    l: float  # noqa: E741 - the paper's name for the distance along the segment
    """Distance along the segment (m)."""
    ticks: int
    """Ticks spent in the current state, this one included; t_h = ticks · T_s (§6.3)."""
    u: float
    """Spline parameter of the output position, in [0, 1)."""
    v: float
    """Scheduled speed p_vi (m/s)."""
    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float
    psi: float
    curve: Curve
    """The segment being flown: ``plan.segments[i]`` or the rejoin segment that replaces it."""
    rejoin: bool
    """After Pilot_assist: the next segment is a rejoin segment from where the vehicle is."""
    aborted: bool
    """A runup timed out: Ground holds until the pilot cycles m_a. In Hover and Descent: a
    safe-landing command, so the hover ends in Descent, which sinks at the safe landing's rate."""
    events: tuple[Event, ...]
    carry: float
    """Seconds the current state had already run at its first tick: the part of that tick left
    after the previous state ended (a waypoint is reached between ticks). A segment entered with a
    carry starts where that time has taken it along, a hover's t_hi counts it (§6.3, §6.4)."""

    @property
    def t_s(self) -> float:
        """Time of this state's outputs (s)."""
        return self.k * self.machine.ts

    @property
    def t_h(self) -> float:
        """Γ's t_h: time spent in the current state by the end of this tick (s)."""
        return self.ticks * self.machine.ts

    @property
    def outputs(self) -> Outputs:
        """Δ as this state holds it."""
        return Outputs(self.x, self.y, self.z, self.vx, self.vy, self.vz, self.psi, int(self.mode))


def initial_state(plan: Plan, config: FsmConfig | None = None) -> FsmState:
    """s₀ = Off (§6.1), whose outputs λ(Off) = ⟨p_x1(0), 0, ψ₀, 0⟩ initialise the estimator."""
    machine = make_machine(plan, config or FsmConfig())
    x, y, z = machine.waypoints[0]
    return FsmState(
        machine, Mode.OFF, 0, 0, 0.0, 1, 0.0, 0.0, x, y, z, 0.0, 0.0, 0.0, machine.psi0,
        machine.curves[0], False, False, (), 0.0,
    )
