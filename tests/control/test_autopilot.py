"""The autopilot cascade without a plant: signs, references, manual override and bumpless transfer."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from smoothflight.control.autopilot import (
    LOOPS,
    OMEGA,
    PHI,
    PSI,
    THETA,
    AutopilotState,
    R,
    StuckServo,
    U,
    X,
    Y,
    Z,
    autopilot_step,
    wrap_pi,
)
from smoothflight.control.gains import load_config
from smoothflight.control.manual import Sticks

HOVER, FOLLOW, GROUND, TAKEOFF = 4, 5, 1, 3


@pytest.fixture(scope="module")
def config():
    return load_config()


def vehicle(config, x=0.0, y=0.0, z=-10.0, psi=0.0, u=0.0):
    """At rest (or at body speed u) in the trim attitude, rotor at the governor's speed."""
    state = [0.0] * 17
    state[X], state[Y], state[Z], state[PSI], state[U] = x, y, z, psi, u
    state[PHI], state[THETA] = config.trim.phi_rad, config.trim.theta_rad
    state[OMEGA] = config.trim.omega_radps
    return state


def step(config, ap, state, x_fsm=(0.0, 0.0, -10.0), v_fsm=(0.0, 0.0, 0.0), psi=0.0, m0=HOVER, **kw):
    return autopilot_step(config, ap, x_fsm, v_fsm, psi, m0, state, **kw)


def test_at_the_reference_in_trim_the_outputs_are_the_trim_sticks(config):
    ap = AutopilotState(config, HOVER)
    out = step(config, ap, vehicle(config))
    assert out == pytest.approx(tuple(config.trim.sticks), abs=1e-12)
    assert (ap.phi_ref, ap.theta_ref, ap.psi_ref) == pytest.approx(
        (config.trim.phi_rad, config.trim.theta_rad, 0.0), abs=1e-12
    )


@pytest.mark.parametrize(
    ("psi", "error", "expect"),
    [
        # Heading north, the reference 1 m north: accelerate forward → nose down (θ_ref < θ_trim).
        (0.0, (1.0, 0.0), ("theta", -1)),
        # Heading east, the reference 1 m north: north is to the left → roll left (φ_ref < φ_trim).
        (math.pi / 2, (1.0, 0.0), ("phi", -1)),
        # Heading east, the reference 1 m east: forward → nose down.
        (math.pi / 2, (0.0, 1.0), ("theta", -1)),
        # Heading north, the reference 1 m east: to the right → roll right.
        (0.0, (0.0, 1.0), ("phi", 1)),
    ],
)
def test_position_error_tilts_the_disc_towards_the_reference(config, psi, error, expect):
    ap = AutopilotState(config, HOVER)
    step(config, ap, vehicle(config, psi=psi), x_fsm=(error[0], error[1], -10.0), psi=psi)
    axis, sign = expect
    delta = ap.theta_ref - config.trim.theta_rad if axis == "theta" else ap.phi_ref - config.trim.phi_rad
    other = ap.phi_ref - config.trim.phi_rad if axis == "theta" else ap.theta_ref - config.trim.theta_rad
    assert sign * delta > 1e-3 and abs(other) < 1e-12


def test_below_the_reference_raises_the_collective(config):
    ap = AutopilotState(config, HOVER)
    out = step(config, ap, vehicle(config, z=-9.0))
    assert out.col > config.trim.sticks.col


def test_heading_error_takes_the_short_way_round(config):
    # ψ = −π + 0.1, ψ_fsm = π − 0.1: the short way is −0.2 rad (yaw left, less pedal).
    ap = AutopilotState(config, HOVER)
    out = step(config, ap, vehicle(config, psi=-math.pi + 0.1), psi=math.pi - 0.1)
    assert out.ped < config.trim.sticks.ped
    assert wrap_pi(math.pi - 0.1 - (-math.pi + 0.1)) == pytest.approx(-0.2)


def test_manual_sticks_pass_through(config):
    ap = AutopilotState(config, HOVER)
    man = Sticks(0.3, -0.1, 0.2, 0.05, 0.4)
    assert step(config, ap, vehicle(config, x=3.0), m_a=0, sticks_man=man) == man


def test_manual_to_auto_with_a_steady_vehicle_gives_exactly_the_pilot_sticks(config):
    # Every loop tracked: outer loops follow what their inner loops measure, inner loops the
    # sticks. With nothing moving, the first automatic output is the last manual one.
    ap = AutopilotState(config, HOVER)
    man = Sticks(0.45, 0.05, -0.03, 0.1, 0.2)
    state = vehicle(config, x=0.3, y=-0.2, z=-10.4, psi=0.2, u=0.5)
    for _ in range(50):
        step(config, ap, state, x_fsm=(0.0, 0.0, -10.0), m_a=0, sticks_man=man)
    auto = step(config, ap, state, x_fsm=(0.0, 0.0, -10.0))
    assert auto == pytest.approx(tuple(man), abs=1e-9)


