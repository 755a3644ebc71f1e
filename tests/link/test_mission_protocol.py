"""The mission micro-service against the protocol as a client sees it: every message goes
through pymavlink's MAVLink 2 packing and parsing on both sides, answers are read field by field.

Each test runs in both of serve's flavours: PX4 numbers the mission from item 0; ArduPilot keeps
home as item 0 (its ground stations upload it there and download it back) and numbers the mission
from 1, so the same mission's items, refusals and reached items are one number higher."""

from __future__ import annotations

import enum
import math
import struct
from dataclasses import dataclass, field

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.errors import SmoothflightError
from smoothflight.formats import geodesy, load_mission, mavlink
from smoothflight.link import mission_protocol
from smoothflight.link.mission_protocol import ITEM_RETRIES, ITEM_TIMEOUT_S, MissionProtocol
from smoothflight.mission import Home, Mission, check_turns, validate
from smoothflight.trajectory.feasibility import flyable_plan

HOME = Home(47.397742, 8.545594, 488.0)
GCS = (255, 190)
SCRIPT = (245, 1)
VEHICLE = (1, 1)


class Refused(SmoothflightError):
    """The test vehicle's refusal of a command not allowed now."""


class Mode(enum.Enum):
    READY = "ready"
    MISSION = "mission"
    LOITER = "loiter"


@dataclass
class Vehicle:
    """The mission side of the live vehicle's contract, fast and in any state a test puts it:
    plans what it is given as ``fly`` does (the envelope), refuses a new mission while flying
    one unless holding."""

    mission: Mission | None = None
    flight_mode: Mode = Mode.READY
    current_waypoint: int = 0
    takeoff_alt_m: float = 2.5
    cruise_speed_mps: float = 5.0
    flying: bool = False
    set_calls: list[int] = field(default_factory=list)

    def set_mission(self, mission: Mission) -> None:
        if self.flying and self.flight_mode is not Mode.LOITER:
            raise Refused("a mission is being flown: hold first (AUTO.LOITER)")
        flyable_plan(mission)
        self.mission = mission

    def clear_mission(self) -> None:
        if self.flying:
            raise Refused("in flight")
        self.mission = None

    def set_current(self, waypoint: int) -> None:
        self.set_calls.append(waypoint)
        self.current_waypoint = waypoint


@dataclass(frozen=True)
class Event:
    kind: str
    waypoint: int = -1


def wire(msg: mavlink2.MAVLink_message, sender: tuple[int, int]) -> mavlink2.MAVLink_message:
    """``msg`` as the receiver decodes it after MAVLink 2 packing by ``sender``."""
    packer = mavlink2.MAVLink(None, srcSystem=sender[0], srcComponent=sender[1])
    decoded = mavlink2.MAVLink(None).parse_char(msg.pack(packer))
    assert decoded is not None
    return decoded


class Client:
    """A ground station talking to the protocol: what it sends and what it decodes back."""

    def __init__(self, protocol: MissionProtocol, ids: tuple[int, int] = GCS) -> None:
        self.protocol = protocol
        self.ids = ids

    @property
    def first(self) -> int:
        """The sequence number of the mission's first item: 1 where item 0 is home (ArduPilot)."""
        return 1 if self.protocol.home_item else 0

    def numbered(self, items: list[mavlink2.MAVLink_message]) -> list[mavlink2.MAVLink_message]:
        """A mission's ``items`` (numbered from 0) as this vehicle's ground station sends them:
        for ArduPilot home first, as item 0, in the items' own message kind."""
        if not self.first or not items:
            return items
        legacy = items[0].get_type() == "MISSION_ITEM"
        moved = []
        for item in items:
            copy = wire(item, self.ids)
            copy.seq = item.seq + 1
            moved.append(copy)
        return [home_item(legacy), *moved]

    def send(self, msg: mavlink2.MAVLink_message, now_s: float = 0.0) -> list[mavlink2.MAVLink_message]:
        return [wire(answer, VEHICLE) for answer in self.protocol.handle(wire(msg, self.ids), now_s)]

    def poll(self, now_s: float) -> list[mavlink2.MAVLink_message]:
        return [wire(answer, VEHICLE) for answer in self.protocol.poll(now_s)]


