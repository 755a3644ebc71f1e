"""The compiled middle of a closed-loop tick (sim/loop.py): cascade, log row k, envelope, plant.

After the FSM output Δ_k and the hold mode are known (Python), one call does what is only
arithmetic and copying:

1. the autopilot's cascade (``control.autopilot.cascade``) writes δ_k and φ_ref, θ_ref into the
   autopilot's ``out`` array;
2. row k of the preallocated log table gets Δ_k, the attitude references, x(t_k) and δ_k;
3. x(t_k) is checked against the simulator's envelope (the ``OUTSIDE_ENVELOPE`` flag; the loop
   says which limit and stops);
4. the plant advances x in place over [t_k, t_k+1) with δ_k and the wind held, and x(t_k+1) is
   checked to be finite (``NOT_FINITE``; the loop stops at the next tick, before using it).

:func:`control_and_advance` is the whole of it, for the loop without actuator faults; with them
(or with the cascade timed alone) the loop calls :func:`control`, puts the servos' positions into
the control vector itself, and calls :func:`record_and_advance`.

The inputs come packed in two arrays besides the autopilot's, the plant's and the log's:
``reference`` (Δ_k, the feed-forward's last values, k, m_a, contact, the hold mode, the sticks
held: ``REF_*``), which the loop writes every tick with one ``struct`` call (the sticks held with
a second one when they change), and ``run`` (the c.g. offset, the envelope, T_s,
the sub-steps: ``RUN_*``), written once.

Why compiled: every crossing from Python into numba costs ≈ 0.3 µs plus ≈ 0.1 µs per array and
≈ 0.02 µs per number passed, and packing the log row from Python ≈ 1.4 µs, where the whole tick
has 20 µs at 1,000× real time. The arithmetic is the plain-Python tick's (no fastmath here; the
cascade and the plant keep their own settings), so the log is the same, bit for bit.
"""

from __future__ import annotations

import math

from numba import njit

from smoothflight.control.autopilot import OUT_PHI_REF, OUT_THETA_REF, OUT_THR, cascade
from smoothflight.plant import state as st
from smoothflight.plant.integrate import LIFTOFF, advance_tick
from smoothflight.sim.log import INDEX, INPUT_START, STATE_START

OUTSIDE_ENVELOPE = LIFTOFF << 1
"""x(t_k) is outside the envelope: beyond the tilt, the speed or the distance from the reference."""
NOT_FINITE = LIFTOFF << 2
"""x(t_k+1) has a NaN or an infinity."""

M0, M_A, CONTACT = INDEX["m0"], INDEX["m_a"], INDEX["contact"]
X_FSM, PHI_REF, THETA_REF = INDEX["x_fsm"], INDEX["phi_ref"], INDEX["theta_ref"]
N_STICKS = OUT_THR + 1

# The tick's two packed inputs (float64 arrays). ``reference``, written every tick: Δ_k, what the
# cascade holds and feeds forward, and the tick's integers.
REF_X, REF_Y, REF_Z, REF_VX, REF_VY, REF_VZ, REF_PSI, REF_M0 = range(8)
"""Δ_k: x_fsm, y_fsm, z_fsm (skids), v_fsm, ψ_fsm and m₀."""
REF_PSI_LAST, REF_V_D_LAST = 8, 9
"""The previous tick's ψ_fsm and v_fsm,d (the heading-rate and climb-acceleration feed-forward)."""
REF_K, REF_M_A, REF_CONTACT, REF_HOLD = 10, 11, 12, 13
"""k, m_a, the skids' contact at t_k and the cascade's hold mode (integers, exact in a float64)."""
REF_HELD = 14
"""The five sticks the cascade holds (``control.autopilot.begin_tick``), δ_col … δ_t: last, so
that the loop rewrites them only when they change."""
REFERENCE_SIZE = REF_HELD + N_STICKS
# ``run``, fixed for a run.
RUN_OFFSET, RUN_MAX_TILT, RUN_MAX_SPEED_SQ, RUN_MAX_DISTANCE_SQ, RUN_TS = range(5)
RUN_SUBSTEPS, RUN_COPY_STICKS = 5, 6
"""The c.g.'s height above the skids, the envelope (tilt, speed², distance²), T_s, the RK4
sub-steps per tick; and 1 when δ_k goes from ``out`` into ``controls``, 0 when the caller has put
the servos' positions there."""
RUN_SIZE = 7

INSIDE, ATTITUDE, SPEED, DISTANCE = range(4)
"""What :func:`envelope_breach` finds: inside, or the first limit left."""

