"""The vehicle loop at ``--speedup max``: the telemetry of a compiled run, built afterwards from the
log rows, is what the same flight flown tick by tick sends (every packet, its bytes, its sequence
number and its time), and several packets go in one datagram that pymavlink reads whole."""

from __future__ import annotations

import socket
import struct

import pytest
from pymavlink.dialects.v20 import common as m

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.link.links import DATAGRAM_BYTES, open_link, parse_link
from smoothflight.link.server import VehicleServer
from smoothflight.link.streams import PX4_SITL_HOME
from smoothflight.sim.configurations import configuration
from smoothflight.sim.faults import Faults, SensorOutage
from smoothflight.sim.live import LiveVehicle
from smoothflight.sim.loop import SimSettings

HEADER_BYTES, CRC_BYTES = 10, 2


def tlog_records(tlog: bytes, origin_us: int) -> list[tuple[int, bytes]]:
    """(µs since the server's start, packet) of each record, split by the MAVLink 2 length byte."""
    records, at = [], 0
    while at < len(tlog):
        (t_us,) = struct.unpack_from(">Q", tlog, at)
        length = HEADER_BYTES + tlog[at + 9] + CRC_BYTES
        records.append((t_us - origin_us, tlog[at + 8 : at + 8 + length]))
        at += 8 + length
    return records


def served_flight(name: str, batched: bool, faults: Faults | None = None) -> list[tuple[int, bytes]]:
    """The telemetry log of ``name`` flown from arm to disarm with no client on the link."""
    mission = load_mission(example(name))
    settings = SimSettings(seed=0, wind_mps=1.0, faults=faults or Faults())
    vehicle = LiveVehicle(settings, mission, configuration("sr").options())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sink:
        sink.bind(("127.0.0.1", 0))
        link = open_link(parse_link(f"udpout:127.0.0.1:{sink.getsockname()[1]}"), 1)
        try:
            server = VehicleServer(vehicle, [link], PX4_SITL_HOME, speedup=None, tlog=True)
            vehicle.arm()
            vehicle.start_mission()
            if batched:
                assert server.run(once=True) == "landed"
            else:
                while not server.finished_flight():
                    server.tick(1)
        finally:
            link.close()
    return tlog_records(server.tlog(), server._tlog_origin_us)


@pytest.mark.parametrize("name", ["hover", "square-10"])
def test_batched_runs_send_the_packets_of_a_tick_by_tick_run(name):
    reference = served_flight(name, batched=False)
    batched = served_flight(name, batched=True)
    kinds = {m.MAVLink(None).parse_char(packet).get_type() for _, packet in reference}
    assert {"ATTITUDE", "GLOBAL_POSITION_INT", "VFR_HUD", "SERVO_OUTPUT_RAW", "EXTENDED_SYS_STATE"} <= kinds
    assert len(batched) == len(reference)
    for k, (got, want) in enumerate(zip(batched, reference, strict=True)):
        assert got == want, f"record {k}"


def test_a_sensor_fault_inside_a_run_is_shown_at_its_ticks():
    # A GPS outage of 0.3 s, shorter than a run and starting inside one: the health bits, the GPS
    # fixes and the STATUSTEXTs of its start and end at the ticks a tick-by-tick run sends them.
    faults = Faults(outages=(SensorOutage("gps", 12.37, 0.3),))
    reference = served_flight("hover", batched=False, faults=faults)
    batched = served_flight("hover", batched=True, faults=faults)
    messages = [m.MAVLink(None).parse_char(packet) for _, packet in reference]
    texts = [msg.text for msg in messages if msg.get_type() == "STATUSTEXT"]
    assert "GPS unhealthy: outage" in texts and "GPS healthy again" in texts
    assert len(batched) == len(reference)
    for k, (got, want) in enumerate(zip(batched, reference, strict=True)):
        assert got == want, f"record {k}"


def test_packets_share_datagrams_up_to_the_limit_and_parse_whole():
    mission = load_mission(example("hover"))
    vehicle = LiveVehicle(SimSettings(seed=0), mission, configuration("sr").options())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sink:
        sink.bind(("127.0.0.1", 0))
        sink.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        sink.settimeout(5.0)
        link = open_link(parse_link(f"udpout:127.0.0.1:{sink.getsockname()[1]}"), 1)
        try:
            server = VehicleServer(vehicle, [link], PX4_SITL_HOME, speedup=None)
            server.run(max_time_s=20.0)
        finally:
            link.close()
        sink.settimeout(0.0)
        datagrams = []
        while True:
            try:
                datagrams.append(sink.recv(65536))
            except BlockingIOError:
                break
    parser = m.MAVLink(None)
    messages = [msg for datagram in datagrams for msg in parser.parse_buffer(datagram) or []]
    assert max(len(d) for d in datagrams) <= DATAGRAM_BYTES
    assert len(messages) == server.counts.sent > 2 * len(datagrams)
    assert all(msg.get_type() != "BAD_DATA" for msg in messages)
    assert [msg.get_seq() for msg in messages] == [k % 256 for k in range(len(messages))]
