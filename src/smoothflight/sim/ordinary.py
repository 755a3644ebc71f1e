"""The closed loop's ordinary ticks in one compiled call: many ticks without a return to Python.

Most ticks of a flight do nothing but arithmetic: the FSM stays in its state, the gain scheduler
is settled or blends a transition, the hold mode is the ground's, the lift-off's or flying, the
health monitor finds nothing, the run neither ends nor leaves the envelope. :func:`fly_ordinary`
flies such ticks one after the other, each as ``sim.loop.Simulation.step`` flies it and with the
same arithmetic (the FSM's ordinary tick ``fsm.compiled_tick``, the scheduler's
``control.schedule.transition_tick``, the monitor's ``sim.health.rotor_ticks_after``, then the
tick of ``sim.tick.control_and_advance``), and stops before the first tick that needs Python:

- the FSM makes a transition or acts on an external event (``fsm.compiled_tick.ordinary_tick``
  says it cannot do the tick);
- m_a = 0 (the pilot's sticks), the gain scheduler switches sets or may re-interpolate a
  speed-scheduled set (the speed is within ``SPEED_MARGIN`` of moving by a quantum: its exact
  value is CPython's ``math.hypot``, which the compiled ``hypot`` can miss by an ulp);
- the monitor trips, End is reached, x(t_k) is outside the envelope, x is not finite, the tick
  is the last one before the time limit or the one a fault starts at (``stop_k``).

Every check of a tick comes before anything of it is written (but Δ_k into the tick's
``reference`` array, which ``step`` writes again), so the tick it stops before is flown whole by
``Simulation.step``, the reference. The loop uses it where no Python runs inside a
tick anyway (no estimator, no sensor or actuator fault, not timed; docs/sim.md "Speed").
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from smoothflight.control.autopilot import (
    FLY,
    GROUND_HOLD,
    OUT_VE,
    OUT_VN,
    TAKEOFF_MODE,
    TAKEOFF_ON_SKIDS,
    AutopilotConfig,
    AutopilotState,
    end_tick,
)
from smoothflight.control.pid import PidGains
from smoothflight.control.schedule import SPEED_QUANTUM_MPS, transition_tick
from smoothflight.fsm import FsmState, Machine, Mode, Outputs
from smoothflight.fsm.compiled_tick import (
    F_MODE,
    F_PSI,
    F_SIZE,
    F_VX,
    F_VY,
    F_VZ,
    F_X,
    F_Y,
    F_Z,
    machine_array,
    ordinary_tick,
    pack_state,
    unpack_state,
)
from smoothflight.native import entry
from smoothflight.plant import state as st
from smoothflight.plant.integrate import ON_GROUND, TOUCHDOWN
from smoothflight.sim.health import HealthLimits, HealthState, rotor_ticks_after
from smoothflight.sim.tick import (
    INSIDE,
    NOT_FINITE,
    REF_CONTACT,
    REF_HOLD,
    REF_K,
    REF_M0,
    REF_M_A,
    REF_PSI_LAST,
    REF_V_D_LAST,
    control_and_advance,
    envelope_breach,
)

__all__ = [
    "LOOP_SIZE",
    "SCHEDULE_SIZE",
    "SPEED_MARGIN",
    "OrdinaryRun",
    "fly_ordinary",
]

(L_K, L_STOP_K, L_FLAGS, L_CONTACT, L_PSI_LAST, L_V_D_LAST, L_HOLD, L_OFFSET, L_OMEGA_NOM, L_MAX_DISTANCE,
 L_MAX_TILT, L_MIN_RATIO, L_ROTOR_TICKS, L_PERSISTENT) = range(14)
"""The loop's numbers (``loop`` array): the next tick k, the tick to stop before, the last tick's
flags and contact, the autopilot's last ψ_fsm and v_fsm,d and hold mode, the c.g. offset, Ω_nom,
the health limits and the monitor's rotor-speed count."""
LOOP_SIZE = 14

S_TICKS, S_SETTLED, S_SPEED, S_ON_SPEED, S_TRANSITION, S_H = range(6)
"""The gain scheduler's numbers (``schedule`` array): ticks since the switch, 1 when settled, the
speed of the last interpolation, 1 when the set is scheduled on speed, T_transition, h."""
SCHEDULE_SIZE = 6

SPEED_MARGIN = 1e-9
"""m/s: a speed this close to moving by a quantum since the last interpolation is left to Python."""

_GROUND_MODES_TOP = int(Mode.RUNUP)
_END = int(Mode.END)
_Z, _OMEGA = st.Z, st.OMEGA
_new = tuple.__new__

