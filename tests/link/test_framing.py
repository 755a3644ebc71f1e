"""The vehicle's own MAVLink 2 framing against pymavlink's ``pack``, the reference, byte for byte."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pymavlink.dialects.v20 import common as m

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.link.framing import frame
from smoothflight.link.streams import DEFAULT_RATES_HZ, PX4_SITL_HOME, Telemetry
from smoothflight.sim.live import LiveVehicle


def packed_by_pymavlink(msg, seq: int, system: int = 1, component: int = 1) -> bytes:
    mav = m.MAVLink(None, srcSystem=system, srcComponent=component)
    mav.seq = seq
    return msg.pack(mav)


def test_every_streamed_message_of_a_flying_vehicle_frames_as_pymavlink_packs_it():
    vehicle = LiveVehicle(mission=load_mission(example("hover")))
    telemetry = Telemetry(vehicle, PX4_SITL_HOME, 1, lambda: m.MAVLink_mission_current_message(3, 5, 2))
    vehicle.arm()
    vehicle.start_mission()
    framed = 0
    for tick in range(600):
        vehicle.step()
        for seq, msg_id in enumerate(DEFAULT_RATES_HZ):
            msg = telemetry.build(msg_id)
            packet = frame(msg, (tick + seq) % 256, 1, 1)
            if packet is not None:
                assert packet == packed_by_pymavlink(msg, (tick + seq) % 256)
                framed += 1
    assert framed >= 600 * (len(DEFAULT_RATES_HZ) - 2)  # all but HOME_POSITION, BATTERY_STATUS


@given(st.integers(0, 255), st.integers(1, 255), st.integers(0, 255), st.integers(0, 2**32 - 1),
       st.sampled_from([0, 1, 2**31 - 1, -(2**31)]), st.integers(-(2**15), 2**15 - 1))
def test_zero_tails_and_ids_frame_as_pymavlink_packs_them(seq, system, component, ms, lat, vz):
    for msg in (
        m.MAVLink_heartbeat_message(0, 0, 0, 0, 0, 0),  # an all-zero payload keeps one byte
        m.MAVLink_global_position_int_message(ms, lat, 0, 0, 0, 0, 0, vz, 0),
        m.MAVLink_mission_current_message(0, 0, 0),  # extension fields
        m.MAVLink_raw_rpm_message(0, 0.0),  # an id above 255
    ):
        assert frame(msg, seq, system, component) == packed_by_pymavlink(msg, seq, system, component)


@pytest.mark.parametrize("msg", [
    m.MAVLink_statustext_message(6, b"text"),
    m.MAVLink_battery_status_message(0, 0, 0, 0, [0] * 10, 0, 0, 0, 0),
])
def test_messages_with_arrays_or_text_are_left_to_pymavlink(msg):
    assert frame(msg, 0, 1, 1) is None
