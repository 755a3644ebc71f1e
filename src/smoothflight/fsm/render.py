"""Rendering a plan with no plant (``smoothflight render``): every report is taken as met.

The vehicle is exactly at the reference, the rotor is at nominal speed at once, and touchdown is
reported when the reference reaches the ground (z = 0); the vehicle never goes below it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.errors import SmoothflightError
from smoothflight.fsm.config import FsmConfig
from smoothflight.fsm.modes import Mode
from smoothflight.fsm.signals import Event, Outputs, VehicleReport
from smoothflight.fsm.state import FsmState, initial_state
from smoothflight.fsm.step import step
from smoothflight.trajectory.plan import Plan

GROUND_Z_M = 0.0
"""NED z of the ground (the missions' alt 0)."""

COLUMNS = ("t", "state", "mode", "x", "y", "z", "vx", "vy", "vz", "psi", "i", "u", "l")


class RenderError(SmoothflightError):
    """A rendering that did not reach End within its tick budget."""


@dataclass(frozen=True)
class Rendering:
    """One row per tick: t (s), m₀, NED position (m), velocity (m/s), ψ (rad), i, u, l (m)."""

    plan: Plan
    config: FsmConfig
    t: np.ndarray
    mode: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    psi: np.ndarray
    i: np.ndarray
    u: np.ndarray
    l: np.ndarray  # noqa: E741 - Γ's name
    events: tuple[Event, ...]

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])


def met_report(outputs: Outputs, m_a: int = 1) -> VehicleReport:
    """What a perfect vehicle reports when it sits exactly on ``outputs``."""
    z = min(outputs.z, GROUND_Z_M)
    return VehicleReport(
        m_a, outputs.x, outputs.y, z, outputs.vx, outputs.vy, outputs.vz, outputs.psi, 1.0,
        outputs.z >= GROUND_Z_M, math.nan,
    )


def tick_budget(plan: Plan, config: FsmConfig) -> int:
    """Ticks a render may take: twice every predicted and configured duration, plus slack."""
    landing = plan.mission.settings
    descent = landing.descent_height_m / landing.descent_speed_mps
    braking = plan.mission.settings.max_speed_mps / config.brake_decel_mps2
    seconds = plan.total_time_s + config.ground_time_s + config.runup_timeout_s + descent + braking
    return int(2.0 * seconds / config.ts_s) + 100 * (plan.n + 2)


def expected_ticks(plan: Plan, config: FsmConfig) -> int:
    """Ticks a render of ``plan`` takes: Off, Ground, Runup, the predicted time, End, with margins
    for the braking at the end of a mission flown at speed and for the paper's Euler lag (under
    ln(v₁/v_ε) T_s / 2, three ticks, per segment)."""
    braking = plan.mission.settings.max_speed_mps / config.brake_decel_mps2
    seconds = config.ground_time_s + plan.total_time_s + braking
    return int(seconds / config.ts_s) + 4 * plan.n + 16


def render_plan(plan: Plan, config: FsmConfig | None = None) -> Rendering:
    """Run the machine from Off until End has stopped, recording every tick.

    The rows go into one preallocated table of a float per column per tick, sized from the plan's
    predicted time (the render's own time to within a tick per segment) and doubled should it fill:
    the memory is what is kept, not a Python tuple per tick.
    """
    config = config or FsmConfig()
    state = initial_state(plan, config)
    table = np.empty((expected_ticks(plan, config), len(_ROW_FIELDS)))
    table[0] = _row(state)
    count = 1
    outputs = state.outputs
    budget = tick_budget(plan, config)
    while not (state.mode is Mode.END and outputs.vx == outputs.vy == outputs.vz == 0.0):
        if state.k >= budget:
            raise RenderError(f"{plan.mission.source}: render: End not reached within {budget} ticks")
        state, outputs = step(state, met_report(outputs))
        if count == table.shape[0]:
            table = np.concatenate([table, np.empty_like(table)])
        table[count] = _row(state)
        count += 1
    table = table[:count]
    return Rendering(
        plan=plan,
        config=config,
        t=table[:, 0],
        mode=table[:, 1].astype(np.int8),
        position=table[:, 2:5],
        velocity=table[:, 5:8],
        psi=table[:, 8],
        i=table[:, 9].astype(np.int64),
        u=table[:, 10],
        l=table[:, 11],
        events=state.events,
    )


_ROW_FIELDS = ("t", "mode", "x", "y", "z", "vx", "vy", "vz", "psi", "i", "u", "l")


def _row(state: FsmState) -> tuple[float, ...]:
    return (
        state.t_s, int(state.mode), state.x, state.y, state.z, state.vx, state.vy, state.vz, state.psi,
        state.i, state.u, state.l,
    )


@dataclass(frozen=True)
class Visit:
    """A run of consecutive ticks in one state."""

    mode: Mode
    start_s: float
    duration_s: float


def visits(rendering: Rendering) -> tuple[Visit, ...]:
    """The states in the order they were visited and the time spent in each (ticks × T_s)."""
    modes = rendering.mode
    change = np.flatnonzero(np.diff(modes)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [modes.size]])
    ts = rendering.config.ts_s
    return tuple(
        Visit(Mode(int(modes[s])), float(rendering.t[s]), float((e - s) * ts))
        for s, e in zip(starts, ends, strict=True)
    )


def flight_time_s(rendering: Rendering) -> float:
    """From entering Takeoff to entering End: what the plan's predicted time (Eq. 4 + T_h) covers."""
    takeoff = np.flatnonzero(rendering.mode == Mode.TAKEOFF)
    end = np.flatnonzero(rendering.mode == Mode.END)
    return float(rendering.t[end[0]] - rendering.t[takeoff[0]])


_SEGMENT_MODES = (Mode.TAKEOFF, Mode.WP_FOLLOW, Mode.WP_LAND)


def segment_times(rendering: Rendering) -> np.ndarray:
    """Rendered time of each plan segment, what the plan's ``Segment.time`` predicts: from its
    first tick to the first tick of the next waypoint's index; the landing to the first tick on
    the ground (touchdown is reported from it; End follows a tick later). Γ's i never decreases,
    so each boundary is a binary search."""
    t, i, modes = rendering.t, rendering.i, rendering.mode
    plan = rendering.plan
    flying = np.flatnonzero(np.isin(modes, _SEGMENT_MODES))
    segments = np.arange(plan.n)
    starts = flying[np.searchsorted(i[flying], segments)]
    ends = np.searchsorted(i, segments + 1)
    if plan.mission.lands:
        landing = starts[-1]
        ends[-1] = landing + np.flatnonzero(rendering.position[landing:, 2] >= GROUND_Z_M)[0]
    return t[ends] - t[starts]