_M = "float64[::1]"
_A = "float64[:, ::1]"
_SIGNATURE = (
    f"int64({_M}, {_M}, {_M}, {_M}, {_M}, "  # fsm, scratch, curve, machine, hover times
    f"{_A}, {_A}, {_M}, {_M}, {_M}, "  # scheduler: start, target, changing, same set per m0, numbers
    f"{_A}, {_A}, {_A}, {_M}, {_M}, "  # autopilot: pids, gains, limits, constants, out
    f"{_A}, {_M}, {_M}, {_M}, {_M}, {_A}, {_M}, {_M}, {_M})"  # table … params (sim.tick), m_a, loop
)


@njit(_SIGNATURE, cache=True)
def fly_ordinary(
    fsm, scratch, curve, machine, hover_times,
    start, target, changing, same_set, schedule,
    pids, gains, limits, constants, ap_out,
    table, reference, run, x, controls, wind, params, m_a_at, loop,
):
    """Fly ticks from ``loop[L_K]`` until one needs Python (module docstring) or ``loop[L_STOP_K]``;
    every array is updated in place as ``Simulation.step`` would; returns the ticks flown."""
    k = int(loop[L_K])
    stop_k = int(loop[L_STOP_K])
    flags = int(loop[L_FLAGS])
    contact = int(loop[L_CONTACT])
    offset, omega_nom = loop[L_OFFSET], loop[L_OMEGA_NOM]
    persistent = int(loop[L_PERSISTENT])
    rotor_ticks = int(loop[L_ROTOR_TICKS])
    flown = 0
    while k < stop_k:
        if flags & NOT_FINITE or m_a_at[k] != 1.0:
            break
        m0 = int(fsm[F_MODE])
        x_fsm, y_fsm, z_fsm = fsm[F_X], fsm[F_Y], fsm[F_Z]
        vx, vy, vz, psi = fsm[F_VX], fsm[F_VY], fsm[F_VZ], fsm[F_PSI]
        if m0 == _END and vx == 0.0 and vy == 0.0 and vz == 0.0:
            break
        reference[0], reference[1], reference[2], reference[3] = x_fsm, y_fsm, z_fsm, vx
        reference[4], reference[5], reference[6], reference[REF_M0] = vy, vz, psi, m0
        if envelope_breach(x, reference, run) != INSIDE:
            break
        # The scheduler: no switch of sets, no re-interpolation on speed this tick.
        if same_set[m0] == 0.0:
            break
        if schedule[S_ON_SPEED] != 0.0:
            speed = math.hypot(ap_out[OUT_VN], ap_out[OUT_VE])
            if abs(speed - schedule[S_SPEED]) >= SPEED_QUANTUM_MPS - SPEED_MARGIN:
                break
        rotor = rotor_ticks_after(
            x, x_fsm, y_fsm, z_fsm, m0, offset, omega_nom, loop[L_MAX_DISTANCE], loop[L_MAX_TILT],
            loop[L_MIN_RATIO], rotor_ticks, persistent,
        )
        if rotor < 0:
            break
        # Element by element (here and below): a slice assignment compiles numba's shape check
        # and its error message, seconds of compile time.
        for i in range(F_SIZE):
            scratch[i] = fsm[i]
        ratio, z_report = x[_OMEGA] / omega_nom, x[_Z] + offset
        if not ordinary_tick(scratch, curve, machine, hover_times, ratio, contact == 1, z_report, math.nan):
            break
        # Every check passed: the tick is flown.
        if schedule[S_SETTLED] == 0.0:
            schedule[S_TICKS] += 1.0
            if transition_tick(start, target, changing, gains, int(schedule[S_TICKS]), schedule[S_H],
                               schedule[S_TRANSITION]):
                schedule[S_SETTLED] = 1.0
        if m0 <= _GROUND_MODES_TOP:
            hold = GROUND_HOLD
        elif m0 == TAKEOFF_MODE and contact == 1:
            hold = TAKEOFF_ON_SKIDS
        else:
            hold = FLY
        reference[REF_PSI_LAST], reference[REF_V_D_LAST] = loop[L_PSI_LAST], loop[L_V_D_LAST]
        reference[REF_K], reference[REF_M_A], reference[REF_CONTACT] = k, 1.0, contact
        reference[REF_HOLD] = hold
        flags = control_and_advance(
            pids, gains, limits, constants, x, table, reference, run, ap_out, x, controls, wind, params
        )
        loop[L_PSI_LAST], loop[L_V_D_LAST], loop[L_HOLD] = psi, vz, hold
        rotor_ticks = rotor
        for i in range(F_SIZE):
            fsm[i] = scratch[i]
        contact = 1 if flags & (ON_GROUND | TOUCHDOWN) else 0
        k += 1
        flown += 1
    loop[L_K], loop[L_FLAGS], loop[L_CONTACT], loop[L_ROTOR_TICKS] = k, flags, contact, rotor_ticks
    return flown


_fly_ordinary = entry(fly_ordinary)
"""Called without numba's type dispatch (``smoothflight.native``): every array is built here."""


