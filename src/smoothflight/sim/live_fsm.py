"""The live vehicle's own δ_ext: FSM states it puts the machine in between ticks (pure functions).

A new plan in the air is flown as the FSM flies back to its plan after Pilot_assist (§6.5,
fsm/rejoin.py): Hover at the reference in force, braking from its velocity, with the rejoin flag
set, so that after ``rejoin_hold_s`` it rejoins the plan towards the chosen waypoint. A speed
change keeps the path, so the machine is swapped where the FSM is. Each move is logged as a
transition of the machine's event log.
"""

from __future__ import annotations

from smoothflight.envelope import max_velocity_jump_mps
from smoothflight.fsm import Event, FsmConfig, FsmState, Mode
from smoothflight.fsm.curve import speed
from smoothflight.fsm.state import make_machine
from smoothflight.sim.live_events import Refused
from smoothflight.sim.live_reference import Reference
from smoothflight.trajectory.plan import Plan

__all__ = ["hover_here", "logged", "on_plan", "redirected", "speeds_swapped"]


def logged(old: FsmState, state: FsmState, reason: str) -> FsmState:
    """``state`` taking over from ``old`` at its tick, the transition appended to ``old``'s log."""
    event = Event(old.k * old.machine.ts, old.mode, state.mode, reason)
    return state._replace(k=old.k, events=(*old.events, event))


def on_plan(fsm: FsmState, plan: Plan, config: FsmConfig) -> FsmState:
    """Before the takeoff (Off, Ground, Runup): the same state on ``plan``."""
    machine = make_machine(plan, config)
    return fsm._replace(machine=machine, curve=machine.curves[0])


def redirected(fsm: FsmState, plan: Plan, config: FsmConfig, reference: Reference, i: int) -> FsmState:
    """Hover at ``reference`` (braking from its velocity), then rejoin ``plan`` towards waypoint
    i + 1 (``fsm.step``'s Hover with the rejoin flag)."""
    machine = fsm.machine if fsm.machine.plan is plan else make_machine(plan, config)
    x, y, z, vx, vy, vz, psi = reference
    return fsm._replace(
        machine=machine, mode=Mode.HOVER, i=i, l=0.0, ticks=1, u=0.0, v=0.0, x=x, y=y, z=z, vx=vx, vy=vy,
        vz=vz, psi=psi, curve=machine.curves[i], rejoin=True, aborted=False, carry=0.0,
    )


def hover_here(fsm: FsmState) -> FsmState:
    """A plain Hover at the FSM's outputs (braking from their velocity): the state a commanded
    safe landing acts on."""
    return fsm._replace(mode=Mode.HOVER, ticks=1, rejoin=False, aborted=False)


def speeds_swapped(fsm: FsmState, plan: Plan, config: FsmConfig, v_mps: float) -> FsmState:
    """The same path at ``plan``'s speeds from the next tick on; ``Refused`` when the path
    differs or the jump of the speed reference is beyond what the autopilot follows."""
    old = fsm.machine
    for a, b in zip(old.plan.segments, plan.segments, strict=True):
        if (a.x, a.y, a.z) != (b.x, b.y, b.z):
            raise Refused(f"speed {v_mps:g} m/s: the new speeds change the path's shape")
    machine = make_machine(plan, config)
    curve = fsm.curve
    if fsm.mode in (Mode.TAKEOFF, Mode.WP_FOLLOW, Mode.WP_LAND) and curve is old.curves[fsm.i]:
        curve = machine.curves[fsm.i]
        jump = abs(speed(curve, fsm.u) - fsm.v)
        limit = max_velocity_jump_mps()
        if jump > limit:
            raise Refused(
                f"speed {v_mps:g} m/s: a {jump:.1f} m/s jump of the speed reference, more than the"
                f" {limit:.1f} m/s the autopilot follows"
            )
    elif fsm.mode is Mode.HOVER and not fsm.rejoin:
        curve = machine.curves[min(fsm.i, machine.n - 1)]
    return fsm._replace(machine=machine, curve=curve)
