"""The autopilot of Fig. 2: FSM output ⟨x_fsm, v_fsm, ψ, m_0⟩ + vehicle state → δ_col, δ_lon, δ_lat,
δ_ped, δ_t, with the safety pilot's override m_a / δ_man.

Cascade (docs/control.md), one PID of ``control.pid`` per loop, gains from the scheduler:

    pos_n, pos_e  x_fsm − x (NED)        → velocity command   (P; v_fsm is the feed-forward)
    vel_n, vel_e  velocity command − v   → acceleration command (PI)
                  |a| clipped to vel_n's limit (a per-axis limit alone tilts √2 as far diagonally),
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

With a cyclic servo stuck (SPIN_ON_LON: δ_lat stuck; SPIN_ON_LAT: δ_lon stuck) the vehicle spins
about its mast at ``SpinSteering.spin_rate_radps`` and steers its tilt with the one cyclic axis
left; the spin carries that axis round, and the stuck axis's steady rate only makes the tilt
circle (radius rate / spin rate) instead of grow (docs/faults.md derives it):

    velocity      P on velocity and position error (NED) → acceleration command a_n, a_e
    tilt          t = the thrust's horizontal direction, e = t − (a/g + trim tilt) in the heading
                  frame; working axis lon: q_c = (ψ̇ sin φ_trim + k e_fwd + sin φ sin θ p) / cos θ
                                       lat: p_c = (−ψ̇ sin θ_trim − k e_right) / cos φ
                  so that, with ṫ ≈ R_ψ (−q, p), the error obeys s² + k s + ψ̇² (stable either way)
    rate_roll,    p_c − p, q_c − q → δ_lat, δ_lon         (PI, the model's 1/K_att p_c feed-forward;
    rate_pitch                                            blended in from the attitude loop's δ)
    heading       ψ_ref turning at the spin rate in place of ψ_fsm, from the heading reference and
                  rate last flown at spin_accel_radps2; the way the main rotor's torque turns the
                  fuselage (the tail rotor does less) unless the other leaves a stuck δ_lon less
                  to circle out (``_spin_direction``)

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
from typing import cast

import numpy as np
from numba import njit

from smoothflight import angles
from smoothflight.control.manual import Sticks
from smoothflight.control.pid import INTEGRAL, STATE_SIZE, PidGains, PidLimits, pid_row_update
from smoothflight.control.schedule import GainTable, SchedulerState, schedule_step
from smoothflight.plant.state import OMEGA, PHI, PSI, THETA, P, Q, R, U, V, W, X, Y, Z

LOOPS = ("pos_n", "pos_e", "vel_n", "vel_e", "roll", "pitch", "alt", "climb", "yaw", "gov")
"""The PID array, in the order of every gain set."""
POS_N, POS_E, VEL_N, VEL_E, ROLL, PITCH, ALT, CLIMB, YAW, GOV = range(len(LOOPS))
CLIMB_ROTOR, RATE_ROLL, RATE_PITCH = len(LOOPS), len(LOOPS) + 1, len(LOOPS) + 2
"""The rows after the scheduled loops, one gain set each: the climb loop on rotor speed (flown
with the collective stuck) and the roll and pitch rate loops (flown with a cyclic stuck)."""
EXTRA_ROWS = RATE_PITCH + 1 - len(LOOPS)

_new = tuple.__new__
"""Builds the Sticks from a tuple without its keyword-parsing ``__new__`` (twice as fast)."""

_GAIN_ROWS = struct.Struct(f"={len(LOOPS) * len(PidGains._fields)}d")
"""The scheduled rows of ``AutopilotState.gains`` (Kp, Ti, Td, Kd per loop) as one struct."""

GROUND_MODES = frozenset({0, 1, 2})
"""Off, Ground, Runup: the vehicle sits on the ground with the ground sticks applied."""
TAKEOFF_MODE = 3
"""m₀ of Takeoff: on the skids it lifts off (``TAKEOFF_ON_SKIDS``), then it climbs."""

FLY, GROUND_HOLD, MANUAL, FLY_ON_ROTOR_SPEED, SPIN_ON_LON, SPIN_ON_LAT, TAKEOFF_ON_SKIDS = 0, 1, 2, 3, 4, 5, 6
"""What the cascade does this tick: fly; hold the ground sticks (the governor flies); pass the
pilot's sticks (every loop tracks); fly with the collective held where its stuck servo is, the
climb loop commanding Ω_c; spin and steer the tilt with δ_lon (δ_lat held where its stuck servo
is) or with δ_lat (δ_lon held); lift off: Takeoff with the skids still on the ground."""

(COL_TRIM, LON_TRIM, LAT_TRIM, PED_TRIM, THR_TRIM, PHI_TRIM, THETA_TRIM, OMEGA_C, PED_PER_COL, H, G,
 YAW_RATE_FF_MAX, OMEGA_PER_CLIMB, OMEGA_PER_CLIMB_ACCEL, CLIMB_ACCEL_FF_MAX, SPIN_RATE, SPIN_ACCEL,
 SPIN_DIRECTION, SPIN_MARGIN, SPIN_BLEND, TILT_GAIN, SPIN_VEL_GAIN, SPIN_POS_GAIN, K_ROLL,
 K_PITCH, SIN_PHI_TRIM, SIN_THETA_TRIM) = range(27)
"""The cascade's constants, in the order of ``AutopilotState.constants``."""