def texts(answers: list[mavlink2.MAVLink_message]) -> str:
    """The STATUSTEXT lines of ``answers``, chunks joined."""
    return "".join(m.text for m in answers if m.get_type() == "STATUSTEXT")


def acks(answers: list[mavlink2.MAVLink_message]) -> list[int]:
    return [m.type for m in answers if m.get_type() == "MISSION_ACK"]


def lat_lon(x: float, y: float) -> tuple[int, int]:
    lat, lon, _ = geodesy.to_geodetic(HOME, x, y, 0.0)
    return round(float(lat) * 1e7), round(float(lon) * 1e7)


def item_int(seq: int, command: int, params=(0.0, 0.0, 0.0, math.nan), x=0, y=0, z=0.0, frame=3):
    return mavlink2.MAVLink_mission_item_int_message(
        *VEHICLE, seq, frame, command, 0, 1, *params, x, y, z, mavlink2.MAV_MISSION_TYPE_MISSION
    )


def home_item(legacy: bool = False) -> mavlink2.MAVLink_message:
    """Item 0 of an ArduPilot list: home, a waypoint in the global frame (AMSL)."""
    if legacy:
        return mavlink2.MAVLink_mission_item_message(
            *VEHICLE, 0, 0, 16, 0, 1, 0, 0, 0, 0, HOME.lat_deg, HOME.lon_deg, HOME.alt_amsl_m
        )
    lat, lon = round(HOME.lat_deg * 1e7), round(HOME.lon_deg * 1e7)
    return item_int(0, 16, x=lat, y=lon, z=HOME.alt_amsl_m, frame=0)


def square_items() -> list[mavlink2.MAVLink_message]:
    """Take off to 10 m, 3 m/s, two corners of a 20 m square, land at the second."""
    north, corner = lat_lon(20.0, 0.0), lat_lon(20.0, 20.0)
    return [
        item_int(0, 22, x=lat_lon(0.0, 0.0)[0], y=lat_lon(0.0, 0.0)[1], z=10.0),
        item_int(1, 178, params=(1.0, 3.0, -1.0, 0.0), frame=2),
        item_int(2, 16, x=north[0], y=north[1], z=10.0),
        item_int(3, 16, x=corner[0], y=corner[1], z=10.0),
        item_int(4, 21, x=corner[0], y=corner[1], z=0.0),
    ]


SQUARE_WAYPOINTS = [
    (0.0, 0.0, 0.0, 0.0, 0.0),
    (0.0, 0.0, 10.0, 0.0, 0.0),
    (20.0, 0.0, 10.0, 3.0, 0.0),
    (20.0, 20.0, 10.0, 0.0, 0.0),  # the corner and the point above the landing: one stop
    (20.0, 20.0, 0.0, 0.0, 0.0),
]


def upload(client: Client, items: list[mavlink2.MAVLink_message], now_s: float = 0.0):
    """Count, then each item as requested (the mission's ``items`` as the client numbers them:
    ``Client.numbered``); returns the last answers."""
    items = client.numbered(items)
    answers = client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)), now_s)
    for item in items:
        assert answers[0].get_type() in ("MISSION_REQUEST_INT", "MISSION_REQUEST")
        assert answers[0].seq == item.seq
        answers = client.send(item, now_s)
    return answers


INT_RESOLUTION_M = 0.006
"""Half of MISSION_ITEM_INT's 1e-7° step, north (5.6 mm); east it is smaller."""


def assert_waypoints(mission: Mission, expected, tolerance_m: float = 0.0) -> None:
    got = [(w.x, w.y, w.alt, w.v, w.hover) for w in mission.waypoints]
    assert len(got) == len(expected)
    for point, want in zip(got, expected, strict=True):
        assert point == pytest.approx(want, abs=tolerance_m)


@pytest.fixture
def vehicle() -> Vehicle:
    return Vehicle()


def protocol_for(vehicle, flavour: str) -> MissionProtocol:
    return MissionProtocol(vehicle, HOME, home_item=flavour == "ardupilot")


@pytest.fixture
def client(vehicle: Vehicle, flavour: str) -> Client:
    return Client(protocol_for(vehicle, flavour))


