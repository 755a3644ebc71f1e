"""What ``serve`` tells a pymavlink station about its sensors: SYS_STATUS's GPS bit clears in a
timed GPS outage and only then, and GPS_RAW_INT carries the simulated receiver's noisy fix, lost in
the outage, with the spread the packaged GPS model gives."""

from __future__ import annotations

import math
import statistics
import time
from importlib import resources

import pymap3d
import pytest

from smoothflight.example_missions import example
from smoothflight.sensors import load_sensor_params
from tests.link.station import command, heartbeat, mavutil, serving, station

M = mavutil.mavlink
HOME = (47.397742, 8.545594, 488.0)  # PX4's simulator home: the example has none
TS = 0.02
OUTAGE_T_S, OUTAGE_S = 12.0, 5.0
FLIGHT_TIMEOUT_S = 150.0
OTHER_BITS = (M.MAV_SYS_STATUS_SENSOR_3D_GYRO | M.MAV_SYS_STATUS_SENSOR_3D_ACCEL
              | M.MAV_SYS_STATUS_SENSOR_3D_MAG | M.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE)
GPS_BIT = M.MAV_SYS_STATUS_SENSOR_GPS


def fly_hover(estimator: str) -> dict:
    """The hover example served with a GPS outage, the station arming and starting it: the boot
    time of the arm (bracketed by the messages around the armed HEARTBEAT) and what came in."""
    gcs = station()
    args = [str(example("hover")), "--speedup", "max", "--once", "--max-time", "300",
            "--estimator", estimator, "--sensor-outage", f"sensor=gps,t={OUTAGE_T_S:g},duration={OUTAGE_S:g}"]
    got: dict = {"sys_status": [], "gps": [], "position": {}, "texts": []}
    with serving(args, [gcs], FLIGHT_TIMEOUT_S) as served:
        heartbeat(gcs)
        for msg_id, interval_us in ((M.MAVLINK_MSG_ID_SYS_STATUS, 20000),
                                    (M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 20000),
                                    (M.MAVLINK_MSG_ID_GPS_RAW_INT, 200000)):  # the receiver's 5 Hz
            ack = command(gcs, M.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, interval_us)
            assert ack.result == M.MAV_RESULT_ACCEPTED
        position = gcs.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=10)
        assert position is not None
        # Sent without waiting for the answer here: the loop below must see the armed HEARTBEAT.
        gcs.mav.command_long_send(1, 1, M.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
        last_ms, armed_after, pending = position.time_boot_ms, None, []
        deadline = time.monotonic() + FLIGHT_TIMEOUT_S
        while served.thread.is_alive() and time.monotonic() < deadline:
            msg = gcs.recv_match(blocking=True, timeout=0.5)
            if msg is None or msg.get_srcSystem() != 1:
                continue
            kind = msg.get_type()
            if kind == "HEARTBEAT" and msg.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED and armed_after is None:
                armed_after = last_ms
            elif kind == "SYS_STATUS":
                pending.append(msg)
            elif kind == "GPS_RAW_INT":
                got["gps"].append(msg)
            elif kind == "GLOBAL_POSITION_INT":
                got["position"][msg.time_boot_ms] = msg
                last_ms = msg.time_boot_ms
                # SYS_STATUS has no time: it is of the tick of the position that follows it (both
                # streamed at every tick, SYS_STATUS first).
                got["sys_status"] += [(last_ms * 1e-3, status) for status in pending]
                pending.clear()
                if armed_after is not None and "armed_before" not in got:
                    got["armed_before"] = msg.time_boot_ms
            elif kind == "COMMAND_ACK":
                got["start"] = msg.result
            elif kind == "STATUSTEXT":
                got["texts"].append((msg.severity, msg.text))
        assert served.join(10.0) == 0
    assert got["start"] == M.MAV_RESULT_ACCEPTED and armed_after is not None
    got["armed_after"] = armed_after
    return got


@pytest.fixture(scope="module")
def hover_none():
    return fly_hover("none")


def outage_window_s(got: dict) -> tuple[float, float, float, float]:
    """The outage in boot time: (earliest start, latest start, earliest end, latest end), the arm
    being somewhere between the two position messages around the armed HEARTBEAT."""
    early, late = got["armed_after"] * 1e-3, got["armed_before"] * 1e-3
    return early + OUTAGE_T_S, late + OUTAGE_T_S, early + OUTAGE_T_S + OUTAGE_S, late + OUTAGE_T_S + OUTAGE_S


@pytest.mark.parametrize("estimator", ["none", "ekf"])
def test_the_gps_bit_is_unhealthy_in_the_outage_and_healthy_outside(estimator, hover_none):
    got = hover_none if estimator == "none" else fly_hover("ekf")
    start_lo, start_hi, end_lo, end_hi = outage_window_s(got)
    margin = 3 * TS  # the bits are of the last tick flown; a message's tick is known to one tick
    statuses = got["sys_status"]
    assert len(statuses) > 1000  # 50 Hz over the flight
    inside = outside = 0
    for t, msg in statuses:
        assert msg.onboard_control_sensors_present & (OTHER_BITS | GPS_BIT) == OTHER_BITS | GPS_BIT
        assert msg.onboard_control_sensors_enabled == msg.onboard_control_sensors_present
        assert msg.onboard_control_sensors_health & OTHER_BITS == OTHER_BITS, f"t {t}: another unhealthy"
        healthy = bool(msg.onboard_control_sensors_health & GPS_BIT)
        if start_hi + margin <= t < end_lo:
            assert not healthy, f"t {t:.2f} s: GPS healthy in the outage"
            inside += 1
        elif t < start_lo or t >= end_hi + margin:
            assert healthy, f"t {t:.2f} s: GPS unhealthy outside the outage"
            outside += 1
    assert inside >= (OUTAGE_S - 0.5) / TS and outside > 1000
    assert (M.MAV_SEVERITY_WARNING, "GPS unhealthy: outage") in got["texts"]
    assert (M.MAV_SEVERITY_INFO, "GPS healthy again") in got["texts"]


def test_gps_raw_int_loses_its_fix_in_the_outage_only(hover_none):
    start_lo, start_hi, end_lo, end_hi = outage_window_s(hover_none)
    latency, period = load_sensor_params().gps.latency_s, 1.0 / load_sensor_params().gps.rate_hz
    no_fix = [m.time_usec * 1e-6 for m in hover_none["gps"] if m.fix_type == M.GPS_FIX_TYPE_NO_FIX]
    fixed = [m.time_usec * 1e-6 for m in hover_none["gps"] if m.fix_type == M.GPS_FIX_TYPE_3D_FIX]
    assert len(no_fix) + len(fixed) == len(hover_none["gps"])
    # A fix valid at t is delivered at t + latency: those delivered in the outage are lost.
    assert len(no_fix) >= OUTAGE_S / period - 1
    assert all(start_lo - latency - TS <= t < end_hi - latency + TS for t in no_fix)
    assert not any(start_hi - latency + TS <= t < end_lo - latency - period for t in fixed)
    assert any(t < start_lo - latency for t in fixed) and any(t >= end_hi for t in fixed)
    lost = [m for m in hover_none["gps"] if m.fix_type == M.GPS_FIX_TYPE_NO_FIX]
    assert all(m.satellites_visible == 0 and m.eph == 65535 for m in lost)


def test_gps_raw_int_is_the_truth_plus_the_models_noise(hover_none):
    """On ``--estimator none`` GLOBAL_POSITION_INT is the true state; each fix against it at its
    time of validity: per-axis errors of mean about 0 and standard deviation σ (data/sensors.yaml).
    A sample σ of n normal values has a relative standard error of 1 / √(2n), 3.5 % for the n ≥ 400
    fixes of this flight: the bound used, ±25 %, is over 7 of them; the mean within 5 σ / √n."""
    gps_model = load_sensor_params().gps
    sigma_h, sigma_v = gps_model.position_noise_horizontal_m, gps_model.position_noise_vertical_m
    north, east, down = [], [], []
    for fix in hover_none["gps"]:
        if fix.fix_type != M.GPS_FIX_TYPE_3D_FIX:
            continue
        truth = hover_none["position"].get(round(fix.time_usec * 1e-3))
        if truth is None:
            continue  # valid before the 50 Hz stream started
        n, e, d = pymap3d.geodetic2ned(fix.lat * 1e-7, fix.lon * 1e-7, fix.alt * 1e-3,
                                       truth.lat * 1e-7, truth.lon * 1e-7, truth.alt * 1e-3)
        north.append(n)
        east.append(e)
        down.append(d)
        assert fix.satellites_visible > 0
        assert fix.eph == round(100 * math.sqrt(2) * sigma_h) and fix.epv == round(100 * sigma_v)
        assert fix.h_acc == round(1000 * math.sqrt(2) * sigma_h) and fix.v_acc == round(1000 * sigma_v)
    count = len(north)
    assert count >= 400  # 5 Hz over the flight, from the arm to the disarm
    for errors, sigma in ((north, sigma_h), (east, sigma_h), (down, sigma_v)):
        assert abs(statistics.fmean(errors)) < 5 * sigma / math.sqrt(count)
        assert 0.75 * sigma < statistics.pstdev(errors) < 1.25 * sigma


def test_without_the_ekf_the_receiver_is_the_sensor_files(tmp_path):
    """``serve --sensors`` on the true state: GPS_RAW_INT's accuracy is the file's GPS model."""
    model = load_sensor_params()
    text = resources.files("smoothflight").joinpath("data", "sensors.yaml").read_text()
    noisy = tmp_path / "noisy.yaml"
    noisy.write_text(text.replace("position_noise_horizontal_m: 1.0", "position_noise_horizontal_m: 3.0"))
    assert model.gps.position_noise_horizontal_m == 1.0
    gcs = station()
    with serving(["--sensors", str(noisy), "--speedup", "max", "--max-time", "3"], [gcs], 60.0) as served:
        fix = gcs.recv_match(type="GPS_RAW_INT", blocking=True, timeout=30)
        assert served.join(30.0) == 0
    assert fix is not None and fix.h_acc == round(1000 * math.sqrt(2) * 3.0)