(OUT_COL, OUT_LON, OUT_LAT, OUT_PED, OUT_THR, OUT_PHI_REF, OUT_THETA_REF, OUT_VN, OUT_VE, OUT_VD,
 OUT_OMEGA_C, OUT_PSI_REF, OUT_PSI_RATE, OUT_SPIN_S) = range(14)
"""What one cascade tick writes: the sticks applied, the attitude references, the NED velocity,
the governor's Ω_c, the heading reference flown and its rate (ψ_fsm's, or the spin's), the time
spun so far; a spin continues from the last tick's."""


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
class SpinSteering:
    """The spin flown when a cyclic servo is stuck (``data/spin.yaml``, docs/faults.md)."""

    spin_rate_radps: float
    """|r| of the spin: the tilt error's natural frequency, and the rate whose ratio to the stuck
    axis's steady rate is the residual tilt."""
    spin_accel_radps2: float
    """How fast the heading reference's rate goes from the one flown to the spin rate."""
    direction: float
    """+1 or −1: the sign of the spin's yaw rate, unless the other leaves the stuck axis a rate
    smaller by ``direction_margin_radps`` to circle out (:func:`_spin_direction`)."""
    direction_margin_radps: float
    blend_s: float
    """The working axis's δ goes from the attitude loop's to the rate loop's over this time."""
    tilt_gain_per_s: float
    """k: the tilt error's damping term, s² + k s + r²."""
    velocity_gain_per_s: float
    """Acceleration command per m/s of velocity error."""
    position_gain_per_s: float
    """Velocity command per m of position error."""
    k_roll_radps: float
    """Steady roll rate per unit δ_lat (the design model's K_att, ``gains.yaml`` design.model)."""
    k_pitch_radps: float
    """Steady pitch rate per unit δ_lon."""
    rate_gains: PidGains
    """The roll and pitch rate loops (stick per rad/s)."""
    rate_limits: PidLimits


@dataclass(frozen=True)
class StuckServo:
    """A servo the onboard monitor found off its command (``sim.health``), and where it is."""

    channel: str
    """``Sticks`` field: col, lon, lat, ped or t."""
    position: float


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
    spin: SpinSteering
    """The spin flown with a cyclic stuck (SPIN_ON_LON, SPIN_ON_LAT)."""


