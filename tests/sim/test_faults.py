"""Faults in flight: each fault's per-tick effect, and what a flight with it does.

Flights use a short hop (take off to 4 m, hover 8 s, land) so the file stays fast; the table of
docs/faults.md flies the example missions.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from concurrent.futures import ProcessPoolExecutor
from importlib import resources

import numpy as np
import pytest
import yaml

from smoothflight.control.gains import load_config
from smoothflight.control.manual import Sticks
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.mission import Settings, mission_from_mapping
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.gusts import Gust, GustShape, gust_series
from smoothflight.sim import fault_table as ft
from smoothflight.sim.faults import (
    ActuatorState,
    FaultError,
    Faults,
    PowerLoss,
    Saturation,
    SensorOutage,
    StateBias,
    StateNoise,
    StuckActuator,
    Turbulence,
    actuate,
    actuators,
    disturbance,
    plant_params,
    sense,
    sensing,
)
from smoothflight.sim.loop import EndReason, Envelope, SimSettings, fly, time_limit_s
from smoothflight.sim.metrics import flight_metrics
from smoothflight.sim.touchdown import MAX_SINK_MPS, touchdown_speeds_mps
from smoothflight.trajectory.build import build_plan

TS = 0.02
HOP = {
    "name": "hop",
    "waypoints": [
        {"x": 0, "y": 0, "alt": 0, "v": 0},
        {"x": 0, "y": 0, "alt": 4, "v": 0, "hover": 8},
        {"x": 0, "y": 0, "alt": 0, "v": 0},
    ],
}
HOVER_START_S = 16.0
"""Inside the hop's hover (Hover from about 14.5 s to 22.5 s)."""


@functools.cache
def hop_plan():
    return build_plan(mission_from_mapping(HOP, "hop.yaml"))


NO_FAULTS = Faults()
ENVELOPE = Envelope()


@functools.cache
def hop_flight(faults: Faults = NO_FAULTS, seed: int = 0, envelope: Envelope = ENVELOPE):
    return fly(hop_plan(), SimSettings(seed=seed, faults=faults, envelope=envelope))


def in_hover(log) -> np.ndarray:
    return log["m0"] == Mode.HOVER


# --- per-tick effects ------------------------------------------------------------------------------


def test_saturation_clips_only_its_channels_from_its_start():
    servos = actuators(Faults(saturation=Saturation(0.5, ("lon", "lat"), start_s=1.0)), TS)
    command = Sticks(0.9, -0.8, 0.7, 0.6, 0.95)
    before = actuate(servos, ActuatorState(), command, 49)
    after = actuate(servos, ActuatorState(), command, 50)
    assert tuple(before) == tuple(command)
    assert tuple(after) == (0.9, -0.5, 0.5, 0.6, 0.95)


def test_a_stuck_servo_keeps_the_value_of_its_first_stuck_tick_or_the_value_given():
    servos = actuators(Faults(stuck=(StuckActuator("ped", 0.1), StuckActuator("col", 0.0, value=-0.2))), TS)
    state = ActuatorState()
    first = actuate(servos, state, Sticks(0.5, 0.0, 0.0, 0.3, 0.0), 5)
    assert first.ped == 0.3 and first.col == -0.2
    later = actuate(servos, state, Sticks(0.1, 0.2, 0.3, -0.9, 0.4), 6)
    assert tuple(later) == (-0.2, 0.2, 0.3, 0.3, 0.4)
    early = actuate(servos, ActuatorState(), Sticks(0.5, 0.0, 0.0, 0.7, 0.0), 4)
    assert early.ped == 0.7  # 0.1 s is tick 5


def test_power_loss_cuts_the_maximum_power_to_the_fraction():
    params = prm.to_array(prm.load_params())
    degraded = plant_params(Faults(power_loss=PowerLoss(3.0, 0.4)), params)
    assert degraded[prm.P_MAX] == 0.4 * params[prm.P_MAX]
    changed = np.flatnonzero(degraded != params)
    assert set(changed) <= {prm.P_MAX, prm.P_IDLE}
    assert plant_params(Faults(), params) is None


