"""The closed loop end to end: determinism, reference frames, tracking, bumpless switches, the monitor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.control.gains import load_config
from smoothflight.control.manual import Sticks, hold
from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.trim import trim
from smoothflight.sim.configurations import configuration
from smoothflight.sim.loop import (
    EndReason,
    Envelope,
    Pacer,
    SimError,
    SimSettings,
    Simulation,
    clock_read_us,
    fly,
    time_limit_s,
)
from smoothflight.sim.metrics import flight_metrics
from smoothflight.trajectory.build import build_plan
from tests.sim.flights import flight_of, plan_of

STEP_LIMIT = 0.01
"""A 'step' in δ: a change within one tick above 0.5 % of the stick's travel [−1, 1]."""
SWITCH_WINDOW_S = 0.5


def test_two_runs_with_the_same_seed_are_bit_identical_and_another_seed_differs():
    plan = plan_of("line-5", "nn")
    first = fly(plan, SimSettings(seed=7))
    second = fly(plan, SimSettings(seed=7))
    assert first.log.data.tobytes() == second.log.data.tobytes()
    assert first.log.meta == second.log.meta
    other = fly(plan, SimSettings(seed=8))
    assert not np.array_equal(other.log["wind_n"][:100], first.log["wind_n"][:100])


def test_the_ground_reference_is_the_cg_rest_height_so_takeoff_never_pulls_down():
    log = flight_of("hover").log
    offset = log.meta["reference_point_below_cg_m"]
    rest_z = st.rest_z(prm.to_array(prm.load_params()))
    assert offset == pytest.approx(-rest_z)
    takeoff = np.flatnonzero(log["m0"] == Mode.TAKEOFF)
    first = takeoff[0]
    # The takeoff reference starts at the ground waypoint (alt 0) = where the c.g. rests.
    assert log["z_fsm"][first] - offset == pytest.approx(rest_z, abs=0.01)
    # Before lift-off the collective only rises from the ground sticks: the climb loop never
    # sees a reference below the vehicle (which would wind it down).
    on_skids = takeoff[log["contact"][takeoff] == 1]
    assert on_skids.size > 0
    assert log["d_col"][on_skids].min() >= load_config().ground.col - 1e-9
    # End holds the touchdown point: the c.g. on the ground, the reference at alt 0.
    assert log["z"][-1] == rest_z
    assert log["z_fsm"][-1] == pytest.approx(0.0, abs=1e-12)


L_ROUTE = """\
name: l-route
waypoints:
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 5, v: 0, hover: 2}
  - {x: 20, y: 0, alt: 5, v: 2}
  - {x: 20, y: 20, alt: 5, v: 0, hover: 2}
  - {x: 20, y: 20, alt: 0, v: 0}
"""
"""A 5 m takeoff, two legs at right angles and a landing."""


def liftoff(log):
    """(largest horizontal distance from the pad, largest and smallest roll) from the last tick on
    the skids until the skids are 1 m above the pad."""
    contact = log["contact"]
    lift = int(np.flatnonzero((contact[:-1] == 1) & (contact[1:] == 0))[0])
    up = lift + int(np.flatnonzero(log["z"][lift:] <= log["z"][lift] - 1.0)[0])
    span = slice(lift, up + 1)
    drift = np.hypot(log["x"][span] - log["x"][lift], log["y"][span] - log["y"][lift]).max()
    return float(drift), float(log["phi"][span].max()), float(log["phi"][span].min())


@pytest.mark.parametrize(("mission", "config"), [("hover", "sr"), ("l-route", "nn")])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_liftoff_from_a_level_pad_holds_the_pad_and_rolls_no_further_than_the_trim(tmp_path, mission, config,
                                                                                    seed):
    """The skids hold the fuselage level while the rotor must lean the thrust by the hover trim's
    roll φ_trim against the tail rotor. With the cyclic pre-trimmed on the skids the vehicle leaves
    the pad within 0.3 m and rolls onto φ_trim without passing it by more than 3°."""
    if mission == "hover":
        log = flight_of("hover", config, seed).log
    else:
        path = tmp_path / "l-route.yaml"
        path.write_text(L_ROUTE)
        log = fly(build_plan(load_mission(path), configuration(config).options()), SimSettings(seed=seed)).log
    phi_trim = trim(0.0).phi_rad
    drift, phi_max, phi_min = liftoff(log)
    assert drift < 0.3
    assert phi_max < phi_trim + math.radians(3.0)
    assert phi_min > -math.radians(1.0)


def test_hover_in_the_papers_wind_is_held_within_a_tenth_of_a_metre():
    for seed in (0, 1):
        flight = flight_of("hover", "sr", seed)
        assert flight.completed
        assert flight_metrics(flight.log).position_error_m < 0.1