class AutopilotState:
    """The PID state rows (``LOOPS``, then ``CLIMB_ROTOR``, ``RATE_ROLL``, ``RATE_PITCH`` ×
    ``pid.STATE_SIZE``), the scheduler state and
    the gains in force as an array, the attitude references, NED velocity, Ω_c and hold mode of the
    last tick, the last ψ_fsm and v_fsm,d."""

    __slots__ = (
        "constants", "gains", "gains_buffer", "gains_source", "hold", "limits", "omega_c", "out", "phi_ref",
        "pids",
        "psi_fsm", "psi_ref", "schedule", "theta_ref", "v_d", "v_d_fsm", "v_e", "v_n",
    )

    def __init__(self, config: AutopilotConfig, m0: int = 0) -> None:
        self.schedule = SchedulerState(config.table, m0)
        self.pids = np.zeros((len(LOOPS) + EXTRA_ROWS, STATE_SIZE))
        self.gains_source: tuple[PidGains, ...] = self.schedule.current
        self.gains = _gain_rows(config, self.gains_source)
        self.gains_buffer = memoryview(self.gains).cast("B")  # type: ignore[arg-type]  # numpy's stubs make ndarray a Buffer from Python 3.12 on
        self.limits = np.array(
            [
                (lim.u_min, lim.u_max, lim.tt_s)
                for lim in (*config.limits, config.rotor_speed.limits, *(config.spin.rate_limits,) * 2)
            ],
            dtype=np.float64,
        )
        trim, rotor, spin = config.trim, config.rotor_speed, config.spin
        self.constants = np.array(
            (*trim.sticks, trim.phi_rad, trim.theta_rad, trim.omega_radps, trim.ped_per_col, config.h_s,
             config.g_mps2, config.yaw_rate_ff_max_radps, rotor.per_climb_radps_per_mps,
             rotor.per_climb_accel_radps_per_mps2, rotor.climb_accel_ff_max_mps2, spin.spin_rate_radps,
             spin.spin_accel_radps2, spin.direction, spin.direction_margin_radps, spin.blend_s,
             spin.tilt_gain_per_s, spin.velocity_gain_per_s,
             spin.position_gain_per_s, spin.k_roll_radps, spin.k_pitch_radps, math.sin(trim.phi_rad),
             math.sin(trim.theta_rad)),
            dtype=np.float64,
        )
        self.out = np.zeros(OUT_SPIN_S + 1)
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
    """The gains in force, one row per loop: the scheduled ones, then ``CLIMB_ROTOR``'s and the
    rate loops'."""
    rate = config.spin.rate_gains
    return np.array((*scheduled, config.rotor_speed.gains, rate, rate), dtype=np.float64)


def _write_gains(state: AutopilotState, scheduled: tuple[PidGains, ...]) -> None:
    """``scheduled`` into the scheduled rows of ``state.gains``, in place: in a gain transition this
    runs every tick, and one struct write costs a quarter of building the array anew."""
    _GAIN_ROWS.pack_into(state.gains_buffer, 0, *itertools.chain.from_iterable(scheduled))


wrap_pi = njit("float64(float64)", cache=True)(angles.wrap_pi)
"""``smoothflight.angles.wrap_pi`` compiled, for the cascade."""


_LOOP_SIGNATURE = (
    "float64(float64[:, ::1], float64[:, ::1], float64[:, ::1], int64, "
    + "float64, " * 5 + "boolean, float64, boolean)"
)
"""One compiled loop for the cascade's twelve calls: without a signature numba would compile one
for each literal loop index and flag it is called with (and inlining it, as many copies into the
cascade, costs seconds of compile time). Compiled without numba's runtime, which would count a
reference up and down for each array at every call."""


@njit(_LOOP_SIGNATURE, cache=True, _nrt=False)  # type: ignore[call-overload]  # _nrt: not in numba's stubs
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


@njit(cache=True, inline="always")
def _spin_direction(c, spin_lon, hold_lon, hold_lat, sin_phi_trim, sin_theta_trim):
    """The spin's sign. Spinning a fuselage rolled φ_trim and pitched θ_trim asks the pitch axis for
    ψ̇ sin φ_trim and the roll axis for −ψ̇ sin θ_trim; the stuck one has K (δ − trim) instead,
    and the tilt circles out the difference. The configured way, unless the other way leaves a
    difference smaller by the margin."""
    if spin_lon:
        stuck = c[K_ROLL] * (hold_lat - c[LAT_TRIM])
        asked = -c[SPIN_RATE] * sin_theta_trim
    else:
        stuck = c[K_PITCH] * (hold_lon - c[LON_TRIM])
        asked = c[SPIN_RATE] * sin_phi_trim
    way = c[SPIN_DIRECTION]
    if abs(stuck + way * asked) < abs(stuck - way * asked) - c[SPIN_MARGIN]:
        return -way
    return way