def test_bias_adds_exactly_and_noise_has_the_stated_deviation_per_axis():
    rows = 20000
    errors = sensing(Faults(bias=StateBias((("z", 0.5), ("psi", 0.1)), start_s=0.1)), rows, 3, TS)
    xs = [float(j) for j in range(17)]
    assert sense(errors, xs, 4) == xs
    seen = sense(errors, xs, 5)
    assert seen[14] == 14.5 and seen[8] == 8.1
    untouched = [j for j in range(17) if j not in (8, 14)]
    assert [seen[j] for j in untouched] == [xs[j] for j in untouched]
    noisy = sensing(Faults(noise=StateNoise(0.1, 0.2, 0.01, 0.03)), rows, 3, TS)
    std = noisy.noise.std(axis=0)
    expected = np.repeat([0.2, 0.1, 0.01, 0.03], 3)  # columns: vel (u v w), pos (x y z), att, rate
    order = {j: k for k, j in enumerate(noisy.indices)}
    for j, sigma in zip((st.U, st.V, st.W, st.X, st.Y, st.Z, st.PHI, st.THETA, st.PSI, st.P, st.Q, st.R),
                        expected, strict=True):
        # The sample deviation of N normal draws has a relative standard error 1/√(2N) = 0.5 %.
        assert std[order[j]] == pytest.approx(sigma, rel=0.03)
    assert np.abs(np.corrcoef(noisy.noise.T) - np.eye(12)).max() < 0.05
    again = sensing(Faults(noise=StateNoise(0.1, 0.2, 0.01, 0.03)), rows, 3, TS)
    other = sensing(Faults(noise=StateNoise(0.1, 0.2, 0.01, 0.03)), rows, 4, TS)
    assert np.array_equal(noisy.noise, again.noise) and not np.array_equal(noisy.noise, other.noise)


def test_disturbance_is_the_gust_sum_plus_a_seeded_turbulence_of_its_own():
    gust = Gust(1.0, 4.0, math.radians(90.0), 0.0, GustShape.STEP)
    only = disturbance(Faults(gusts=(gust,)), 200, TS, seed=0)
    assert np.array_equal(only, gust_series((gust,), 200, TS))
    assert only[60].tolist() == pytest.approx([0.0, -4.0, 0.0], abs=1e-12)  # from the east, blows west
    rough = disturbance(Faults(turbulence=Turbulence(7.7)), 3000, TS, seed=0)
    assert np.array_equal(rough, disturbance(Faults(turbulence=Turbulence(7.7)), 3000, TS, seed=0))
    assert not np.array_equal(rough, disturbance(Faults(turbulence=Turbulence(7.7)), 3000, TS, seed=1))
    assert disturbance(Faults(), 10, TS, 0) is None


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: Saturation(0.0), "saturation: limit"),
        (lambda: Saturation(0.5, ("col", "tail")), "saturation: channels"),
        (lambda: StuckActuator("rudder", 1.0), "stuck actuator: channel"),
        (lambda: StuckActuator("col", -1.0), "stuck actuator: start_s"),
        (lambda: StuckActuator("col", 1.0, value=1.5), "stuck actuator: value"),
        (lambda: PowerLoss(1.0, 1.2), "power loss: fraction"),
        (lambda: PowerLoss(math.nan, 0.5), "power loss: start_s"),
        (lambda: StateNoise(position_m=-0.1), "state noise: position_m"),
        (lambda: StateBias((("a1", 0.1),)), "state bias: a1"),
        (lambda: StateBias((("z", math.inf),)), "state bias: z"),
        (lambda: Turbulence(40.0), "turbulence: w20_mps"),
        (lambda: Turbulence(7.7, altitude_m=0.0), "turbulence: altitude_m"),
        (lambda: SensorOutage("imu", 1.0), "sensor outage: sensor"),
        (lambda: SensorOutage("gps", -1.0), "sensor outage: start_s"),
        (lambda: SensorOutage("gps", 1.0, 0.0), "sensor outage: duration_s"),
    ],
)
def test_a_bad_fault_is_refused_naming_the_fault_and_item(make, words):
    with pytest.raises(FaultError, match=words):
        make()


# --- flights ---------------------------------------------------------------------------------------