def test_manual_to_auto_while_moving_makes_no_step(config):
    # A vehicle drifting under a scripted pilot: the output change at the switch is no larger
    # than the automatic tick-to-tick changes right after it.
    ap = AutopilotState(config, HOVER)
    outs = []
    for k in range(200):
        t = 0.02 * k
        state = vehicle(config, x=0.5 * t, z=-10.0 + 0.1 * math.sin(t), psi=0.05 * t, u=0.5)
        state[PHI] += 0.02 * math.sin(2 * t)
        man = Sticks(0.4 + 0.05 * math.sin(t), 0.02, 0.01 * math.cos(t), 0.1, 0.2)
        outs.append(
            step(
                config,
                ap,
                state,
                x_fsm=(0.5 * t, 0.0, -10.0),
                v_fsm=(0.5, 0, 0),
                m_a=int(k >= 100),
                sticks_man=man,
            )
        )
    jumps = [
        max(abs(a - b) for a, b in zip(o1[:4], o2[:4], strict=True)) for o1, o2 in itertools.pairwise(outs)
    ]
    assert jumps[99] <= 2.0 * max(jumps[100:110]) + 1e-6


def test_ground_modes_hold_the_ground_sticks_and_takeoff_starts_from_them(config):
    ap = AutopilotState(config, 0)
    state = vehicle(config, z=-0.2)
    state[PHI] = state[THETA] = 0.0
    for m0 in (0, GROUND, 2):
        out = step(config, ap, state, x_fsm=(0.0, 0.0, -0.2), m0=m0)
        assert out[:4] == tuple(config.ground)[:4]
    first = step(config, ap, state, x_fsm=(0.0, 0.0, -0.2), m0=TAKEOFF)
    assert first[:4] == pytest.approx(tuple(config.ground)[:4], abs=1e-9)


def test_on_the_skids_in_takeoff_the_cyclic_stands_pre_trimmed_for_the_hover_tilt(config):
    """Level on the skids the attitude loops fly about the hover trim's φ_trim, θ_trim (the
    horizontal loops hold no acceleration): δ_lat = δ_lat,trim + Kp_roll (φ_trim − 0) once the
    ground sticks' tracking term has faded, so the disc leans towards the trim tilt before the
    fuselage can. Without the skid switch the loops start from the ground attitude instead."""
    state = vehicle(config, z=-0.2)
    state[PHI] = state[THETA] = 0.0
    x_fsm = (0.0, 0.0, -0.2)
    on_skids = AutopilotState(config, GROUND)
    step(config, on_skids, state, x_fsm=x_fsm, m0=GROUND)
    for _ in range(500):  # 10 s: the tracking term fades with Tt = 1 s
        out = step(config, on_skids, state, x_fsm=x_fsm, m0=TAKEOFF, on_skids=True)
    assert on_skids.phi_ref == pytest.approx(config.trim.phi_rad, abs=1e-12)
    assert on_skids.theta_ref == pytest.approx(config.trim.theta_rad, abs=1e-12)
    kp_roll = on_skids.gains[LOOPS.index("roll"), 0]
    expected = config.trim.sticks.lat + kp_roll * config.trim.phi_rad
    assert out.lat == pytest.approx(expected, abs=1e-3)
    free = AutopilotState(config, GROUND)
    step(config, free, state, x_fsm=x_fsm, m0=GROUND)
    first = step(config, free, state, x_fsm=x_fsm, m0=TAKEOFF)
    assert free.phi_ref == pytest.approx(0.0, abs=1e-9)
    assert first.lat == pytest.approx(config.ground.lat, abs=1e-9)


# --- the collective stuck: the climb loop on rotor speed (FLY_ON_ROTOR_SPEED) ----------------------


def test_while_the_collective_flies_the_rotor_speed_command_stays_nominal(config):
    ap = AutopilotState(config, HOVER)
    for _ in range(20):
        out = step(config, ap, vehicle(config, z=-9.0))  # 1 m low: the climb loop raises δ_col
        assert ap.omega_c == config.trim.omega_radps
    assert out.col > config.trim.sticks.col


