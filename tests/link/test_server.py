"""The served vehicle against pymavlink clients: commands and their acks, message rates on the
simulated clock, two clients at once, signing, garbage on the port. Each test runs ``serve`` at
20× for a bounded simulated time, in both flavours (``flavour``: PX4, ArduPilot Copter)."""

from __future__ import annotations

import math
import socket
import threading
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smoothflight.cli.main import main
from smoothflight.example_missions import example
from tests.link.station import (
    command,
    custom_mode,
    heartbeat,
    mavutil,
    port_of,
    serve_process,
    serving,
    station,
)

M = mavutil.mavlink
NAN = float("nan")
HOVER = str(example("hover"))


def wait_for(conn, kind: str, timeout_s: float = 10.0, where=lambda msg: True):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        msg = conn.recv_match(type=kind, blocking=True, timeout=0.5)
        if msg is not None and where(msg):
            return msg
    return None


def latest(conn, kind: str):
    """The newest ``kind`` the vehicle has sent: the backlog read through (at 20x it outruns a
    reader that sleeps), else the next one."""
    newest = None
    while (msg := conn.recv_match(type=kind, blocking=False)) is not None:
        newest = msg
    return newest or wait_for(conn, kind)


def armed(conn) -> bool:
    """The armed flag of the next heartbeat the vehicle sends."""
    msg = wait_for(conn, "HEARTBEAT", where=lambda m: m.get_srcSystem() == 1)
    assert msg is not None
    return bool(msg.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)


AUTOPILOTS = {"px4": M.MAV_AUTOPILOT_PX4, "ardupilot": M.MAV_AUTOPILOT_ARDUPILOTMEGA}


