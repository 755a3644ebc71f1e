"""The MAVLink mission protocol, vehicle side (mavlink.io "Mission Protocol"), INT and legacy.

A pure state machine on the simulated clock: :meth:`MissionProtocol.handle` takes the mission
messages a client sends, :meth:`MissionProtocol.poll` drives the item timeouts and retries, and
:meth:`MissionProtocol.on_event` turns the vehicle's "reached" and "completed" events into
MISSION_ITEM_REACHED and MISSION_CURRENT; each returns the messages to send. No sockets: the
server loop owns the link.

Upload: MISSION_COUNT → MISSION_REQUEST_INT per item (MISSION_REQUEST once the client answers
with a legacy MISSION_ITEM) → at the last item the list goes through the same translation,
validation and planning as a ``.plan`` file (``formats.mavlink.translate``, then the vehicle's
``set_mission``) → MISSION_ACK with the matching MAV_MISSION_RESULT, and a STATUSTEXT with the
one-line reason when refused. A refused or abandoned upload leaves the vehicle's mission as it
was. Download: MISSION_REQUEST_LIST → MISSION_COUNT → the item asked for, in the message kind it
was asked with; the items are the ones uploaded, or the export of a mission loaded from a file
(``formats.mavlink.mission_items``). Items are numbered by their MAVLink sequence number, from 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.errors import MissionError, SmoothflightError
from smoothflight.formats import mavlink as items_format
from smoothflight.link.statustext import StatusText
from smoothflight.mission import Home, Mission, check_turns

__all__ = [
    "HANDLED",
    "ITEM_RETRIES",
    "ITEM_TIMEOUT_S",
    "MAX_ITEMS",
    "NO_MISSION_TOTAL",
    "MissionProtocol",
    "MissionVehicle",
    "StoredItem",
    "UnsupportedCommand",
    "VehicleEvent",
    "mission_result",
]

ITEM_TIMEOUT_S = 1.5
"""How long the vehicle waits for the item it requested before asking again (the protocol's
default item timeout)."""

ITEM_RETRIES = 5
"""Requests repeated for one item before the upload is cancelled (the protocol's default)."""

MAX_ITEMS = 1000
"""Longest list the vehicle stores; a longer MISSION_COUNT is answered MAV_MISSION_NO_SPACE."""

NO_MISSION_TOTAL = 65535
"""MISSION_CURRENT.total when the vehicle has no mission (UINT16_MAX, as the message defines)."""

SOURCE = "mission upload"
"""How refusals name what they refuse: 'mission upload: item 3: <rule>'."""

HANDLED = frozenset(
    {
        "MISSION_COUNT",
        "MISSION_ITEM",
        "MISSION_ITEM_INT",
        "MISSION_REQUEST",
        "MISSION_REQUEST_INT",
        "MISSION_REQUEST_LIST",
        "MISSION_CLEAR_ALL",
        "MISSION_SET_CURRENT",
        "MISSION_ACK",
    }
)
"""The message types :meth:`MissionProtocol.handle` answers."""

_GLOBAL_FRAMES = frozenset(
    {
        items_format.MavFrame.GLOBAL,
        items_format.MavFrame.GLOBAL_RELATIVE_ALT,
        items_format.MavFrame.GLOBAL_INT,
        items_format.MavFrame.GLOBAL_RELATIVE_ALT_INT,
        items_format.MavFrame.GLOBAL_TERRAIN_ALT,
        items_format.MavFrame.GLOBAL_TERRAIN_ALT_INT,
    }
)
"""Frames whose MISSION_ITEM_INT x, y are degrees × 1e7."""

_LOCAL_FRAMES = frozenset(
    {
        items_format.MavFrame.LOCAL_NED,
        items_format.MavFrame.LOCAL_ENU,
        items_format.MavFrame.LOCAL_OFFSET_NED,
        items_format.MavFrame.BODY_NED,
        items_format.MavFrame.BODY_OFFSET_NED,
        items_format.MavFrame.BODY_FRD,
        items_format.MavFrame.LOCAL_FRD,
        items_format.MavFrame.LOCAL_FLU,
    }
)
"""Frames whose MISSION_ITEM_INT x, y are metres × 1e4."""

_INT32 = (-(2**31), 2**31 - 1)


class FlightModeName(Protocol):
    """A flight mode (``sim.live.FlightMode``): the protocol reads its name."""

    @property
    def name(self) -> str: ...


class VehicleEvent(Protocol):
    """A vehicle event (``sim.live.LiveEvent``): its kind and, for "reached", the waypoint."""

    @property
    def kind(self) -> str: ...

    @property
    def waypoint(self) -> int: ...


class MissionVehicle(Protocol):
    """What the protocol reads and commands on the vehicle (``sim.live.LiveVehicle``)."""

    @property
    def mission(self) -> Mission | None: ...

    @property
    def flight_mode(self) -> FlightModeName: ...

    @property
    def current_waypoint(self) -> int: ...

    takeoff_alt_m: float
    cruise_speed_mps: float

    def set_mission(self, mission: Mission) -> None: ...

    def clear_mission(self) -> None: ...

    def set_current(self, waypoint: int) -> None: ...


@dataclass(frozen=True)
class StoredItem:
    """One mission item as the vehicle keeps it: params 5–7 in degrees/metres, whatever message
    brought it (MISSION_ITEM_INT's scaled integers are divided out)."""

    command: int
    frame: int
    params: tuple[float, ...]
    autocontinue: int = 1

    @classmethod
    def from_message(cls, msg: mavlink2.MAVLink_message) -> StoredItem:
        """The item of a MISSION_ITEM or MISSION_ITEM_INT."""
        x, y = float(msg.x), float(msg.y)
        if msg.get_type() == "MISSION_ITEM_INT":
            if msg.frame in _GLOBAL_FRAMES:
                x, y = msg.x / 1e7, msg.y / 1e7
            elif msg.frame in _LOCAL_FRAMES:
                x, y = msg.x / 1e4, msg.y / 1e4
        params = (msg.param1, msg.param2, msg.param3, msg.param4, x, y, msg.z)
        return cls(msg.command, msg.frame, tuple(float(p) for p in params), msg.autocontinue)

    def message(
        self, seq: int, target: tuple[int, int], current: bool, legacy: bool
    ) -> mavlink2.MAVLink_message:
        """This item as MISSION_ITEM (``legacy``) or MISSION_ITEM_INT, numbered ``seq``."""
        p1, p2, p3, p4, x, y, z = self.params
        if legacy:
            return mavlink2.MAVLink_mission_item_message(
                *target, seq, self.frame, self.command, int(current), self.autocontinue,
                p1, p2, p3, p4, x, y, z, mavlink2.MAV_MISSION_TYPE_MISSION,
            )  # fmt: skip
        scale = 1e7 if self.frame in _GLOBAL_FRAMES else 1e4 if self.frame in _LOCAL_FRAMES else 1.0
        return mavlink2.MAVLink_mission_item_int_message(
            *target, seq, self.frame, self.command, int(current), self.autocontinue,
            p1, p2, p3, p4, _int32(x * scale), _int32(y * scale), z, mavlink2.MAV_MISSION_TYPE_MISSION,
        )  # fmt: skip


def _int32(value: float) -> int:
    if not math.isfinite(value):
        return 0
    return min(max(round(value), _INT32[0]), _INT32[1])


@dataclass(frozen=True)
class _Stored:
    """The vehicle's mission with the items it is downloaded as and the item of each waypoint."""

    mission: Mission
    items: tuple[StoredItem, ...]
    waypoint_items: tuple[tuple[int, ...], ...]


@dataclass
class _Upload:
    partner: tuple[int, int]
    count: int
    items: list[StoredItem]
    legacy: bool
    deadline_s: float
    retries: int = 0


class UnsupportedCommand(MissionError):
    """An uploaded item whose command the vehicle does not fly."""


def mission_result(error: SmoothflightError) -> int:
    """The MAV_MISSION_RESULT of a refusal: UNSUPPORTED for a command not flown, the param or
    frame an item rule names, INVALID for any other mission rule (validation, turns, envelope),
    DENIED for what the vehicle refuses now (``sim.live.Refused``)."""
    if isinstance(error, UnsupportedCommand):
        return mavlink2.MAV_MISSION_UNSUPPORTED
    if isinstance(error, items_format.ItemParamError):
        return mavlink2.MAV_MISSION_INVALID_PARAM1 + error.param - 1
    if isinstance(error, items_format.ItemFrameError):
        return mavlink2.MAV_MISSION_UNSUPPORTED_FRAME
    if isinstance(error, MissionError):
        return mavlink2.MAV_MISSION_INVALID
    return mavlink2.MAV_MISSION_DENIED


class MissionProtocol:
    """The vehicle's mission micro-service (system ``sysid``, component ``compid``), the
    vehicle's local frame placed at ``home``."""

    def __init__(
        self,
        vehicle: MissionVehicle,
        home: Home,
        sysid: int = 1,
        compid: int = mavlink2.MAV_COMP_ID_AUTOPILOT1,
        statustext: StatusText | None = None,
        home_item: bool = False,
    ) -> None:
        self.vehicle = vehicle
        self.home = home
        self.home_item = home_item
        """ArduPilot's numbering: item 0 is home (kept as sent, not flown), the mission from 1."""
        self.sysid = sysid
        self.compid = compid
        self._text = statustext or StatusText()
        self._upload: _Upload | None = None
        self._stored: _Stored | None = None
        self._legacy: dict[tuple[int, int], bool] = {}
        """Per client: True once it used the legacy messages (MISSION_ITEM, MISSION_REQUEST)."""
        self._complete = False
        self._started = False

    # -- messages in -------------------------------------------------------------------------

    def handle(self, msg: mavlink2.MAVLink_message, now_s: float) -> list[mavlink2.MAVLink_message]:
        """The answer to one mission message addressed to this vehicle (others: no answer)."""
        kind = msg.get_type()
        if kind not in HANDLED or not self._addressed(msg):
            return []
        partner = (msg.get_srcSystem(), msg.get_srcComponent())
        if kind == "MISSION_SET_CURRENT":
            return self._set_current(msg.seq)
        mission_type = msg.mission_type
        if kind in ("MISSION_ITEM", "MISSION_ITEM_INT"):
            return self._item(msg, partner, now_s)
        if kind == "MISSION_ACK":
            if self._upload is not None and self._upload.partner == partner:
                self._upload = None  # the client gives up its upload
            return []
        if mission_type != mavlink2.MAV_MISSION_TYPE_MISSION:
            return [self._ack(partner, mavlink2.MAV_MISSION_UNSUPPORTED, mission_type)]
        if kind == "MISSION_COUNT":
            return self._count(msg.count, partner, now_s)
        if kind == "MISSION_CLEAR_ALL":
            return self._clear(partner)
        if kind == "MISSION_REQUEST_LIST":
            return [mavlink2.MAVLink_mission_count_message(*partner, len(self._download_items()))]
        return self._download(msg.seq, partner, legacy=kind == "MISSION_REQUEST")

    @property
    def deadline_s(self) -> float:
        """The simulated time :meth:`poll` next has something to do at (inf with no upload)."""
        return math.inf if self._upload is None else self._upload.deadline_s

    def poll(self, now_s: float) -> list[mavlink2.MAVLink_message]:
        """Requests repeated after ``ITEM_TIMEOUT_S`` without the item; after ``ITEM_RETRIES`` of
        them the upload is cancelled (MAV_MISSION_OPERATION_CANCELLED) and the mission kept."""
        upload = self._upload
        if upload is None or now_s < upload.deadline_s:
            return []
        if upload.retries < ITEM_RETRIES:
            upload.retries += 1
            upload.deadline_s = now_s + ITEM_TIMEOUT_S
            return [self._request(upload)]
        self._upload = None
        seq = len(upload.items)
        reason = f"{SOURCE}: item {seq} of {upload.count} never came; the mission is kept"
        return [
            self._ack(upload.partner, mavlink2.MAV_MISSION_OPERATION_CANCELLED),
            *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason),
        ]

    def on_event(self, event: VehicleEvent) -> list[mavlink2.MAVLink_message]:
        """MISSION_ITEM_REACHED for each item of a reached waypoint (kind "reached"), then
        MISSION_CURRENT; MISSION_CURRENT at "completed"; other kinds: nothing."""
        kind, waypoint = event.kind, event.waypoint
        if kind == "completed":
            self._complete = True
            return [self.current()]
        if kind != "reached":
            return []
        stored = self._vehicle_stored()
        if stored is None or not 0 <= waypoint < len(stored.waypoint_items):
            return []
        self._started = True
        seqs = stored.waypoint_items[waypoint]
        reached = [mavlink2.MAVLink_mission_item_reached_message(seq) for seq in seqs]
        return [*reached, self.current()] if reached else []

    def current(self) -> mavlink2.MAVLink_mission_current_message:
        """MISSION_CURRENT: the item being flown to, the number of items (a home kept as item 0
        left out, as the message defines it; UINT16_MAX with no mission, since 0 would mean the
        count is not supported) and the mission state."""
        stored = self._vehicle_stored()
        if stored is None:
            no_mission = mavlink2.MISSION_STATE_NO_MISSION
            return mavlink2.MAVLink_mission_current_message(0, NO_MISSION_TOTAL, no_mission)
        total = len(stored.items) - (1 if self.home_item else 0)
        seq = self._current_seq(stored)
        if self.vehicle.flight_mode.name == "MISSION":
            self._started, self._complete = True, False
            state = mavlink2.MISSION_STATE_ACTIVE
        elif self._complete:
            state = mavlink2.MISSION_STATE_COMPLETE
        elif self._started:
            state = mavlink2.MISSION_STATE_PAUSED
        else:
            state = mavlink2.MISSION_STATE_NOT_STARTED
        return mavlink2.MAVLink_mission_current_message(seq, total, state)

    # -- upload ------------------------------------------------------------------------------

    def _count(self, count: int, partner: tuple[int, int], now_s: float) -> list[mavlink2.MAVLink_message]:
        if self._upload is not None and self._upload.partner != partner:
            reason = f"{SOURCE}: busy with the upload of system {self._upload.partner[0]}"
            return [
                self._ack(partner, mavlink2.MAV_MISSION_ERROR),
                *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason),
            ]
        self._upload = None
        if count == 0:
            return self._clear(partner)
        if count > MAX_ITEMS:
            reason = f"{SOURCE}: {count} items; the vehicle stores at most {MAX_ITEMS}"
            return [
                self._ack(partner, mavlink2.MAV_MISSION_NO_SPACE),
                *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason),
            ]
        legacy = self._legacy.get(partner, False)
        self._upload = _Upload(partner, count, [], legacy, now_s + ITEM_TIMEOUT_S)
        return [self._request(self._upload)]

    def _item(
        self, msg: mavlink2.MAVLink_message, partner: tuple[int, int], now_s: float
    ) -> list[mavlink2.MAVLink_message]:
        upload = self._upload
        if upload is None or upload.partner != partner:
            return []
        upload.legacy = msg.get_type() == "MISSION_ITEM"
        self._legacy[partner] = upload.legacy
        upload.deadline_s = now_s + ITEM_TIMEOUT_S
        if msg.seq != len(upload.items) or msg.mission_type != mavlink2.MAV_MISSION_TYPE_MISSION:
            return [self._request(upload)]
        upload.retries = 0
        upload.items.append(StoredItem.from_message(msg))
        if len(upload.items) < upload.count:
            return [self._request(upload)]
        self._upload = None
        return self._accept(tuple(upload.items), partner)

    def _accept(
        self, items: tuple[StoredItem, ...], partner: tuple[int, int]
    ) -> list[mavlink2.MAVLink_message]:
        """Translate, validate, plan and hand over the uploaded list, or refuse it."""
        first = 1 if self.home_item and items else 0
        try:
            imported = _translate(items[first:], self.home, self.vehicle, first)
            self.vehicle.set_mission(imported.mission)
        except SmoothflightError as error:
            reason = str(error) if isinstance(error, MissionError) else f"{SOURCE}: {error}"
            return [
                self._ack(partner, mission_result(error)),
                *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason),
            ]
        mapping = _shifted(imported.waypoint_items, first)
        self._stored = _Stored(imported.mission, items, mapping)
        self._complete = self._started = False
        notes = [
            message
            for warning in imported.warnings
            for message in self._text.messages(mavlink2.MAV_SEVERITY_WARNING, f"mission: {warning}")
        ]
        waypoints = len(imported.mission.waypoints)
        accepted = f"mission accepted: {len(items)} items, {waypoints} waypoints"
        return [
            self._ack(partner, mavlink2.MAV_MISSION_ACCEPTED),
            *notes,
            *self._text.messages(mavlink2.MAV_SEVERITY_INFO, accepted),
        ]

    def _request(self, upload: _Upload) -> mavlink2.MAVLink_message:
        seq = len(upload.items)
        if upload.legacy:
            return mavlink2.MAVLink_mission_request_message(*upload.partner, seq)
        return mavlink2.MAVLink_mission_request_int_message(*upload.partner, seq)

    # -- clear, set current, download ---------------------------------------------------------

    def _clear(self, partner: tuple[int, int]) -> list[mavlink2.MAVLink_message]:
        try:
            self.vehicle.clear_mission()
        except SmoothflightError as error:
            reason = f"mission clear: {error}"
            return [
                self._ack(partner, mavlink2.MAV_MISSION_DENIED),
                *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason),
            ]
        self._stored = None
        self._complete = self._started = False
        return [self._ack(partner, mavlink2.MAV_MISSION_ACCEPTED)]

    def _set_current(self, seq: int) -> list[mavlink2.MAVLink_message]:
        """Fly to the waypoint of item ``seq`` (or the first after it, for a non-navigation
        item); answered by MISSION_CURRENT, with a STATUSTEXT when refused."""
        stored = self._vehicle_stored()
        waypoint = None
        if stored is not None:
            waypoint = next(
                (k for k, seqs in enumerate(stored.waypoint_items) if seqs and max(seqs) >= seq), None
            )
        if stored is None or waypoint is None or not 0 <= seq < len(stored.items):
            total = len(stored.items) if stored else 0
            reason = f"mission set current: item {seq} is not an item of the mission ({total} items)"
            return [self.current(), *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason)]
        try:
            self.vehicle.set_current(waypoint)
        except SmoothflightError as error:
            reason = f"mission set current: {error}"
            return [self.current(), *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason)]
        self._complete = False
        return [self.current()]

    def _download(self, seq: int, partner: tuple[int, int], legacy: bool) -> list[mavlink2.MAVLink_message]:
        if self._upload is not None and self._upload.partner == partner:
            return []
        self._legacy[partner] = legacy
        items = self._download_items()
        if not 0 <= seq < len(items):
            return [self._ack(partner, mavlink2.MAV_MISSION_INVALID_SEQUENCE)]
        stored = self._vehicle_stored()
        current = stored is not None and seq == self._current_seq(stored)
        return [items[seq].message(seq, partner, current, legacy)]

    def _download_items(self) -> tuple[StoredItem, ...]:
        """The items a client downloads; without a mission, ArduPilot's list still holds home."""
        stored = self._vehicle_stored()
        if stored is not None:
            return stored.items
        return (self._home_stored(),) if self.home_item else ()

    def _home_stored(self) -> StoredItem:
        """Home as ArduPilot's item 0: a waypoint in the global frame, its altitude AMSL."""
        home = self.home
        params = (0.0, 0.0, 0.0, 0.0, home.lat_deg, home.lon_deg, home.alt_amsl_m)
        return StoredItem(mavlink2.MAV_CMD_NAV_WAYPOINT, mavlink2.MAV_FRAME_GLOBAL, params)

    # -- the vehicle's mission ----------------------------------------------------------------

    def _vehicle_stored(self) -> _Stored | None:
        """The items of the vehicle's mission: the uploaded ones, or the export of a mission the
        vehicle got another way (a file), translated back to map its waypoints to items. The
        export is for the vehicle's cruise speed: uploaded back, it is the same mission."""
        mission = self.vehicle.mission
        if mission is None:
            return None
        if self._stored is not None and self._stored.mission is mission:
            return self._stored
        speed = self.vehicle.cruise_speed_mps
        try:
            exported = items_format.mission_items(mission, self.home, speed)
        except MissionError:
            return None
        items = tuple(StoredItem(item.command, item.frame, item.params) for item in exported)
        source = items_format.MissionSource(_source_items(items), self.home, SOURCE, mission.name, speed)
        try:
            mapping = items_format.translate(source).waypoint_items
        except MissionError:
            mapping = ()
        if len(mapping) != len(mission.waypoints):
            mapping = ()
        if self.home_item:
            items, mapping = (self._home_stored(), *items), _shifted(mapping, 1)
        self._stored = _Stored(mission, items, mapping)
        return self._stored

    def _current_seq(self, stored: _Stored) -> int:
        """The first item of the waypoint being flown to (or of the next waypoint that has one)."""
        after = stored.waypoint_items[max(self.vehicle.current_waypoint, 0) :]
        seq = next((seqs[0] for seqs in after if seqs), None)
        if seq is None:
            return max(len(stored.items) - 1, 0)
        return seq

    def _addressed(self, msg: mavlink2.MAVLink_message) -> bool:
        return msg.target_system == self.sysid and msg.target_component in (0, self.compid)

    def _ack(
        self, partner: tuple[int, int], result: int, mission_type: int = mavlink2.MAV_MISSION_TYPE_MISSION
    ) -> mavlink2.MAVLink_mission_ack_message:
        return mavlink2.MAVLink_mission_ack_message(*partner, result, mission_type)


