"""The FSM's ordinary ticks compiled: a tick that stays in its state (§6.1–6.5), on a packed state.

Most ticks of a flight change no state: Ground and Runup wait, Takeoff, WP_follow and WP_land
advance along their curve, Hover counts t_h towards t_hi, Descent sinks. :func:`ordinary_tick`
does such a tick on the machine's state packed in one float64 array (``F_*``, what ``FsmState``
holds but the plan, the curve and the event log), with the same arithmetic as ``fsm.step``, and
reports whether it could: every tick that makes a transition, logs an event or acts on an
external event (m_a, a safe landing, a rejoin, a runup timeout) is left to ``fsm.step``, the
reference, which the closed loop then calls (``sim.ordinary``). One compiled function per
state's concern: :func:`ground_waits`, :func:`runup_waits`, :func:`landing_goes_on`,
:func:`hover_waits`, :func:`descent_tick`; the segment tick is ``fsm.segment_tick``'s.

:func:`pack_state` and :func:`unpack_state` go between ``FsmState`` and the packed array;
``tests/fsm/test_compiled_tick.py`` checks every tick of every example's rendering against
``fsm.step``, bit for bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from smoothflight.fsm.modes import Mode
from smoothflight.fsm.segment_tick import segment_tick
from smoothflight.fsm.signals import Outputs
from smoothflight.fsm.state import FsmState, Machine
from smoothflight.fsm.step import TIME_SLACK_S

__all__ = [
    "F_SIZE",
    "M_SIZE",
    "descent_tick",
    "ground_waits",
    "hover_waits",
    "landing_goes_on",
    "machine_array",
    "ordinary_tick",
    "pack_state",
    "runup_waits",
    "unpack_state",
]

(F_MODE, F_K, F_I, F_L, F_TICKS, F_U, F_V, F_X, F_Y, F_Z, F_VX, F_VY, F_VZ, F_PSI, F_REJOIN, F_ABORTED,
 F_CARRY) = range(17)
"""Where each field of ``FsmState`` sits in the packed state (integers and flags exact in a float64)."""
F_SIZE = 17

(M_TS, M_EXACT, M_YAW_STEP, M_GROUND_TIME, M_RUNUP_TIMEOUT, M_ROTOR_TOLERANCE, M_DESCENT_HEIGHT,
 M_DESCENT_SPEED, M_DESCENT_STEP, M_DESCENT_LEAD) = range(10)
"""The machine's constants the ordinary ticks read (``Machine`` and ``FsmConfig``)."""
M_SIZE = 10

_GROUND, _RUNUP, _TAKEOFF, _HOVER, _WP_FOLLOW, _WP_LAND, _DESCENT, _END = (
    int(Mode.GROUND), int(Mode.RUNUP), int(Mode.TAKEOFF), int(Mode.HOVER), int(Mode.WP_FOLLOW),
    int(Mode.WP_LAND), int(Mode.DESCENT), int(Mode.END),
)


def machine_array(machine: Machine) -> np.ndarray:
    """The ``M_*`` constants of ``machine``."""
    config = machine.config
    return np.array(
        (machine.ts, machine.exact, machine.yaw_step, config.ground_time_s, config.runup_timeout_s,
         config.rotor_tolerance, machine.descent_height, machine.descent_speed, machine.descent_step,
         config.descent_lead_m),
        dtype=np.float64,
    )


def pack_state(state: FsmState, f: np.ndarray) -> None:
    """``state``'s numbers into the packed state ``f``, in place."""
    f[:] = (
        int(state.mode), state.k, state.i, state.l, state.ticks, state.u, state.v, state.x, state.y, state.z,
        state.vx, state.vy, state.vz, state.psi, state.rejoin, state.aborted, state.carry,
    )


def unpack_state(f: np.ndarray, like: FsmState) -> tuple[FsmState, Outputs]:
    """The ``FsmState`` and Δ of the packed state ``f``; the machine, curve and events of ``like``
    (an ordinary tick keeps them)."""
    (mode, k, i, l, ticks, u, v, x, y, z, vx, vy, vz, psi, rejoin, aborted, carry) = f.tolist()  # noqa: E741 - Γ's l
    m0 = int(mode)
    state = FsmState(
        like.machine, Mode(m0), int(k), int(i), l, int(ticks), u, v, x, y, z, vx, vy, vz, psi, like.curve,
        rejoin != 0.0, aborted != 0.0, like.events, carry,
    )
    return state, Outputs(x, y, z, vx, vy, vz, psi, m0)


@njit("boolean(float64[::1], float64[::1])", cache=True)
def ground_waits(f, m):
    """Ground (§6.1) stays Ground this tick: its reference stands still and the ground time is not
    over (or a runup timed out: it holds until the pilot cycles m_a)."""
    if f[F_VX] != 0.0 or f[F_VY] != 0.0 or f[F_VZ] != 0.0:
        return False
    return f[F_ABORTED] != 0.0 or f[F_TICKS] * m[M_TS] < m[M_GROUND_TIME] - TIME_SLACK_S