def test_no_faults_leaves_the_flight_bit_identical_and_the_log_without_fault_keys():
    plain = fly(hop_plan(), SimSettings(seed=0))
    explicit = hop_flight()
    assert plain.log.data.tobytes() == explicit.log.data.tobytes()
    assert plain.log.meta == explicit.log.meta
    assert "faults" not in plain.log.meta and "safe_landing" not in plain.log.meta
    assert time_limit_s(hop_plan(), SimSettings()) < time_limit_s(
        hop_plan(), SimSettings(faults=Faults(power_loss=PowerLoss(1.0, 0.5)))
    )


def test_a_5_mps_step_gust_in_the_hover_adds_to_the_wind_and_the_hop_completes_within_a_metre():
    gust = Gust(HOVER_START_S, 5.0, math.radians(30.0), 0.0, GustShape.STEP)
    flight = hop_flight(Faults(gusts=(gust,)))
    plain = hop_flight()
    n = min(len(flight.log), len(plain.log))
    wind = plain.log.data[:n, -3:] + gust_series((gust,), n, TS)
    assert np.array_equal(flight.log.data[:n, -3:], wind)
    assert flight.completed and ft.outcome(flight, 1.0)[0] is ft.Outcome.COMPLETED
    # The hover drifts off while the integrators learn the new wind, then returns.
    k = int(HOVER_START_S / TS)
    hover = in_hover(flight.log)
    offset = np.hypot(flight.log["x"] - flight.log["x_fsm"], flight.log["y"] - flight.log["y_fsm"])
    assert offset[k:][hover[k:]].max() > offset[:k][hover[:k]].max()
    assert flight_metrics(flight.log).position_error_m < 1.0


def test_power_loss_below_hover_power_ends_in_the_safe_landing_the_monitor_commands():
    flight = hop_flight(Faults(power_loss=PowerLoss(HOVER_START_S, 0.4)))
    log = flight.log
    low = log["Omega"] / prm.load_params().mr_nominal_speed_rad_s < 0.9
    low[: int(HOVER_START_S / TS)] = False  # the rotor run-up on the ground
    first = int(np.flatnonzero(low)[0])
    assert low[first : first + 25].all()  # 0.5 s of 25 ticks below 0.9
    assert log.meta["safe_landing"]["t_s"] == pytest.approx((first + 24) * TS, abs=1e-9)
    reasons = [e.reason for e in flight.events]
    assert any(r.startswith("safe landing commanded: rotor speed") for r in reasons)
    assert flight.states[-3:] == ("Hover", "Descent", "End")
    assert flight.end is EndReason.END and not flight.completed
    result, detail = ft.outcome(flight)
    assert result is ft.Outcome.SAFE, detail
    assert touchdown_speeds_mps(log)[0] <= MAX_SINK_MPS


def test_the_safe_landings_reference_reset_moves_no_input():
    """The Hover of a safe landing starts where the vehicle is: its first tick, tracked by every
    loop, and the next ones move no input by more than 0.005 (untracked, the vanished outer-loop
    errors stepped δ_col and δ_lat by ≈ 0.04 here); 0.005 is a quarter of a working servo's 0.02 of
    the monitor, and above the hover's own tick-to-tick change before the power loss."""
    log = hop_flight(Faults(power_loss=PowerLoss(HOVER_START_S, 0.4))).log
    k = round(log.meta["safe_landing"]["t_s"] / TS)
    sticks = np.column_stack([log[c] for c in ("d_col", "d_lon", "d_lat", "d_ped")])
    steps = np.abs(np.diff(sticks, axis=0))
    assert steps[k - 1 : k + 5].max() < 0.005
    before = round(HOVER_START_S / TS)
    assert steps[before - 100 : before].max() < 0.005


def test_a_stuck_lateral_servo_is_logged_as_held_and_lands_at_once_without_the_hold():
    flight = hop_flight(Faults(stuck=(StuckActuator("lat", HOVER_START_S),)))
    log = flight.log
    k = round(HOVER_START_S / TS)
    assert np.all(log["d_lat"][k:] == log["d_lat"][k])
    assert "servo d_lat" in flight.safe_landing
    # A stuck cyclic cannot hold the position: Descent follows as soon as the braking reference
    # has stopped, well inside the 2 s hold of the other safe landings.
    commanded, descent = (e for e in flight.events if e.reason.startswith("safe landing"))
    assert descent.target is Mode.DESCENT and "cannot hold" in descent.reason
    assert descent.t_s - commanded.t_s < SimSettings().fsm.safe_hold_s / 2
    assert ft.outcome(flight)[0] is ft.Outcome.SAFE