_STATE = "float64[::1]"
_ARRAY = "float64[:, ::1]"
_TAIL = f"{_ARRAY}, {_STATE}, {_STATE}, {_STATE}, {_STATE}, {_STATE}, {_ARRAY}, {_STATE}"
"""table, reference, run, out, x, controls, the wind series, plant parameters."""
_AUTOPILOT = f"{_ARRAY}, {_ARRAY}, {_ARRAY}, {_STATE}, {_STATE}"
"""The autopilot's pids, gains, limits, constants, and the state it sees."""


@njit(f"int64({_STATE}, {_STATE}, {_STATE})", cache=True)
def envelope_breach(x, reference, run):
    """The simulator's envelope (``sim.loop.Envelope``): the first of its limits that the plant
    state ``x`` has left, tilt (|φ| or |θ|), speed |(u, v, w)|, distance from Δ_k's point; or
    INSIDE."""
    tilt = run[RUN_MAX_TILT]
    phi, theta = x[st.PHI], x[st.THETA]
    if phi > tilt or phi < -tilt or theta > tilt or theta < -tilt:
        return ATTITUDE
    if x[st.U] * x[st.U] + x[st.V] * x[st.V] + x[st.W] * x[st.W] > run[RUN_MAX_SPEED_SQ]:
        return SPEED
    dx, dy = x[st.X] - reference[REF_X], x[st.Y] - reference[REF_Y]
    dz = x[st.Z] + run[RUN_OFFSET] - reference[REF_Z]
    if dx * dx + dy * dy + dz * dz > run[RUN_MAX_DISTANCE_SQ]:
        return DISTANCE
    return INSIDE


@njit(f"int64({_TAIL})", cache=True)
def record_and_advance(table, reference, run, out, x, controls, wind_ned, params):
    """Steps 2–4 of the module docstring; returns ``plant.integrate``'s flags with this module's.

    Δ_k is in the mission's frame (skids), x in the plant's (c.g.): ``run[RUN_OFFSET]`` is the
    c.g.'s height above the skids. The row logs what the plant gets.
    """
    if run[RUN_COPY_STICKS] != 0.0:
        for j in range(N_STICKS):
            controls[j] = out[j]
    k = int(reference[REF_K])
    row = table[k]
    row[M0], row[M_A], row[CONTACT] = reference[REF_M0], reference[REF_M_A], reference[REF_CONTACT]
    for j in range(REF_M0):
        row[X_FSM + j] = reference[j]
    row[PHI_REF], row[THETA_REF] = out[OUT_PHI_REF], out[OUT_THETA_REF]
    for j in range(x.shape[0]):
        row[STATE_START + j] = x[j]
    for j in range(N_STICKS):
        row[INPUT_START + j] = controls[j]
    flags = 0
    if envelope_breach(x, reference, run) != INSIDE:
        flags |= OUTSIDE_ENVELOPE
    flags |= advance_tick(x, controls, wind_ned[k], run[RUN_TS], int(run[RUN_SUBSTEPS]), params)
    for j in range(x.shape[0]):
        if not math.isfinite(x[j]):
            flags |= NOT_FINITE
            break
    return flags


@njit(f"void({_AUTOPILOT}, {_STATE}, {_STATE}, {_STATE})", cache=True)
def control(pids, gains, limits, constants, xc, reference, run, out):
    """Step 1: the cascade (``control.autopilot.cascade``) on ``xc``, the state the autopilot sees,
    with Δ_k moved from the skids to the c.g.; writes ``out``."""
    cascade(
        pids, gains, limits, constants, xc, reference[REF_X], reference[REF_Y],
        reference[REF_Z] - run[RUN_OFFSET], reference[REF_VX], reference[REF_VY], reference[REF_VZ],
        reference[REF_PSI], reference[REF_PSI_LAST], reference[REF_V_D_LAST], int(reference[REF_HOLD]),
        reference[REF_HELD], reference[REF_HELD + 1], reference[REF_HELD + 2], reference[REF_HELD + 3],
        reference[REF_HELD + 4], out,
    )


@njit(f"int64({_AUTOPILOT}, {_TAIL})", cache=True)
def control_and_advance(
    pids, gains, limits, constants, xc, table, reference, run, out, x, controls, wind_ned, params
):
    """Steps 1–4: :func:`control`, then :func:`record_and_advance`."""
    control(pids, gains, limits, constants, xc, reference, run, out)
    return record_and_advance(table, reference, run, out, x, controls, wind_ned, params)
