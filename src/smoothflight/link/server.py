"""The vehicle loop of ``smoothflight serve``: tick the live vehicle, talk MAVLink between ticks.

One pass of :meth:`VehicleServer.tick`: the vehicle steps one T_s (at ``--speedup max`` up to
``QUIET_RUN_S`` of them in one compiled run, whose streams are built afterwards from the run's
log rows); its new events go out as STATUSTEXT (and, through the mission protocol,
MISSION_ITEM_REACHED and MISSION_CURRENT); a change of arming, flight mode or landed state sends
HEARTBEAT and EXTENDED_SYS_STATE at once; the streams due at the new simulated time are sent on
every link. The links are polled without blocking: at ``--speedup max`` after each run of ticks
and at least once a millisecond, paced (real time or N× faster) in the wait for the tick's
wall-clock deadline, so a command is answered within that wait. A tick that ends after its
deadline is counted as missed and the loop carries on from where the schedule is (it does not
skip simulated time); a vehicle more than CATCH_UP_S of simulated time behind restarts its
schedule from now instead of running flat out to catch up, which a companion paced by the
vehicle's clock could not follow. For the same companion, in OFFBOARD (GUIDED) a setpoint
OFFBOARD_LOSS_S old is not flown past until SETPOINT_LOSS_WALL_S of wall clock has passed without
the next one. Packets are batched per datagram (links.py) and written before every
wall-clock wait, after every poll and at exit.

A peer's message is dispatched only when it is whole and valid: garbage, bad CRCs and (with a
signing key) unsigned, wrongly signed or replayed messages are dropped by pymavlink's parser and
counted; messages addressed to another system or component are ignored; a message the vehicle
does not speak is ignored. None of them raises or stops the vehicle.

The telemetry log (``--tlog``) is the standard .tlog: for each message sent or received, an
8-byte big-endian timestamp in µs, then the packet as it went over the wire. Its timestamps are
the wall-clock time the server started plus the simulated time, so a replay runs at the
vehicle's own pace whatever the speedup was.
"""

from __future__ import annotations

import contextlib
import math
import select
import struct
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TextIO

from pymavlink.dialects.v20 import common as m

from smoothflight.link.commands import CommandHandler, command_from
from smoothflight.link.links import Link
from smoothflight.link.mission_protocol import HANDLED as MISSION_MESSAGES
from smoothflight.link.mission_protocol import MissionProtocol
from smoothflight.link.parameters import HANDLED as PARAMETER_MESSAGES
from smoothflight.link.parameters import Parameters
from smoothflight.link.setpoints import setpoint_from
from smoothflight.link.statustext import StatusText
from smoothflight.link.streams import DEFAULT_RATES_HZ, Streams, Telemetry
from smoothflight.mission import Home
from smoothflight.sim.live import FlightMode, LandedState, LiveEvent, LiveVehicle, Refused
from smoothflight.sim.live_offboard import OFFBOARD_LOSS_S

__all__ = ["CATCH_UP_S", "SETPOINT_LOSS_WALL_S", "STATUS_PERIOD_S", "Counts", "VehicleServer"]

SETPOINT_LOSS_WALL_S = OFFBOARD_LOSS_S
"""Wall-clock seconds without a setpoint before OFFBOARD counts them lost, beside the simulated
COM_OF_LOSS_T: at any speedup a companion has PX4's 0.5 s of real time to answer."""
CATCH_UP_S = 0.1
"""Simulated seconds a paced vehicle may fall behind its wall-clock schedule and still catch up;
further behind (a process starved for a while), the schedule restarts from now."""
STATUS_PERIOD_S = 1.0
"""Wall-clock seconds between two status lines (and two checks for silent clients)."""

MAX_SPEED_POLL_S = 0.001
"""At ``--speedup max`` the links are polled after every run of several ticks, and else once a
millisecond of wall clock, not every tick: a receive is a system call, and a client cannot tell
a millisecond."""

QUIET_RUN_S = 1.0
"""At ``--speedup max``, the most simulated time flown in one compiled run (the links are polled
between runs: a command waits at most this much simulated time)."""