@njit("boolean(float64[::1], float64[::1], float64)", cache=True)
def runup_waits(f, m, ratio):
    """Runup (§6.1) stays Runup: Ω/Ω_nom is not within the tolerance of 1 and the timeout is not over."""
    if abs(ratio - 1.0) <= m[M_ROTOR_TOLERANCE]:
        return False
    return f[F_TICKS] * m[M_TS] < m[M_RUNUP_TIMEOUT] - TIME_SLACK_S


@njit("boolean(float64[::1], boolean, float64)", cache=True)
def landing_goes_on(m, touchdown, height):
    """WP_land goes on along its curve: no touchdown, and the height (the sonar's, else −z) above
    the mission's ``descent_height``."""
    return not touchdown and height > m[M_DESCENT_HEIGHT]


@njit("boolean(float64[::1], float64[::1], float64[::1])", cache=True)
def hover_waits(f, m, hover_times):
    """Hover (§6.3) stays Hover: stopped, no safe landing or rejoin pending, and t_h (with the
    ``carry`` before its first tick) short of the waypoint's t_hi."""
    if f[F_VX] != 0.0 or f[F_VY] != 0.0 or f[F_VZ] != 0.0:
        return False
    if f[F_ABORTED] != 0.0 or f[F_REJOIN] != 0.0:
        return False
    elapsed = f[F_CARRY] + f[F_TICKS] * m[M_TS]
    return elapsed < hover_times[int(f[F_I])] - TIME_SLACK_S


@njit("void(float64[::1], float64[::1], float64)", cache=True)
def descent_tick(f, m, z_report):
    """Descent (§6.5) of a planned landing, in place: the sink rate ramped towards the mission's
    ``descent_speed``, the reference kept at most ``descent_lead_m`` below the vehicle."""
    v_previous = f[F_V]
    change = m[M_DESCENT_SPEED] - v_previous
    limit = m[M_DESCENT_STEP]
    v = v_previous + (limit if change > limit else -limit if change < -limit else change)
    ts = m[M_TS]
    z = f[F_Z] + ts * v
    lowest = z_report + m[M_DESCENT_LEAD]
    f[F_L] += ts * v
    f[F_TICKS] += 1.0
    f[F_V] = v
    f[F_Z] = z if not z > lowest else lowest
    f[F_VX] = f[F_VY] = 0.0
    f[F_VZ] = v
    f[F_REJOIN] = f[F_ABORTED] = 0.0
    f[F_CARRY] = 0.0
    f[F_K] += 1.0


@njit("boolean(float64[::1], float64[::1], float64[::1], float64[::1], float64, boolean, float64, float64)",
      cache=True)
def ordinary_tick(f, curve, m, hover_times, ratio, touchdown, z_report, height_agl):
    """One tick of ``fsm.step`` on the packed state ``f``, in place, when it stays in its state;
    False (``f`` untouched) when the tick is one for ``fsm.step``: a transition, Off, Pilot_assist,
    End or a stop braked, a safe landing's hover or descent, a rejoin's hover.

    ``curve`` is the state's ``Curve.packed``; the report's m_a is 1 and it commands no safe
    landing (the caller leaves those ticks to ``fsm.step``): ``ratio`` Ω/Ω_nom, ``touchdown``,
    the reported z (skids) and height above ground (NaN: none).
    """
    mode = int(f[F_MODE])
    if mode in (_GROUND, _END):
        if mode == _GROUND and not ground_waits(f, m):
            return False
        if mode == _END and (f[F_VX] != 0.0 or f[F_VY] != 0.0 or f[F_VZ] != 0.0):
            return False
    elif mode == _RUNUP:
        if not runup_waits(f, m, ratio):
            return False
    elif mode == _HOVER:
        if not hover_waits(f, m, hover_times):
            return False
    elif mode in (_TAKEOFF, _WP_FOLLOW, _WP_LAND):
        if mode == _WP_LAND:
            height = height_agl if height_agl == height_agl else -z_report
            if not landing_goes_on(m, touchdown, height):
                return False
        l1, u, v, x, y, z, vx, vy, vz, psi = segment_tick(
            curve, f[F_L], f[F_U], f[F_V], f[F_X], f[F_Y], f[F_Z], f[F_PSI], m[M_TS], m[M_EXACT] != 0.0,
            mode == _WP_FOLLOW, m[M_YAW_STEP],
        )
        if u != u:
            return False  # the segment ends: a transition
        f[F_L], f[F_U], f[F_V], f[F_X], f[F_Y], f[F_Z] = l1, u, v, x, y, z
        f[F_VX], f[F_VY], f[F_VZ], f[F_PSI] = vx, vy, vz, psi
        f[F_REJOIN] = f[F_ABORTED] = 0.0
    elif mode == _DESCENT:
        if touchdown or f[F_ABORTED] != 0.0:
            return False
        descent_tick(f, m, z_report)
        return True
    else:
        return False
    # Held states and segments: t_h and k count on.
    f[F_TICKS] += 1.0
    f[F_K] += 1.0
    return True