def test_square_30_under_sr_tracks_within_half_a_metre_and_3_degrees_of_yaw():
    flight = flight_of("square-30", "sr", 0)
    metrics = flight_metrics(flight.log)
    assert flight.completed
    assert metrics.position_error_m < 0.5
    assert math.degrees(metrics.E["psi"]) < 3.0


def _largest_change_after(log, ticks: np.ndarray) -> np.ndarray:
    """max |δ_k − δ_(k−1)| per paper input over each tick in ``ticks`` and the next 0.5 s."""
    delta = np.abs(np.diff(log.inputs[:, :4], axis=0))
    span = round(SWITCH_WINDOW_S / log.meta["ts_s"])
    return np.array([delta[k - 1 : k - 1 + span].max(axis=0) for k in ticks])


def test_gain_set_changes_in_flight_move_no_input_by_a_step():
    log = flight_of("square-30", "sr", 0).log
    table = load_config().table
    sets = np.array([table.mode_sets[int(m)] for m in log["m0"]])
    changes = np.flatnonzero(sets[1:] != sets[:-1]) + 1
    airborne = changes[log["contact"][changes] == 0]
    # Takeoff → hover, hover → forward, forward → hover, hover → landing.
    assert {(sets[k - 1], sets[k]) for k in airborne} >= {
        ("takeoff", "hover"), ("hover", "forward"), ("forward", "hover"), ("hover", "landing"),
    }
    assert _largest_change_after(log, airborne).max() <= STEP_LIMIT


def test_manual_to_auto_in_a_hover_moves_no_input_by_a_step_and_the_mission_completes():
    flight = flight_of("hover", "sr", 0, ((50.0, 52.0),))
    log = flight.log
    assert "Pilot_assist" in flight.states and flight.completed
    m_a = log["m_a"]
    back = np.flatnonzero((m_a[1:] == 1) & (m_a[:-1] == 0)) + 1
    assert back.size == 1
    k = back[0]
    # The pilot held the sticks the autopilot last applied: the first automatic tick continues them.
    held = log.inputs[k - 1, :4]
    assert np.array_equal(log.inputs[np.flatnonzero(m_a == 0)[0], :4], held)
    assert np.abs(log.inputs[k, :4] - held).max() <= 1e-3 < STEP_LIMIT


def test_a_scripted_pilot_stick_log_is_what_the_vehicle_gets():
    sticks = Sticks(0.55, 0.0, 0.02, 0.41, 0.19)
    plan = plan_of("hover")
    flight = fly(plan, SimSettings(manual=((40.0, 41.0),), pilot=hold(sticks)))
    log = flight.log
    manual = log["m_a"] == 0
    assert manual.sum() == 50
    assert np.array_equal(log.inputs[manual], np.tile(sticks, (50, 1)))


def test_a_pilot_who_takes_the_vehicle_far_away_still_leaves_time_to_rejoin_and_land():
    # Held sticks 0.02 nose-down of trim for 5 s: the vehicle is 15 m away when the autopilot
    # takes over, and the rejoin back to the hover waypoint at the takeoff's 1 m/s peak takes
    # about a minute. The allowance of a window without a rejoin (window + hold + braking, the
    # limit before the rejoin term) would have ended the run in the landing.
    plan = plan_of("hover")
    trim = load_config().trim.sticks
    settings = SimSettings(manual=((40.0, 45.0),), pilot=hold(trim._replace(lon=trim.lon - 0.02)))
    flight = fly(plan, settings)
    log = flight.log
    k = round(45.0 / 0.02)
    assert math.hypot(log["x"][k], log["y"][k]) > 10.0
    assert flight.completed, flight.detail
    without_rejoin = time_limit_s(plan, SimSettings()) + 5.0 + settings.fsm.rejoin_hold_s + (
        plan.mission.settings.max_speed_mps / settings.fsm.brake_decel_mps2
    )
    assert flight.duration_s > without_rejoin


def test_leaving_the_envelope_ends_the_run_with_the_reason():
    plan = plan_of("hover")
    tilted = fly(plan, SimSettings(envelope=Envelope(max_tilt_rad=math.radians(2.0))))
    # The hovering X-Cell rolls about 5° (tail thrust), so a 2° envelope is left once it flies.
    assert tilted.end is EndReason.ATTITUDE and not tilted.completed
    assert "roll" in tilted.detail
    assert abs(tilted.log["phi"][-1]) > math.radians(2.0)
    far = fly(plan, SimSettings(envelope=Envelope(max_distance_m=0.05)))
    assert far.end is EndReason.DISTANCE and "from the reference" in far.detail


