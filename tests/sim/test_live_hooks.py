"""The loop's hooks for a commanded vehicle: each left at its default flies fly's log; growth,
placement, the external reference and the pilot's sticks do what they say."""

from __future__ import annotations

import numpy as np
import pytest

from smoothflight.control.manual import Sticks
from smoothflight.fsm import Mode, Outputs
from smoothflight.sim.log import INDEX
from smoothflight.sim.loop import EndReason, SimSettings, Simulation, fly
from tests.sim.flights import plan_of


def test_growing_the_table_and_the_wind_before_any_tick_keeps_fly_s_log_bit_for_bit():
    plan = plan_of("hover")
    settings = SimSettings(seed=3)
    reference = fly(plan, settings)
    simulation = Simulation(plan, settings)
    rows = simulation.rows
    simulation.grow(3 * rows)
    assert simulation.rows == 3 * rows
    simulation.run()
    flight = simulation.finish()
    assert flight.end is EndReason.END
    assert np.array_equal(flight.log.data, reference.log.data)


def test_a_grown_run_goes_on_past_its_first_time_limit():
    simulation = Simulation(plan_of("hover"), SimSettings())
    simulation.launch = False  # held in Runup: the plan's time limit passes on the ground
    rows = simulation.rows
    for _ in range(rows + 10):
        if simulation.k + 2 >= simulation.rows:
            simulation.grow(2 * simulation.rows)
        assert simulation.step()
    assert simulation.mode is Mode.RUNUP and simulation.k == rows + 10


def test_placing_the_vehicle_moves_the_plant_and_the_takeoff_climbs_from_there():
    simulation = Simulation(plan_of("hover"), SimSettings(wind_mps=0.0))
    simulation.place(3.0, -4.0, 1.0, 2.5)
    state = simulation.state
    assert (state[12], state[13], state[16]) == (3.0, -4.0, 2.5)
    while simulation.mode is not Mode.HOVER and simulation.time_s < 60.0:
        simulation.step()
    log = simulation.log_so_far()
    assert (log["x"][0], log["y"][0]) == (3.0, -4.0)
    assert simulation.mode is Mode.HOVER
    assert np.hypot(simulation.state[12], simulation.state[13]) < 0.3  # climbed to the top at (0, 0)


def test_an_external_reference_is_flown_and_logged_while_the_fsm_follows_in_pilot_assist():
    simulation = Simulation(plan_of("hover"), SimSettings(wind_mps=0.0))
    while simulation.mode is not Mode.HOVER:
        simulation.step()
    out = simulation.reference
    simulation.external = Outputs(out.x + 2.0, out.y, out.z, 0.0, 0.0, 0.0, out.psi, int(Mode.HOVER))
    for _ in range(round(10.0 / simulation.ts)):
        simulation.step()
    assert simulation.mode is Mode.PILOT_ASSIST
    log = simulation.log_so_far()
    assert log["x_fsm"][-1] == out.x + 2.0 and log["m_a"][-1] == 1
    assert simulation.state[12] == pytest.approx(out.x + 2.0, abs=0.1)


def test_sticks_from_outside_are_applied_with_m_a_0():
    simulation = Simulation(plan_of("hover"), SimSettings(wind_mps=0.0))
    while simulation.mode is not Mode.HOVER:
        simulation.step()
    sticks = simulation.applied._replace(lon=0.05)
    simulation.sticks = Sticks(*sticks)
    simulation.step()
    assert simulation.applied == sticks
    assert simulation.log_so_far()["m_a"][-1] == 0
    assert simulation.log_so_far().data[-1, INDEX["d_lon"]] == 0.05