def test_int_upload_is_requested_item_by_item_and_flown_as_translated(client, vehicle):
    items = client.numbered(square_items())
    answers = client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)))
    (request,) = answers
    assert request.get_type() == "MISSION_REQUEST_INT"
    assert (request.target_system, request.target_component, request.seq, request.mission_type) == (
        *GCS, 0, mavlink2.MAV_MISSION_TYPE_MISSION,
    )  # fmt: skip
    assert (request.get_srcSystem(), request.get_srcComponent()) == VEHICLE
    for item in items[:-1]:
        (request,) = client.send(item)
        assert request.get_type() == "MISSION_REQUEST_INT" and request.seq == item.seq + 1
    answers = client.send(items[-1])
    assert answers[0].get_type() == "MISSION_ACK"
    assert (answers[0].target_system, answers[0].target_component) == GCS
    assert answers[0].type == mavlink2.MAV_MISSION_ACCEPTED
    assert f"mission accepted: {len(items)} items, 5 waypoints" in texts(answers)
    assert_waypoints(vehicle.mission, SQUARE_WAYPOINTS, INT_RESOLUTION_M)


def test_legacy_upload_is_answered_in_legacy_requests(client, vehicle):
    # LOCAL_NED items: x north, y east, z down, in metres (exact in float32)
    items = client.numbered([
        mavlink2.MAVLink_mission_item_message(*VEHICLE, 0, 1, 22, 0, 1, 0, 0, 0, 0, 0.0, 0.0, -8.0),
        mavlink2.MAVLink_mission_item_message(*VEHICLE, 1, 1, 16, 0, 1, 4.0, 0, 0, 0, 15.0, 0.0, -8.0),
        mavlink2.MAVLink_mission_item_message(*VEHICLE, 2, 1, 21, 0, 1, 0, 0, 0, 0, 15.0, 0.0, 0.0),
    ])
    (request,) = client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)))
    assert request.get_type() == "MISSION_REQUEST_INT"  # a client's kind is known from its first item
    for item in items[:-1]:
        (request,) = client.send(item)
        assert request.get_type() == "MISSION_REQUEST" and request.seq == item.seq + 1
        assert request.target_system == GCS[0]
    answers = client.send(items[-1])
    assert acks(answers) == [mavlink2.MAV_MISSION_ACCEPTED]
    # param 1 of the waypoint: a 4 s hold, into which the landing's approach merges; between
    # the two stops a pass-through point at the cruise speed (§5: no two stops in a row)
    assert_waypoints(
        vehicle.mission,
        [(0, 0, 0, 0, 0), (0, 0, 8, 0, 0), (7.5, 0, 8, 5.0, 0), (15, 0, 8, 0, 4.0), (15, 0, 0, 0, 0)],
    )
    # the next upload of this client starts in its kind; another client's in the INT kind
    (request,) = client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)))
    assert request.get_type() == "MISSION_REQUEST"
    client.send(mavlink2.MAVLink_mission_ack_message(*VEHICLE, mavlink2.MAV_MISSION_OPERATION_CANCELLED))
    (request,) = Client(client.protocol, SCRIPT).send(mavlink2.MAVLink_mission_count_message(*VEHICLE, 3))
    assert request.get_type() == "MISSION_REQUEST_INT"


def download(client: Client, legacy: bool = False) -> list[mavlink2.MAVLink_message]:
    (count,) = client.send(mavlink2.MAVLink_mission_request_list_message(*VEHICLE))
    assert count.get_type() == "MISSION_COUNT" and count.target_system == GCS[0]
    kind = (
        mavlink2.MAVLink_mission_request_message if legacy else mavlink2.MAVLink_mission_request_int_message
    )
    got = []
    for seq in range(count.count):
        (item,) = client.send(kind(*VEHICLE, seq))
        assert item.get_type() == ("MISSION_ITEM" if legacy else "MISSION_ITEM_INT") and item.seq == seq
        got.append(item)
    return got


def float32(value: float) -> float:
    return struct.unpack("<f", struct.pack("<f", value))[0]


FIELDS = ("seq", "frame", "command", "autocontinue", "x", "y", "z", "mission_type")


def same_params(a, b) -> bool:
    pairs = [(getattr(a, f"param{k}"), getattr(b, f"param{k}")) for k in range(1, 5)]
    return all(p == q or (math.isnan(p) and math.isnan(q)) for p, q in pairs)


def test_download_gives_back_the_uploaded_items(client):
    items = [wire(item, GCS) for item in client.numbered(square_items())]
    upload(client, square_items())
    got = download(client)
    assert len(got) == len(items)
    for sent, back in zip(items, got, strict=True):
        assert [getattr(back, f) for f in FIELDS] == [getattr(sent, f) for f in FIELDS]
        assert same_params(sent, back)


