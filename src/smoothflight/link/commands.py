"""COMMAND_LONG and COMMAND_INT → the live vehicle's commands → COMMAND_ACK (PX4's meanings).

Each command gets one :class:`Outcome`: the MAV_RESULT, the reason a known command was refused
(the vehicle's :class:`Refused` text or a parameter rule; sent as STATUSTEXT beside the DENIED
ack), and the messages to send once (REQUEST_MESSAGE and its older forms). Anything the vehicle
does not implement is MAV_RESULT_UNSUPPORTED without a text, so a ground station that probes
(AVAILABLE_MODES, component metadata) moves on quietly.

PX4's conventions: ARM_DISARM's param2 = 21196 forces a disarm in the air; NAV_TAKEOFF's param7
is the altitude above mean sea level (NaN: the takeoff altitude parameter), and with COMMAND_INT
in a relative-altitude frame it is the height above home; DO_SET_MODE carries the base mode
(with CUSTOM_MODE_ENABLED), the main mode and the AUTO sub-mode; DO_CHANGE_SPEED's param2 = −1
leaves the speed as it is.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pymavlink.dialects.v20 import common as m

from smoothflight.link.modes import copter_flight_mode, flight_mode
from smoothflight.link.streams import Streams, Telemetry
from smoothflight.sim.live import FlightMode, LiveVehicle, Refused

__all__ = ["FORCE_MAGIC", "Command", "CommandHandler", "Outcome", "command_from"]

FORCE_MAGIC = 21196
"""ARM_DISARM param2 that lets PX4 disarm in the air."""

_RELATIVE_FRAMES = frozenset({
    m.MAV_FRAME_GLOBAL_RELATIVE_ALT, m.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
})


@dataclass(frozen=True)
class Command:
    """One command as both message kinds carry it: params 1–7 (COMMAND_INT's x, y scaled 1e-7)."""

    command: int
    params: tuple[float, float, float, float, float, float, float]
    frame: int = m.MAV_FRAME_GLOBAL


def command_from(msg: Any) -> Command:
    """The command of a COMMAND_LONG or COMMAND_INT message."""
    if msg.get_type() == "COMMAND_INT":
        params = (msg.param1, msg.param2, msg.param3, msg.param4, msg.x * 1e-7, msg.y * 1e-7, msg.z)
        return Command(msg.command, params, msg.frame)
    return Command(
        msg.command, (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6, msg.param7)
    )


@dataclass(frozen=True)
class Outcome:
    """The ack's result, a reason to send as STATUSTEXT (refusals), message ids to send once."""

    result: int
    reason: str = ""
    replies: tuple[int, ...] = ()


ACCEPTED = Outcome(m.MAV_RESULT_ACCEPTED)
UNSUPPORTED = Outcome(m.MAV_RESULT_UNSUPPORTED)


def _denied(reason: str) -> Outcome:
    return Outcome(m.MAV_RESULT_DENIED, reason)


def _message_id(value: float, command: str) -> int | str:
    """A message id parameter, or the rule it breaks."""
    if not math.isfinite(value) or value != int(value) or not 0 <= value <= 2**24 - 1:
        return f"{command}: param1 must be a message id, got {value:g}"
    return int(value)


class CommandHandler:
    """Runs commands on the vehicle; the streams and telemetry serve the message requests."""

    def __init__(
        self, vehicle: LiveVehicle, streams: Streams, telemetry: Telemetry, ardupilot: bool = False
    ) -> None:
        self.ardupilot = ardupilot
        """ArduPilot's meanings: DO_SET_MODE's param2 a Copter mode number, NAV_TAKEOFF's param7
        the height above home."""
        self.vehicle = vehicle
        self.streams = streams
        self.telemetry = telemetry
        self._handlers: dict[int, Callable[[Command], Outcome]] = {
            m.MAV_CMD_COMPONENT_ARM_DISARM: self._arm_disarm,
            m.MAV_CMD_NAV_TAKEOFF: self._takeoff,
            m.MAV_CMD_NAV_LAND: lambda c: self._run(self.vehicle.land),
            m.MAV_CMD_NAV_RETURN_TO_LAUNCH: lambda c: self._run(self.vehicle.return_to_launch),
            m.MAV_CMD_DO_SET_MODE: self._set_mode,
            m.MAV_CMD_MISSION_START: lambda c: self._run(self.vehicle.start_mission),
            m.MAV_CMD_DO_CHANGE_SPEED: self._change_speed,
            m.MAV_CMD_REQUEST_MESSAGE: self._request_message,
            m.MAV_CMD_SET_MESSAGE_INTERVAL: self._set_interval,
            m.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: self._capabilities,
            m.MAV_CMD_GET_HOME_POSITION: lambda c: Outcome(
                m.MAV_RESULT_ACCEPTED, replies=(m.MAVLINK_MSG_ID_HOME_POSITION,)
            ),
        }

    def handle(self, command: Command) -> Outcome:
        """The outcome of ``command``; the vehicle changed as it says."""
        handler = self._handlers.get(command.command)
        return UNSUPPORTED if handler is None else handler(command)

    @staticmethod
    def _run(action: Callable[[], None]) -> Outcome:
        try:
            action()
        except Refused as refusal:
            return _denied(str(refusal))
        return ACCEPTED

    def _arm_disarm(self, c: Command) -> Outcome:
        arm, force = c.params[0], c.params[1]
        if arm == 1.0:
            return self._run(self.vehicle.arm)
        if arm == 0.0:
            return self._run(lambda: self.vehicle.disarm(force=force == FORCE_MAGIC))
        return _denied(f"ARM_DISARM: param1 must be 1 (arm) or 0 (disarm), got {arm:g}")

    def _takeoff(self, c: Command) -> Outcome:
        alt = c.params[6]
        if math.isnan(alt):
            return self._run(self.vehicle.takeoff)
        if not math.isfinite(alt):
            return _denied(f"TAKEOFF: altitude must be finite, got {alt:g}")
        home_alt = self.telemetry.home.alt_amsl_m
        relative = self.ardupilot or c.frame in _RELATIVE_FRAMES
        height = alt if relative else alt - home_alt
        if height <= 0.0:
            return _denied(f"TAKEOFF: {alt:g} m AMSL is not above home ({home_alt:g} m)")
        return self._run(lambda: self.vehicle.takeoff(height))

    def _set_mode(self, c: Command) -> Outcome:
        base, main, sub = c.params[0], c.params[1], c.params[2]
        finite = all(math.isfinite(p) for p in (base, main, sub))
        if not finite or not int(base) & m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return _denied("SET_MODE: needs a PX4 custom mode (base mode with CUSTOM_MODE_ENABLED)")
        mode = copter_flight_mode(int(main)) if self.ardupilot else flight_mode(int(main), int(sub))
        v = self.vehicle
        actions: dict[FlightMode, Callable[[], None]] = {
            FlightMode.MISSION: v.start_mission,
            FlightMode.LOITER: v.hold,
            FlightMode.LAND: v.land,
            FlightMode.RTL: v.return_to_launch,
            FlightMode.TAKEOFF: v.takeoff,
            FlightMode.MANUAL: lambda: v.pilot(FlightMode.MANUAL),
            FlightMode.POSCTL: lambda: v.pilot(FlightMode.POSCTL),
            FlightMode.OFFBOARD: v.offboard,
        }
        if mode is None or mode not in actions:
            return _denied(f"SET_MODE: no mode main {main:g} sub {sub:g} on this vehicle")
        if mode is v.flight_mode:
            return ACCEPTED
        return self._run(actions[mode])

    def _change_speed(self, c: Command) -> Outcome:
        kind, speed = c.params[0], c.params[1]
        if kind not in (0.0, 1.0):
            return _denied(f"CHANGE_SPEED: only airspeed (0) or ground speed (1), got speed type {kind:g}")
        if speed == -1.0:
            return ACCEPTED
        if not (math.isfinite(speed) and speed > 0.0):
            return _denied(f"CHANGE_SPEED: speed must be > 0 m/s, got {speed:g}")
        return self._run(lambda: self.vehicle.set_speed(speed))

    def _request_message(self, c: Command) -> Outcome:
        msg_id = _message_id(c.params[0], "REQUEST_MESSAGE")
        if isinstance(msg_id, str):
            return _denied(msg_id)
        if not self.telemetry.has(msg_id):
            return UNSUPPORTED
        return Outcome(m.MAV_RESULT_ACCEPTED, replies=(msg_id,))

    def _set_interval(self, c: Command) -> Outcome:
        msg_id = _message_id(c.params[0], "SET_MESSAGE_INTERVAL")
        if isinstance(msg_id, str):
            return _denied(msg_id)
        interval = c.params[1]
        if not math.isfinite(interval) or interval < -1:
            return _denied(f"SET_MESSAGE_INTERVAL: interval must be -1, 0 or > 0 µs, got {interval:g}")
        if not self.telemetry.has(msg_id):
            return UNSUPPORTED
        self.streams.set_interval(msg_id, interval, self.vehicle.time_s)
        return ACCEPTED

    def _capabilities(self, c: Command) -> Outcome:
        if c.params[0] != 1.0:
            return ACCEPTED
        return Outcome(m.MAV_RESULT_ACCEPTED, replies=(m.MAVLINK_MSG_ID_AUTOPILOT_VERSION,))
