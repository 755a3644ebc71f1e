"""One sample of the machine: ``step(state, report) -> (state, outputs)`` (§6, Eq. 5).

Each tick applies δ_ext when the pilot's m_a changes, otherwise the state's δ_int, and then
the output function λ of the state it lands in (λ is "triggered after entering any state",
§6), so a tick never emits the output of a state it has already left. The function is pure:
the same state and report give the same result, bit for bit.
"""

from __future__ import annotations

import math

from smoothflight.fsm.curve import Curve, enter_packed, make_curve, position, speed, tangent, time_to_end
from smoothflight.fsm.heading import wrap
from smoothflight.fsm.modes import Mode
from smoothflight.fsm.rejoin import rejoin_segment
from smoothflight.fsm.segment_tick import segment_tick, velocity_heading
from smoothflight.fsm.signals import Event, Outputs, VehicleReport
from smoothflight.fsm.state import FsmState
from smoothflight.native import entry
from smoothflight.trajectory.segment import SegmentKind

_new = tuple.__new__
"""Builds a NamedTuple from a tuple without its Python-level __new__: half the cost per tick."""

_segment_tick = entry(segment_tick)
"""Called without numba's type dispatch (``smoothflight.native``): ≈ 0.5 µs of the tick."""

_time_to_end = entry(time_to_end)
_enter_packed = entry(enter_packed)

_CODES = tuple(int(mode) for mode in Mode)
"""m₀ of each mode as a plain int."""

_HOVER, _WP_FOLLOW, _WP_LAND, _DESCENT, _PILOT_ASSIST, _END = (
    Mode.HOVER, Mode.WP_FOLLOW, Mode.WP_LAND, Mode.DESCENT, Mode.PILOT_ASSIST, Mode.END
)
"""The tick's modes as module names: an Enum attribute lookup costs ~0.13 µs in Python 3.11."""

_SAFE_LANDING_FROM = frozenset({Mode.GROUND, Mode.RUNUP, Mode.TAKEOFF, Mode.HOVER, Mode.WP_FOLLOW})
"""States a safe-landing command acts on (WP_land and Descent are landing already)."""

TIME_SLACK_S = 1e-9
"""Timers compare t_h ≥ T with this slack, so that k · T_s = T counts as reached. t_h counts the
current tick (a state entered and left at once lasted T_s), so a state timed for T lasts
⌈T / T_s⌉ · T_s: t_hi within one T_s (§6.3)."""

_SEGMENT_MODES = {
    SegmentKind.TAKEOFF: Mode.TAKEOFF,
    SegmentKind.FLIGHT: Mode.WP_FOLLOW,
    SegmentKind.LAND: Mode.WP_LAND,
}