@njit(_CASCADE_SIGNATURE, cache=True)
def cascade(
    pids, gains, limits, c, x, x_n, x_e, x_d, v_n_fsm, v_e_fsm, v_d_fsm, psi_fsm, psi_fsm_last, v_d_fsm_last,
    hold, hold_col, hold_lon, hold_lat, hold_ped, hold_t, out,
):
    """One tick of the cascade (module docstring) on the state array ``x``; writes ``out``.

    ``c`` holds the constants (``COL_TRIM`` …), ``hold`` is FLY, GROUND_HOLD or MANUAL with the
    sticks held, FLY_ON_ROTOR_SPEED with ``hold_col`` the stuck collective, or SPIN_ON_LON
    (SPIN_ON_LAT) with ``hold_lat`` (``hold_lon``) the stuck cyclic; ``psi_fsm_last`` and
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
    spin_lon, spin_lat = hold == SPIN_ON_LON, hold == SPIN_ON_LAT
    spinning = spin_lon or spin_lat
    skids = hold == TAKEOFF_ON_SKIDS
    held = hold != FLY and not on_rotor and not spinning and not skids
    a_fwd = -g * (theta - c[THETA_TRIM])
    a_right = g * (phi - c[PHI_TRIM])
    f_an, f_ae = cp * a_fwd - sp * a_right, sp * a_fwd + cp * a_right

    # Spinning, the working axis moves from this cascade's δ to the spin's over blend_s; the
    # cascade's horizontal loops fly until then, and track after.
    spin_s = blend = 0.0
    if spinning:
        spin_s = out[OUT_SPIN_S] + h
        blend = min(spin_s / c[SPIN_BLEND], 1.0)
    blended = held or blend == 1.0

    # On the skids the horizontal loops track the trim tilt (no acceleration: their integrators
    # hold nothing), so the attitude references are the hover trim's and the attitude loops fly
    # about them with the fuselage held level: from the first Takeoff tick the cyclic stands
    # pre-trimmed for the hover's tilt (the skids hold the airframe, so that moves nothing), and
    # at lift-off every loop goes on from there.
    if skids:
        f_an = f_ae = 0.0

    # Horizontal: position → velocity → acceleration (NED), then attitude in the heading frame.
    vc_n = _loop(pids, gains, limits, POS_N, h, x_n, x[X], v_n_fsm, 0.0, False, v_n, blended or skids)
    vc_e = _loop(pids, gains, limits, POS_E, h, x_e, x[Y], v_e_fsm, 0.0, False, v_e, blended or skids)
    a_n = _loop(pids, gains, limits, VEL_N, h, vc_n, v_n, 0.0, 0.0, False, f_an, blended or skids)
    a_e = _loop(pids, gains, limits, VEL_E, h, vc_e, v_e, 0.0, 0.0, False, f_ae, blended or skids)
    # The per-axis limit bounds the horizontal vector too: diagonally it would tilt √2 times as far.
    a_norm, a_max = math.hypot(a_n, a_e), limits[VEL_N, 1]
    if a_norm > a_max:
        a_n, a_e = a_n * a_max / a_norm, a_e * a_max / a_norm
    phi_ref = c[PHI_TRIM] + (cp * a_e - sp * a_n) / g
    theta_ref = c[THETA_TRIM] - (cp * a_n + sp * a_e) / g
    lat = _loop(pids, gains, limits, ROLL, h, phi_ref, phi, c[LAT_TRIM], phi_dot, True, hold_lat, held)
    lon = _loop(pids, gains, limits, PITCH, h, theta_ref, theta, c[LON_TRIM], theta_dot, True, hold_lon, held)

    # The rate loops fly only spinning; otherwise they track the attitude loops' δ.
    p_c = q_c = 0.0
    sin_phi_trim, sin_theta_trim = c[SIN_PHI_TRIM], c[SIN_THETA_TRIM]
    if spinning:
        # A slower P law on velocity and position (the tilt loop closes at the spin rate); the
        # attitude references reported are what it asks.
        kv, kx = c[SPIN_VEL_GAIN], c[SPIN_POS_GAIN]
        a_n = kv * (kx * (x_n - x[X]) + v_n_fsm - v_n)
        a_e = kv * (kx * (x_e - x[Y]) + v_e_fsm - v_e)
        phi_ref = c[PHI_TRIM] + (cp * a_e - sp * a_n) / g
        theta_ref = c[THETA_TRIM] - (cp * a_n + sp * a_e) / g
        # The thrust's horizontal direction per unit of thrust in the heading frame (forward, right)
        # is (−cos φ sin θ, sin φ); its error from what the acceleration command and the trim tilt ask:
        e_fwd = -cf * st - (cp * a_n + sp * a_e) / g + sin_theta_trim
        e_right = sf - (cp * a_e - sp * a_n) / g - sin_phi_trim
        # Exactly, ṫ_fwd = ψ̇ t_right − cos θ q + sin φ sin θ p and ṫ_right = −ψ̇ t_fwd + cos φ p:
        # these rates make ė = −k e of the working axis's component (the trim tilt turns with ψ).
        q_c = (psi_dot * sin_phi_trim + c[TILT_GAIN] * e_fwd + sf * st * p) / ct
        p_c = (-psi_dot * sin_theta_trim - c[TILT_GAIN] * e_right) / cf
    lat_rate = _loop(pids, gains, limits, RATE_ROLL, h, p_c, p, c[LAT_TRIM] + p_c / c[K_ROLL], 0.0, False,
                     hold_lat if spin_lon else lat, not spin_lat)
    lon_rate = _loop(pids, gains, limits, RATE_PITCH, h, q_c, q, c[LON_TRIM] + q_c / c[K_PITCH], 0.0, False,
                     hold_lon if spin_lat else lon, not spin_lon)
    if spinning:
        if spin_lon:
            lat, lon = hold_lat, lon + blend * (lon_rate - lon)
        else:
            lat, lon = lat + blend * (lat_rate - lat), hold_lon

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

    # Heading: wrapped error; trim, collective and heading-rate feed-forward on the pedal. Spinning,
    # the heading reference turns on from the last one flown, its rate going from the last one to
    # the spin rate at the spin acceleration.
    if spinning:
        heading, rate_ff = out[OUT_PSI_REF], out[OUT_PSI_RATE]
        target = c[SPIN_RATE] * _spin_direction(c, spin_lon, hold_lon, hold_lat, sin_phi_trim, sin_theta_trim)
        dr = c[SPIN_ACCEL] * h
        rate_ff = min(max(target, rate_ff - dr), rate_ff + dr)
        heading = wrap_pi(heading + rate_ff * h)
    else:
        heading = psi_fsm
        rate_max = c[YAW_RATE_FF_MAX]
        rate_ff = min(max(wrap_pi(psi_fsm - psi_fsm_last) / h, -rate_max), rate_max)
    ped_ff = c[PED_TRIM] + c[PED_PER_COL] * (col - c[COL_TRIM]) + gains[YAW, 0] * gains[YAW, 2] * rate_ff
    psi_r = psi + wrap_pi(heading - psi)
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
    out[OUT_PSI_REF], out[OUT_PSI_RATE], out[OUT_SPIN_S] = heading, rate_ff, spin_s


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
    stuck: StuckServo | None = None,
    on_skids: bool = False,
) -> Sticks:
    """One tick (Ts = h_s): the inputs δ for the FSM output and the state ``x``.

    With m_a = 0 the pilot's ``sticks_man`` pass through and every loop tracks them. With
    ``stuck`` (a servo found stuck) the vehicle flies on rotor speed (the collective) or spins and
    steers with the other cyclic axis (a cyclic). ``on_skids`` is the skid switch (``begin_tick``).
    The attitude references computed are left in ``state.phi_ref``, ``state.theta_ref``,
    ``state.psi_ref``, the body velocity rotated to NED in ``state.v_n``, ``state.v_e``,
    ``state.v_d`` (the vehicle's report to the FSM uses the same rotation), Ω_c in ``state.omega_c``.

    The tick is :func:`begin_tick`, :func:`cascade` and :func:`end_tick`; the closed loop calls
    the three itself, so that the compiled cascade hands its output to the plant without Python.
    """
    held = begin_tick(config, state, psi_fsm, v_fsm[2], m0, m_a, sticks_man, stuck, on_skids=on_skids)
    if not isinstance(x, np.ndarray):
        x = np.asarray(x, dtype=np.float64)
    cascade(
        state.pids, state.gains, state.limits, state.constants, x, *x_fsm, *v_fsm, psi_fsm, state.psi_fsm,
        state.v_d_fsm, state.hold, *held, state.out,
    )
    end_tick(state, psi_fsm, v_fsm[2])
    # MANUAL (m_a = 0) comes with the pilot's sticks.
    return cast(Sticks, sticks_man) if state.hold == MANUAL else state.applied()


def begin_tick(
    config: AutopilotConfig,
    state: AutopilotState,
    psi_fsm: float,
    v_d_fsm: float,
    m0: int,
    m_a: int,
    sticks_man: Sticks | None,
    stuck: StuckServo | None,
    reset: bool = False,
    on_skids: bool = False,
) -> Sticks:
    """The tick before the cascade: the gains scheduled for ``m0`` (a speed-scheduled set at the
    horizontal speed of the last tick), the hold mode chosen (left in
    ``state.hold``); returns the sticks the cascade holds (the pilot's, the ground's, or the
    ground's with the stuck servo's position). ``on_skids`` is the skid switch: in Takeoff, until
    it opens, the cascade lifts off (TAKEOFF_ON_SKIDS).

    A stuck collective flies on rotor speed, a stuck δ_lat spins on δ_lon (SPIN_ON_LON), a stuck
    δ_lon on δ_lat; a stuck pedal or throttle changes no loop (the FSM lands).

    ``reset``: the FSM has just put its reference where the vehicle is (a safe landing's Hover).
    For this tick every loop tracks the sticks last applied, as after the pilot's sticks, and the
    reference's jump feeds no heading rate or climb acceleration forward: the outer loops' errors
    vanish at once, and without this they stepped the collective and the lateral cyclic by ≈ 0.04
    (a power-loss landing) and, through the climb-acceleration feed-forward, the throttle by 0.15
    (a stuck collective's switch to rotor speed).
    """
    gains = schedule_step(config.table, state.schedule, m0, config.h_s, math.hypot(state.v_n, state.v_e))
    if gains is not state.gains_source:
        state.gains_source = gains
        _write_gains(state, gains)
    if reset:
        state.psi_fsm, state.v_d_fsm = psi_fsm, v_d_fsm
    if m_a == 0:
        hold, held = MANUAL, cast(Sticks, sticks_man)  # m_a = 0 comes with the pilot's sticks
    elif reset:
        hold, held = MANUAL, state.applied()
    elif m0 in GROUND_MODES:
        hold, held = GROUND_HOLD, config.ground
    elif stuck is not None and stuck.channel in _STUCK_MODES:
        hold, held = _STUCK_MODES[stuck.channel], config.ground._replace(**{stuck.channel: stuck.position})
        if hold == FLY_ON_ROTOR_SPEED and state.hold != FLY_ON_ROTOR_SPEED:
            _hand_collective_to_rotor_speed(state, stuck.position)
    elif m0 == TAKEOFF_MODE and on_skids:
        hold, held = TAKEOFF_ON_SKIDS, config.ground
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
     state.omega_c, state.psi_ref, _, _) = state.out.tolist()
    state.psi_fsm = psi_fsm
    state.v_d_fsm = v_d_fsm


_STUCK_MODES = {"col": FLY_ON_ROTOR_SPEED, "lat": SPIN_ON_LON, "lon": SPIN_ON_LAT}
"""The hold mode flown with each servo that has one."""


def _hand_collective_to_rotor_speed(state: AutopilotState, stuck_col: float) -> None:
    """Bumpless switch to FLY_ON_ROTOR_SPEED: the pedal's collective feed-forward moves from the
    collective last commanded to the stuck one, and the yaw integral takes the difference, so the
    pedal does not step (the yaw loop had already balanced the torque of the stuck collective)."""
    last_col = state.out[OUT_COL]
    state.pids[YAW, INTEGRAL] += state.constants[PED_PER_COL] * (last_col - stuck_col)
