"""smoothflight as a companion computer: the plan and the FSM on board, an external autopilot flying.

The companion renders the smooth trajectory with the paper's FSM (§6), clocked by the autopilot's
``time_boot_ms``, and streams it as SET_POSITION_TARGET_LOCAL_NED (position, velocity and yaw,
type_mask 0x09C0, MAV_FRAME_LOCAL_NED) for the autopilot's own position cascade to track: PX4 in
OFFBOARD, ArduPilot Copter in GUIDED. Each FSM tick steps on the rendered reference as met
(``fsm.render.met_report``): the trajectory is the plan's whatever the vehicle does, and the
monitors judge how well it is flown. The vehicle's own reported state enters the FSM only where
the paper's machine reads it: while a pilot has the vehicle (Pilot_assist, m_a = 0) and at the
handover back, so the rejoin starts from where the vehicle is (§6.5, as ``fly --manual``).

Sequence: wait for the autopilot's heartbeat, position and home (``connect``); stream the ground
start for PRIME_S; ask for the setpoint mode; arm; (ArduPilot: NAV_TAKEOFF to ``--takeoff-alt``);
run the FSM from Off through Takeoff, Hover, WP_follow and WP_land; at Descent (the mission's last
``descent_height``) hand the landing to the autopilot's NAV_LAND and wait for the disarm. The
design and the monitors' thresholds are docs/offboard.md.
"""

from __future__ import annotations

import math
import os
import struct
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

from smoothflight.errors import SmoothflightError
from smoothflight.fsm import FsmConfig, FsmState, Mode, Outputs, VehicleReport, initial_state, step
from smoothflight.fsm.render import met_report
from smoothflight.link.companion_flavour import FLAVOURS, Flavour, FlavourModes, flavour_of_autopilot
from smoothflight.link.companion_frame import LocalFrame, frame_at_home
from smoothflight.link.companion_lead import LeadEstimate
from smoothflight.link.companion_monitor import DeviationWatch, LinkWatch
from smoothflight.link.companion_record import FlightRecord
from smoothflight.link.companion_view import HISTORY, AutopilotView
from smoothflight.sim.loop import EndReason, Flight
from smoothflight.trajectory.plan import Plan

__all__ = [
    "COMPANION_COMPONENT",
    "COMPANION_SYSTEM",
    "TYPE_MASK",
    "Companion",
    "CompanionSettings",
    "LinkError",
    "Phase",
    "open_link",
]

TYPE_MASK = (
    mavlink.POSITION_TARGET_TYPEMASK_AX_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_AY_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_AZ_IGNORE
    | mavlink.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
)
"""0x09C0: position, velocity (the cascade's feed-forward) and yaw; no acceleration, no yaw rate."""
COMPANION_SYSTEM = 245
COMPANION_COMPONENT = mavlink.MAV_COMP_ID_ONBOARD_COMPUTER
PRIME_S = 1.0
"""Setpoints stream this long (autopilot time) before the mode is asked: PX4 enters OFFBOARD only
with setpoints in the last second."""
RETRY_S = 1.0
"""Wall-clock seconds between repeats of a command the autopilot has not yet acted on."""
TRIES = 5
"""How many times a mode change, an arm or a takeoff is asked before the companion gives up."""
TAKEOFF_REACHED_M = 0.2
"""ArduPilot's NAV_TAKEOFF is done when the vehicle is this close below ``--takeoff-alt``."""
HOLD_S = 2.0
"""After a deviation, the hold lasts this long (autopilot time) before the landing is commanded."""
LAND_TIMEOUT_S = 120.0
"""Autopilot time allowed from NAV_LAND to the disarm."""
ENGAGE_TIMEOUT_S = 10.0
"""Autopilot time allowed for the setpoint mode, and then the arm, to show in its HEARTBEAT."""
TAKEOFF_TIMEOUT_S = 60.0
"""Autopilot time allowed for ArduPilot's NAV_TAKEOFF climb."""
WAIT_POLL_S = 0.02
_ACCEPTED = frozenset({mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_IN_PROGRESS})
_RESULTS = {value: entry.name for value, entry in mavlink.enums["MAV_RESULT"].items()}
_STREAMS = (
    mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    mavlink.MAVLINK_MSG_ID_ATTITUDE,
    mavlink.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED,
)
_FLOAT32 = struct.Struct("<3f")