def test_a_stuck_collective_switches_to_rotor_speed_without_a_step(config):
    # Two autopilots with the same history of a vehicle 1 m low; one learns the collective is stuck.
    below = vehicle(config, z=-9.0)
    flying, stuck = AutopilotState(config, HOVER), AutopilotState(config, HOVER)
    for _ in range(20):
        step(config, flying, below)
        last = step(config, stuck, below)
    col_stuck = 0.55
    a = step(config, flying, below)
    b = step(config, stuck, below, stuck=StuckServo("col", col_stuck))
    assert b.col == col_stuck and (b.lon, b.lat) == (a.lon, a.lat)
    # Ω_c continues from the command in force, so the throttle is the one of the flying autopilot.
    assert stuck.omega_c == pytest.approx(config.trim.omega_radps, abs=1e-12)
    assert b.t == pytest.approx(a.t, abs=1e-12)
    # The pedal's collective feed-forward moves to the stuck collective and the yaw integral takes
    # the difference: the pedal continues from the last tick, as if the collective had not moved.
    ped_per_col = config.trim.ped_per_col
    assert b.ped == pytest.approx(a.ped - ped_per_col * (a.col - last.col), abs=1e-12)


def test_on_rotor_speed_the_climb_error_integrates_into_omega_c(config):
    # At rest 1 m below the reference: climb command Kp_alt · 1 m = 1 m/s (hover set), climb 0.
    # The first tick repeats Ω_nom; then Ω_c grows by Kp h / Ti · e per tick (P is absorbed).
    gains = config.rotor_speed.gains
    e = config.table.sets["hover"][LOOPS.index("alt")].kp * 1.0
    for z, sign in ((-9.0, 1.0), (-11.0, -1.0)):
        ap = AutopilotState(config, HOVER)
        step(config, ap, vehicle(config, z=z))
        omegas = []
        for _ in range(10):
            step(config, ap, vehicle(config, z=z), stuck=StuckServo("col", config.trim.sticks.col))
            omegas.append(ap.omega_c)
        per_tick = gains.kp * config.h_s / gains.ti_s * e
        expected = [config.trim.omega_radps + sign * n * per_tick for n in range(10)]
        assert omegas == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("dv", [0.01, 0.1])
def test_on_rotor_speed_the_reference_climb_is_fed_forward_through_the_heave_model(config, dv):
    # At the reference, at rest, on rotor speed; then the reference starts down by dv in one tick:
    # Ω_c = Ω_nom − dv (Kp + (−Z_w/K_Ω)) − (1/K_Ω) min(dv/h, a_max): the PI's P on the climb
    # error −dv, the steady ΔΩ of that sink, and the acceleration clipped to the FSM's largest.
    rotor = config.rotor_speed
    ap = AutopilotState(config, HOVER)
    at_reference = vehicle(config)
    step(config, ap, at_reference)
    step(config, ap, at_reference, stuck=StuckServo("col", config.trim.sticks.col))
    assert ap.omega_c == pytest.approx(config.trim.omega_radps, abs=1e-12)
    step(config, ap, at_reference, v_fsm=(0.0, 0.0, dv), stuck=StuckServo("col", config.trim.sticks.col))
    accel = min(dv / config.h_s, rotor.climb_accel_ff_max_mps2)
    expected = (config.trim.omega_radps - dv * (rotor.gains.kp + rotor.per_climb_radps_per_mps)
                - accel * rotor.per_climb_accel_radps_per_mps2)
    assert ap.omega_c == pytest.approx(expected, abs=1e-9)


# --- a cyclic stuck: the spin (SPIN_ON_LON, SPIN_ON_LAT) -------------------------------------------


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_a_stuck_cyclic_spins_the_heading_on_from_the_last_reference_at_the_spin_acceleration(
    config, direction
):
    # Flying on a heading reference of 0.3 rad held still, the vehicle turning at ψ̇ = 0.4 rad/s
    # (level: r = ψ̇). From the first spin tick the heading reference turns on from 0.3 rad, its rate
    # from the 0 flown growing by spin_accel · h a tick the spin's way (whichever way the vehicle
    # turns), up to the spin rate; ψ_fsm (1 rad from then on) is no longer flown.
    config = dataclasses.replace(config, spin=dataclasses.replace(config.spin, direction=direction))
    spin, h = config.spin, config.h_s
    here = vehicle(config)
    here[PHI] = here[THETA] = 0.0
    here[R] = 0.4
    ap = AutopilotState(config, HOVER)
    step(config, ap, here, psi=0.3)
    step(config, ap, here, psi=0.3)
    stuck = StuckServo("lat", config.trim.sticks.lat)
    heading, rate = 0.3, 0.0
    for _ in range(int(1.5 * spin.spin_rate_radps / (spin.spin_accel_radps2 * h))):
        step(config, ap, here, psi=1.0, stuck=stuck)
        rate = direction * min(abs(rate) + spin.spin_accel_radps2 * h, spin.spin_rate_radps)
        heading = wrap_pi(heading + rate * h)
        assert ap.psi_ref == pytest.approx(heading, abs=1e-9)
    assert rate == direction * spin.spin_rate_radps