def _source_items(items: tuple[StoredItem, ...], first: int = 0) -> tuple[items_format.MissionItem, ...]:
    """The items as ``translate`` reads them, named 'item SEQ' (numbered from ``first``, as the
    client numbered them); DO_JUMP targets are sequence numbers."""
    return tuple(
        items_format.MissionItem(f"item {first + seq}", item.command, item.frame, item.params, seq)
        for seq, item in enumerate(items)
    )


def _shifted(mapping: tuple[tuple[int, ...], ...], first: int) -> tuple[tuple[int, ...], ...]:
    """Each waypoint's item numbers, counted from ``first``."""
    return tuple(tuple(seq + first for seq in seqs) for seqs in mapping)


def _translate(
    items: tuple[StoredItem, ...], home: Home, vehicle: MissionVehicle, first: int = 0
) -> items_format.ImportedMission:
    """The uploaded list as a validated mission with room to turn at every leg, as ``load_mission``
    reads a ``.plan`` file to fly it; a list that does not start with a takeoff takes off to
    MIS_TAKEOFF_ALT first, as PX4 does."""
    for seq, item in enumerate(items):
        where = f"item {first + seq}"
        items_format.check_frame(item.frame, SOURCE, where)
        if item.command not in items_format.FLOWN_COMMANDS:
            rule = f"{items_format.command_name(item.command)} is not flown by this vehicle"
            raise UnsupportedCommand(SOURCE, rule, where)
    source = items_format.MissionSource(
        _source_items(items, first),
        home,
        SOURCE,
        "uploaded mission",
        vehicle.cruise_speed_mps,
        takeoff_alt_m=vehicle.takeoff_alt_m,
    )
    imported = items_format.translate(source)
    check_turns(imported.mission)
    return imported