def _as_sent(x: float, y: float, z: float) -> tuple[float, float, float]:
    """A position as the wire carries it (float32), the key an echo is looked up by."""
    a, b, c = _FLOAT32.unpack(_FLOAT32.pack(x, y, z))
    return a, b, c
EXTENDED_STATE_HZ = 5.0


class LinkError(SmoothflightError):
    """The autopilot did not answer what the companion needs before it can fly (exit 2)."""


class Phase(StrEnum):
    """Where the companion is in its flight."""

    PRIMING = "priming"
    ENGAGING = "engaging"
    ARMING = "arming"
    TAKING_OFF = "taking off"
    FLYING = "flying"
    HOLDING = "holding"
    LANDING = "landing"
    DONE = "done"


@dataclass(frozen=True)
class CompanionSettings:
    """The options of ``smoothflight offboard`` that shape the flight."""

    flavour: Flavour | None = None
    """None: the family the autopilot's HEARTBEAT names."""
    rate_hz: float = 50.0
    takeoff_alt_m: float = 1.0
    max_deviation_m: float = 5.0
    home_tolerance_m: float = 5.0
    wait_s: float = 10.0
    fsm: FsmConfig = field(default_factory=FsmConfig)


def open_link(url: str):
    """A pymavlink connection on ``url`` (udpin:, udpout:, tcp:, serial), MAVLink 2, as system 245's
    onboard computer."""
    os.environ["MAVLINK20"] = "1"  # read by pymavlink when the connection picks its dialect
    try:
        return mavutil.mavlink_connection(
            url, source_system=COMPANION_SYSTEM, source_component=COMPANION_COMPONENT, dialect="common"
        )
    except (OSError, ValueError) as error:
        raise LinkError(f"--link {url}: cannot open ({error})") from None