def spin_flight(offset: float, start_s: float = HOVER_START_S, spin_rate_radps: float | None = None):
    """The hop with δ_lat stuck ``offset`` from its trim; the packaged spin, or one at another rate."""
    config = load_config()
    if spin_rate_radps is not None:
        config = dataclasses.replace(
            config, spin=dataclasses.replace(config.spin, spin_rate_radps=spin_rate_radps)
        )
    faults = Faults(stuck=(StuckActuator("lat", start_s, config.trim.sticks.lat + offset),))
    return fly(hop_plan(), SimSettings(seed=0, faults=faults), autopilot=config), config


TALL_HOP = {
    **HOP, "waypoints": [HOP["waypoints"][0], {**HOP["waypoints"][1], "alt": 10}, HOP["waypoints"][2]]
}
TALL_HOVER_S = 25.0
"""Inside the 10 m hop's hover: its descent gives 7 s of steady spin."""


@functools.cache
def tall_hop_plan():
    return build_plan(mission_from_mapping(TALL_HOP, "tall-hop.yaml"))


@pytest.mark.parametrize(
    ("channel", "offset"), [("lat", 0.08), ("lat", -0.15), ("lon", 0.08), ("lon", -0.15)]
)
def test_a_cyclic_stuck_off_trim_is_flown_down_spinning_with_the_closed_form_tilt_error(channel, offset):
    """δ_lat stuck Δ off trim rolls the fuselage at p_s = K_roll Δ beyond the −ψ̇ sin θ_trim that
    spinning it asks (δ_lon: pitch, q_s = K_pitch Δ − ψ̇ sin φ_trim). Spinning at ω, the steady tilt
    error e (heading frame) follows in closed form (docs/faults.md): with u = t − t_trim the tilt
    beyond trim and β = k_v k_x / ω², the velocity loop asks a/g = (k_v/ω)(J u + (k_x/ω) u) of a
    tilt circling at ω, so e = (1 − β) u − (k_v/ω) J u; the stuck axis fixes u_fwd = p_s / ω
    (u_right = q_s / ω) and the working axis's law ω u_right = k e_fwd (ω u_fwd = −k e_right)."""
    config = load_config()
    spin, trim = config.spin, config.trim
    faults = Faults(stuck=(StuckActuator(channel, TALL_HOVER_S, getattr(trim.sticks, channel) + offset),))
    flight = fly(tall_hop_plan(), SimSettings(seed=0, faults=faults))
    result, detail = ft.outcome(flight)
    assert result is ft.Outcome.SAFE, detail
    log = flight.log
    steady = ((log["m0"] == Mode.DESCENT) & (log["t"] > log.meta["safe_landing"]["t_s"] + 3.0)
              & (log["z"] < -1.5))
    assert steady.sum() > 300
    phi, theta, p, q, r, phi_ref, theta_ref = (
        log[c][steady] for c in ("phi", "theta", "p", "q", "r", "phi_ref", "theta_ref")
    )
    omega = np.mean((q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta))  # ψ̇
    assert abs(omega) == pytest.approx(spin.spin_rate_radps, rel=0.02)
    e_fwd = np.mean(-np.cos(phi) * np.sin(theta) + theta_ref - trim.theta_rad + math.sin(trim.theta_rad))
    e_right = np.mean(np.sin(phi) - (phi_ref - trim.phi_rad) - math.sin(trim.phi_rad))
    k, kv = spin.tilt_gain_per_s, spin.velocity_gain_per_s
    beta = kv * spin.position_gain_per_s / omega**2
    gain = (1.0 - beta) / (1.0 - k * kv / omega**2)
    if channel == "lat":
        p_s = np.mean(np.cos(phi) * p) + omega * math.sin(trim.theta_rad)
        assert p_s == pytest.approx(spin.k_roll_radps * offset, rel=0.1)
        u_fwd = p_s / omega
        expected_fwd = gain * u_fwd
        expected_right = (1.0 - beta) * k * expected_fwd / omega - kv / omega * u_fwd
    else:
        q_s = np.mean(np.cos(theta) * q - np.sin(phi) * np.sin(theta) * p) - omega * math.sin(trim.phi_rad)
        asked = omega * math.sin(trim.phi_rad)
        assert q_s == pytest.approx(spin.k_pitch_radps * offset - asked, rel=0.1, abs=0.03)
        u_right = q_s / omega
        expected_right = gain * u_right
        expected_fwd = -(1.0 - beta) * k * expected_right / omega + kv / omega * u_right
    assert e_fwd == pytest.approx(expected_fwd, rel=0.1, abs=0.01)
    assert e_right == pytest.approx(expected_right, rel=0.1, abs=0.01)