class OrdinaryRun:
    """A run's arrays for :func:`fly_ordinary` and the translation between them and the loop's
    Python objects (the FSM state, the autopilot's and the health monitor's state)."""

    __slots__ = (
        "arrays", "changing", "config", "fsm", "loop", "machine", "same_set", "schedule", "start", "stop_k",
        "target",
    )

    def __init__(
        self,
        machine: Machine,
        config: AutopilotConfig,
        limits: HealthLimits,
        health: HealthState,
        m_a_at: list[int],
        offset_m: float,
        omega_nom: float,
        stop_k: int,
        plant: tuple[np.ndarray, ...],
    ) -> None:
        self.config, self.stop_k = config, stop_k
        self.fsm = np.zeros(F_SIZE)
        self.machine = machine_array(machine)
        loops = len(config.table.loops)
        self.start, self.target = np.zeros((loops, 4)), np.zeros((loops, 4))
        self.changing, self.same_set = np.zeros(loops), np.zeros(len(config.table.mode_sets))
        self.schedule = np.zeros(SCHEDULE_SIZE)
        self.schedule[[S_TRANSITION, S_H]] = config.table.transition_s, config.h_s
        self.loop = np.zeros(LOOP_SIZE)
        fixed = [L_STOP_K, L_OFFSET, L_OMEGA_NOM, L_MAX_DISTANCE, L_MAX_TILT, L_MIN_RATIO, L_PERSISTENT]
        self.loop[fixed] = (
            stop_k, offset_m, omega_nom, limits.max_distance_m, limits.max_tilt_rad,
            limits.min_rotor_speed_ratio, health.persistent_ticks,
        )
        table, reference, run, x, controls, wind, params = plant
        self.arrays = (
            np.array(machine.hover_times, dtype=np.float64), table, reference, run, x, controls, wind, params,
            np.asarray(m_a_at, dtype=np.float64),
        )

    def fly(
        self, k: int, flags: int, contact: int, state: FsmState, ap: AutopilotState, health: HealthState,
        until_k: int | None = None,
    ) -> int:
        """Fly the ordinary ticks from tick ``k`` on (:func:`fly_ordinary`), before ``until_k`` if
        given; the ticks flown."""
        loop, schedule, scheduler = self.loop, self.schedule, ap.schedule
        stop_k = self.stop_k if until_k is None else min(self.stop_k, until_k)
        # Element by element: numpy's fancy-index assignment costs microseconds a call, and a live
        # vehicle makes a call every few ticks.
        loop[L_K], loop[L_STOP_K], loop[L_FLAGS], loop[L_CONTACT] = k, stop_k, flags, contact
        loop[L_PSI_LAST], loop[L_V_D_LAST], loop[L_ROTOR_TICKS] = ap.psi_fsm, ap.v_d_fsm, health.rotor_ticks
        pack_state(state, self.fsm)
        table = self.config.table
        settled = scheduler.current is scheduler.target
        schedule[S_TICKS], schedule[S_SETTLED] = scheduler.ticks, settled
        schedule[S_SPEED], schedule[S_ON_SPEED] = scheduler.speed, scheduler.set_name in table.speed_schedules
        self.same_set[:] = [name == scheduler.set_name for name in table.mode_sets]
        if not settled:
            self.start[:], self.target[:] = scheduler.start, scheduler.target
            self.changing[:] = 0.0
            self.changing[list(scheduler.changing)] = 1.0
        hover_times, table_, reference, run, x, controls, wind, params, m_a = self.arrays
        return _fly_ordinary(
            self.fsm, np.empty(F_SIZE), state.curve.packed, self.machine, hover_times,
            self.start, self.target, self.changing, self.same_set, schedule,
            ap.pids, ap.gains, ap.limits, ap.constants, ap.out,
            table_, reference, run, x, controls, wind, params, m_a, loop,
        )

    def result(
        self, state: FsmState, ap: AutopilotState, health: HealthState
    ) -> tuple[int, int, int, FsmState, Outputs]:
        """After :meth:`fly` flew ticks from ``state``: the autopilot's and the monitor's state
        brought up to date, and (k, flags, contact, the FSM state, Δ) of the next tick."""
        loop, scheduler = self.loop, ap.schedule
        health.rotor_ticks = int(loop[L_ROTOR_TICKS])
        ap.hold = int(loop[L_HOLD])
        end_tick(ap, float(loop[L_PSI_LAST]), float(loop[L_V_D_LAST]))
        if scheduler.current is not scheduler.target:
            scheduler.ticks = int(self.schedule[S_TICKS])
            if self.schedule[S_SETTLED] != 0.0:
                scheduler.current = scheduler.target
            else:
                rows = ap.gains[:len(scheduler.target)].tolist()
                scheduler.current = tuple(_new(PidGains, row) for row in rows)
            ap.gains_source = scheduler.current
        fsm, out = unpack_state(self.fsm, state)
        return int(loop[L_K]), int(loop[L_FLAGS]), int(loop[L_CONTACT]), fsm, out