def test_legacy_download_of_an_int_upload_carries_degrees(client):
    items = square_items()
    upload(client, items)
    for sent, back in zip(client.numbered(items), download(client, legacy=True), strict=True):
        scale = 1e7 if sent.frame in (0, 3) else 1.0
        assert back.x == float32(sent.x / scale)  # degrees in float32: 4e-6° (0.4 m) apart at 47°
        assert back.y == float32(sent.y / scale)


def test_a_mission_loaded_from_a_file_downloads_as_its_export(client, vehicle):
    vehicle.mission = load_mission("src/smoothflight/examples/square-30.yaml")
    got = download(client)
    if client.first:
        assert (got[0].command, got[0].frame, got[0].x, got[0].y) == (16, 0, *lat_lon(0.0, 0.0))
        assert got[0].z == pytest.approx(HOME.alt_amsl_m)
    items = tuple(
        mavlink.MissionItem(f"item {m.seq}", m.command, m.frame,
                            (m.param1, m.param2, m.param3, m.param4, m.x / 1e7, m.y / 1e7, m.z), m.seq)
        if m.frame == 3 else
        mavlink.MissionItem(f"item {m.seq}", m.command, m.frame,
                            (m.param1, m.param2, m.param3, m.param4, m.x, m.y, m.z), m.seq)
        for m in got[client.first:]
    )  # fmt: skip
    # read back with the vehicle's default speed, as an upload of the list would be
    source = mavlink.MissionSource(items, HOME, "download", "back", vehicle.cruise_speed_mps)
    back = mavlink.translate(source).mission
    expected = [(w.x, w.y, w.alt, w.v, w.hover) for w in vehicle.mission.waypoints]
    assert_waypoints(back, expected, INT_RESOLUTION_M)


def refused(client: Client, vehicle: Vehicle, items, result: int, *phrases: str) -> None:
    before = vehicle.mission
    answers = upload(client, items)
    assert acks(answers) == [result], texts(answers)
    line = texts(answers)
    for phrase in phrases:
        assert phrase in line
    assert vehicle.mission is before


@pytest.fixture
def flown(client, vehicle) -> Mission:
    """The square uploaded: the mission every refusal must keep."""
    upload(client, square_items())
    assert vehicle.mission is not None
    return vehicle.mission


def test_an_unsupported_command_is_refused_and_the_mission_kept(client, vehicle, flown):
    items = square_items()
    items.insert(2, item_int(2, 183, params=(1.0, 1500.0, 0.0, 0.0), frame=2))  # DO_SET_SERVO
    items = [item_int(k, m.command, (m.param1, m.param2, m.param3, m.param4), m.x, m.y, m.z, m.frame)
             for k, m in enumerate(items)]  # fmt: skip
    refused(client, vehicle, items, mavlink2.MAV_MISSION_UNSUPPORTED, f"item {2 + client.first}",
            "DO_SET_SERVO (183)")


def _with_delay(seconds: float) -> list[mavlink2.MAVLink_message]:
    """The square with a NAV_DELAY after its first corner, as MAVSDK sends ``loiter_time_s``."""
    items = square_items()
    items.insert(3, item_int(3, 93, params=(seconds, -1.0, -1.0, -1.0), frame=2))
    return [item_int(k, m.command, (m.param1, m.param2, m.param3, m.param4), m.x, m.y, m.z, m.frame)
            for k, m in enumerate(items)]  # fmt: skip


def test_a_nav_delay_hovers_at_the_waypoint_before_it(client, vehicle):
    answers = upload(client, _with_delay(4.0))
    assert acks(answers) == [mavlink2.MAV_MISSION_ACCEPTED], texts(answers)
    # The corner becomes a 4 s hover; the legs from the takeoff's top and to the landing corner now
    # run stop to stop, so each gets its pass-through point at the mission's 3 m/s.
    expected = [
        (0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 10.0, 0.0, 0.0), (10.0, 0.0, 10.0, 3.0, 0.0),
        (20.0, 0.0, 10.0, 0.0, 4.0), (20.0, 10.0, 10.0, 3.0, 0.0), (20.0, 20.0, 10.0, 0.0, 0.0),
        (20.0, 20.0, 0.0, 0.0, 0.0),
    ]
    assert_waypoints(vehicle.mission, expected, INT_RESOLUTION_M)