def test_without_the_spin_a_lateral_cyclic_stuck_off_trim_rolls_over():
    # The same fault, the spin rate 0.001 rad/s: nothing moves the disc about the roll axis.
    flight, _ = spin_flight(0.15, spin_rate_radps=1e-3)
    assert flight.end is EndReason.ATTITUDE and ft.outcome(flight)[0] is ft.Outcome.LOST


def test_a_cyclic_stuck_in_the_final_landing_is_found_and_flown_around():
    # At 24 s the hop is in WP_land: the FSM lands on (no Hover), the monitor's servo check is armed
    # there too, so the autopilot spins (without the spin this fault rolls the vehicle over at 27 s).
    flight, config = spin_flight(0.1, start_s=24.0)
    assert flight.states[-3:] == ("WP_land", "Descent", "End")
    assert flight.safe_landing.startswith("servo d_lat")
    result, detail = ft.outcome(flight)
    assert result is ft.Outcome.SAFE, detail
    after = flight.log["t"] > flight.log.meta["safe_landing"]["t_s"] + 2.0
    assert np.median(np.abs(flight.log["r"][after])) == pytest.approx(config.spin.spin_rate_radps, rel=0.05)


LONG_HOP = {
    **HOP, "waypoints": [HOP["waypoints"][0], {**HOP["waypoints"][1], "hover": 12}, HOP["waypoints"][2]]
}
"""The hop with a 12 s hover: a collective stuck where it is is found only once the climb loop's
command has left it by the monitor's 0.03 for 0.5 s (9.5 s after the fault at seed 0), and the
safe landing this test follows starts from that Hover."""


def test_a_stuck_collective_lands_softly_on_rotor_speed():
    plan = build_plan(mission_from_mapping(LONG_HOP, "long-hop.yaml"))
    flight = fly(plan, SimSettings(seed=0, faults=Faults(stuck=(StuckActuator("col", HOVER_START_S),))))
    log = flight.log
    k = round(HOVER_START_S / TS)
    assert np.all(log["d_col"][k:] == log["d_col"][k])
    assert "servo d_col" in flight.safe_landing
    assert flight.states[-4:] == ("Hover", "Hover", "Descent", "End")
    result, detail = ft.outcome(flight)
    assert result is ft.Outcome.SAFE, detail
    sink, across = touchdown_speeds_mps(log)
    assert sink <= 0.5 and across <= 0.5  # the descent's 0.3 m/s, not a fall
    # The height is flown on the rotor: slower than nominal to sink at 1 m/s (thrust ∝ Ω²),
    # back up for the 0.3 m/s of the last metre.
    omega_nom = prm.load_params().mr_nominal_speed_rad_s
    descent = log["m0"] == Mode.DESCENT
    fast = descent & (log["vz_fsm"] == SimSettings().fsm.safe_descent_speed_mps)
    slow = descent & (log["vz_fsm"] == Settings().descent_speed_mps)
    assert fast.any() and slow.any()
    assert np.median(log["Omega"][fast]) < np.median(log["Omega"][slow]) < omega_nom
    assert log["Omega"][fast].max() < 0.97 * omega_nom


