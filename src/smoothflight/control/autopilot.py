"""The autopilot of Fig. 2: FSM output ⟨x_fsm, v_fsm, ψ, m_0⟩ + vehicle state → δ_col, δ_lon, δ_lat,
δ_ped, δ_t, with the safety pilot's override m_a / δ_man.

Cascade (docs/control.md), one PID of ``control.pid`` per loop, gains from the scheduler:

    pos_n, pos_e  x_fsm − x (NED)        → velocity command   (P; v_fsm is the feed-forward)
    vel_n, vel_e  velocity command − v   → acceleration command (PI)
                  rotated to the heading frame: θ_ref = θ_trim − a_fwd / g, φ_ref = φ_trim + a_right / g
    roll, pitch   φ_ref − φ, θ_ref − θ   → δ_lat, δ_lon       (P on attitude, D on the Euler rate)
    alt           z_fsm − z              → climb-rate command (P; −v_fsm,z is the feed-forward)
    climb         climb command − climb  → δ_col              (PI about the trim collective)
    yaw           wrap(ψ_fsm − ψ)        → δ_ped              (PID, D on ψ̇; trim, collective and
                                                                heading-rate feed-forward)
    gov           Ω_c − Ω                → δ_t                (PI about the trim throttle)

With the collective servo stuck (FLY_ON_ROTOR_SPEED, docs/faults.md) the collective stays where the
servo is and the climb loop drives the governor's rotor-speed command instead (at a fixed
collective the thrust goes with Ω²: a lower Ω descends):

    climb_rotor   climb command − climb  → Ω_c                (PI about Ω_nom, not scheduled; the
                                                                heave model's inverse of the
                                                                reference climb as feed-forward)

Bumpless transfer (Fig. 2): when the pilot has the sticks (m_a = 0), or on the ground before
takeoff (Off, Ground, Runup: the ground sticks), every loop tracks: the actuator loops follow the
stick applied, and each outer loop follows what its inner loop measures (velocity, acceleration
implied by the attitude, climb rate), so that the first automatic tick continues from there.
"""

from __future__ import annotations

import itertools
import math
import struct
from dataclasses import dataclass

import numpy as np
from numba import njit

from smoothflight.control.manual import Sticks
from smoothflight.control.pid import INTEGRAL, STATE_SIZE, PidGains, PidLimits, pid_row_update
from smoothflight.control.schedule import GainTable, SchedulerState, schedule_step

U, V, W, P, Q, R, PHI, THETA, PSI, A1, B1, OMEGA, X, Y, Z = range(15)
"""Indices of the vehicle state, in the order of ARCHITECTURE.md."""

LOOPS = ("pos_n", "pos_e", "vel_n", "vel_e", "roll", "pitch", "alt", "climb", "yaw", "gov")
"""The PID array, in the order of every gain set."""
POS_N, POS_E, VEL_N, VEL_E, ROLL, PITCH, ALT, CLIMB, YAW, GOV = range(len(LOOPS))
CLIMB_ROTOR = len(LOOPS)
"""The row, after the scheduled loops, of the climb loop on rotor speed: one gain set, flown only
with the collective stuck."""

_new = tuple.__new__
"""Builds the Sticks from a tuple without its keyword-parsing ``__new__`` (twice as fast)."""

_GAIN_ROWS = struct.Struct(f"={len(LOOPS) * len(PidGains._fields)}d")
"""The scheduled rows of ``AutopilotState.gains`` (Kp, Ti, Td, Kd per loop) as one struct."""

GROUND_MODES = frozenset({0, 1, 2})
"""Off, Ground, Runup: the vehicle sits on the ground with the ground sticks applied."""

FLY, GROUND_HOLD, MANUAL, FLY_ON_ROTOR_SPEED = 0, 1, 2, 3
"""What the cascade does this tick: fly; hold the ground sticks (the governor flies); pass the
pilot's sticks (every loop tracks); fly with the collective held where its stuck servo is, the
climb loop commanding Ω_c."""

(COL_TRIM, LON_TRIM, LAT_TRIM, PED_TRIM, THR_TRIM, PHI_TRIM, THETA_TRIM, OMEGA_C, PED_PER_COL, H, G,
 YAW_RATE_FF_MAX, OMEGA_PER_CLIMB, OMEGA_PER_CLIMB_ACCEL, CLIMB_ACCEL_FF_MAX) = range(15)