def test_a_nav_delay_until_a_time_of_day_names_param_1(client, vehicle, flown):
    where = f"item {3 + client.first}"
    refused(client, vehicle, _with_delay(-1.0), mavlink2.MAV_MISSION_INVALID_PARAM1, where, "time of day")


@pytest.mark.parametrize("frame", [10, 14])  # terrain altitude; a reserved number
def test_a_frame_that_cannot_place_the_item_is_refused(client, vehicle, flown, frame):
    items = square_items()
    m = items[3]
    items[3] = item_int(3, 16, x=m.x, y=m.y, z=10.0, frame=frame)
    refused(client, vehicle, items, mavlink2.MAV_MISSION_UNSUPPORTED_FRAME,
            f"mission upload: item {3 + client.first}: ")


def test_a_speed_above_the_limit_is_refused(client, vehicle, flown):
    items = square_items()
    items[1] = item_int(1, 178, params=(1.0, 12.0, -1.0, 0.0), frame=2)
    rule = "speed 12.0 m/s is above the maximum 10.0"
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID, f"item {2 + client.first}", rule)


def test_a_negative_hold_time_names_param_1(client, vehicle, flown):
    items = square_items()
    m = items[2]
    items[2] = item_int(2, 16, params=(-3.0, 0.0, 0.0, math.nan), x=m.x, y=m.y, z=10.0)
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID_PARAM1, f"item {2 + client.first}",
            "hold time (param 1)")


def test_a_takeoff_to_the_ground_names_param_7(client, vehicle, flown):
    items = square_items()
    items[0] = item_int(0, 22, z=-1.0)
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID_PARAM7, f"item {client.first}",
            "takeoff altitude")


def test_a_latitude_out_of_range_names_param_5(client, vehicle, flown):
    items = square_items()
    m = items[2]
    items[2] = item_int(2, 16, x=950_000_000, y=m.y, z=10.0)
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID_PARAM5_X, f"item {2 + client.first}",
            "latitude 95.0")


def test_a_turn_with_no_room_is_refused(client, vehicle, flown):
    # out 20 m north at 3 m/s and straight back through the corner: a reversal at speed
    there, back = lat_lon(20.0, 0.0), lat_lon(0.0, 0.0)
    items = [
        item_int(0, 22, z=10.0),
        item_int(1, 178, params=(1.0, 3.0, -1.0, 0.0), frame=2),
        item_int(2, 16, x=there[0], y=there[1], z=10.0),
        item_int(3, 16, params=(2.0, 0.0, 0.0, math.nan), x=back[0], y=back[1], z=10.0),
    ]
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID, f"item {2 + client.first}", "turn")


def test_a_list_with_nothing_to_fly_is_refused(client, vehicle, flown):
    items = [item_int(0, 178, params=(1.0, 3.0, -1.0, 0.0), frame=2)]
    refused(client, vehicle, items, mavlink2.MAV_MISSION_INVALID, "no NAV_TAKEOFF: nothing to fly")


def test_an_upload_while_a_mission_is_flown_is_denied_unless_holding(client, vehicle, flown):
    vehicle.flying, vehicle.flight_mode = True, Mode.MISSION
    rule = "mission upload: a mission is being flown"
    refused(client, vehicle, square_items(), mavlink2.MAV_MISSION_DENIED, rule)
    vehicle.flight_mode = Mode.LOITER
    assert acks(upload(client, square_items())) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert vehicle.mission is not flown


def test_fence_and_rally_lists_are_unsupported(client):
    for mission_type in (mavlink2.MAV_MISSION_TYPE_FENCE, mavlink2.MAV_MISSION_TYPE_RALLY):
        for msg in (
            mavlink2.MAVLink_mission_count_message(*VEHICLE, 3, mission_type),
            mavlink2.MAVLink_mission_request_list_message(*VEHICLE, mission_type),
            mavlink2.MAVLink_mission_clear_all_message(*VEHICLE, mission_type),
        ):
            (ack,) = client.send(msg)
            assert (ack.type, ack.mission_type) == (mavlink2.MAV_MISSION_UNSUPPORTED, mission_type)


