"""A pymavlink ground station flies the square-30 example through ``smoothflight serve``: it only
arms and starts the mission, then follows it to the landing; the served flight's log is the one
``fly`` writes for the same mission, bit for bit."""

from __future__ import annotations

import math
import time

import numpy as np
import pymap3d

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.sim.log import read_log
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import PlanOptions
from tests.link.station import command, custom_mode, heartbeat, mavutil, serving, station

HOME = (47.397742, 8.545594, 488.0)  # PX4's simulator home: the example has none
FLIGHT_TIMEOUT_S = 150.0
M = mavutil.mavlink


def download(conn) -> list:
    """The vehicle's mission items, by the INT protocol."""
    conn.mav.mission_request_list_send(conn.target_system, 1, M.MAV_MISSION_TYPE_MISSION)
    count = conn.recv_match(type="MISSION_COUNT", blocking=True, timeout=10)
    assert count is not None
    items = []
    for seq in range(count.count):
        conn.mav.mission_request_int_send(conn.target_system, 1, seq, M.MAV_MISSION_TYPE_MISSION)
        item = conn.recv_match(type="MISSION_ITEM_INT", blocking=True, timeout=10)
        assert item is not None and item.seq == seq
        items.append(item)
    conn.mav.mission_ack_send(conn.target_system, 1, M.MAV_MISSION_ACCEPTED, M.MAV_MISSION_TYPE_MISSION)
    return items


def test_pymavlink_arms_starts_and_follows_square_30_to_landing(tmp_path):
    gcs = station()
    log_path = tmp_path / "served.csv"
    tlog_path = tmp_path / "served.tlog"
    args = [str(example("square-30")), "--speedup", "max", "--once", "--max-time", "600",
            "--log", str(log_path), "--tlog", str(tlog_path)]
    with serving(args, [gcs], FLIGHT_TIMEOUT_S) as served:
        first = heartbeat(gcs)
        assert (first.type, first.autopilot) == (M.MAV_TYPE_HELICOPTER, M.MAV_AUTOPILOT_PX4)
        assert first.get_srcComponent() == 1
        assert first.custom_mode == custom_mode(4, 1)  # AUTO.READY
        assert not first.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
        items = download(gcs)
        # 50 Hz positions, so that the one sent with each MISSION_ITEM_REACHED is of that tick.
        ack = command(gcs, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 20000)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_MISSION_START, 0, 0).result == M.MAV_RESULT_ACCEPTED
        reached: list[tuple[int, object]] = []
        modes, landed_states, armed = set(), [], []
        position = None
        deadline = time.monotonic() + FLIGHT_TIMEOUT_S
        while served.thread.is_alive() and time.monotonic() < deadline:
            msg = gcs.recv_match(blocking=True, timeout=0.5)
            if msg is None or msg.get_srcSystem() != 1:
                continue
            kind = msg.get_type()
            if kind == "GLOBAL_POSITION_INT":
                position = msg
            elif kind == "MISSION_ITEM_REACHED":
                reached.append((msg.seq, position))
            elif kind == "HEARTBEAT":
                modes.add(msg.custom_mode)
                armed.append(bool(msg.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED))
            elif kind == "EXTENDED_SYS_STATE":
                landed_states.append(msg.landed_state)
        assert served.join(10.0) == 0
    # Every item that places a waypoint is reached in order, the last one too.
    placed = [item.seq for item in items if item.command in (M.MAV_CMD_NAV_WAYPOINT, M.MAV_CMD_NAV_LAND)]
    seqs = [seq for seq, _ in reached]
    assert seqs == sorted(seqs) and set(placed) <= set(seqs) and seqs[-1] == items[-1].seq
    # ... where the vehicle said it was, within 1 m of the item (pymap3d, not the vehicle's geodesy).
    by_seq = {item.seq: item for item in items}
    for seq, at in reached:
        item = by_seq[seq]
        if item.command != M.MAV_CMD_NAV_WAYPOINT:
            continue
        north, east, _ = pymap3d.geodetic2ned(at.lat * 1e-7, at.lon * 1e-7, HOME[2], item.x * 1e-7,
                                              item.y * 1e-7, HOME[2])
        error = math.sqrt(north**2 + east**2 + (at.relative_alt * 1e-3 - item.z) ** 2)
        assert error < 1.0, f"item {seq}: {error:.2f} m from the waypoint"
    assert {custom_mode(4, 2), custom_mode(4, 4), custom_mode(4, 6)} <= modes  # TAKEOFF, MISSION, LAND
    assert M.MAV_LANDED_STATE_IN_AIR in landed_states and landed_states[-1] == M.MAV_LANDED_STATE_ON_GROUND
    assert True in armed and armed[-1] is False
    # The served flight is fly's flight: same mission, same seed, same log.
    flown = fly(flyable_plan(load_mission(example("square-30")), PlanOptions()), SimSettings()).log
    served_log = read_log(log_path)
    assert served_log.columns == flown.columns
    assert np.array_equal(served_log.data, flown.data)
    # The tlog reads back in pymavlink with what the station saw: heartbeats, the reached items.
    replay = mavutil.mavlink_connection(str(tlog_path))
    kinds: dict[str, int] = {}
    while (msg := replay.recv_msg()) is not None:
        kinds[msg.get_type()] = kinds.get(msg.get_type(), 0) + 1
    assert kinds["MISSION_ITEM_REACHED"] == len(reached)
    assert kinds["COMMAND_LONG"] == 3 and kinds["COMMAND_ACK"] == 3
    duration_s = served_log.data.shape[0] * 0.02
    assert kinds["HEARTBEAT"] >= duration_s - 1