STICK_FULL_SCALE = 1000.0
"""MANUAL_CONTROL's axes: x, y, r in −1000…1000, z in 0…1000."""
INT16_MAX = 32767
"""MANUAL_CONTROL's value for an axis a joystick does not have."""

_SEVERITY = {
    "lost": m.MAV_SEVERITY_CRITICAL, "notice": m.MAV_SEVERITY_NOTICE, "unhealthy": m.MAV_SEVERITY_WARNING,
}
_COMMANDS = frozenset({"COMMAND_LONG", "COMMAND_INT"})


@dataclass
class Counts:
    """What the server saw and did, for the status line and the report at exit."""

    ticks: int = 0
    missed_deadlines: int = 0
    worst_late_ms: float = 0.0
    received: int = 0
    sent: int = 0
    garbage: int = 0
    other_system: int = 0


class VehicleServer:
    """The live vehicle behind a set of links, as component 1 of ``system_id``."""

    def __init__(
        self,
        vehicle: LiveVehicle,
        links: list[Link],
        home: Home,
        system_id: int = 1,
        speedup: float | None = 1.0,
        schedules: Mapping[str, tuple[tuple[float, str], ...]] | None = None,
        notices: TextIO | None = None,
        status: TextIO | None = None,
        tlog: bool = False,
        ardupilot: bool = False,
    ) -> None:
        self.vehicle = vehicle
        self.ardupilot = ardupilot
        if ardupilot:
            # Copter's GUIDED: no stream needed to enter it, setpoints flown only once its own
            # takeoff is done, and none lost: the last position is held.
            vehicle.offboard_loss_s = None
            vehicle.offboard_needs_stream = False
            vehicle.setpoints_in_air_only = True
        self.links = links
        self.system_id = system_id
        self.speedup = speedup
        self.notices = notices
        self.status = status
        self.counts = Counts()
        self.texts = StatusText()
        self.mission = MissionProtocol(vehicle, home, system_id, statustext=self.texts, home_item=ardupilot)
        self.parameters = Parameters(vehicle, schedules or {}, system_id, statustext=self.texts)
        self.telemetry = Telemetry(vehicle, home, system_id, self.mission.current, ardupilot)
        self.streams = Streams(DEFAULT_RATES_HZ)
        self.commands = CommandHandler(vehicle, self.streams, self.telemetry, ardupilot)
        self.stopped = ""
        self._tlog: list[bytes] | None = [] if tlog else None
        self._tlog_origin_us = int(time.time() * 1e6)
        self._flew = False
        self._setpoint_refusals: set[str] = set()
        self._setpoint_wall_s = -math.inf
        self._shown: tuple[bool, str, int] = (vehicle.armed, vehicle.flight_mode, vehicle.fsm_mode)

    # sending
    def _log(self, packet: bytes, t_s: float | None = None) -> None:
        if self._tlog is not None:
            t_us = self._tlog_origin_us + round(1e6 * (self.vehicle.time_s if t_s is None else t_s))
            self._tlog.append(struct.pack(">Q", t_us) + packet)

    def send(self, msg: Any, link: Link | None = None, t_s: float | None = None) -> None:
        """Send ``msg`` on ``link``, or on every link; logged once, at simulated time ``t_s`` (now
        by default)."""
        packet = b""
        for each in (link,) if link is not None else self.links:
            sent = each.send(msg)
            packet = packet or sent
        if packet:
            self._log(packet, t_s)
            self.counts.sent += 1

    def statustext(self, text: str, severity: int = m.MAV_SEVERITY_INFO) -> None:
        """``text`` on every link, in chunks when it is longer than one STATUSTEXT."""
        for msg in self.texts.messages(severity, text):
            self.send(msg)

    def tlog(self) -> bytes:
        """The telemetry log so far."""
        return b"".join(self._tlog or [])

    # the vehicle
    def _event(self, event: LiveEvent) -> None:
        self.statustext(event.text, _SEVERITY.get(event.kind, m.MAV_SEVERITY_INFO))
        for msg in self.mission.on_event(event):
            self.send(msg)

    def tick(self, ticks: int = 1) -> None:
        """One T_s of the vehicle (up to ``ticks`` of them when nothing happens in between:
        ``LiveVehicle.advance``), its events and its streams. The streams due at the ticks of a
        compiled run before its last are built afterwards from the log rows of those ticks: the
        messages, bytes and sequence numbers a tick-by-tick run sends."""
        vehicle = self.vehicle
        self._watch_setpoints()
        start = vehicle.tick
        # In OFFBOARD the setpoints' loss is watched at every tick, so the ticks go one by one.
        if ticks > 1 and vehicle.flight_mode is not FlightMode.OFFBOARD:
            flown = vehicle.advance(ticks)
        else:
            vehicle.step()
            flown = 1
        self.counts.ticks += flown
        if flown > 1:
            self._streams_within(start + 1, start + flown - 1)
        self._flew = self._flew or vehicle.armed
        for event in vehicle.events():
            self._event(event)
        now = vehicle.time_s
        shown = (vehicle.armed, vehicle.flight_mode, vehicle.fsm_mode)
        if shown != self._shown:
            # A change of arming, mode or FSM state (which sets the landed state) goes out at
            # once, not at the next 1 Hz message: at a speedup a client would miss short phases.
            self._shown = shown
            self.send(self.telemetry.heartbeat())
            self.send(self.telemetry.extended_sys_state())
        for msg_id in self.streams.due(now):
            msg = self.telemetry.build(msg_id)
            if msg is not None:
                self.send(msg)
        for msg in self.mission.poll(now):
            self.send(msg)

    def _streams_within(self, first: int, last: int) -> None:
        """The streams due at boot ticks ``first`` to ``last`` of the compiled run just flown, each
        tick's messages built from what the vehicle showed then (``LiveVehicle.shown_at``)."""
        streams, ts = self.streams, self.vehicle.ts
        due: list[tuple[int, list[int]]] = []
        tick = first
        while True:
            tick = max(tick, _first_tick_at(streams.next_due_s, ts))
            if tick > last:
                break
            due.append((tick, streams.due(tick * ts)))
            tick += 1
        if not due:
            return
        shown = self.vehicle.shown_at([tick for tick, _ in due])
        for (tick, msg_ids), at in zip(due, shown, strict=True):
            for msg in self.telemetry.build_at(msg_ids, at):
                self.send(msg, t_s=tick * ts)

    def _quiet_ticks(self, max_time_s: float) -> int:
        """The ticks to fly before the next one at which the mission protocol or the time limit is
        due, that one included (at least 1, at most ``QUIET_RUN_S``' worth): flown at once, they
        change nothing a client sees, since the streams of the ticks inside are built from their rows."""
        ts = self.vehicle.ts
        due = min(self.mission.deadline_s, max_time_s)
        tick = self.vehicle.tick
        most = round(QUIET_RUN_S / ts)
        if due - tick * ts >= most * ts:
            return most
        return max(1, min(most, _first_tick_at(due, ts) - tick))

    def finished_flight(self) -> bool:
        """The vehicle has flown, landed and disarmed, or the flight was lost."""
        v = self.vehicle
        return bool(v.lost) or (self._flew and not v.armed and v.landed_state == LandedState.ON_GROUND)

    # receiving
    def poll(self) -> None:
        """Every message waiting on every link, dispatched; the replies written at once."""
        for link in self.links:
            for msg in link.receive():
                self._dispatch(link, msg)
        self.flush()

    def flush(self) -> None:
        """Every link's batch of packets written now (links.py)."""
        for link in self.links:
            link.flush()

    def _addressed_elsewhere(self, msg: Any) -> bool:
        target = getattr(msg, "target_system", 0)
        component = getattr(msg, "target_component", 0)
        return target not in (0, self.system_id) or component not in (0, m.MAV_COMP_ID_AUTOPILOT1)

    def _dispatch(self, link: Link, msg: Any) -> None:
        kind = msg.get_type()
        if kind == "BAD_DATA":
            self.counts.garbage += 1
            return
        self.counts.received += 1
        self._log(bytes(msg.get_msgbuf()))
        notice = link.heard(msg, time.monotonic())
        if notice:
            self._notice(notice)
        if msg.get_srcSystem() == self.system_id or self._addressed_elsewhere(msg):
            self.counts.other_system += 1
            return
        if kind in _COMMANDS:
            self._command(link, msg)
        elif kind == "MANUAL_CONTROL":
            self._sticks(msg)
        elif kind == "SET_POSITION_TARGET_LOCAL_NED":
            self._setpoint(msg)
        elif kind in MISSION_MESSAGES:
            for reply in self.mission.handle(msg, self.vehicle.time_s):
                self.send(reply, link)
        elif kind in PARAMETER_MESSAGES:
            for reply in self.parameters.handle(msg, self.vehicle.time_s):
                self.send(reply, link)

    def _command(self, link: Link, msg: Any) -> None:
        command = command_from(msg)
        outcome = self.commands.handle(command)
        self.send(
            m.MAVLink_command_ack_message(
                command.command, outcome.result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent()
            ),
            link,
        )
        if outcome.reason:
            self.statustext(outcome.reason, m.MAV_SEVERITY_WARNING)
        for msg_id in outcome.replies:
            reply = self.telemetry.build(msg_id)
            if reply is not None:
                self.send(reply, link)

    def _setpoint(self, msg: Any) -> None:
        """A setpoint for OFFBOARD (link/setpoints.py); a refused one is told once per reason."""
        setpoint = setpoint_from(msg, float(self.vehicle.attitude_rad[2]))
        if isinstance(setpoint, str):
            if setpoint not in self._setpoint_refusals:
                self._setpoint_refusals.add(setpoint)
                self.statustext(setpoint, m.MAV_SEVERITY_WARNING)
            return
        taken = self.vehicle.setpoints.last
        self.vehicle.setpoint(setpoint)
        if self.vehicle.setpoints.last is not taken:  # ArduPilot drops those before its takeoff
            self._setpoint_wall_s = time.monotonic()

    def _await_setpoint(self) -> None:
        """In OFFBOARD (GUIDED), once the newest setpoint is OFFBOARD_LOSS_S of simulated time old,
        wait for the next one until SETPOINT_LOSS_WALL_S of wall clock has passed since it came: a
        vehicle simulated faster than real time would otherwise fly on for seconds of simulated
        time on a setpoint whose successor a descheduled companion has not sent yet."""
        v = self.vehicle
        while v.flight_mode is FlightMode.OFFBOARD and v.setpoints.age_s(v.time_s) >= OFFBOARD_LOSS_S:
            left = self._setpoint_wall_s + SETPOINT_LOSS_WALL_S - time.monotonic()
            if left <= 0.0:
                return
            select.select([link.connection.fd for link in self.links], [], [], left)
            self.poll()

    def _watch_setpoints(self) -> None:
        """PX4's COM_OF_LOSS_T on the simulated clock, and not before SETPOINT_LOSS_WALL_S of wall
        clock without one: a vehicle simulated 20 times faster than real time cannot ask a
        companion on a shared machine to answer within a millisecond or two."""
        v = self.vehicle
        loss = v.offboard_loss_s
        if loss is None or v.flight_mode is not FlightMode.OFFBOARD:
            return
        stalled = time.monotonic() - self._setpoint_wall_s > SETPOINT_LOSS_WALL_S
        if stalled and v.setpoints.age_s(v.time_s) > loss:
            v.setpoints_lost()

    def _sticks(self, msg: Any) -> None:
        def axis(value: int, neutral: float, low: float) -> float:
            if value == INT16_MAX:
                return neutral
            return max(low, min(1.0, value / STICK_FULL_SCALE))

        if self.ardupilot and self.vehicle.flight_mode is FlightMode.LOITER:
            # Copter's LOITER is the pilot's position hold: sticks fly it as PX4's POSCTL (refused
            # on the skids or while the health monitor lands the vehicle: the sticks change nothing).
            with contextlib.suppress(Refused):
                self.vehicle.pilot(FlightMode.POSCTL)
        self.vehicle.sticks(axis(msg.x, 0.0, -1.0), axis(msg.y, 0.0, -1.0), axis(msg.z, 0.5, 0.0),
                            axis(msg.r, 0.0, -1.0))

    # the run
    def _notice(self, line: str) -> None:
        if self.notices is not None:
            print(line, file=self.notices, flush=True)

    def dropped_signatures(self) -> int:
        return sum(link.dropped_signatures() for link in self.links)

    def status_line(self) -> str:
        v = self.vehicle
        vx, vy, vz = (float(c) for c in v.velocity_ned_mps)
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        alt = -float(v.position_ned_m[2])
        clients = sum(len(link.clients) for link in self.links)
        c = self.counts
        return (
            f"t {v.time_s:8.2f} s  {v.flight_mode.value:<8} {v.fsm_mode.label:<12} alt {alt:6.2f} m  "
            f"speed {speed:5.2f} m/s  clients {clients}  dropped {self.dropped_signatures()} unsigned, "
            f"{c.garbage} garbage  missed deadlines {c.missed_deadlines}"
        )

    def _wall_second(self) -> None:
        now = time.monotonic()
        for link in self.links:
            for line in link.silent(now):
                self._notice(line)
        if self.status is not None:
            print(self.status_line(), file=self.status, flush=True)

    def _wait_until(self, deadline: float) -> None:
        """Poll the links until the wall-clock ``deadline``, waking as soon as one has data."""
        sockets = [link.connection.fd for link in self.links]
        while True:
            self.poll()
            left = deadline - time.perf_counter()
            if left <= 0.0:
                return
            select.select(sockets, [], [], left)

    def run(
        self, once: bool = False, max_time_s: float = math.inf, stop: Callable[[], str] = lambda: ""
    ) -> str:
        """Tick until ``stop()`` names a reason, the flight is over (``once``) or the time is up;
        the reason ("landed", "lost", "time", or stop's)."""
        try:
            return self._run(once, max_time_s, stop)
        finally:
            self.flush()

    def _run(self, once: bool, max_time_s: float, stop: Callable[[], str]) -> str:
        period = 0.0 if self.speedup is None else self.vehicle.ts / self.speedup
        catch_up_wall_s = CATCH_UP_S * period / self.vehicle.ts
        wall0 = time.perf_counter()
        next_second = time.monotonic() + STATUS_PERIOD_S
        next_poll = 0.0
        while True:
            ticks = self.counts.ticks
            self._await_setpoint()
            self.tick(1 if period > 0.0 else self._quiet_ticks(max_time_s))
            if once and self.finished_flight():
                return "lost" if self.vehicle.lost else "landed"
            if self.vehicle.time_s >= max_time_s:
                return "time"
            if period > 0.0:
                self.flush()  # the tick's messages leave before the wait for its deadline
                deadline = wall0 + self.counts.ticks * period
                late = time.perf_counter() - deadline
                if late > 0.0:
                    self.counts.missed_deadlines += 1
                    self.counts.worst_late_ms = max(self.counts.worst_late_ms, 1000.0 * late)
                    if late > catch_up_wall_s:
                        wall0 += late
                    self.poll()
                else:
                    self._wait_until(deadline)
            elif self.counts.ticks - ticks > 1 or time.perf_counter() >= next_poll:
                next_poll = time.perf_counter() + MAX_SPEED_POLL_S
                self.poll()
            if time.monotonic() >= next_second:
                next_second += STATUS_PERIOD_S
                self._wall_second()
            reason = stop()
            if reason:
                return reason


def _first_tick_at(t_s: float, ts: float) -> int:
    """The first tick k with k·ts ≥ t_s (a huge k for an infinite t_s)."""
    if not math.isfinite(t_s):
        return 2**62
    k = max(0, math.ceil(t_s / ts))
    while k > 0 and (k - 1) * ts >= t_s:
        k -= 1
    while k * ts < t_s:
        k += 1
    return k