def test_a_list_beyond_the_store_is_refused_for_space(client):
    answers = client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, mission_protocol.MAX_ITEMS + 1))
    assert acks(answers) == [mavlink2.MAV_MISSION_NO_SPACE]


def test_a_truncated_upload_times_out_as_the_protocol_says(client, vehicle, flown):
    items = client.numbered(square_items())
    t0 = 100.0
    client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)), t0)
    client.send(items[0], t0)
    client.send(items[1], t0 + 0.2)  # the client stops after its second item
    last = t0 + 0.2
    assert client.poll(last + ITEM_TIMEOUT_S - 0.01) == []
    for retry in range(1, ITEM_RETRIES + 1):
        (request,) = client.poll(last + retry * ITEM_TIMEOUT_S)
        assert request.get_type() == "MISSION_REQUEST_INT" and request.seq == 2
        assert client.poll(last + retry * ITEM_TIMEOUT_S + 0.5) == []
    answers = client.poll(last + (ITEM_RETRIES + 1) * ITEM_TIMEOUT_S)
    assert acks(answers) == [mavlink2.MAV_MISSION_OPERATION_CANCELLED]
    assert f"item 2 of {len(items)} never came; the mission is kept" in texts(answers)
    assert vehicle.mission is flown
    assert client.send(items[2], last + 20.0) == []  # the transfer is over
    assert client.poll(last + 30.0) == []


def test_a_wrong_sequence_number_is_asked_again(client, vehicle):
    items = client.numbered(square_items())
    client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)))
    client.send(items[0])
    for wrong in (items[0], items[3]):  # a repeat, a skip
        (request,) = client.send(wrong)
        assert request.get_type() == "MISSION_REQUEST_INT" and request.seq == 1
    for item in items[1:-1]:
        client.send(item)
    assert acks(client.send(items[-1])) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert_waypoints(vehicle.mission, SQUARE_WAYPOINTS, INT_RESOLUTION_M)


def test_a_second_client_waits_for_the_first_upload(vehicle, flavour):
    protocol = protocol_for(vehicle, flavour)
    gcs, script = Client(protocol, GCS), Client(protocol, SCRIPT)
    items = gcs.numbered(square_items())
    gcs.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)))
    answers = script.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, 2))
    assert acks(answers) == [mavlink2.MAV_MISSION_ERROR] and answers[0].target_system == SCRIPT[0]
    assert script.send(items[0]) == []  # not its transfer
    for item in items[:-1]:
        gcs.send(item)
    assert acks(gcs.send(items[-1])) == [mavlink2.MAV_MISSION_ACCEPTED]


def test_a_list_of_waypoints_takes_off_to_the_takeoff_altitude_first(client, vehicle):
    vehicle.takeoff_alt_m = 6.0
    a, b = lat_lon(30.0, 0.0), lat_lon(60.0, 0.0)
    items = [item_int(0, 16, x=a[0], y=a[1], z=4.0), item_int(1, 16, x=b[0], y=b[1], z=4.0)]
    answers = upload(client, items)
    assert acks(answers) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert "no NAV_TAKEOFF: takes off to 6 m above home first" in texts(answers)
    # up to 6 m, then items 0 and 1 at the cruise speed; the flight ends airborne at item 1
    assert_waypoints(
        vehicle.mission,
        [(0, 0, 0, 0, 0), (0, 0, 6, 0, 0), (30, 0, 4, 5.0, 0), (60, 0, 4, 5.0, 0)],
        INT_RESOLUTION_M,
    )
    # a first waypoint above the takeoff altitude: the climb goes up to it
    vehicle.takeoff_alt_m = 2.5
    a = lat_lon(0.0, 0.0)
    items = [item_int(0, 16, x=a[0], y=a[1], z=8.0), item_int(1, 16, x=b[0], y=b[1], z=8.0)]
    answers = upload(client, items)
    assert "takes off to 8 m above home first (at least 2.5 m)" in texts(answers)
    assert_waypoints(
        vehicle.mission, [(0, 0, 0, 0, 0), (0, 0, 8, 0, 0), (60, 0, 8, 5.0, 0)], INT_RESOLUTION_M
    )


