"""``serve --flavour ardupilot``'s mission numbering: item 0 is home, as ArduPilot keeps it."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.link.mission_protocol import MissionProtocol
from smoothflight.sim.live import LiveVehicle
from tests.link.test_mission_protocol import HOME, Client, acks, download, item_int, lat_lon, upload
from tests.link.test_mission_protocol_live import hop_items


def _home_item() -> mavlink2.MAVLink_message:
    lat, lon = lat_lon(0.0, 0.0)
    return item_int(0, mavlink2.MAV_CMD_NAV_WAYPOINT, x=lat, y=lon, z=HOME.alt_amsl_m, frame=0)


def _numbered_from_one(items: list[mavlink2.MAVLink_message]) -> list[mavlink2.MAVLink_message]:
    for item in items:
        item.seq += 1
    return items


def test_with_home_as_item_0_the_same_mission_is_flown_and_downloaded_back_with_its_home():
    px4_vehicle, copter_vehicle = LiveVehicle(), LiveVehicle()
    px4 = Client(MissionProtocol(px4_vehicle, HOME))
    copter = Client(MissionProtocol(copter_vehicle, HOME, home_item=True))
    assert acks(upload(px4, hop_items())) == [mavlink2.MAV_MISSION_ACCEPTED]
    copter_items = [_home_item(), *_numbered_from_one(hop_items())]
    assert acks(upload(copter, copter_items)) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert copter_vehicle.mission is not None and px4_vehicle.mission is not None
    assert copter_vehicle.mission.waypoints == px4_vehicle.mission.waypoints
    got = download(copter)
    assert len(got) == len(copter_items)
    assert (got[0].command, got[0].x, got[0].y) == (mavlink2.MAV_CMD_NAV_WAYPOINT, *lat_lon(0.0, 0.0))
    assert [(g.command, g.x, g.y) for g in got[1:]] == [(i.command, i.x, i.y) for i in hop_items()]


def test_a_refusal_names_the_item_as_the_client_numbered_it():
    copter = Client(MissionProtocol(LiveVehicle(), HOME, home_item=True))
    items = [_home_item(), *_numbered_from_one(hop_items())]
    items[2] = item_int(2, mavlink2.MAV_CMD_DO_SET_SERVO, params=(1.0, 1500.0, 0.0, 0.0), frame=2)
    answers = upload(copter, items)
    assert acks(answers) != [mavlink2.MAV_MISSION_ACCEPTED]
    text = "".join(m.text for m in answers if m.get_type() == "STATUSTEXT")
    assert "item 2" in text, text
