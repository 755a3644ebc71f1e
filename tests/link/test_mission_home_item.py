"""``serve --flavour ardupilot``'s mission numbering against PX4's: with home as item 0, the same
mission is flown, and downloads back with its home first."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.link.mission_protocol import MissionProtocol
from smoothflight.sim.live import LiveVehicle
from tests.link.test_mission_protocol import HOME, Client, acks, download, lat_lon, upload
from tests.link.test_mission_protocol_live import hop_items


def test_with_home_as_item_0_the_same_mission_is_flown_and_downloaded_back_with_its_home():
    px4_vehicle, copter_vehicle = LiveVehicle(), LiveVehicle()
    px4 = Client(MissionProtocol(px4_vehicle, HOME))
    copter = Client(MissionProtocol(copter_vehicle, HOME, home_item=True))
    assert acks(upload(px4, hop_items())) == [mavlink2.MAV_MISSION_ACCEPTED]
    assert acks(upload(copter, hop_items())) == [mavlink2.MAV_MISSION_ACCEPTED]  # home first
    assert copter_vehicle.mission is not None and px4_vehicle.mission is not None
    assert copter_vehicle.mission.waypoints == px4_vehicle.mission.waypoints
    got = download(copter)
    assert len(got) == len(hop_items()) + 1
    assert (got[0].command, got[0].x, got[0].y) == (mavlink2.MAV_CMD_NAV_WAYPOINT, *lat_lon(0.0, 0.0))
    assert [(g.command, g.x, g.y) for g in got[1:]] == [(i.command, i.x, i.y) for i in hop_items()]
