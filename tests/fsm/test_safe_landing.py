"""The monitor's safe landing (docs/faults.md): hold then descend, or descend at once when the
vehicle cannot hold its position; and the Descent reference that waits for a vehicle held up."""

from __future__ import annotations

import pytest

from smoothflight.fsm import FsmConfig, FsmConfigError, Mode, step
from smoothflight.mission import Settings
from tests.fsm.builders import at, line_plan, report

TS = 0.02
REASON = "servo d_lat 0.03 from its command for 0.5 s"


def commanded(cannot_hold: bool, **vehicle):
    """A hovering vehicle at (12, 0, −10) given the safe-landing command: the state it enters."""
    plan = line_plan()
    state = at(plan, Mode.HOVER, i=2, x=12.0, z=-10.0)
    new, _ = step(state, report(state, safe_landing=REASON, cannot_hold=cannot_hold, **vehicle))
    assert new.mode is Mode.HOVER and new.aborted
    return new


def test_a_safe_landing_holds_where_the_vehicle_is_and_keeps_the_heading_reference():
    plan = line_plan()
    state = at(plan, Mode.HOVER, i=2, x=12.0, z=-10.0, psi=0.3)
    _, out = step(state, report(state, safe_landing=REASON, x=12.4, y=-0.2, z=-9.7, vx=0.5, psi=0.33))
    assert (out.x, out.y, out.z, out.vx) == (12.4, -0.2, -9.7, 0.5)
    assert out.psi == 0.3  # not the vehicle's 0.33: the autopilot sees no heading step


def test_a_safe_landing_holds_its_time_before_the_descent():
    config = FsmConfig()
    state = commanded(False)
    ticks = 0
    while state.mode is Mode.HOVER:
        state, out = step(state, report(state, safe_landing=REASON))
        ticks += 1
    assert ticks == round(config.safe_hold_s / TS)
    assert state.events[-1].reason == f"safe landing: held {config.safe_hold_s:g} s"
    assert state.mode is Mode.DESCENT and out.vz == pytest.approx(Settings().descent_ramp_mps2 * TS)


def test_a_vehicle_that_cannot_hold_its_position_descends_as_soon_as_its_reference_has_stopped():
    config = FsmConfig()
    state = commanded(True)
    state, out = step(state, report(state, safe_landing=REASON, cannot_hold=True))
    assert state.mode is Mode.DESCENT and "cannot hold its position, no hold" in state.events[-1].reason
    assert (out.x, out.y, out.vx, out.vy) == (12.0, 0.0, 0.0, 0.0)
    assert out.vz == pytest.approx(Settings().descent_ramp_mps2 * TS)
    # Moving at the command, the reference brakes to a stop first (1 m/s at 1 m/s²: 1 s).
    state = commanded(True, vx=1.0)
    ticks = 0
    while state.mode is Mode.HOVER:
        state, out = step(state, report(state, safe_landing=REASON, cannot_hold=True))
        ticks += 1
    assert ticks == round(1.0 / (config.brake_decel_mps2 * TS)) + 1
    assert state.mode is Mode.DESCENT


def test_the_descent_reference_waits_for_a_vehicle_held_up_and_is_unchanged_for_one_that_follows():
    plan = line_plan(stop_at_end=True, land=True)
    config = FsmConfig()
    lead = config.descent_lead_m
    state = at(plan, Mode.DESCENT, config, i=3, v=0.3, x=20.0, z=-0.8)
    following, out = step(state, report(state, z=-0.8 + 0.05))
    assert out.z == pytest.approx(-0.8 + TS * 0.3, abs=1e-15) and out.vz == 0.3
    # Held 0.5 m above: the reference stays ``lead`` below the vehicle tick after tick (it would
    # sink 0.3 m/s deeper into the vehicle's path otherwise), still asking for the descent speed.
    held = state
    for _ in range(100):
        held, out = step(held, report(held, z=-1.3))
        assert out.z == pytest.approx(-1.3 + lead, abs=1e-15) and out.vz == 0.3
    assert following.z > held.z


def test_a_negative_descent_lead_is_refused():
    with pytest.raises(FsmConfigError, match="descent_lead_m"):
        FsmConfig(descent_lead_m=-0.1)