def test_reached_waypoints_are_reported_as_their_items(client, vehicle):
    upload(client, square_items())
    protocol = client.protocol
    # waypoints: ground start, top of takeoff (item 0), north (item 2), corner (item 3 and the
    # landing's approach), touchdown (item 4); with home as item 0, each one number higher
    first = client.first
    expected = {0: [], 1: [0 + first], 2: [2 + first], 3: [3 + first], 4: [4 + first]}
    for waypoint, seqs in expected.items():
        vehicle.current_waypoint = min(waypoint + 1, 4)
        answers = [wire(m, VEHICLE) for m in protocol.on_event(Event("reached", waypoint))]
        assert [m.seq for m in answers if m.get_type() == "MISSION_ITEM_REACHED"] == seqs
    vehicle.current_waypoint = 2
    current = wire(protocol.current(), VEHICLE)
    # the total leaves out a home kept as item 0 (MISSION_CURRENT's definition)
    state = (current.seq, current.total, current.mission_state)
    assert state == (2 + first, 5, mavlink2.MISSION_STATE_PAUSED)
    vehicle.flight_mode = Mode.MISSION
    assert wire(protocol.current(), VEHICLE).mission_state == mavlink2.MISSION_STATE_ACTIVE
    vehicle.flight_mode = Mode.READY
    (done,) = protocol.on_event(Event("completed"))
    assert done.mission_state == mavlink2.MISSION_STATE_COMPLETE
    assert protocol.on_event(Event("transition")) == []


def test_set_current_flies_to_the_waypoint_of_the_item(client, vehicle):
    upload(client, square_items())
    first = client.first
    (current,) = client.send(mavlink2.MAVLink_mission_set_current_message(*VEHICLE, 3 + first))
    assert vehicle.set_calls == [3] and current.seq == 3 + first
    speed_change = mavlink2.MAVLink_mission_set_current_message(*VEHICLE, 1 + first)
    (current,) = client.send(speed_change)
    assert vehicle.set_calls == [3, 2] and current.seq == 2 + first
    answers = client.send(mavlink2.MAVLink_mission_set_current_message(*VEHICLE, 9))
    line = f"item 9 is not an item of the mission ({5 + first} items)"
    assert line in texts(answers) and vehicle.set_calls == [3, 2]


def test_clear_all_and_an_empty_upload_clear_the_mission(client, vehicle, flown):
    vehicle.flying = True
    answers = client.send(mavlink2.MAVLink_mission_clear_all_message(*VEHICLE))
    assert acks(answers) == [mavlink2.MAV_MISSION_DENIED] and "mission clear: in flight" in texts(answers)
    assert vehicle.mission is flown
    vehicle.flying = False
    assert acks(client.send(mavlink2.MAVLink_mission_clear_all_message(*VEHICLE))) == [0]
    assert vehicle.mission is None
    upload(client, square_items())
    assert acks(client.send(mavlink2.MAVLink_mission_count_message(*VEHICLE, 0))) == [0]
    assert vehicle.mission is None
    # ArduPilot's list always holds its home, item 0
    assert [(m.seq, m.command, m.frame, m.x, m.y) for m in download(client)] == (
        [(0, 16, 0, *lat_lon(0.0, 0.0))] if client.first else []
    )
    current = wire(client.protocol.current(), VEHICLE)
    # No mission: total is UINT16_MAX (the message's definition; 0 would mean "not supported").
    assert (current.total, current.mission_state) == (65535, mavlink2.MISSION_STATE_NO_MISSION)


def test_messages_for_another_vehicle_are_not_answered(client):
    assert client.send(mavlink2.MAVLink_mission_count_message(7, 1, 3)) == []
    assert client.send(mavlink2.MAVLink_mission_request_list_message(1, 50)) == []
    assert client.send(mavlink2.MAVLink_mission_request_list_message(1, 0)) != []


# -- any sequence of mission messages --------------------------------------------------------

_floats = st.floats(width=32, allow_nan=True, allow_infinity=True)
_int32 = st.integers(-(2**31), 2**31 - 1)
_seq = st.integers(0, 7)