def step(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """Advance ``state`` by one T_s given this tick's ``report``; return the new state and Δ."""
    mode = state.mode
    if report.m_a == 0:
        if mode is _PILOT_ASSIST:
            return _assist(state, report, state.ticks + 1, state.events)
        if mode is not _END:
            events = _logged(state, _PILOT_ASSIST, "m_a = 0: the pilot has control")
            return _assist(state, report, 1, events)
    if report.safe_landing and not state.aborted and mode in _SAFE_LANDING_FROM:
        return _safe_landing(state, report)
    return _TICKS[mode](state, report)


def _logged(state: FsmState, target: Mode, reason: str) -> tuple[Event, ...]:
    """The log with the transition made at this tick (t = (k + 1) T_s) appended."""
    return (*state.events, Event((state.k + 1) * state.machine.ts, state.mode, target, reason))


def _emit(state: FsmState) -> tuple[FsmState, Outputs]:
    return state, _new(
        Outputs, (state.x, state.y, state.z, state.vx, state.vy, state.vz, state.psi, _CODES[state.mode])
    )


def _held(state: FsmState, mode: Mode, ticks: int, events: tuple) -> tuple[FsmState, Outputs]:
    """A state whose outputs do not change (Ground, Runup, a stopped Hover or End)."""
    (machine, _, k, i, distance, _, u, v, x, y, z, vx, vy, vz, psi, curve, rejoin, aborted, _, carry) = state
    new = _new(
        FsmState,
        (
            machine, mode, k + 1, i, distance, ticks, u, v, x, y, z, vx, vy, vz, psi, curve, rejoin, aborted,
            events, carry,
        ),
    )
    return new, _new(Outputs, (x, y, z, vx, vy, vz, psi, _CODES[mode]))


def _off(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """δ_int(Off) = (Ground, ⟨1, 0, 0, 0, 0⟩) (§6.1); Ground keeps Off's outputs."""
    events = _logged(state, Mode.GROUND, "initial values set")
    ground = state._replace(mode=Mode.GROUND, k=state.k + 1, i=0, l=0.0, ticks=1, u=0.0, v=0.0, events=events)
    return _emit(ground)


def _ground(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """Ground lasts ``ground_time_s``, then Runup (§6.1); after an aborted runup it holds. Entered
    from Pilot_assist with the vehicle still rolling, it first brakes the reference to a stop."""
    if state.vx or state.vy or state.vz:
        return _stopping(state, Mode.GROUND, state.events)
    machine = state.machine
    if not state.aborted and state.ticks * machine.ts >= machine.config.ground_time_s - TIME_SLACK_S:
        events = _logged(state, Mode.RUNUP, f"ground time {machine.config.ground_time_s:g} s done")
        return _held(state, Mode.RUNUP, 1, events)
    return _held(state, Mode.GROUND, state.ticks + 1, state.events)


def _runup(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """Runup waits for Ω near nominal (§6.1) and the launch gate, or aborts to Ground after
    ``runup_timeout_s`` without Ω near nominal."""
    config = state.machine.config
    ratio = report.rotor_speed_ratio
    if abs(ratio - 1.0) <= config.rotor_tolerance:
        if not report.launch:
            return _held(state, Mode.RUNUP, 1, state.events)  # at speed: the timeout restarts
        return _start_takeoff(state, f"rotor speed {ratio:.3f} of nominal")
    if state.ticks * state.machine.ts >= config.runup_timeout_s - TIME_SLACK_S:
        reason = f"runup timeout: rotor speed {ratio:.3f} of nominal after {config.runup_timeout_s:g} s"
        events = _logged(state, Mode.GROUND, reason)
        return _emit(state._replace(mode=Mode.GROUND, k=state.k + 1, ticks=1, aborted=True, events=events))
    return _held(state, Mode.RUNUP, state.ticks + 1, state.events)


def _start_takeoff(state: FsmState, reason: str) -> tuple[FsmState, Outputs]:
    """Runup → Takeoff on segment 0, or on a climb from where the pilot left the vehicle."""
    machine = state.machine
    curve = machine.curves[0]
    if state.rejoin:
        accel = machine.config.rejoin_accel_mps2
        segment = rejoin_segment(machine.plan, 0, (state.x, state.y, state.z), accel, climb=True)
        if segment is not None:
            curve = make_curve(segment)
    return _enter_segment(state, Mode.TAKEOFF, 0, curve, _logged(state, Mode.TAKEOFF, reason))


def _enter_segment(
    state: FsmState, mode: Mode, i: int, curve: Curve, events: tuple, carry: float = 0.0
) -> tuple[FsmState, Outputs]:
    """Enter Takeoff, WP_follow or WP_land on ``curve``, which began ``carry`` seconds before this
    tick (the rest of the tick in which the previous state ended): λ gives p_xi(u) at p_vi where
    that part of a tick has taken it, p_xi(0) at p_vi(0) for carry 0."""
    machine = state.machine
    if carry > 0.0:
        if machine.exact:
            l, u = _enter_packed(curve.packed, carry)  # noqa: E741 - Γ's l
        else:
            l = min(carry * speed(curve, 0.0), curve.length * (1.0 - 1e-12))  # noqa: E741 - Γ's l
            u = l / curve.length
    else:
        l = u = 0.0  # noqa: E741 - Γ's l
    v = speed(curve, l / curve.length)
    x, y, z = position(curve, u)
    tx, ty, tz = tangent(curve, u)
    vx, vy, vz, psi = _velocity_heading(state, mode, x - state.x, y - state.y, z - state.z, tx, ty, tz, v)
    return _emit(
        FsmState(
            machine, mode, state.k + 1, i, l, 1, u, v, x, y, z, vx, vy, vz, psi, curve, False, False,
            events, carry,
        )
    )


def _velocity_heading(
    state: FsmState, mode: Mode, dx: float, dy: float, dz: float, tx: float, ty: float, tz: float, v: float
) -> tuple[float, float, float, float]:
    """v_fsm and ψ for a step (``fsm.segment_tick.velocity_heading``) in ``mode`` from ``state``'s ψ."""
    return velocity_heading(dx, dy, dz, tx, ty, tz, v, state.psi, mode is _WP_FOLLOW, state.machine.yaw_step)


def _segment(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """δ_int and λ of Takeoff (§6.2), WP_follow (§6.4) and WP_land: advance l, then u, then p_xi(u)
    (``fsm.segment_tick``, compiled: the hot path, docs/fsm.md gives its cost); the landing's
    touchdown and height guards and the end test's transitions are here."""
    machine = state.machine
    mode = state.mode
    if mode is _WP_LAND:
        if report.touchdown:
            return _touchdown(state, report, "touchdown reported during WP_land")
        height = report.height_agl_m if report.height_agl_m == report.height_agl_m else -report.z
        if height <= machine.descent_height:
            return _descend(state, state.v, 1, _logged(state, _DESCENT, f"height {height:.2f} m"))
    c = state.curve
    l1, u, v, x, y, z, vx, vy, vz, psi = _segment_tick(
        c.packed, state.l, state.u, state.v, state.x, state.y, state.z, state.psi, machine.ts, machine.exact,
        mode is _WP_FOLLOW, machine.yaw_step,
    )
    if u != u:
        return _segment_end(state, _carry(state))
    new = _new(
        FsmState,
        (
            machine, mode, state.k + 1, state.i, l1, state.ticks + 1, u, v, x, y, z, vx, vy, vz, psi, c,
            False, False, state.events, state.carry,
        ),
    )
    return new, _new(Outputs, (x, y, z, vx, vy, vz, psi, _CODES[mode]))


def _carry(state: FsmState) -> float:
    """The part of this tick left after the segment's end is reached from ``state``'s l: the next
    state began then, so the ticks lose no time at a waypoint (the plan's times add up)."""
    machine = state.machine
    ts = machine.ts
    curve = state.curve
    if machine.exact:
        return ts - _time_to_end(curve.packed, state.l, ts)
    return max(ts - (curve.length - state.l) / speed(curve, state.l / curve.length), 0.0)


def _segment_end(state: FsmState, carry: float) -> tuple[FsmState, Outputs]:
    """The end test u ≥ 1 − T_s v / l_i holds (§6.4): waypoint w = i + 1 is reached, ``carry``
    seconds before this tick, which the next state has already run.

    - Takeoff → Hover at the top (§6.2); a landing segment that ends before touchdown → Descent;
    - a zero-speed waypoint → Hover (also the last one: it hovers, then End);
    - the last waypoint at speed → End;
    - otherwise → WP_follow on the next segment at u = 0.
    "Zero speed" is the plan's speed at w (≤ v_ε, §5), which the schedule only approaches.
    """
    machine = state.machine
    w = state.i + 1
    label = machine.plan.mission.label(w)
    kind = state.curve.kind
    if kind is SegmentKind.LAND:
        return _descend(state, state.v, 1, _logged(state, Mode.DESCENT, "end of the landing segment"))
    if kind is SegmentKind.TAKEOFF or machine.stops[w]:
        return _enter_hover(state, w, _logged(state, Mode.HOVER, f"reached {label}"), carry)
    if w == machine.n:
        x, y, z = machine.waypoints[w]
        tx, ty, tz = tangent(state.curve, 1.0)
        v = speed(state.curve, 1.0)
        vx, vy, vz, _ = _velocity_heading(state, Mode.END, 0.0, 0.0, 0.0, tx, ty, tz, v)
        events = _logged(state, Mode.END, f"reached {label}, the last waypoint")
        return _emit(
            FsmState(
                machine, Mode.END, state.k + 1, w, state.l, 1, state.u, v, x, y, z, vx, vy, vz, state.psi,
                state.curve, False, False, events, 0.0,
            )
        )
    events = _logged(state, Mode.WP_FOLLOW, f"passed {label}")
    return _enter_segment(state, _SEGMENT_MODES[machine.curves[w].kind], w, machine.curves[w], events, carry)


def _enter_hover(state: FsmState, w: int, events: tuple, carry: float) -> tuple[FsmState, Outputs]:
    """λ(Hover) = ⟨p_x(w)(0), 0, ψ, 4⟩ (§6.3): the waypoint itself, zero speed, heading kept; the
    hover began ``carry`` seconds before this tick."""
    machine = state.machine
    x, y, z = machine.waypoints[w]
    curve = machine.curves[min(w, machine.n - 1)]
    return _emit(
        FsmState(
            machine, Mode.HOVER, state.k + 1, w, 0.0, 1, 0.0, 0.0, x, y, z, 0.0, 0.0, 0.0, state.psi, curve,
            False, False, events, carry,
        )
    )


def _braked(state: FsmState) -> tuple[float, float, float, float, float, float]:
    """Position and velocity one T_s later while the speed falls at ``brake_decel_mps2``.

    A sinking reference may not stop below the mission's ``descent_height`` (the ground, if it is already
    lower): braking a pilot's fast descent at the gentle rate would carry it into the ground. When
    the room left is shorter than the braking distance, the sink rate alone falls at the rate that
    stops it there, v_z² / (2 room).
    """
    vx, vy, vz = state.vx, state.vy, state.vz
    size = math.sqrt(vx * vx + vy * vy + vz * vz)
    remaining = size - state.machine.brake_step
    scale = remaining / size if remaining > 0.0 and size > 0.0 else 0.0
    ts = state.machine.ts
    z = state.z
    floor = -state.machine.descent_height
    room = (floor if z < floor else 0.0) - z
    if vz > 0.0 and vz * size > 2.0 * state.machine.config.brake_decel_mps2 * room:
        vz = max(vz - ts * vz * vz / (2.0 * room), 0.0) if room > 0.0 else 0.0
        z = min(z + ts * vz, z + room)
    else:
        vz *= scale
        z += ts * vz
    vx, vy = vx * scale, vy * scale
    return state.x + ts * vx, state.y + ts * vy, z, vx, vy, vz


def _stopping(state: FsmState, mode: Mode, events: tuple) -> tuple[FsmState, Outputs]:
    """Ground or Hover after Pilot_assist, End after a last waypoint flown at speed: brake, then hold."""
    x, y, z, vx, vy, vz = _braked(state)
    return _emit(
        FsmState(
            state.machine, mode, state.k + 1, state.i, state.l, 1, state.u, state.v, x, y, z, vx, vy, vz,
            state.psi, state.curve, state.rejoin, state.aborted, events, 0.0,
        )
    )


def _hover(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """δ_int(Hover) (§6.3): count t_h up to t_hi, then fly the next segment (or End after the last).

    After Pilot_assist the hover first brakes to a stop where the vehicle is, holds for
    ``rejoin_hold_s`` and then rejoins the mission along a new segment. After a safe-landing
    command (``aborted``) it brakes, holds ``safe_hold_s`` and descends where it is.
    """
    if state.vx or state.vy or state.vz:
        return _stopping(state, Mode.HOVER, state.events)
    machine = state.machine
    t_h = state.ticks * machine.ts
    if state.aborted:
        if report.cannot_hold:
            reason = "safe landing: the vehicle cannot hold its position, no hold"
            return _descend(state, 0.0, 1, _logged(state, _DESCENT, reason), True)
        hold = machine.config.safe_hold_s
        if t_h >= hold - TIME_SLACK_S:
            return _descend(state, 0.0, 1, _logged(state, _DESCENT, f"safe landing: held {hold:g} s"), True)
        return _held(state, _HOVER, state.ticks + 1, state.events)
    if state.rejoin:
        if t_h >= machine.config.rejoin_hold_s - TIME_SLACK_S:
            return _rejoin(state)
        return _held(state, _HOVER, state.ticks + 1, state.events)
    i = state.i
    # t_hi counts from when the waypoint was reached, ``carry`` before the hover's first tick.
    hover = machine.hover_times[i]
    elapsed = state.carry + t_h
    if elapsed < hover - TIME_SLACK_S:
        return _held(state, _HOVER, state.ticks + 1, state.events)
    reason = f"hovered {hover:g} s at {machine.plan.mission.label(i)}"
    if i == machine.n:
        return _held(state, Mode.END, 1, _logged(state, Mode.END, reason))
    mode = _SEGMENT_MODES[machine.curves[i].kind]
    carry = elapsed - hover if elapsed > hover else 0.0
    return _enter_segment(state, mode, i, machine.curves[i], _logged(state, mode, reason), carry)


def _safe_landing(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """δ_ext for a monitor's safe-landing command, an external event like m_a (§6.1).

    In the air (Takeoff, Hover, WP_follow): Hover where the vehicle is, braking from its own
    velocity (so nothing jumps), ``aborted`` so that the hover ends in Descent, not the mission.
    The heading reference is kept: the vehicle was tracking it, and taking the vehicle's heading
    instead stepped ψ_fsm, which the autopilot's heading-rate feed-forward turned into a pedal kick.
    On the ground (Ground, Runup): End, the mission is not flown. WP_land and Descent are already
    landing and go on; the reason is logged.
    """
    reason = f"safe landing commanded: {report.safe_landing}"
    if state.mode is Mode.GROUND or state.mode is Mode.RUNUP:
        events = _logged(state, _END, reason)
        return _emit(state._replace(mode=_END, k=state.k + 1, i=state.machine.n, ticks=1, events=events))
    events = _logged(state, _HOVER, reason)
    return _emit(
        state._replace(
            mode=_HOVER, k=state.k + 1, ticks=1, x=report.x, y=report.y, z=report.z, vx=report.vx,
            vy=report.vy, vz=report.vz, rejoin=False, aborted=True, events=events,
        )
    )


def _rejoin(state: FsmState) -> tuple[FsmState, Outputs]:
    """Hover → the mode of the interrupted segment, along a segment from here to its end waypoint
    (or a later one, see ``rejoin``); Γ's i becomes the plan segment the rejoin ends with."""
    machine = state.machine
    i = min(state.i, machine.n - 1)
    segment = rejoin_segment(machine.plan, i, (state.x, state.y, state.z), machine.config.rejoin_accel_mps2)
    if segment is None:
        return _segment_end(state._replace(i=i, curve=machine.curves[i]), 0.0)
    mode = _SEGMENT_MODES[segment.kind]
    label = machine.plan.mission.label(segment.start + 1)
    events = _logged(state, mode, f"rejoining towards {label} after Pilot_assist")
    return _enter_segment(state, mode, segment.start, make_curve(segment), events)


def _descend(
    state: FsmState, v_previous: float, ticks: int, events: tuple, safe: bool = False
) -> tuple[FsmState, Outputs]:
    """λ(Descent): straight down at a sink rate ramped towards the mission's ``descent_speed``. A
    safe landing (``safe``, kept in ``aborted``) sinks at ``safe_descent_speed_mps`` down to the
    height from which the ramp reaches ``descent_speed`` at ``descent_height``."""
    machine = state.machine
    config = machine.config
    target = machine.descent_speed
    if safe:
        fast = config.safe_descent_speed_mps
        ramp_m = (fast * fast - target * target) / (2.0 * machine.descent_ramp)
        if -state.z > machine.descent_height + ramp_m:
            target = fast
    change = target - v_previous
    limit = machine.descent_step
    v = v_previous + (limit if change > limit else -limit if change < -limit else change)
    ts = machine.ts
    z = state.z + ts * v
    new = FsmState(
        machine, _DESCENT, state.k + 1, state.i, state.l + ts * v, ticks, state.u, v, state.x, state.y, z,
        0.0, 0.0, v, state.psi, state.curve, False, safe, events, 0.0,
    )
    return new, _new(Outputs, (state.x, state.y, z, 0.0, 0.0, v, state.psi, _CODES[_DESCENT]))


def _descent(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """Descent until touchdown is reported (§6.5: "guidance by an independent sensor"). The
    reference waits for a vehicle more than ``descent_lead_m`` above it: where the ground is, is
    not known, and a reference sinking on below a vehicle held up would ask for a sink rate that
    grows with the time it is held (the vehicle drops at that rate when the updraft ends)."""
    if report.touchdown:
        return _touchdown(state, report, "touchdown reported")
    new, out = _descend(state, state.v, state.ticks + 1, state.events, state.aborted)
    lowest = report.z + state.machine.config.descent_lead_m
    if new.z > lowest:
        return new._replace(z=lowest), out._replace(z=lowest)
    return new, out


def _touchdown(state: FsmState, report: VehicleReport, reason: str) -> tuple[FsmState, Outputs]:
    """→ End where the vehicle sits, speed zero: the ground has stopped it."""
    return _emit(
        state._replace(
            mode=Mode.END, k=state.k + 1, i=state.machine.n, ticks=1, v=0.0, x=report.x, y=report.y,
            z=report.z, vx=0.0, vy=0.0, vz=0.0, events=_logged(state, Mode.END, reason),
        )
    )


def _end(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """End is terminal (§6.5): it brakes to a stop if it was entered at speed, then holds."""
    if state.vx or state.vy or state.vz:
        return _stopping(state, _END, state.events)
    return _held(state, _END, state.ticks + 1, state.events)


def _assist(state: FsmState, report: VehicleReport, ticks: int, events: tuple) -> tuple[FsmState, Outputs]:
    """δ_ext(s, m_a = 0) = Pilot_assist, Γ kept (§6.1–6.4); λ follows the vehicle, so the
    autopilot's references are where the vehicle is and the handover is bumpless."""
    psi = wrap(report.psi)
    new = FsmState(
        state.machine, _PILOT_ASSIST, state.k + 1, state.i, state.l, ticks, state.u, state.v,
        report.x, report.y, report.z, report.vx, report.vy, report.vz, psi, state.curve, state.rejoin,
        state.aborted, events, 0.0,
    )
    code = _CODES[_PILOT_ASSIST]
    return new, _new(Outputs, (report.x, report.y, report.z, report.vx, report.vy, report.vz, psi, code))


def _leave_assist(state: FsmState, report: VehicleReport) -> tuple[FsmState, Outputs]:
    """m_a back to 1. On the ground before the takeoff is done: Ground again, then a climb from
    where the vehicle is. On the ground later: End (the mission is not relaunched). In the air:
    Hover where the vehicle is, braking from its velocity, then rejoin (``_hover``)."""
    machine = state.machine
    # Every branch first repeats the vehicle's own state, so nothing jumps; Ground, Hover and End
    # then brake the velocity reference to a stop.
    moving = state._replace(
        k=state.k + 1, ticks=1, x=report.x, y=report.y, z=report.z, vx=report.vx, vy=report.vy,
        vz=report.vz, psi=wrap(report.psi), aborted=False, rejoin=True,
    )
    if report.touchdown:
        if state.i == 0:
            events = _logged(state, Mode.GROUND, "m_a = 1 on the ground: starting again")
            return _emit(moving._replace(mode=Mode.GROUND, events=events))
        events = _logged(state, Mode.END, "m_a = 1 on the ground after the takeoff: mission not resumed")
        return _emit(moving._replace(mode=Mode.END, i=machine.n, rejoin=False, events=events))
    events = _logged(state, Mode.HOVER, "m_a = 1: holding where the vehicle is")
    return _emit(moving._replace(mode=Mode.HOVER, events=events))


_TICKS = (
    _off,
    _ground,
    _runup,
    _segment,
    _hover,
    _segment,
    _segment,
    _descent,
    _leave_assist,
    _end,
)
"""δ_int and λ of each state, indexed by m₀; Pilot_assist's entry here is its δ_ext for m_a = 1."""
