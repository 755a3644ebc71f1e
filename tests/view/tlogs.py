"""Telemetry logs written from a flight log with pymavlink's encoder, in the ``.tlog`` layout
(each packet after its 8-byte big-endian receive time in µs), as a vehicle's ground station keeps them."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
from pymavlink import mavutil

from smoothflight.sim.log import FlightLog
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, ned_velocity

EPOCH_US = 1_700_000_000_000_000
"""The first packet's receive time (µs since 1970)."""
PX4_MISSION = (4 << 16) | (4 << 24)
PX4_READY = (4 << 16) | (1 << 24)


def tlog_rows(log: FlightLog, every: int) -> np.ndarray:
    return np.arange(0, len(log), every)


def write_tlog(path: Path, log: FlightLog, every: int = 5, local: bool = True) -> None:
    """LOCAL_POSITION_NED (or, with ``local`` False, GLOBAL_POSITION_INT about 45° N, 7° E),
    ATTITUDE and SERVO_OUTPUT_RAW every ``every`` ticks, a HEARTBEAT every 50 (PX4 AUTO.MISSION
    while the FSM flies the path, AUTO.READY otherwise)."""
    mav = mavutil.mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    v_n, v_e, v_d = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    packets = []
    for k in tlog_rows(log, every):
        usec = EPOCH_US + round(float(log["t"][k]) * 1e6)
        ms = round(float(log["t"][k]) * 1e3)
        messages = []
        if k % 50 == 0:
            mode = PX4_MISSION if int(log["m0"][k]) == 5 else PX4_READY
            messages.append(mavutil.mavlink.MAVLink_heartbeat_message(4, 12, 129, mode, 4, 3))
        if local:
            messages.append(
                mavutil.mavlink.MAVLink_local_position_ned_message(
                    ms, log["x"][k], log["y"][k], log["z"][k] + offset, v_n[k], v_e[k], v_d[k]
                )
            )
        else:
            north, east, alt = log["x"][k], log["y"][k], -(log["z"][k] + offset)
            lat = 45.0 + np.degrees(north / 6_367_000.0)
            lon = 7.0 + np.degrees(east / (6_367_000.0 * np.cos(np.radians(45.0))))
            messages.append(
                mavutil.mavlink.MAVLink_global_position_int_message(
                    ms,
                    round(lat * 1e7),
                    round(lon * 1e7),
                    round(alt * 1e3),
                    round(alt * 1e3),
                    round(v_n[k] * 100),
                    round(v_e[k] * 100),
                    round(v_d[k] * 100),
                    0,
                )
            )
        messages.append(
            mavutil.mavlink.MAVLink_attitude_message(
                ms, log["phi"][k], log["theta"][k], log["psi"][k], 0, 0, 0
            )
        )
        pwm = [round(1500 + 500 * float(d)) for d in log.inputs[k]]
        messages.append(mavutil.mavlink.MAVLink_servo_output_raw_message(usec % 2**32, 0, *pwm, 0, 0, 0))
        packets += [struct.pack(">Q", usec) + message.pack(mav) for message in messages]
    path.write_bytes(b"".join(packets))
