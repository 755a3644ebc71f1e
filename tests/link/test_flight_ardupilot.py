"""A pymavlink ground station flies square-30 through ``smoothflight serve --flavour ardupilot`` as
it would fly ArduPilot Copter: the mission downloaded with home as item 0 (the upload of such a
list: test_mission_home_item.py), AUTO by Copter's mode number, MISSION_START, the items reached
to the landing; the served flight is ``fly``'s, bit for bit."""

from __future__ import annotations

import time

import numpy as np

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.sim.log import read_log
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import PlanOptions
from tests.link.station import command, heartbeat, mavutil, serving, station
from tests.link.test_flight_pymavlink import HOME, download

FLIGHT_TIMEOUT_S = 150.0
M = mavutil.mavlink
STABILIZE, AUTO, LAND = 0, 3, 9


def test_pymavlink_flies_square_30_on_the_ardupilot_flavour(tmp_path):
    gcs = station()
    log_path = tmp_path / "served.csv"
    args = [str(example("square-30")), "--flavour", "ardupilot", "--speedup", "max", "--once",
            "--max-time", "600", "--log", str(log_path)]
    with serving(args, [gcs], FLIGHT_TIMEOUT_S) as served:
        first = heartbeat(gcs)
        assert (first.type, first.autopilot) == (M.MAV_TYPE_HELICOPTER, M.MAV_AUTOPILOT_ARDUPILOTMEGA)
        assert first.custom_mode == STABILIZE
        items = download(gcs)
        home = items[0]
        assert home.command == M.MAV_CMD_NAV_WAYPOINT and home.frame == M.MAV_FRAME_GLOBAL
        assert (home.x, home.y) == (round(HOME[0] * 1e7), round(HOME[1] * 1e7))
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_DO_SET_MODE, 1, AUTO).result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_MISSION_START, 0, 0).result == M.MAV_RESULT_ACCEPTED
        reached, modes = [], set()
        deadline = time.monotonic() + FLIGHT_TIMEOUT_S
        while served.thread.is_alive() and time.monotonic() < deadline:
            msg = gcs.recv_match(blocking=True, timeout=0.5)
            if msg is None or msg.get_srcSystem() != 1:
                continue
            if msg.get_type() == "MISSION_ITEM_REACHED":
                reached.append(msg.seq)
            elif msg.get_type() == "HEARTBEAT":
                modes.add(msg.custom_mode)
        assert served.join(10.0) == 0
    assert 0 not in reached and reached == sorted(reached) and reached[-1] == items[-1].seq
    assert {AUTO, LAND} <= modes
    flown = fly(flyable_plan(load_mission(example("square-30")), PlanOptions()), SimSettings()).log
    assert np.array_equal(read_log(log_path).data, flown.data)