@pytest.mark.parametrize(("channel", "working"), [("lat", "lon"), ("lon", "lat")])
def test_a_stuck_cyclic_is_held_where_it_is_and_the_other_axis_blends_over_without_a_step(
    config, channel, working
):
    # Two autopilots with the same history of a vehicle 1 m off its reference; one learns a cyclic
    # is stuck. Its stuck axis gets the servo's position, its working axis starts where the flying
    # one's attitude loop is and moves to the rate loop's δ by blend_s (h / blend_s of it at once).
    off = vehicle(config, x=1.0)
    flying, spinning = AutopilotState(config, HOVER), AutopilotState(config, HOVER)
    for _ in range(20):
        step(config, flying, off)
        step(config, spinning, off)
    position = getattr(config.trim.sticks, channel) + 0.1
    a = step(config, flying, off)
    b = step(config, spinning, off, stuck=StuckServo(channel, position))
    assert getattr(b, channel) == position
    assert abs(getattr(b, working) - getattr(a, working)) < 0.005
    assert (b.col, b.t) == pytest.approx((a.col, a.t), abs=1e-12)


def test_the_sticks_applied_are_the_ground_sticks_before_the_first_tick_then_the_last_output(config):
    """``AutopilotState.applied`` is what a pilot taking over holds (sim/loop.py)."""
    ap = AutopilotState(config, HOVER)
    assert ap.applied() == config.ground
    out = step(config, ap, vehicle(config, x=0.5), psi=0.1)
    assert ap.applied() == out
    assert out != tuple(config.trim.sticks)


def test_a_reference_reset_tick_holds_the_sticks_last_applied_and_the_next_tick_continues(config):
    """``begin_tick(reset=True)``: the FSM has put its reference on the vehicle. That tick every loop
    tracks the sticks last applied (the output is exactly them); the next tick, same state and
    reference, moves no input by more than the tracking leaves (the outer loops' offsets fade)."""
    from smoothflight.control.autopilot import begin_tick, cascade, end_tick

    ap = AutopilotState(config, FOLLOW)
    here = vehicle(config, x=2.0, y=-1.0, u=1.0)
    for _ in range(20):  # flying towards a reference 3 m ahead
        before = step(config, ap, here, x_fsm=(5.0, -1.0, -10.0), v_fsm=(1.0, 0.0, 0.0), m0=FOLLOW)
    x = np.asarray(here)
    outputs = []
    for reset in (True, False):
        held = begin_tick(config, ap, 0.0, 0.0, FOLLOW, 1, None, None, reset)
        cascade(
            ap.pids, ap.gains, ap.limits, ap.constants, x, 2.0, -1.0, -10.0, 1.0, 0.0, 0.0, 0.0, ap.psi_fsm,
            ap.v_d_fsm, ap.hold, *held, ap.out,
        )
        end_tick(ap, 0.0, 0.0)
        outputs.append(ap.applied())
    assert outputs[0] == before
    assert max(abs(a - b) for a, b in zip(outputs[1], before, strict=True)) < 2e-3


@pytest.mark.parametrize("bearing_deg", [0.0, 45.0, 135.0])
def test_the_acceleration_command_is_bounded_as_a_horizontal_vector(config, bearing_deg):
    # 100 m off in any direction at rest: the velocity loops saturate. With ψ = 0 the heading
    # frame is NED, so φ_ref − φ_trim = a_e / g and θ_trim − θ_ref = a_n / g: |a| is the limit,
    # along the bearing, diagonally as on an axis.
    bearing = math.radians(bearing_deg)
    ap = AutopilotState(config, FOLLOW)
    x_fsm = (100 * math.cos(bearing), 100 * math.sin(bearing), -10.0)
    step(config, ap, vehicle(config), x_fsm=x_fsm, m0=FOLLOW)
    g, a_max = config.g_mps2, config.limits[LOOPS.index("vel_n")].u_max
    a_n = (config.trim.theta_rad - ap.theta_ref) * g
    a_e = (ap.phi_ref - config.trim.phi_rad) * g
    assert math.hypot(a_n, a_e) == pytest.approx(a_max)
    assert math.atan2(a_e, a_n) == pytest.approx(bearing)


def test_the_velocity_command_reaches_the_envelopes_speed(config):
    # Flying the reference at 14.5 m/s from 2 m behind: the position loop asks more than 14.5 m/s
    # (a velocity command clipped at the reference speed could never catch up).
    ap = AutopilotState(config, FOLLOW)
    state = vehicle(config, x=-2.0, u=14.5)
    for _ in range(3):
        step(config, ap, state, x_fsm=(0.0, 0.0, -10.0), v_fsm=(14.5, 0.0, 0.0), m0=FOLLOW)
    # v_cmd = 14.5 + Kp_x · 2 m > v: the velocity loop asks to speed up, nose down.
    assert ap.theta_ref < config.trim.theta_rad
