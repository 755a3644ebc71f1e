"""The onboard health monitor (sim/health.py): what trips it, in which states, and what it reports."""

from __future__ import annotations

import math

import pytest

from smoothflight.control.autopilot import StuckServo
from smoothflight.control.manual import Sticks
from smoothflight.fsm import Mode, Outputs
from smoothflight.plant import state as st
from smoothflight.sim.health import HealthLimits, HealthState, health_step

TS = 0.02
LIMITS = HealthLimits()
OMEGA_NOM = 167.0
COMMANDED = Sticks(0.55, 0.0, 0.02, 0.4, 0.2)


def seen(x: float = 0.0) -> list[float]:
    state = [0.0] * st.N_STATE
    state[st.X], state[st.Z], state[st.OMEGA] = x, -10.0, OMEGA_NOM
    return state


def reference(mode: Mode) -> Outputs:
    return Outputs(0.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, int(mode))


def run(mode: Mode, delivered: Sticks, ticks: int, x: float = 0.0) -> tuple[HealthState, list[str]]:
    state = HealthState(LIMITS, TS)
    reasons = [
        health_step(LIMITS, state, seen(x), reference(mode), 0.0, OMEGA_NOM, COMMANDED, delivered)
        for _ in range(ticks)
    ]
    return state, reasons


PERSISTENT = math.ceil(LIMITS.persistence_s / TS)


@pytest.mark.parametrize("mode", [Mode.HOVER, Mode.WP_FOLLOW, Mode.WP_LAND, Mode.DESCENT])
def test_a_servo_off_its_command_for_the_persistence_time_is_found_stuck_where_it_is(mode):
    delivered = COMMANDED._replace(lat=0.05)  # 0.03 off: above the 0.02 limit
    state, reasons = run(mode, delivered, PERSISTENT)
    assert reasons[:-1] == [""] * (PERSISTENT - 1)
    assert reasons[-1] == "servo d_lat 0.03 from its command for 0.5 s"
    assert state.stuck == StuckServo("lat", 0.05) and state.cannot_hold


def test_a_collective_off_its_command_is_stuck_but_the_vehicle_can_hold():
    state, reasons = run(Mode.HOVER, COMMANDED._replace(col=0.6), PERSISTENT)
    assert reasons[-1].startswith("servo d_col") and state.stuck == StuckServo("col", 0.6)
    assert not state.cannot_hold


def test_a_servo_within_the_limit_or_on_the_ground_trips_nothing():
    assert run(Mode.HOVER, COMMANDED._replace(lon=0.015), 3 * PERSISTENT)[1] == [""] * 3 * PERSISTENT
    for mode in (Mode.GROUND, Mode.RUNUP):
        state, reasons = run(mode, COMMANDED._replace(lat=0.5), 3 * PERSISTENT)
        assert set(reasons) == {""} and state.stuck is None


def test_the_distance_check_is_armed_where_a_safe_landing_acts_not_in_the_landing():
    # 12 m from the reference (limit 10 m): Hover trips at once, WP_land and Descent land on.
    assert run(Mode.HOVER, COMMANDED, 1, x=12.0)[1] == ["12.0 m from the reference (limit 10 m)"]
    for mode in (Mode.WP_LAND, Mode.DESCENT):
        assert run(mode, COMMANDED, 3, x=12.0)[1] == ["", "", ""]