class Companion:
    """One flight of ``plan`` on the autopilot at the other end of ``connection``.

    ``notify`` receives one line per monitor event; ``wall`` is the clock the link watch reads.
    """

    def __init__(
        self,
        plan: Plan,
        connection,
        settings: CompanionSettings | None = None,
        notify: Callable[[str], None] = print,
        wall: Callable[[], float] = time.monotonic,
    ) -> None:
        self.plan = plan
        self.settings = settings or CompanionSettings()
        self._conn = connection
        self._notify = notify
        self._wall = wall
        self.view = AutopilotView()
        self.tlog: list[bytes] = []
        self._conn.mav.set_send_callback(self._sent)
        self.modes: FlavourModes = FLAVOURS[self.settings.flavour or Flavour.PX4]
        self.frame: LocalFrame | None = None
        self.phase = Phase.PRIMING
        self._state: FsmState = initial_state(plan, self.settings.fsm)
        self._outputs: Outputs = self._state.outputs
        self._ts = self.settings.fsm.ts_s
        self._period = 1.0 / self.settings.rate_hz
        self._record = FlightRecord(plan, self.settings.fsm, "")
        self.lead = LeadEstimate(self._ts)
        self._ahead = 0
        """Ticks the FSM runs ahead of the autopilot's clock (``companion_lead``)."""
        self._rendered: deque[Outputs] = deque(maxlen=HISTORY)
        """The streamed outputs of the latest FSM ticks, the newest last."""
        self._in_force: Outputs = self._outputs
        self._link: LinkWatch | None = None
        self._deviation = DeviationWatch(self.settings.max_deviation_m)
        self._stream_t0 = math.nan
        self._tick = 0
        self._fsm_t0 = math.nan
        self._next_send = math.nan
        self._streaming = False
        self._pilot = False
        self._was_pilot = False
        self._asked = ""
        self._asked_at = -math.inf
        self._tries = 0
        self._phase_t0 = math.nan
        self._end: tuple[EndReason, str] | None = None
        self._safe_landing: tuple[float, str] | None = None
        self._exit = 0
        self._beat_at = -math.inf

    # ------------------------------------------------------------------ the link

    def _sent(self, msg, *args, **kwargs) -> None:
        self.tlog.append(struct.pack(">Q", int(time.time() * 1e6)) + msg.get_msgbuf())

    def _receive(self, timeout_s: float) -> None:
        """Take in every message waiting (waiting up to ``timeout_s`` for the first)."""
        msg = self._conn.recv_match(blocking=True, timeout=timeout_s)
        while msg is not None:
            if msg.get_type() != "BAD_DATA":
                self.tlog.append(struct.pack(">Q", int(msg._timestamp * 1e6)) + msg.get_msgbuf())
                if self.view.take(msg):
                    if self._link is not None:
                        self._link.heard(self._wall(), msg.get_type() == "HEARTBEAT")
                    if msg.get_type() == "COMMAND_ACK":
                        self._acknowledged(msg)
                    elif msg.get_type() == "POSITION_TARGET_LOCAL_NED":
                        self.lead.echoed(msg.time_boot_ms / 1000.0, (msg.x, msg.y, msg.z))
            msg = self._conn.recv_match(blocking=False)

    def _beat(self) -> None:
        """The companion's own HEARTBEAT at 1 Hz (wall clock): a udpin autopilot learns from it
        where to send."""
        now = self._wall()
        if now - self._beat_at >= 1.0:
            self._beat_at = now
            kind, autopilot = mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID
            self._conn.mav.heartbeat_send(kind, autopilot, 0, 0, mavlink.MAV_STATE_ACTIVE)

    def _command(self, command: int, *params: float) -> None:
        values = [*params, *([0.0] * (7 - len(params)))]
        self._conn.mav.command_long_send(self.view.system, 1, command, 0, *values)

    def _request_streams(self) -> None:
        for message in _STREAMS:
            self._command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, message, 1e6 / self.settings.rate_hz)
        extended = mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE
        self._command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, extended, 1e6 / EXTENDED_STATE_HZ)
        self._command(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_HOME_POSITION)

    def connect(self) -> LocalFrame:
        """Wait (``wait_s`` of wall clock) for the autopilot's heartbeat, its position and its home;
        the mission's frame at that home. LinkError names what never came."""
        deadline = self._wall() + self.settings.wait_s
        asked = -math.inf
        view = self.view
        while True:
            self._beat()
            self._receive(WAIT_POLL_S)
            now = self._wall()
            if view.system and now - asked >= RETRY_S:
                self._request_streams()
                asked = now
            if view.system and view.position is not None and view.home is not None and view.boot_s >= 0.0:
                break
            if now > deadline:
                raise LinkError(f"no {self._missing()} within {self.settings.wait_s:g} s")
        family = flavour_of_autopilot(view.autopilot)
        wanted = self.settings.flavour
        if wanted is None and family is None:
            raise LinkError(f"system {view.system}: autopilot type {view.autopilot} is neither PX4 nor "
                            "ArduPilot: give --flavour")
        if wanted is not None and family is not None and wanted is not family:
            raise LinkError(
                f"system {view.system} is a {family.value} autopilot, not --flavour {wanted.value}"
            )
        self.modes = FLAVOURS[wanted or family or Flavour.PX4]
        self._record.flavour = self.modes.flavour.value
        assert view.home is not None
        tolerance = self.settings.home_tolerance_m
        self.frame = frame_at_home(self.plan.mission, view.home, view.home_local, tolerance)
        now = self._wall()
        self._link = LinkWatch(now, now)
        return self.frame

    def _missing(self) -> str:
        view = self.view
        if not view.system:
            return "HEARTBEAT from an autopilot (component 1)"
        if view.position is None:
            return f"position (LOCAL_POSITION_NED) from system {view.system}"
        if view.home is None:
            return f"home (HOME_POSITION) from system {view.system}"
        return f"boot time (time_boot_ms) from system {view.system}"

    # ------------------------------------------------------------------ the flight

    def fly(self) -> Flight:
        """Fly the plan to its end (module docstring); the flight as the autopilot reported it.
        ``exit_code`` then says how it ended: 0 as planned, 1 a monitor or the autopilot stopped it."""
        assert self._link is not None, "connect first"
        self._stream_t0 = self.view.boot_s
        self._next_send = self._stream_t0
        self._streaming = True
        self._phase_t0 = self._stream_t0
        self._send_setpoint()
        while self.running:
            self._beat()
            self._receive(WAIT_POLL_S)
            if self.phase is Phase.LANDING and not self.view.armed:
                # The disarm ends the flight as it arrives: an autopilot that stops sending once it
                # has disarmed (serve --once) sends no later boot time to clock a tick.
                self._landed(self._tick_time(self._tick))
                break
            lost = self._link.lost(self._wall())
            if lost:
                self._finish(EndReason.INTERRUPTED, f"{lost}; stopped streaming", 1)
                self._notify(f"{lost}: stopped streaming, the autopilot's failsafe has the vehicle")
                break
            self._retry()
            while self.running and self.view.boot_s >= self._tick_time(self._tick + 1):
                self._tick += 1
                self._on_tick(self._tick_time(self._tick))
            # Once per batch of ticks: after a stall, only the newest setpoint is worth sending.
            t_s = self._tick_time(self._tick)
            if self._streaming and t_s >= self._next_send - 1e-9:
                self._send_setpoint()
                self._next_send = max(self._next_send + self._period, t_s + 0.5 * self._period)
        return self._flight()

    def _flight(self) -> Flight:
        """The flight recorded; one that ended before the FSM started holds that moment's row."""
        assert self._end is not None
        if not self._record.rows:
            self._fsm_t0 = self._tick_time(self._tick)
            self._record_tick(self._fsm_t0, self._outputs)
        return self._record.flight(self._state.events, *self._end, safe_landing=self._safe_landing)

    def interrupt(self) -> Flight:
        """Stop where it is (Ctrl-C): no more setpoints; the flight so far."""
        self._finish(EndReason.INTERRUPTED, "interrupted by the user", 130)
        return self._flight()

    @property
    def running(self) -> bool:
        return self.phase is not Phase.DONE

    def _tick_time(self, tick: int) -> float:
        return self._stream_t0 + tick * self._ts

    @property
    def exit_code(self) -> int:
        return self._exit

    def _finish(self, end: EndReason, detail: str, code: int) -> None:
        self._end = (end, detail)
        self._exit = code
        self._streaming = False
        self.phase = Phase.DONE

    def _ask(self, what: str, command: int, *params: float) -> None:
        """Send ``command`` now and repeat it every RETRY_S until the phase moves on."""
        self._asked, self._tries, self._asked_at = what, 1, self._wall()
        self._asked_command = (command, params)
        self._command(command, *params)

    def _retry(self) -> None:
        if not self._asked or self._wall() - self._asked_at < RETRY_S:
            return
        if self._tries >= TRIES:
            self._fail(f"the autopilot did not {self._asked} after {TRIES} requests")
            return
        self._tries += 1
        self._asked_at = self._wall()
        command, params = self._asked_command
        self._command(command, *params)

    def _acknowledged(self, ack) -> None:
        """An accepted command is not repeated (the phase's own check sees it done, or its timeout
        that it never was); a refused one ends the flight."""
        if not self._asked or ack.command != self._asked_command[0]:
            return
        if ack.result in _ACCEPTED:
            self._asked = ""
        else:
            self._fail(f"the autopilot refused to {self._asked}: {_RESULTS.get(ack.result, ack.result)}")

    def _fail(self, why: str) -> None:
        self._notify(why)
        self._asked = ""
        self._finish(EndReason.INTERRUPTED, why, 1)

    def _done_asking(self) -> None:
        self._asked = ""

    def _set_mode(self, mode: tuple[int, int]) -> None:
        self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *mode)

    def _on_tick(self, t_s: float) -> None:
        """One T_s of autopilot time: the phase's step and the FSM's tick."""
        view, modes = self.view, self.modes
        phase = self.phase
        if phase is Phase.PRIMING and t_s - self._phase_t0 >= PRIME_S:
            self._enter(Phase.ENGAGING, t_s)
            self._ask(f"enter {modes.guided_name}", mavlink.MAV_CMD_DO_SET_MODE,
                      mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *modes.guided)
        elif phase in (Phase.ENGAGING, Phase.ARMING) and t_s - self._phase_t0 > ENGAGE_TIMEOUT_S:
            what = f"enter {modes.guided_name}" if phase is Phase.ENGAGING else "arm"
            self._fail(f"the autopilot did not {what} within {ENGAGE_TIMEOUT_S:g} s")
            return
        elif phase is Phase.ENGAGING and modes.is_guided(view.custom_mode):
            self._enter(Phase.ARMING, t_s)
            self._ask("arm", mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
        elif phase is Phase.ARMING and view.armed:
            if modes.takeoff_first:
                self._enter(Phase.TAKING_OFF, t_s)
                self._streaming = False
                self._ask(f"take off to {self.settings.takeoff_alt_m:g} m", mavlink.MAV_CMD_NAV_TAKEOFF,
                          0, 0, 0, math.nan, math.nan, math.nan, self.settings.takeoff_alt_m)
            else:
                self._start_fsm(t_s)
        elif phase is Phase.TAKING_OFF:
            if self._altitude() >= self.settings.takeoff_alt_m - TAKEOFF_REACHED_M:
                self._streaming = True
                self._next_send = t_s
                self._start_fsm(t_s)
            elif t_s - self._phase_t0 > TAKEOFF_TIMEOUT_S:
                self._fail(f"NAV_TAKEOFF did not reach {self.settings.takeoff_alt_m:g} m in "
                           f"{TAKEOFF_TIMEOUT_S:g} s")
                return
        if self.phase in (Phase.FLYING, Phase.HOLDING, Phase.LANDING):
            self._fly_tick(t_s)

    def _enter(self, phase: Phase, t_s: float) -> None:
        self._done_asking()
        self.phase = phase
        self._phase_t0 = t_s

    def _start_fsm(self, t_s: float) -> None:
        self._enter(Phase.FLYING, t_s)
        self._fsm_t0 = t_s

    def _altitude(self) -> float:
        assert self.frame is not None and self.view.position is not None
        return -self.frame.to_mission(*self.view.position)[2]

    def _vehicle_report(self, m_a: int) -> VehicleReport:
        """The vehicle's own state in the mission's frame, as the FSM reads it."""
        assert self.frame is not None and self.view.position is not None
        x, y, z = self.frame.to_mission(*self.view.position)
        vx, vy, vz = self.view.velocity
        psi = self.view.attitude[2]
        psi = 0.0 if math.isnan(psi) else psi
        return VehicleReport(m_a, x, y, z, vx, vy, vz, psi, 1.0, self.view.on_ground)

    def _fly_tick(self, t_s: float) -> None:
        view, modes = self.view, self.modes
        if self.phase is Phase.FLYING:
            if not view.armed:
                self._fail(f"the autopilot disarmed in {self._state.mode.label}")
                return
            self._watch_mode(t_s)
        self._render_ahead()
        before = self._in_force.m0
        reference = self._in_force = self._rendered[-1 - self._ahead]
        self._record_tick(t_s, reference)
        if self.phase is Phase.FLYING and not self._pilot:
            self._watch_deviation(t_s, reference)
        if self.phase is Phase.FLYING and reference.m0 == Mode.DESCENT and before != Mode.DESCENT:
            self._land(t_s, f"Descent at {-reference.z:.1f} m: NAV_LAND for the last metre")
        elif self.phase is Phase.FLYING and reference.m0 == Mode.END and not self.plan.mission.lands:
            self._set_mode(modes.hold)
            self._notify("End: the mission ends in the air; the autopilot holds there")
            self._finish(EndReason.END, f"mission flown; holding at t = {t_s - self._fsm_t0:.2f} s", 0)
        elif self.phase is Phase.HOLDING and t_s - self._phase_t0 >= HOLD_S:
            self._land(t_s, "hold done: NAV_LAND where it is")
        elif self.phase is Phase.LANDING:
            if not view.armed:
                self._landed(t_s)
            elif t_s - self._phase_t0 > LAND_TIMEOUT_S:
                self._fail(f"the autopilot did not disarm within {LAND_TIMEOUT_S:g} s of NAV_LAND")

    def _landed(self, t_s: float) -> None:
        code = 0 if self._safe_landing is None else 1
        self._notify("landed and disarmed")
        self._finish(EndReason.END, f"landed and disarmed at t = {t_s - self._fsm_t0:.2f} s", code)

    def _render_ahead(self) -> None:
        """Step the FSM once for this tick, and once more (up to the lead) or not at all (down
        to it) while its lead differs from the delay measured; none of it while a pilot has the
        vehicle, whose own state the FSM then follows."""
        target = 0 if (self._pilot or self._was_pilot or self.phase is not Phase.FLYING) else self.lead.ticks
        if self._pilot or self._was_pilot:
            self._ahead = 0
        steps = 1 + (target > self._ahead) - (target < self._ahead)
        for _ in range(steps):
            if self._pilot or self._was_pilot:
                report = self._vehicle_report(0 if self._pilot else 1)
                self._was_pilot = False
            else:
                report = met_report(self._outputs)
            self._state, self._outputs = step(self._state, report)
            self._rendered.append(self._setpoint_outputs(self._outputs))
        self._ahead = min(self._ahead + steps - 1, len(self._rendered) - 1)

    def _record_tick(self, t_s: float, reference: Outputs) -> None:
        """Log the reference in force at ``t_s`` (as streamed) and the vehicle's report for it."""
        view = self.view
        state = view.state_at(t_s)
        if state is None or self.frame is None:
            self._record.add(t_s - self._fsm_t0, reference, self._m_a, view.on_ground, None,
                             view.velocity, view.attitude, view.rates)
            return
        (x, y, z, vx, vy, vz), (phi, theta, psi, p, q, r) = state
        self._record.add(
            t_s - self._fsm_t0, reference, self._m_a, view.on_ground, self.frame.to_mission(x, y, z),
            (vx, vy, vz), (phi, theta, psi), (p, q, r),
        )

    @property
    def _m_a(self) -> int:
        return 0 if self._pilot else 1

    def _watch_mode(self, t_s: float) -> None:
        """A pilot took over when the autopilot left the setpoint mode; the mode back hands it over."""
        guided = self.modes.is_guided(self.view.custom_mode)
        if self._pilot and guided:
            self._pilot = False
            self._was_pilot = True
            x, y, z = self._vehicle_report(1)[1:4]
            self._notify(f"back in {self.modes.guided_name}: rejoining the plan from ({x:.1f}, {y:.1f}, "
                         f"alt {-z:.1f}) m")
        elif not self._pilot and not guided:
            self._pilot = True
            self._deviation.reset()
            self._notify(f"the autopilot left {self.modes.guided_name} for "
                         f"{self.modes.mode_name(self.view.custom_mode)}: Pilot_assist (m_a = 0), "
                         "streaming the vehicle's own position")

    def _watch_deviation(self, t_s: float, reference: Outputs) -> None:
        assert self.frame is not None and self.view.position is not None
        distance = math.dist(self.frame.to_mission(*self.view.position), reference[:3])
        if self._deviation.step(t_s, distance):
            limit = self.settings.max_deviation_m
            why = f"{distance:.1f} m from the reference for over 2 s (--max-deviation {limit:g} m)"
            self._notify(f"{why}: hold, then land")
            self._safe_landing = (t_s - self._fsm_t0, why)
            self._set_mode(self.modes.hold)
            self._streaming = False
            self._enter(Phase.HOLDING, t_s)

    def _land(self, t_s: float, line: str) -> None:
        self._notify(line)
        self._streaming = False
        self._enter(Phase.LANDING, t_s)
        self._command(mavlink.MAV_CMD_NAV_LAND, 0, 0, 0, math.nan, math.nan, math.nan, math.nan)

    def _setpoint_outputs(self, out: Outputs) -> Outputs:
        """The FSM's outputs as streamed: on ArduPilot, the climb is held at the NAV_TAKEOFF height
        until the rendered takeoff passes it (the vehicle is already there)."""
        floor = -self.settings.takeoff_alt_m
        climbing = out.m0 <= Mode.TAKEOFF and out.z > floor
        if self.modes.takeoff_first and climbing and self.phase is Phase.FLYING:
            return out._replace(z=floor, vz=0.0)
        return out

    def _send_setpoint(self) -> None:
        assert self.frame is not None
        flying = self.phase is Phase.FLYING and self._rendered
        out = self._rendered[-1] if flying else self._outputs
        x, y, z = _as_sent(*self.frame.to_autopilot(out.x, out.y, out.z))
        t_s = self._tick_time(self._tick)
        self.lead.sent(t_s, (x, y, z), math.sqrt(out.vx**2 + out.vy**2 + out.vz**2))
        # The time the setpoint is for: this tick's, plus the FSM's lead.
        boot_ms = round(1000.0 * (t_s + self._ahead * self._ts)) & 0xFFFFFFFF
        self._conn.mav.set_position_target_local_ned_send(
            boot_ms, self.view.system, 1, mavlink.MAV_FRAME_LOCAL_NED, TYPE_MASK,
            x, y, z, out.vx, out.vy, out.vz, 0.0, 0.0, 0.0, out.psi, 0.0,
        )