def take_off_at_10_hz(conn) -> None:
    """LOCAL_POSITION_NED at 10 Hz, then arm and take off to MIS_TAKEOFF_ALT, each acknowledged."""
    heartbeat(conn)
    assert command(conn, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
                   100_000).result == M.MAV_RESULT_ACCEPTED
    assert command(conn, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert command(conn, M.MAV_CMD_NAV_TAKEOFF, *[NAN] * 7).result == M.MAV_RESULT_ACCEPTED


def test_commands_are_acked_as_the_autopilot_does(flavour):
    gcs = station()
    with serving([HOVER, "--speedup", "20", "--max-time", "200", "--flavour", flavour], [gcs]) as served:
        assert heartbeat(gcs).autopilot == AUTOPILOTS[flavour]
        version = command(gcs, M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
        assert version.result == M.MAV_RESULT_ACCEPTED
        caps = wait_for(gcs, "AUTOPILOT_VERSION").capabilities
        for bit in (M.MAV_PROTOCOL_CAPABILITY_MISSION_INT, M.MAV_PROTOCOL_CAPABILITY_MAVLINK2,
                    M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT, M.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT):
            assert caps & bit
        assert command(gcs, M.MAV_CMD_DO_SET_SERVO, 1, 1500).result == M.MAV_RESULT_UNSUPPORTED
        # A known command with a bad parameter: DENIED, and a STATUSTEXT saying why.
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 7).result == M.MAV_RESULT_DENIED
        assert "param1" in wait_for(gcs, "STATUSTEXT").text
        # Not in the air: a land is refused by the vehicle, with its reason.
        assert command(gcs, M.MAV_CMD_NAV_LAND, *[NAN] * 7).result == M.MAV_RESULT_DENIED
        assert wait_for(gcs, "STATUSTEXT").severity == M.MAV_SEVERITY_WARNING
        # Another component or another system: no answer at all.
        gcs.mav.command_long_send(1, 42, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
        gcs.mav.command_long_send(9, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
        assert wait_for(gcs, "COMMAND_ACK", 1.0) is None
        assert not armed(gcs)
        # COMMAND_INT to component 0: a takeoff to 3 m above home (relative frame) is flown.
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        gcs.mav.command_int_send(1, 0, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_NAV_TAKEOFF, 0, 0,
                                 NAN, 0, 0, NAN, 0, 0, 3.0)
        assert wait_for(gcs, "COMMAND_ACK").result == M.MAV_RESULT_ACCEPTED
        top = wait_for(gcs, "GLOBAL_POSITION_INT", 30.0, where=lambda m: m.relative_alt > 2900)
        assert top is not None
        # In the air, a disarm needs the force magic (PX4 and ArduPilot alike).
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 0).result == M.MAV_RESULT_DENIED
        assert armed(gcs)
        assert served.thread.is_alive()
    assert served.join(60.0) == 0


MODES = {
    "ready": ((4, 1), 0),  # AUTO.READY; STABILIZE, Copter's mode on the ground
    "takeoff": ((4, 2), 4),  # AUTO.TAKEOFF; Copter takes off in GUIDED
    "hold": ((4, 3), 5),  # AUTO.LOITER; LOITER
    "rtl": ((4, 5), 6),
    "land": ((4, 6), 9),
}
"""Each mode as PX4 (main, sub) and as ArduPilot Copter's number (mavlink-vehicle reference)."""


def test_modes_are_commanded_and_shown_in_the_flavours_numbers(flavour):
    px4 = flavour == "px4"

    def shown(name: str) -> int:
        (main, sub), copter = MODES[name]
        return custom_mode(main, sub) if px4 else copter

    def set_mode(name: str) -> int:
        (main, sub), copter = MODES[name]
        params = (main, sub) if px4 else (copter, 0)
        return command(gcs, M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *params).result

    def seen(name: str) -> bool:
        return wait_for(gcs, "HEARTBEAT", where=lambda m: m.custom_mode == shown(name)) is not None

    gcs = station()
    args = [HOVER, "--speedup", "20", "--max-time", "300", "--once", "--flavour", flavour]
    with serving(args, [gcs]) as served:
        assert heartbeat(gcs).custom_mode == shown("ready")
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_NAV_TAKEOFF, *[NAN] * 7).result == M.MAV_RESULT_ACCEPTED
        assert seen("takeoff")
        assert wait_for(gcs, "GLOBAL_POSITION_INT", 30.0, where=lambda m: m.relative_alt > 2000) is not None
        for name in ("hold", "rtl", "land"):
            assert set_mode(name) == M.MAV_RESULT_ACCEPTED, name
            assert seen(name), name
        # a number the family has no mode for
        unknown = (8, 0) if px4 else (99, 0)
        ack = command(gcs, M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *unknown)
        assert ack.result == M.MAV_RESULT_DENIED
        assert served.join(60.0) == 0  # landed and disarmed (--once)


def test_sticks_fly_the_pilots_position_mode(flavour):
    """MANUAL_CONTROL in PX4's POSCTL and in Copter's LOITER (its pilot position hold): full
    forward stick flies the vehicle along its heading; without sticks it holds there."""
    position_mode = (3, 0) if flavour == "px4" else (5, 0)
    gcs = station()
    args = [HOVER, "--speedup", "20", "--max-time", "100", "--flavour", flavour]
    with serving(args, [gcs]) as served:
        take_off_at_10_hz(gcs)
        assert wait_for(gcs, "LOCAL_POSITION_NED", 30.0, where=lambda m: m.z < -2.0) is not None
        ack = command(gcs, M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *position_mode)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        heading = latest(gcs, "ATTITUDE").yaw
        start = latest(gcs, "LOCAL_POSITION_NED")
        until = time.monotonic() + 0.5  # 10 s of simulated time at 20x
        while time.monotonic() < until:
            gcs.mav.manual_control_send(1, 1000, 0, 500, 0, 0)  # full forward, mid throttle
            time.sleep(0.005)
        time.sleep(0.5)  # the stick timeout and the braking
        end = latest(gcs, "LOCAL_POSITION_NED")
        assert served.thread.is_alive()
    assert served.join(30.0) == 0
    north, east = end.x - start.x, end.y - start.y
    along = north * math.cos(heading) + east * math.sin(heading)
    across = -north * math.sin(heading) + east * math.cos(heading)
    assert along > 20.0 and abs(across) < 0.1 * along, (along, across)
    assert end.z < -1.0  # mid throttle: still in the air


def test_a_silent_companion_costs_half_a_second_of_simulated_time_until_its_loss(flavour):
    """In OFFBOARD (Copter: GUIDED) at 20x, setpoints silent for 0.3 s of wall clock (6 s of
    simulated time) are waited for after 0.5 s of simulated time (COM_OF_LOSS_T) and the vehicle
    stays in the mode; silent past 0.5 s in both clocks, PX4 leaves for AUTO.LOITER and Copter
    stays in GUIDED, holding the last position (GUID_TIMEOUT)."""
    px4 = flavour == "px4"
    guided = custom_mode(6) if px4 else 4
    gcs = station()
    args = [HOVER, "--speedup", "20", "--max-time", "100", "--flavour", flavour]
    with serving(args, [gcs]) as served:
        take_off_at_10_hz(gcs)
        assert wait_for(gcs, "GLOBAL_POSITION_INT", 30.0, where=lambda m: m.relative_alt > 2400) is not None
        here, yaw = latest(gcs, "LOCAL_POSITION_NED"), latest(gcs, "ATTITUDE").yaw

        def stream(seconds: float) -> None:
            until = time.monotonic() + seconds
            while time.monotonic() < until:
                gcs.mav.set_position_target_local_ned_send(
                    0, 1, 1, M.MAV_FRAME_LOCAL_NED, 0x09C0, here.x, here.y, here.z, 0, 0, 0, 0, 0, 0, yaw, 0)
                time.sleep(0.002)

        stream(0.2)
        mode = (6, 0) if px4 else (4, 0)
        ack = command(gcs, M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, *mode)
        assert ack.result == M.MAV_RESULT_ACCEPTED
        stream(0.2)
        before = latest(gcs, "ATTITUDE").time_boot_ms
        time.sleep(0.3)
        after = latest(gcs, "ATTITUDE").time_boot_ms
        stream(0.2)
        assert latest(gcs, "HEARTBEAT").custom_mode == guided
        assert (after - before) * 1e-3 < 1.0  # 0.5 s, a stream period and a tick or two
        time.sleep(1.0)
        gone = custom_mode(4, 3) if px4 else guided
        assert latest(gcs, "HEARTBEAT").custom_mode == gone
        assert served.thread.is_alive()
    assert served.join(30.0) == 0


def test_message_rates_follow_the_simulated_clock_and_set_message_interval(flavour):
    gcs = station()
    with serving(["--speedup", "20", "--max-time", "60", "--flavour", flavour], [gcs]) as served:
        heartbeat(gcs)
        ack = command(gcs, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE, 500_000)  # 2 Hz
        assert ack.result == M.MAV_RESULT_ACCEPTED
        ack = command(gcs, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_VFR_HUD, -1)  # off
        assert ack.result == M.MAV_RESULT_ACCEPTED
        wait_for(gcs, "ATTITUDE")
        stamps: dict[str, list[int]] = {"ATTITUDE": [], "GLOBAL_POSITION_INT": [], "HEARTBEAT_N": []}
        vfr = 0
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and served.thread.is_alive():
            msg = gcs.recv_match(blocking=True, timeout=0.5)
            if msg is None:
                continue
            kind = msg.get_type()
            if kind in stamps:
                stamps[kind].append(msg.time_boot_ms)
            vfr += kind == "VFR_HUD"
    assert served.join(30.0) == 0
    assert vfr == 0
    for kind, hz in (("ATTITUDE", 2.0), ("GLOBAL_POSITION_INT", 5.0)):
        times = stamps[kind]
        rate = (len(times) - 1) / ((times[-1] - times[0]) * 1e-3)
        assert rate == pytest.approx(hz, rel=0.05), kind


def test_two_clients_see_the_same_vehicle_and_each_gets_its_own_acks(flavour):
    gcs, script = station(), station(254)
    args = [HOVER, "--speedup", "20", "--max-time", "100", "--flavour", flavour]
    with serving(args, [gcs, script]) as served:
        for conn in (gcs, script):
            assert heartbeat(conn).get_srcSystem() == 1
        assert command(script, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert armed(gcs) and armed(script)
        assert wait_for(gcs, "COMMAND_ACK", 1.0) is None
    assert served.join(30.0) == 0


def test_signing_drops_unsigned_and_replayed_commands(tmp_path, capsys, flavour):
    key = bytes(range(32))
    key_file = tmp_path / "key.hex"
    key_file.write_text(key.hex() + "\n")
    gcs = station()
    with serving([HOVER, "--speedup", "20", "--max-time", "80", "--signing-key", str(key_file),
                  "--flavour", flavour], [gcs]) as served:
        beat = heartbeat(gcs)
        assert beat.get_msgbuf()[2] & M.MAVLINK_IFLAG_SIGNED  # incompat_flags: a signed frame
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1, timeout_s=1.0) is None
        assert not armed(gcs)
        gcs.setup_signing(key, sign_outgoing=True)
        disarm = gcs.mav.command_long_encode(1, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0)
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert armed(gcs)
        gcs.mav.send(disarm)
        replay = bytes(disarm.get_msgbuf())
        assert wait_for(gcs, "COMMAND_ACK").result == M.MAV_RESULT_ACCEPTED
        assert command(gcs, M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        gcs.write(replay)  # the same signed disarm again: its timestamp is old now
        assert wait_for(gcs, "COMMAND_ACK", 1.0) is None
        assert armed(gcs)
    assert served.join(30.0) == 0
    assert "2 dropped for their signature" in capsys.readouterr().err


@pytest.fixture
def garbage_target(flavour):
    """A vehicle in a process of its own, stopped by SIGTERM after the test's examples."""
    gcs = station()
    args = ["--link", f"udpout:127.0.0.1:{port_of(gcs)}", "--speedup", "20", "--flavour", flavour]
    with serve_process(args) as process:
        heartbeat(gcs)
        yield gcs, process
    assert process.returncode == 143
    assert " 0 received" not in process.stderr.read()


def frame_with_flipped_byte(data: bytes, where: int) -> bytes:
    return data[:where] + bytes([data[where] ^ 0xFF]) + data[where + 1:] if data else data


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(noise=st.binary(max_size=300), flip=st.integers(0, 40))
def test_garbage_on_the_port_is_ignored_and_the_vehicle_answers(garbage_target, noise, flip):
    gcs, process = garbage_target
    valid = gcs.mav.command_long_encode(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, 242, 0, 0, 0, 0, 0, 0)
    packet = bytes(valid.pack(gcs.mav))
    for datagram in (noise, frame_with_flipped_byte(packet, min(flip, len(packet) - 1)), packet[:flip]):
        gcs.write(datagram)
    # A corrupted length byte may hold the next frame as its payload: the retry is answered.
    ack = command(gcs, M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_HOME_POSITION, retry_s=0.3)
    assert ack is not None and ack.result == M.MAV_RESULT_ACCEPTED
    assert process.poll() is None


# PX4 only: the link under the flavours is one and the same.
def test_a_tcpin_link_answers_its_client():
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    listener.close()
    result: dict = {}
    served = threading.Thread(target=lambda: result.update(code=main(
        ["serve", "--link", f"tcpin:127.0.0.1:{port}", "--speedup", "20", "--max-time", "40", "--quiet"])),
        daemon=True)
    served.start()
    deadline = time.monotonic() + 30.0
    client = None
    while client is None and time.monotonic() < deadline:
        try:
            client = mavutil.mavlink_connection(f"tcp:127.0.0.1:{port}", source_system=255, retries=0)
        except OSError:
            time.sleep(0.2)
    assert client is not None
    assert heartbeat(client).get_srcComponent() == 1
    assert command(client, M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_HOME_POSITION).result == 0
    served.join(30.0)
    assert result == {"code": 0}