def test_a_run_that_never_reaches_end_stops_at_the_time_limit():
    plan = plan_of("hover")
    # The rotor never reaches nominal speed within a 0.5 s runup timeout: Ground holds for ever.
    settings = SimSettings(fsm=FsmConfig(runup_timeout_s=0.5), time_margin_s=0.0, time_margin_ratio=0.0)
    flight = fly(plan, settings)
    assert flight.end is EndReason.TIME_LIMIT and not flight.completed
    limit = time_limit_s(plan, settings)
    assert flight.duration_s == pytest.approx(math.floor(limit / 0.02 + 1e-9) * 0.02, abs=1e-9)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"wind_mps": -1.0}, "wind"),
        ({"seed": -3}, "seed"),
        ({"substeps": 1}, "sub-step"),
        ({"manual": ((5.0, 3.0),)}, "manual window 1"),
        ({"manual": ((1.0, 5.0), (4.0, 6.0))}, "manual window 2"),
    ],
)
def test_bad_settings_are_refused_with_the_setting_named(changes, match):
    with pytest.raises(SimError, match=match):
        SimSettings(**changes)


def test_a_paced_run_flies_the_same_log_through_the_split_tick(monkeypatch):
    """``realtime`` paces the loop and times the cascade apart from the plant, so the tick takes
    the split path (cascade, then row and plant) instead of the fused call: the log must be the
    same, bit for bit. Sleeping is skipped here, so the run is paced at no cost."""
    import smoothflight.sim.loop as loop

    monkeypatch.setattr(loop.time, "sleep", lambda seconds: None)
    plan = plan_of("line-1", "sr")
    paced = fly(plan, SimSettings(seed=3), realtime=True)
    plain = fly(plan, SimSettings(seed=3))
    assert paced.log.data.tobytes() == plain.log.data.tobytes()
    assert paced.events == plain.events
    pacing = paced.pacing
    assert pacing is not None and plain.pacing is None
    assert pacing.ticks == len(paced.log) - 1  # the last tick ends at End, before the FSM runs
    assert 0.0 < pacing.control_us_median <= pacing.control_us_max
    assert 0.0 < pacing.control_cpu_share < 1.0


def test_a_simulation_stepped_from_outside_flies_what_fly_flies_and_shows_each_tick():
    """Between ticks the simulation shows x at ``time_s`` (the next log row's state) and the
    reference the next tick flies on (that row's Δ)."""
    plan = plan_of("line-1", "sr")
    whole = fly(plan, SimSettings(seed=2))
    log = whole.log
    simulation = Simulation(plan, SimSettings(seed=2))
    assert (simulation.time_s, simulation.mode) == (0.0, Mode.OFF)
    assert simulation.end is None and not simulation.ended
    k = 0
    while True:
        assert simulation.time_s == pytest.approx(log["t"][k], abs=1e-12)
        assert simulation.state.tobytes() == log.states[k].tobytes()
        reference = simulation.reference
        assert (reference.x, reference.y, reference.z, reference.psi) == (
            log["x_fsm"][k], log["y_fsm"][k], log["z_fsm"][k], log["psi_fsm"][k]
        )
        assert simulation.mode == Mode(int(log["m0"][k]))
        going = simulation.step()
        k += 1
        if not going:
            break
        assert not simulation.ended
    assert k == len(log) and simulation.ended and simulation.end is whole.end is EndReason.END
    assert not simulation.step()  # an ended run flies no more ticks
    flight = simulation.finish()
    assert flight.log.data.tobytes() == log.data.tobytes()
    assert flight.log.meta == log.meta and flight.events == whole.events and flight.detail == whole.detail


def test_a_simulation_finished_before_its_end_is_interrupted_with_the_ticks_flown():
    plan = plan_of("hover")
    whole = fly(plan)
    simulation = Simulation(plan)
    for _ in range(400):
        simulation.step()
    flight = simulation.finish()
    assert flight.end is EndReason.INTERRUPTED and not flight.completed
    assert flight.detail == "interrupted at t = 7.98 s" and flight.log.meta["end_reason"] == "interrupted"
    assert flight.duration_s == pytest.approx(7.98, abs=1e-12)
    assert len(flight.log) == 400
    assert flight.log.data.tobytes() == whole.log.data[:400].tobytes()


def test_the_paced_figures_are_the_timed_sections_less_their_two_clock_reads():
    simulation = Simulation(plan_of("line-1", "sr"), timed=True)
    simulation.control_us.extend([10.0, 4.0, 30.0, 0.5])
    pacer = Pacer(simulation)
    pacing = pacer.pacing()
    overhead = 2.0 * clock_read_us()
    net = sorted(max(value - overhead, 0.0) for value in (10.0, 4.0, 30.0, 0.5))
    assert pacing.ticks == 4
    assert pacing.control_us_median == net[2] and pacing.control_us_max == net[3]
    assert pacing.missed_deadlines == 0 and pacing.worst_late_ms == 0.0
