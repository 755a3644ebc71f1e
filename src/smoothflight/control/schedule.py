"""Gain scheduler (§5): one gain set per flight mode, Hermite (α = 0) transitions between sets.

On a mode change every parameter (Kp, Ti, Td, Kd) of every controller moves from its value at the
switch to the new set's value along the cubic Hermite spline with zero end tangents — the cardinal
spline of Eq. 2 with tension α = 0:

    g(τ) = g_0 + (g_1 − g_0) h(τ),   h(τ) = 3τ² − 2τ³,   τ = t / T_transition ∈ [0, 1]

A mode change in the middle of a transition starts a new one from the parameters reached, so every
parameter stays continuous. A loop whose Ti is inf (no integral action) in both sets keeps it.

A gain set may be scheduled on speed (``GainTable.speed_schedules``): sets designed at a few
forward speeds, and the gains at speed V are their piecewise-linear interpolation in V (held
beyond the first and last design speed). The scheduler follows the vehicle's horizontal speed,
re-interpolating once it has moved by ``SPEED_QUANTUM_MPS`` since the last time.
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field

from numba import njit

from smoothflight.control.pid import ControlError, PidGains
from smoothflight.trajectory.segment import Cubic, horner

HERMITE_ALPHA0: Cubic = (-2.0, 3.0, 0.0, 0.0)
"""h(τ) = −2τ³ + 3τ² (§5): the α = 0 cardinal segment from 0 to 1, both tangents zero."""

MODE_NAMES = (
    "Off",
    "Ground",
    "Runup",
    "Takeoff",
    "Hover",
    "WP_follow",
    "WP_land",
    "Descent",
    "Pilot_assist",
    "End",
)
"""The flight modes m_0 = 0 … 9 (§6, docs/architecture.md), by index."""

SPEED_QUANTUM_MPS = 0.25
"""A speed-scheduled set is re-interpolated once the speed has moved this far: the gains change by
a few per cent between design speeds 5 m/s apart, so finer steps buy nothing and cost a blend of
every loop each tick of an acceleration."""


def hermite_blend(tau: float) -> float:
    """h(τ) = 3τ² − 2τ³ for τ clipped to [0, 1] (§5, α = 0)."""
    if tau <= 0.0:
        return 0.0
    if tau >= 1.0:
        return 1.0
    return horner(HERMITE_ALPHA0, tau)


@dataclass(frozen=True)
class GainTable:
    """Gain sets by name, each a PidGains per loop in ``loops`` order, and which set each m_0 uses."""

    loops: tuple[str, ...]
    sets: Mapping[str, tuple[PidGains, ...]]
    mode_sets: tuple[str, ...]
    """Gain-set name for m_0 = 0 … 9."""
    transition_s: float
    """T_transition (s): the duration of a Hermite gain transition; 0 switches at once."""
    speed_schedules: Mapping[str, tuple[tuple[float, str], ...]] = field(default_factory=dict)
    """Gain sets scheduled on speed, by name: (design speed in m/s, set name) pairs, speeds rising."""

    def __post_init__(self) -> None:
        if len(self.mode_sets) != len(MODE_NAMES):
            raise ControlError("gain table", f"needs a gain set for each of the {len(MODE_NAMES)} modes")
        for name, points in self.speed_schedules.items():
            if name in self.sets:
                raise ControlError("gain table", "a speed schedule may not share a gain set's name", name)
            if not points:
                raise ControlError("gain table", "a speed schedule needs at least one design speed", name)
            speeds = [speed for speed, _ in points]
            if speeds[0] < 0.0 or not all(a < b for a, b in itertools.pairwise(speeds)):
                raise ControlError("gain table", f"design speeds must rise from ≥ 0 m/s, got {speeds}", name)
            for _, set_name in points:
                if set_name not in self.sets:
                    rule = f"speed schedule uses unknown gain set {set_name!r}"
                    raise ControlError("gain table", rule, name)
        for mode, name in zip(MODE_NAMES, self.mode_sets, strict=True):
            if name not in self.sets and name not in self.speed_schedules:
                raise ControlError("gain table", f"mode uses unknown gain set {name!r}", mode)
        for name, gains in self.sets.items():
            if len(gains) != len(self.loops):
                raise ControlError("gain table", f"needs gains for the {len(self.loops)} loops", name)
        first = next(iter(self.sets.values()))
        for name, gains in self.sets.items():
            for loop, g, g0 in zip(self.loops, gains, first, strict=True):
                if (g.ti_s == float("inf")) != (g0.ti_s == float("inf")):
                    raise ControlError(
                        "gain table", "Ti must be inf in every gain set or in none", f"{name}.{loop}"
                    )
        if not self.transition_s >= 0.0:
            raise ControlError("gain table", f"transition time must be ≥ 0 s, got {self.transition_s!r}")

    def gains_at(self, name: str, speed_mps: float) -> tuple[PidGains, ...]:
        """Set ``name``'s gains; for a speed schedule, interpolated linearly at ``speed_mps``."""
        points = self.speed_schedules.get(name)
        if points is None:
            return self.sets[name]
        speeds = [speed for speed, _ in points]
        upper = bisect.bisect_right(speeds, speed_mps)
        if upper == 0:
            return self.sets[points[0][1]]
        if upper == len(points):
            return self.sets[points[-1][1]]
        (v0, name0), (v1, name1) = points[upper - 1], points[upper]
        fraction = (speed_mps - v0) / (v1 - v0)
        return tuple(
            _blend(g0, g1, fraction) for g0, g1 in zip(self.sets[name0], self.sets[name1], strict=True)
        )