"""The cascade's constants, in the order of ``AutopilotState.constants``."""

(OUT_COL, OUT_LON, OUT_LAT, OUT_PED, OUT_THR, OUT_PHI_REF, OUT_THETA_REF, OUT_VN, OUT_VE, OUT_VD,
 OUT_OMEGA_C) = range(11)
"""What one cascade tick writes: the sticks applied, the attitude references, the NED velocity,
the governor's Ω_c."""


@dataclass(frozen=True)
class Trim:
    """The hover trim the loops work about (from the plant's trim) and the feed-forward ratios."""

    sticks: Sticks
    phi_rad: float
    theta_rad: float
    omega_radps: float
    """Ω_c, the governor's rotor-speed command."""
    ped_per_col: float
    """δ_ped per unit δ_col that cancels the main-rotor torque change (−N_col / N_ped)."""


@dataclass(frozen=True)
class RotorSpeedClimb:
    """The climb loop on rotor speed, flown when the collective is stuck (``data/rotor_speed.yaml``).

    Its feed-forward inverts the heave model ċ = Z_w c + K_Ω ΔΩ for the reference climb c_ref:
    ΔΩ_ff = (ċ_ref − Z_w c_ref) / K_Ω.
    """

    gains: PidGains
    """Ω_c (rad/s) per m/s of climb error."""
    limits: PidLimits
    """The Ω_c range (rad/s) and the tracking time."""
    per_climb_radps_per_mps: float
    """−Z_w / K_Ω: the steady ΔΩ of a 1 m/s climb."""
    per_climb_accel_radps_per_mps2: float
    """1 / K_Ω: the ΔΩ of a 1 m/s² vertical acceleration."""
    climb_accel_ff_max_mps2: float
    """|ċ_ref| used as feed-forward is clipped to this, so a step of the reference (the FSM holding
    where the vehicle is) kicks no throttle."""


@dataclass(frozen=True)
class AutopilotConfig:
    """Everything the cascade needs: gains, limits (``LOOPS`` order), trim, ground sticks, h."""

    table: GainTable
    limits: tuple[PidLimits, ...]
    trim: Trim
    ground: Sticks
    h_s: float
    g_mps2: float
    yaw_rate_ff_max_radps: float
    """|ψ̇_fsm| used as feed-forward is clipped to this, so a heading step kicks no pedal."""
    rotor_speed: RotorSpeedClimb
    """The climb loop flown on rotor speed (FLY_ON_ROTOR_SPEED)."""


class AutopilotState:
    """The PID state rows (``LOOPS`` and ``CLIMB_ROTOR`` × ``pid.STATE_SIZE``), the scheduler state and
    the gains in force as an array, the attitude references, NED velocity, Ω_c and hold mode of the
    last tick, the last ψ_fsm and v_fsm,d."""

    __slots__ = (
        "constants", "gains", "gains_buffer", "gains_source", "hold", "limits", "omega_c", "out", "phi_ref",
        "pids",
        "psi_fsm", "psi_ref", "schedule", "theta_ref", "v_d", "v_d_fsm", "v_e", "v_n",
    )

    def __init__(self, config: AutopilotConfig, m0: int = 0) -> None:
        self.schedule = SchedulerState(config.table, m0)
        self.pids = np.zeros((len(LOOPS) + 1, STATE_SIZE))
        self.gains_source: tuple[PidGains, ...] = self.schedule.current
        self.gains = _gain_rows(config, self.gains_source)
        self.gains_buffer = memoryview(self.gains).cast("B")
        self.limits = np.array(
            [(lim.u_min, lim.u_max, lim.tt_s) for lim in (*config.limits, config.rotor_speed.limits)],
            dtype=np.float64,
        )
        trim, rotor = config.trim, config.rotor_speed
        self.constants = np.array(
            (*trim.sticks, trim.phi_rad, trim.theta_rad, trim.omega_radps, trim.ped_per_col, config.h_s,
             config.g_mps2, config.yaw_rate_ff_max_radps, rotor.per_climb_radps_per_mps,
             rotor.per_climb_accel_radps_per_mps2, rotor.climb_accel_ff_max_mps2),
            dtype=np.float64,
        )
        self.out = np.zeros(OUT_OMEGA_C + 1)
        self.out[:OUT_THR + 1] = config.ground  # before the first tick the ground sticks are applied
        self.phi_ref = trim.phi_rad
        self.theta_ref = trim.theta_rad
        self.psi_ref = 0.0
        self.psi_fsm: float | None = None
        self.v_d_fsm: float | None = None
        self.v_n = self.v_e = self.v_d = 0.0
        self.omega_c = trim.omega_radps
        self.hold = FLY

    def applied(self) -> Sticks:
        """The sticks the last cascade tick applied (``out``'s first five entries)."""
        return _new(Sticks, self.out[:OUT_THR + 1].tolist())


