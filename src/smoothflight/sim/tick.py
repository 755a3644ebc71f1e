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
(or paced at wall-clock time, to measure the cascade alone) the loop calls the cascade, puts the
servos' positions into the control vector itself, and calls :func:`record_and_advance`.

Why compiled: every crossing from Python into numba costs ≈ 0.3 µs plus ≈ 0.1 µs per array and
≈ 0.02 µs per number passed, and packing the log row from Python ≈ 1.4 µs; the tick has 20 µs
in all at 1,000× real time. The arithmetic is the plain-Python tick's (no fastmath
here; the cascade and the plant keep their own settings), so the log is the same, bit for bit.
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

_RECORD_ARGUMENTS = (
    "float64[:, ::1], int64, int64, int64, int64, " + "float64, " * 8 + "float64[::1], " + "float64, " * 3
    + "float64[::1], float64[::1], float64[:, ::1], float64, int64, float64[::1]"
)
"""table, k, m₀, m_a, contact, Δ_k (7) and the reference offset, out, the envelope (3), x,
controls, the wind series, T_s, sub-steps, plant parameters."""


@njit("int64(boolean, " + _RECORD_ARGUMENTS + ")", cache=True)
def record_and_advance(
    copy_sticks, table, k, m0, m_a, contact, x_fsm, y_fsm, z_fsm, vx_fsm, vy_fsm, vz_fsm, psi_fsm, offset,
    out, max_tilt, max_speed_sq, max_distance_sq, x, controls, wind_ned, dt, substeps, params,
):
    """Steps 2–4 of the module docstring; returns ``plant.integrate``'s flags with this module's.

    Δ_k is in the mission's frame (skids), x in the plant's (c.g.): ``offset`` is the c.g.'s
    height above the skids. With ``copy_sticks`` δ_k goes from ``out`` into ``controls``;
    without, the caller has put the servos' positions there. The row logs what the plant gets.
    """
    if copy_sticks:
        for j in range(N_STICKS):
            controls[j] = out[j]
    row = table[k]
    row[M0], row[M_A], row[CONTACT] = m0, m_a, contact
    row[X_FSM], row[X_FSM + 1], row[X_FSM + 2] = x_fsm, y_fsm, z_fsm
    row[X_FSM + 3], row[X_FSM + 4], row[X_FSM + 5], row[X_FSM + 6] = vx_fsm, vy_fsm, vz_fsm, psi_fsm
    row[PHI_REF], row[THETA_REF] = out[OUT_PHI_REF], out[OUT_THETA_REF]
    for j in range(x.shape[0]):
        row[STATE_START + j] = x[j]
    for j in range(N_STICKS):
        row[INPUT_START + j] = controls[j]
    flags = 0
    phi, theta = x[st.PHI], x[st.THETA]
    dx, dy, dz = x[st.X] - x_fsm, x[st.Y] - y_fsm, x[st.Z] + offset - z_fsm
    if (
        phi > max_tilt or phi < -max_tilt or theta > max_tilt or theta < -max_tilt
        or x[st.U] * x[st.U] + x[st.V] * x[st.V] + x[st.W] * x[st.W] > max_speed_sq
        or dx * dx + dy * dy + dz * dz > max_distance_sq
    ):
        flags |= OUTSIDE_ENVELOPE
    flags |= advance_tick(x, controls, wind_ned[k], dt, substeps, params)
    for j in range(x.shape[0]):
        if not math.isfinite(x[j]):
            flags |= NOT_FINITE
            break
    return flags


@njit(
    "int64(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], float64[::1], float64, float64, "
    "int64, " + "float64, " * 5 + _RECORD_ARGUMENTS + ")",
    cache=True,
)
def control_and_advance(
    pids, gains, limits, constants, xc, psi_fsm_last, v_d_fsm_last, hold, hold_col, hold_lon, hold_lat,
    hold_ped, hold_t, table, k, m0, m_a, contact, x_fsm, y_fsm, z_fsm, vx_fsm, vy_fsm, vz_fsm, psi_fsm,
    offset, out, max_tilt, max_speed_sq, max_distance_sq, x, controls, wind_ned, dt, substeps, params,
):
    """Steps 1–4: the cascade on ``xc`` (the state the autopilot sees; its arguments as
    ``control.autopilot.cascade`` takes them), then :func:`record_and_advance`."""
    cascade(
        pids, gains, limits, constants, xc, x_fsm, y_fsm, z_fsm - offset, vx_fsm, vy_fsm, vz_fsm, psi_fsm,
        psi_fsm_last, v_d_fsm_last, hold, hold_col, hold_lon, hold_lat, hold_ped, hold_t, out,
    )
    return record_and_advance(
        True, table, k, m0, m_a, contact, x_fsm, y_fsm, z_fsm, vx_fsm, vy_fsm, vz_fsm, psi_fsm, offset, out,
        max_tilt, max_speed_sq, max_distance_sq, x, controls, wind_ned, dt, substeps, params,
    )
