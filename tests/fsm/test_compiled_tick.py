"""The compiled ordinary tick against ``fsm.step``, the reference: tick by tick, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from smoothflight.example_missions import example, example_names
from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig, FsmState, Mode, Outputs, VehicleReport, initial_state, step
from smoothflight.fsm.compiled_tick import F_SIZE, machine_array, ordinary_tick, pack_state, unpack_state
from smoothflight.fsm.render import met_report
from smoothflight.sim.configurations import configuration
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.render import RenderMode


def packed(state: FsmState) -> bytes:
    f = np.zeros(F_SIZE)
    pack_state(state, f)
    return f.tobytes()


def bits(out: Outputs) -> bytes:
    return np.array(out, dtype=np.float64).tobytes()


def compiled(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs] | None:
    """The compiled tick on ``state`` and ``report``: the next state and Δ, or None when it leaves
    the tick to ``fsm.step`` (the packed state then untouched)."""
    machine = state.machine
    f = np.zeros(F_SIZE)
    pack_state(state, f)
    before = f.tobytes()
    hover_times = np.array(machine.hover_times, dtype=np.float64)
    done = ordinary_tick(
        f, state.curve.packed, machine_array(machine), hover_times, report.rotor_speed_ratio,
        report.touchdown, report.z, report.height_agl_m,
    )
    if not done:
        assert f.tobytes() == before
        return None
    return unpack_state(f, state)


def check_tick(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs, bool]:
    """``fsm.step`` on ``state`` and, where the compiled tick does it, the same result bit for bit;
    a tick it leaves is one that logs a transition or brakes a stop."""
    new, out = step(state, report)
    mine = compiled(state, report)
    if mine is None:
        moving = state.vx != 0.0 or state.vy != 0.0 or state.vz != 0.0
        assert len(new.events) > len(state.events) or moving or new.mode is not state.mode or state.aborted
        return new, out, False
    state_c, out_c = mine
    assert packed(state_c) == packed(new) and bits(out_c) == bits(out)
    assert state_c == new and out_c == out and state_c.curve is new.curve and state_c.events is new.events
    return new, out, True


@pytest.mark.parametrize("render", [RenderMode.ARC_LENGTH, RenderMode.PAPER])
@pytest.mark.parametrize("name", example_names())
def test_every_tick_of_every_example_rendering_is_the_reference_tick(name, render):
    """The whole rendering (a vehicle exactly on its reference, as ``smoothflight render``) of each
    example: each tick the compiled tick does is ``fsm.step``'s, and it does all but a few."""
    plan = build_plan(load_mission(example(name)), configuration("sr").options())
    state = initial_state(plan, FsmConfig(render=render))
    out = state.outputs
    ticks = ordinary = 0
    while not (state.mode is Mode.END and out.vx == out.vy == out.vz == 0.0):
        state, out, done = check_tick(state, met_report(out))
        ticks += 1
        ordinary += done
    transitions = len(state.events)
    assert ticks - ordinary <= 2 * transitions + 300  # + End's braking after a last waypoint at speed
    assert ordinary > 0.9 * ticks


PLAN = build_plan(load_mission(example("square-30")), configuration("sr").options())
MACHINE = initial_state(PLAN).machine


@settings(max_examples=300, deadline=None)
@given(
    mode=hs.sampled_from([Mode.GROUND, Mode.RUNUP, Mode.HOVER, Mode.DESCENT, Mode.WP_LAND, Mode.END]),
    ticks=hs.integers(1, 1500),
    aborted=hs.booleans(),
    moving=hs.booleans(),
    ratio=hs.floats(0.0, 1.2),
    touchdown=hs.booleans(),
    z=hs.floats(-12.0, 0.0),
    v=hs.floats(0.0, 1.0),
    carry=hs.floats(0.0, 0.02),
    sonar=hs.one_of(hs.just(math.nan), hs.floats(0.0, 12.0)),
)
def test_waiting_states_tick_as_the_reference_for_any_report(
    mode, ticks, aborted, moving, ratio, touchdown, z, v, carry, sonar
):
    """Ground, Runup, Hover, Descent, WP_land and End with any timer, flag, rotor speed, height and
    touchdown: the compiled tick is ``fsm.step``'s or leaves the tick to it."""
    state = initial_state(PLAN)
    i = len(PLAN.segments) - 1 if mode is Mode.WP_LAND else 1
    state = state._replace(
        machine=MACHINE, mode=mode, k=100, i=i, ticks=ticks, z=z, v=v, vz=0.2 if moving else 0.0,
        aborted=aborted and mode is not Mode.WP_LAND, carry=carry, curve=MACHINE.curves[i],
        l=0.3 * MACHINE.curves[i].length, u=0.3,
    )
    report = VehicleReport(1, state.x, state.y, z + 0.05, psi=state.psi, rotor_speed_ratio=ratio,
                           touchdown=touchdown, height_agl_m=sonar)
    check_tick(state, report)