def _gain_rows(config: AutopilotConfig, scheduled: tuple[PidGains, ...]) -> np.ndarray:
    """The gains in force, one row per loop: the scheduled ones, then ``CLIMB_ROTOR``'s."""
    return np.array((*scheduled, config.rotor_speed.gains), dtype=np.float64)


def _write_gains(state: AutopilotState, scheduled: tuple[PidGains, ...]) -> None:
    """``scheduled`` into the scheduled rows of ``state.gains``, in place: in a gain transition this
    runs every tick, and one struct write costs a quarter of building the array anew."""
    _GAIN_ROWS.pack_into(state.gains_buffer, 0, *itertools.chain.from_iterable(scheduled))


@njit("float64(float64)", cache=True)
def wrap_pi(angle: float) -> float:
    """``angle`` wrapped to [−π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def _loop(pids, gains, limits, j, h, r, y, ff, rate, measured_rate, track, tracking):
    """Loop ``j`` of the PID array, with its gains and limits rows."""
    return pid_row_update(
        pids, j, gains[j, 0], gains[j, 1], gains[j, 2], gains[j, 3], limits[j, 0], limits[j, 1],
        limits[j, 2], h, r, y, ff, rate, measured_rate, track, tracking,
    )


_CASCADE_SIGNATURE = (
    "void(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], float64[::1], "
    + "float64, " * 9 + "int64, " + "float64, " * 5 + "float64[::1])"
)
"""One compiled version: the numbers of the FSM output, ints or floats, are converted to float64."""


@njit(_CASCADE_SIGNATURE, cache=True)
def cascade(
    pids, gains, limits, c, x, x_n, x_e, x_d, v_n_fsm, v_e_fsm, v_d_fsm, psi_fsm, psi_fsm_last, v_d_fsm_last,
    hold, hold_col, hold_lon, hold_lat, hold_ped, hold_t, out,
):
    """One tick of the cascade (module docstring) on the state array ``x``; writes ``out``.

    ``c`` holds the constants (``COL_TRIM`` …), ``hold`` is FLY, GROUND_HOLD or MANUAL with the
    sticks held, or FLY_ON_ROTOR_SPEED with ``hold_col`` the stuck collective; ``psi_fsm_last`` and
    ``v_d_fsm_last`` are the previous tick's ψ_fsm and v_fsm,d (the heading-rate and the
    climb-acceleration feed-forward).
    """
    h, g = c[H], c[G]
    u, v, w, p, q, r, phi, theta, psi = x[U], x[V], x[W], x[P], x[Q], x[R], x[PHI], x[THETA], x[PSI]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    tt = st / ct
    v_n = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    v_e = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    v_d = -st * u + sf * ct * v + cf * ct * w
    phi_dot = p + (q * sf + r * cf) * tt
    theta_dot = q * cf - r * sf
    psi_dot = (q * sf + r * cf) / ct

    # What each loop follows while it does not fly: the outer loops what their inner loops
    # measure, the actuator loops the sticks held.
    on_rotor = hold == FLY_ON_ROTOR_SPEED
    held = hold != FLY and not on_rotor
    a_fwd = -g * (theta - c[THETA_TRIM])
    a_right = g * (phi - c[PHI_TRIM])
    f_an, f_ae = cp * a_fwd - sp * a_right, sp * a_fwd + cp * a_right

    # Horizontal: position → velocity → acceleration (NED), then attitude in the heading frame.
    vc_n = _loop(pids, gains, limits, POS_N, h, x_n, x[X], v_n_fsm, 0.0, False, v_n, held)
    vc_e = _loop(pids, gains, limits, POS_E, h, x_e, x[Y], v_e_fsm, 0.0, False, v_e, held)
    a_n = _loop(pids, gains, limits, VEL_N, h, vc_n, v_n, 0.0, 0.0, False, f_an, held)
    a_e = _loop(pids, gains, limits, VEL_E, h, vc_e, v_e, 0.0, 0.0, False, f_ae, held)
    phi_ref = c[PHI_TRIM] + (cp * a_e - sp * a_n) / g
    theta_ref = c[THETA_TRIM] - (cp * a_n + sp * a_e) / g
    lat = _loop(pids, gains, limits, ROLL, h, phi_ref, phi, c[LAT_TRIM], phi_dot, True, hold_lat, held)
    lon = _loop(pids, gains, limits, PITCH, h, theta_ref, theta, c[LON_TRIM], theta_dot, True, hold_lon, held)

    # Vertical: altitude → climb rate → collective (climb = −v_d, so every loop gain is positive);
    # on rotor speed the collective loop follows the stuck servo and the climb loop sets Ω_c,
    # which otherwise follows Ω_nom, so that either switch is bumpless.
    climb_cmd = _loop(pids, gains, limits, ALT, h, -x_d, -x[Z], -v_d_fsm, 0.0, False, -v_d, held)
    col = _loop(pids, gains, limits, CLIMB, h, climb_cmd, -v_d, c[COL_TRIM], 0.0, False, hold_col,
                held or on_rotor)
    accel_max = c[CLIMB_ACCEL_FF_MAX]
    climb_accel = min(max((v_d_fsm_last - v_d_fsm) / h, -accel_max), accel_max)
    omega_ff = c[OMEGA_C] - c[OMEGA_PER_CLIMB] * v_d_fsm + c[OMEGA_PER_CLIMB_ACCEL] * climb_accel
    omega_c = _loop(pids, gains, limits, CLIMB_ROTOR, h, climb_cmd, -v_d, omega_ff, 0.0, False, c[OMEGA_C],
                    not on_rotor)

    # Heading: wrapped error; trim, collective and heading-rate feed-forward on the pedal.
    rate_max = c[YAW_RATE_FF_MAX]
    rate_ff = min(max(wrap_pi(psi_fsm - psi_fsm_last) / h, -rate_max), rate_max)
    ped_ff = c[PED_TRIM] + c[PED_PER_COL] * (col - c[COL_TRIM]) + gains[YAW, 0] * gains[YAW, 2] * rate_ff
    psi_r = psi + wrap_pi(psi_fsm - psi)
    ped = _loop(pids, gains, limits, YAW, h, psi_r, psi, ped_ff, psi_dot, True, hold_ped, held)

    thr = _loop(pids, gains, limits, GOV, h, omega_c, x[OMEGA], c[THR_TRIM], 0.0, False, hold_t,
                hold == MANUAL)

    if held:
        col, lon, lat, ped = hold_col, hold_lon, hold_lat, hold_ped
    if hold == MANUAL:
        thr = hold_t
    out[OUT_COL], out[OUT_LON], out[OUT_LAT], out[OUT_PED], out[OUT_THR] = col, lon, lat, ped, thr
    out[OUT_PHI_REF], out[OUT_THETA_REF] = phi_ref, theta_ref
    out[OUT_VN], out[OUT_VE], out[OUT_VD] = v_n, v_e, v_d
    out[OUT_OMEGA_C] = omega_c


def autopilot_step(
    config: AutopilotConfig,
    state: AutopilotState,
    x_fsm: tuple[float, float, float],
    v_fsm: tuple[float, float, float],
    psi_fsm: float,
    m0: int,
    x: np.ndarray | list[float],
    m_a: int = 1,
    sticks_man: Sticks | None = None,
    stuck_col: float | None = None,
) -> Sticks:
    """One tick (Ts = h_s): the inputs δ for the FSM output and the state ``x``.

    With m_a = 0 the pilot's ``sticks_man`` pass through and every loop tracks them. With
    ``stuck_col`` (the collective servo found stuck there) the vehicle flies on rotor speed. The
    attitude references computed are left in ``state.phi_ref``, ``state.theta_ref``,
    ``state.psi_ref``, the body velocity rotated to NED in ``state.v_n``, ``state.v_e``,
    ``state.v_d`` (the vehicle's report to the FSM uses the same rotation), Ω_c in ``state.omega_c``.

    The tick is :func:`begin_tick`, :func:`cascade` and :func:`end_tick`; the closed loop calls
    the three itself, so that the compiled cascade hands its output to the plant without Python.
    """
    held = begin_tick(config, state, psi_fsm, v_fsm[2], m0, m_a, sticks_man, stuck_col)
    if not isinstance(x, np.ndarray):
        x = np.asarray(x, dtype=np.float64)
    cascade(
        state.pids, state.gains, state.limits, state.constants, x, *x_fsm, *v_fsm, psi_fsm, state.psi_fsm,
        state.v_d_fsm, state.hold, *held, state.out,
    )
    end_tick(state, psi_fsm, v_fsm[2])
    return sticks_man if state.hold == MANUAL else state.applied()


def begin_tick(
    config: AutopilotConfig,
    state: AutopilotState,
    psi_fsm: float,
    v_d_fsm: float,
    m0: int,
    m_a: int,
    sticks_man: Sticks | None,
    stuck_col: float | None,
    reset: bool = False,
) -> Sticks:
    """The tick before the cascade: the gains scheduled for ``m0``, the hold mode chosen (left in
    ``state.hold``); returns the sticks the cascade holds (the pilot's, the ground's, or the
    ground's with the stuck collective).

    ``reset``: the FSM has just put its reference where the vehicle is (a safe landing's Hover).
    For this tick every loop tracks the sticks last applied, as after the pilot's sticks, and the
    reference's jump feeds no heading rate or climb acceleration forward: the outer loops' errors
    vanish at once, and without this they stepped the collective and the lateral cyclic by ≈ 0.04
    (a power-loss landing) and, through the climb-acceleration feed-forward, the throttle by 0.15
    (a stuck collective's switch to rotor speed).
    """
    gains = schedule_step(config.table, state.schedule, m0, config.h_s)
    if gains is not state.gains_source:
        state.gains_source = gains
        _write_gains(state, gains)
    if reset:
        state.psi_fsm, state.v_d_fsm = psi_fsm, v_d_fsm
    if m_a == 0:
        hold, held = MANUAL, sticks_man
    elif reset:
        hold, held = MANUAL, state.applied()
    elif m0 in GROUND_MODES:
        hold, held = GROUND_HOLD, config.ground
    elif stuck_col is not None:
        hold, held = FLY_ON_ROTOR_SPEED, config.ground._replace(col=stuck_col)
        if state.hold != FLY_ON_ROTOR_SPEED:
            _hand_collective_to_rotor_speed(state, stuck_col)
    else:
        hold, held = FLY, config.ground
    state.hold = hold
    if state.psi_fsm is None:
        state.psi_fsm = psi_fsm
        state.v_d_fsm = v_d_fsm
    return held


def end_tick(state: AutopilotState, psi_fsm: float, v_d_fsm: float) -> None:
    """The tick after the cascade: its output into ``state``'s fields; ψ_fsm and v_fsm,d kept
    for the next tick's feed-forward."""
    (_, _, _, _, _, state.phi_ref, state.theta_ref, state.v_n, state.v_e, state.v_d,
     state.omega_c) = state.out.tolist()
    state.psi_fsm = state.psi_ref = psi_fsm
    state.v_d_fsm = v_d_fsm


def _hand_collective_to_rotor_speed(state: AutopilotState, stuck_col: float) -> None:
    """Bumpless switch to FLY_ON_ROTOR_SPEED: the pedal's collective feed-forward moves from the
    collective last commanded to the stuck one, and the yaw integral takes the difference, so the
    pedal does not step (the yaw loop had already balanced the torque of the stuck collective)."""
    last_col = state.out[OUT_COL]
    state.pids[YAW, INTEGRAL] += state.constants[PED_PER_COL] * (last_col - stuck_col)