def test_a_collective_stuck_high_hovers_on_the_rotor_speed_of_its_thrust_without_a_rotor_trip():
    # Stuck at 0.65, above the 0.546 hover trim: at a fixed collective T ∝ Ω², so the hover needs
    # Ω = Ω_nom √(g / (g + K_col Δδ)) (K_col: climb acceleration per unit collective, gains.yaml),
    # below the monitor's 0.9 Ω_nom; the safe landing's reason stays the servo.
    hold_s = 10.0
    faults = Faults(stuck=(StuckActuator("col", HOVER_START_S, value=0.65),))
    flight = fly(hop_plan(), SimSettings(seed=0, faults=faults, fsm=FsmConfig(safe_hold_s=hold_s)))
    log = flight.log
    config = load_config()
    k_col = yaml.safe_load(
        resources.files("smoothflight").joinpath("data", "gains.yaml").read_text()
    )["design"]["model"]["k_col_mps2"]
    g, omega_nom = config.g_mps2, config.trim.omega_radps
    expected = omega_nom * math.sqrt(g / (g + k_col * (0.65 - config.trim.sticks.col)))
    assert expected < 0.9 * omega_nom
    held = next(e for e in flight.events if e.reason.startswith("safe landing: held"))
    settled = (log["t"] > held.t_s - 2.0) & (log["t"] < held.t_s)
    assert np.mean(log["Omega"][settled]) == pytest.approx(expected, rel=0.02)
    assert [e.reason for e in flight.events if "commanded" in e.reason] == [
        f"safe landing commanded: {flight.safe_landing}"
    ]
    assert flight.safe_landing.startswith("servo d_col")
    assert ft.outcome(flight)[0] is ft.Outcome.SAFE


def test_the_envelope_ends_a_run_the_monitor_cannot_save_with_its_reason():
    # The collective stuck full up: even at the lowest Ω_c (0.8 Ω_nom) the thrust exceeds the
    # weight, and the vehicle climbs away from the reference.
    envelope = Envelope(max_distance_m=3.0)
    flight = hop_flight(Faults(stuck=(StuckActuator("col", HOVER_START_S, value=1.0),)), envelope=envelope)
    assert flight.end is EndReason.DISTANCE and "from the reference" in flight.detail
    assert np.isfinite(flight.log.data).all()
    assert ft.outcome(flight)[0] is ft.Outcome.LOST


def test_sensor_bias_moves_the_true_vehicle_by_the_bias_and_the_log_keeps_the_truth():
    # From 18 s: the takeoff-to-hover gain blend is over (a gain change while an error is present
    # leaves part of it in the P-only loops' bumpless term, docs/faults.md).
    flight = hop_flight(Faults(bias=StateBias((("z", 0.5),), start_s=18.0)))
    log = flight.log
    last = np.flatnonzero(in_hover(log))[-25:]  # the last 0.5 s of the hover, 4 s after the bias
    offset = log.meta["reference_point_below_cg_m"]
    # The vehicle believes it is 0.5 m lower than it is, so it flies 0.5 m higher (NED z − 0.5).
    error_z = (log["z"] + offset - log["z_fsm"])[last]
    assert error_z.mean() == pytest.approx(-0.5, abs=0.05)
    assert flight.completed


def test_state_noise_is_flown_through_and_the_flight_stays_deterministic():
    noise = StateNoise(0.05, 0.05, math.radians(0.5), math.radians(1.0))
    faults = Faults(noise=noise, turbulence=Turbulence(7.7))
    first = hop_flight(faults, 5)
    second = fly(hop_plan(), SimSettings(seed=5, faults=faults))
    assert ft.log_digest(first.log) == ft.log_digest(second.log)
    assert first.completed and flight_metrics(first.log).position_error_m < 0.5
    assert first.log.meta["faults"]["noise"]["position_m"] == 0.05


def test_fault_runs_are_bit_identical_across_worker_counts(tmp_path):
    path = tmp_path / "hop.yaml"
    path.write_text(yaml.safe_dump(HOP))
    index = {case.intensity: k for k, case in enumerate(ft.CASES)}
    chosen = ("σ 5 cm, 5 cm/s, 0.5°, 1°/s", "to 40 %", "δ_lat at trim − 0.2")  # noise, power, the spin
    jobs = [(str(path), index[name], seed) for seed, name in enumerate(chosen)]
    alone = [ft.fly_case(job) for job in jobs]
    with ProcessPoolExecutor(2) as pool:
        pooled = list(pool.map(ft.fly_case, jobs))
    assert [r["digest"] for r in alone] == [r["digest"] for r in pooled]
    assert len({r["digest"] for r in alone}) == len(jobs)