class SchedulerState:
    """The set being approached, the parameters at the last switch and now, the loops whose
    parameters differ between the two, and the ticks since the switch."""

    __slots__ = ("changing", "current", "set_name", "speed", "start", "target", "ticks")

    def __init__(self, table: GainTable, m0: int, speed_mps: float = 0.0) -> None:
        self.set_name = table.mode_sets[m0]
        self.speed = speed_mps
        """The speed the target was interpolated at (a speed-scheduled set)."""
        self.target = table.gains_at(self.set_name, speed_mps)
        self.start = self.target
        self.current = self.target
        self.changing: tuple[int, ...] = ()
        self.ticks = 0


def _blend(g0: PidGains, g1: PidGains, h: float) -> PidGains:
    kp0, ti0, td0, kd0 = g0
    kp1, ti1, td1, kd1 = g1
    # tuple.__new__ skips the named tuple's keyword parsing: this runs per loop every tick of a
    # transition.
    return tuple.__new__(PidGains, (
        kp0 + (kp1 - kp0) * h,
        ti0 if ti0 == ti1 else ti0 + (ti1 - ti0) * h,
        td0 + (td1 - td0) * h,
        kd0 + (kd1 - kd0) * h,
    ))


def _changing(start: tuple[PidGains, ...], target: tuple[PidGains, ...]) -> tuple[int, ...]:
    return tuple(j for j, (a, b) in enumerate(zip(start, target, strict=True)) if a != b)


def schedule_step(
    table: GainTable, state: SchedulerState, m0: int, h_s: float, speed_mps: float = 0.0
) -> tuple[PidGains, ...]:
    """The gains of every loop for this tick in mode ``m0`` at horizontal speed ``speed_mps``;
    advances ``state`` by one sample h_s.

    At the tick of a mode change the parameters are still those reached (τ = 0); they arrive at the
    new set T_transition later. A speed-scheduled target follows the speed (in steps of
    ``SPEED_QUANTUM_MPS``), during a transition as after it.
    """
    name = table.mode_sets[m0]
    if name != state.set_name:
        state.set_name = name
        state.start = state.current
        state.speed = speed_mps
        state.target = table.gains_at(name, speed_mps)
        state.changing = _changing(state.start, state.target)
        state.ticks = 0
        return state.current
    if name in table.speed_schedules and abs(speed_mps - state.speed) >= SPEED_QUANTUM_MPS:
        state.speed = speed_mps
        settled = state.current is state.target
        state.target = table.gains_at(name, speed_mps)
        if settled:
            # A PID retuned between ticks moves no output (control.pid), so no transition is needed.
            state.current = state.target
            return state.current
        state.changing = _changing(state.start, state.target)
    if state.current is state.target:
        return state.current
    state.ticks += 1
    tau = state.ticks * h_s / table.transition_s if table.transition_s > 0.0 else 1.0
    if tau >= 1.0:
        state.current = state.target
        return state.current
    h = hermite_blend(tau)
    current = list(state.target)
    start = state.start
    for j in state.changing:
        current[j] = _blend(start[j], current[j], h)
    state.current = tuple(current)
    return state.current


@njit("boolean(float64[:, ::1], float64[:, ::1], float64[::1], float64[:, ::1], int64, float64, float64)",
      cache=True)
def transition_tick(start, target, changing, gains, ticks, h_s, transition_s):
    """:func:`schedule_step`'s tick of a transition under way, compiled for the closed loop's
    ordinary ticks: the gains at ``ticks`` samples of h_s since the switch into ``gains``' first
    rows (one per loop, Kp Ti Td Kd), the loops flagged in ``changing`` blended from ``start``,
    the others at ``target``; True once the transition is over (the gains are ``target``'s).
    The same arithmetic as :func:`hermite_blend` and ``_blend``."""
    # Element by element: an array slice assignment compiles numba's shape check and the
    # formatting of its error message, seconds of compile time for four copies of four numbers.
    tau = ticks * h_s / transition_s if transition_s > 0.0 else 1.0
    loops = target.shape[0]
    if tau >= 1.0:
        for j in range(loops):
            for i in range(4):
                gains[j, i] = target[j, i]
        return True
    h = ((HERMITE_ALPHA0[0] * tau + HERMITE_ALPHA0[1]) * tau + HERMITE_ALPHA0[2]) * tau + HERMITE_ALPHA0[3]
    for j in range(loops):
        if changing[j] == 0.0:
            for i in range(4):
                gains[j, i] = target[j, i]
            continue
        kp0, ti0, td0, kd0 = start[j, 0], start[j, 1], start[j, 2], start[j, 3]
        kp1, ti1, td1, kd1 = target[j, 0], target[j, 1], target[j, 2], target[j, 3]
        gains[j, 0] = kp0 + (kp1 - kp0) * h
        gains[j, 1] = ti0 if ti0 == ti1 else ti0 + (ti1 - ti0) * h
        gains[j, 2] = td0 + (td1 - td0) * h
        gains[j, 3] = kd0 + (kd1 - kd0) * h
    return False
