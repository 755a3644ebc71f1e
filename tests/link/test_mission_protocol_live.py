"""The mission protocol on the real live vehicle (``sim.live.LiveVehicle``): an uploaded list is
planned and flown, a refusal leaves the vehicle's mission, in flight only a holding vehicle takes
a new one, and a flight's reached waypoints come back as the uploaded items; in both flavours
(ArduPilot: home is item 0, the mission's items one number higher)."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.formats import mavlink
from smoothflight.link.mission_protocol import MissionProtocol
from smoothflight.sim.live import FlightMode, LiveVehicle
from smoothflight.sim.loop import SimSettings
from tests.link.test_mission_protocol import (
    VEHICLE,
    Client,
    acks,
    item_int,
    lat_lon,
    protocol_for,
    texts,
    upload,
    wire,
)

MAX_TICKS = 60 * 50
"""A minute of simulated flight bounds every loop below."""


def hop_items() -> list[mavlink2.MAVLink_message]:
    """Take off to 3 m, 12 m north at 2 m/s, land there."""
    north = lat_lon(12.0, 0.0)
    return [
        item_int(0, 22, z=3.0),
        item_int(1, 178, params=(1.0, 2.0, -1.0, 0.0), frame=2),
        item_int(2, 16, x=north[0], y=north[1], z=3.0),
        item_int(3, 21, x=north[0], y=north[1], z=0.0),
    ]


def fly(vehicle: LiveVehicle, protocol: MissionProtocol, until) -> list[mavlink2.MAVLink_message]:
    """Step the vehicle until ``until()`` holds; the protocol's messages from its events."""
    sent = []
    for _ in range(MAX_TICKS):
        vehicle.step()
        for event in vehicle.events():
            sent += [wire(m, VEHICLE) for m in protocol.on_event(event)]
        if until():
            return sent
    raise AssertionError("the vehicle did not get there within a minute")


def test_an_uploaded_list_is_flown_and_its_items_reported_as_reached(flavour):
    vehicle = LiveVehicle(SimSettings(wind_mps=0.0))
    protocol = protocol_for(vehicle, flavour)
    client = Client(protocol)
    assert acks(upload(client, hop_items())) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert vehicle.plan is not None and vehicle.plan.mission is vehicle.mission
    vehicle.start_mission()
    sent = fly(vehicle, protocol, lambda: not vehicle.armed)
    reached = [m.seq for m in sent if m.get_type() == "MISSION_ITEM_REACHED"]
    first = client.first
    # the takeoff, the waypoint, the landing; not the speed change, nor ArduPilot's home
    assert reached == [0 + first, 2 + first, 3 + first]
    final = [m for m in sent if m.get_type() == "MISSION_CURRENT"][-1]
    assert (final.seq, final.total, final.mission_state) == (3 + first, 4, mavlink2.MISSION_STATE_COMPLETE)


def test_in_flight_a_new_list_is_denied_until_the_vehicle_holds(flavour):
    vehicle = LiveVehicle(SimSettings(wind_mps=0.0))
    protocol = protocol_for(vehicle, flavour)
    client = Client(protocol)
    upload(client, hop_items())
    first = vehicle.mission
    vehicle.start_mission()
    fly(vehicle, protocol, lambda: vehicle.flight_mode is FlightMode.MISSION)
    answers = upload(client, hop_items())
    assert acks(answers) == [mavlink2.MAV_MISSION_DENIED]
    assert "mission upload: a mission is being flown" in texts(answers)
    assert vehicle.mission is first
    vehicle.hold()
    assert acks(upload(client, hop_items())) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert vehicle.mission is not first


def test_a_list_beyond_the_envelope_is_refused_by_the_vehicle_and_the_mission_kept(flavour):
    vehicle = LiveVehicle(SimSettings(wind_mps=0.0))
    protocol = protocol_for(vehicle, flavour)
    client = Client(protocol)
    upload(client, hop_items())
    first = vehicle.mission
    # from the 3 m hover, 10 m north and 10 m up at 5 m/s: the climb rate is beyond the autopilot's
    up, on = lat_lon(10.0, 0.0), lat_lon(40.0, 0.0)
    items = [
        item_int(0, 22, z=3.0),
        item_int(1, 178, params=(1.0, 5.0, -1.0, 0.0), frame=2),
        item_int(2, 16, x=up[0], y=up[1], z=13.0),
        item_int(3, 16, x=on[0], y=on[1], z=13.0),
    ]
    answers = upload(client, items)
    assert acks(answers) == [mavlink2.MAV_MISSION_INVALID], texts(answers)
    where = f"mission upload: item {2 + client.first}: "
    assert f"{where}the reference climbs or descends at up to" in texts(answers)
    assert vehicle.mission is first
    request = mavlink2.MAVLink_mission_request_int_message(*VEHICLE, 2 + client.first)
    assert [m.command for m in (wire(m, VEHICLE) for m in protocol.handle(
        wire(request, (255, 190)), 0.0))] == [
        mavlink.MavCmd.NAV_WAYPOINT
    ]  # fmt: skip