def _item_message(kind: str):
    def build(seq, frame, command, p, x, y, z):
        if kind == "int":
            return mavlink2.MAVLink_mission_item_int_message(*VEHICLE, seq, frame, command, 0, 1, *p, x, y, z)
        lat, lon = x / 1e7, y / 1e7
        return mavlink2.MAVLink_mission_item_message(*VEHICLE, seq, frame, command, 0, 1, *p, lat, lon, z)

    return st.builds(
        build,
        _seq,
        st.sampled_from([0, 1, 2, 3, 6, 10, 14, 21]),
        st.sampled_from([16, 19, 20, 21, 22, 177, 178, 183]),
        st.tuples(_floats, _floats, _floats, _floats),
        st.one_of(_int32, st.sampled_from(lat_lon(0.0, 0.0) + lat_lon(20.0, 0.0))),
        st.one_of(_int32, st.sampled_from(lat_lon(0.0, 0.0) + lat_lon(20.0, 0.0))),
        st.one_of(_floats, st.sampled_from([0.0, 5.0, 10.0])),
    )


_message = st.one_of(
    st.builds(lambda n, t: mavlink2.MAVLink_mission_count_message(*VEHICLE, n, t), st.integers(0, 6),
              st.sampled_from([0, 0, 0, 1, 2])),
    _item_message("int"),
    _item_message("legacy"),
    st.builds(lambda s: mavlink2.MAVLink_mission_request_int_message(*VEHICLE, s), _seq),
    st.builds(lambda s: mavlink2.MAVLink_mission_request_message(*VEHICLE, s), _seq),
    st.just(mavlink2.MAVLink_mission_request_list_message(*VEHICLE)),
    st.just(mavlink2.MAVLink_mission_clear_all_message(*VEHICLE)),
    st.builds(lambda s: mavlink2.MAVLink_mission_set_current_message(*VEHICLE, s), _seq),
    st.builds(lambda r: mavlink2.MAVLink_mission_ack_message(*VEHICLE, r), st.integers(0, 15)),
)  # fmt: skip

_step = st.one_of(
    st.tuples(st.just("send"), st.sampled_from([GCS, SCRIPT]), _message),
    st.tuples(st.just("wait"), st.floats(0.0, 4.0), st.none()),
    st.tuples(st.just("square"), st.sampled_from([GCS, SCRIPT]), st.none()),
)


@pytest.mark.parametrize("home_item", [False, True])
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(steps=st.lists(_step, max_size=25), flying=st.booleans())
def test_any_sequence_of_mission_messages_leaves_a_valid_mission_or_the_previous_one(
    home_item, steps, flying
):
    vehicle = Vehicle(flying=flying, flight_mode=Mode.LOITER if flying else Mode.READY)
    protocol = MissionProtocol(vehicle, HOME, home_item=home_item)
    clients = {ids: Client(protocol, ids) for ids in (GCS, SCRIPT)}
    now = 0.0
    for action, arg, msg in steps:
        before = vehicle.mission
        if action == "wait":
            now += arg
            answers = clients[GCS].poll(now)
        elif action == "square":
            items = clients[arg].numbered(square_items())
            answers = clients[arg].send(mavlink2.MAVLink_mission_count_message(*VEHICLE, len(items)), now)
            for item in items:
                answers += clients[arg].send(item, now)
        else:
            answers = clients[arg].send(msg, now)
        answers += [wire(m, VEHICLE) for m in protocol.poll(now)]
        answers.append(wire(protocol.current(), VEHICLE))
        if vehicle.mission is not before and vehicle.mission is not None:
            assert mavlink2.MAV_MISSION_ACCEPTED in acks(answers)
            validate(vehicle.mission)
            check_turns(vehicle.mission)
            flyable_plan(vehicle.mission)


def test_a_file_mission_reports_its_exported_items(client, vehicle):
    vehicle.mission = load_mission("src/smoothflight/examples/square-30.yaml")
    commands = [m.command for m in download(client)]
    protocol = client.protocol
    last = len(vehicle.mission.waypoints) - 1
    (reached, current) = protocol.on_event(Event("reached", last))
    assert commands[reached.seq] == mavlink.MavCmd.NAV_LAND and reached.seq == len(commands) - 1
    assert current.total == len(commands) - client.first  # without a home kept as item 0
    # the top of the takeoff and its 5 s hover: NAV_TAKEOFF then NAV_LOITER_TIME
    answers = protocol.on_event(Event("reached", 1))
    seqs = [m.seq for m in answers if m.get_type() == "MISSION_ITEM_REACHED"]
    assert [commands[seq] for seq in seqs] == [mavlink.MavCmd.NAV_TAKEOFF, mavlink.MavCmd.NAV_LOITER_TIME]
