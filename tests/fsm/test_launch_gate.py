"""The runup gate: Runup at rotor speed takes off only with the gate open."""

from __future__ import annotations

from smoothflight.fsm import FsmConfig, Mode, step
from tests.fsm.builders import at, line_plan, report


def test_a_closed_gate_holds_runup_at_rotor_speed_past_the_timeout_and_an_open_one_takes_off():
    plan = line_plan()
    config = FsmConfig(runup_timeout_s=1.0)
    state = at(plan, Mode.RUNUP, config, ticks=10_000)
    held, out = step(state, report(state, rotor_speed_ratio=1.0, launch=False))
    assert held.mode is Mode.RUNUP and held.ticks == 1 and out.m0 == int(Mode.RUNUP)
    assert held.events == state.events
    launched, out = step(held, report(held, rotor_speed_ratio=1.0))
    assert launched.mode is Mode.TAKEOFF and out.m0 == int(Mode.TAKEOFF)


def test_a_closed_gate_does_not_stop_the_timeout_of_a_rotor_that_never_reaches_speed():
    plan = line_plan()
    config = FsmConfig(runup_timeout_s=1.0)
    state = at(plan, Mode.RUNUP, config, ticks=round(1.0 / config.ts_s))
    aborted, _ = step(state, report(state, rotor_speed_ratio=0.5, launch=False))
    assert aborted.mode is Mode.GROUND and aborted.aborted
