"""A kinematic PX4-like (or ArduPilot-like) autopilot on a loopback UDP port, for the companion's tests.

It is no vehicle model: in OFFBOARD it moves its position by the setpoint's velocity plus a
first-order pull towards the setpoint's position (time constant ``TAU_S``), so a perfect setpoint
stream is tracked within a known lag; it lands at ``LAND_SPEED_MPS`` on NAV_LAND and disarms on
the ground. What it checks is what PX4 checks: OFFBOARD only with setpoints in the last second,
AUTO.LOITER when they stop for 0.5 s. As ArduPilot, GUIDED flies setpoints only once airborne,
after a NAV_TAKEOFF has climbed to its height at ``TAKEOFF_CLIMB_MPS``. Time runs ``speedup``
times faster than the wall clock and is what it reports as ``time_boot_ms``; when the thread is
descheduled its clock slips rather than running a burst of ticks. Everything it received is kept
for the test to inspect.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass, field
from typing import Any

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mavlink

TS_S = 0.02
TAU_S = 0.5
LAND_SPEED_MPS = 0.5
OFFBOARD = 6 << 16
POSCTL = 3 << 16
LOITER = 4 << 16 | 3 << 24
LAND = 4 << 16 | 6 << 24
READY = 4 << 16 | 1 << 24
COPTER = {"guided": 4, "loiter": 5, "land": 9, "ready": 0, "pilot": 0}
"""ArduPilot Copter's mode numbers (STABILIZE 0 stands for the pilot's and the ground's mode)."""
PX4 = {"guided": OFFBOARD, "loiter": LOITER, "land": LAND, "ready": READY, "pilot": POSCTL}
TAKEOFF_CLIMB_MPS = 1.0
WALL_LOSS_S = 0.25
HOME = (47.397742, 8.545594, 488.0)
ORIGIN_OFFSET = (3.0, -2.0, 0.5)
"""Home's LOCAL_NED position: the EKF origin is not at home, as on a real vehicle."""


@dataclass
class Received:
    setpoints: list[tuple[float, Any]] = field(default_factory=list)
    """(boot time, SET_POSITION_TARGET_LOCAL_NED) in order of arrival."""
    commands: list[tuple[float, Any]] = field(default_factory=list)
    modes: list[tuple[float, int]] = field(default_factory=list)
    """(boot time, custom_mode) of every mode change."""


class KinematicAutopilot:
    """Runs in a thread from ``start`` until ``stop``; the companion connects with udpout to ``port``."""

    def __init__(
        self,
        speedup: float = 10.0,
        position: bool = True,
        home: bool = True,
        flavour: str = "px4",
        delay_ticks: int = 0,
        echo: bool = True,
    ) -> None:
        self.delay_ticks = delay_ticks
        """A setpoint is flown this many ticks after it arrives (a slow link)."""
        self.echo = echo
        """Report the target flown in POSITION_TARGET_LOCAL_NED every tick, as PX4 does."""
        self._arrived: list[tuple[int, Any]] = []
        self.copter = flavour == "ardupilot"
        self.modes = COPTER if self.copter else PX4
        self.takeoff_alt_m: float | None = None
        """ArduPilot: the height its NAV_TAKEOFF climbs to, until it is there (then None)."""
        self.conn = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=1, source_component=1)
        self.port = int(self.conn.port.getsockname()[1])
        self.speedup = speedup
        self.send_position = position
        self.send_home = home
        self.t_s = 0.0
        self.p = [ORIGIN_OFFSET[0], ORIGIN_OFFSET[1], ORIGIN_OFFSET[2]]
        self.v = [0.0, 0.0, 0.0]
        self.yaw = 0.0
        self.armed = False
        self.frozen = False
        """True: it stays where it is whatever it is asked (a vehicle that cannot follow)."""
        self.custom_mode = self.modes["ready"]
        self.received = Received()
        self._last_setpoint_s = -1e9
        self._last_setpoint_wall = -1e9
        self._setpoint: Any = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> KinematicAutopilot:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(5.0)
        self.conn.close()

    def set_mode(self, custom_mode: int) -> None:
        """What a pilot's mode switch does."""
        with self._lock:
            self._mode(custom_mode)

    def _mode(self, custom_mode: int) -> None:
        if custom_mode != self.custom_mode:
            self.custom_mode = custom_mode
            self.received.modes.append((self.t_s, custom_mode))

    def _run(self) -> None:
        k = self._k = 0
        start = time.monotonic()
        while not self._stop.is_set():
            with self._lock:
                self._receive()
                self._step()
                self._send(k)
            k += 1
            self._k = k
            self.t_s = k * TS_S
            delay = start + self.t_s / self.speedup - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            elif delay < -2.0 * TS_S / self.speedup:
                # Descheduled: the clock slips instead of catching up in a burst, so a gap in the
                # companion's setpoints is one the companion made, not one this thread's burst made.
                start -= delay

    def _receive(self) -> None:
        while (msg := self.conn.recv_match(blocking=False)) is not None:
            kind = msg.get_type()
            if kind == "SET_POSITION_TARGET_LOCAL_NED":
                self.received.setpoints.append((self.t_s, msg))
                self._arrived.append((self._k + self.delay_ticks, msg))
                self._last_setpoint_s = self.t_s
                self._last_setpoint_wall = time.monotonic()
            elif kind == "COMMAND_LONG":
                self.received.commands.append((self.t_s, msg))
                self._command(msg)

    def _ack(self, msg: Any, result: int) -> None:
        self.conn.mav.command_ack_send(msg.command, result)

    def _command(self, msg: Any) -> None:
        accepted, denied = mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_DENIED
        if msg.command == mavlink.MAV_CMD_DO_SET_MODE:
            mode = int(msg.param2) if self.copter else int(msg.param2) << 16 | int(msg.param3) << 24
            if mode == OFFBOARD and not self.copter and self.t_s - self._last_setpoint_s > 1.0:
                self._ack(msg, denied)
                return
            self._mode(mode)
            self._ack(msg, accepted)
        elif msg.command == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = msg.param1 == 1.0
            self._ack(msg, accepted)
        elif msg.command == mavlink.MAV_CMD_NAV_LAND:
            self._mode(self.modes["land"])
            self._ack(msg, accepted)
        elif msg.command == mavlink.MAV_CMD_NAV_TAKEOFF and self.copter:
            ok = self.armed and self.custom_mode == COPTER["guided"]
            self.takeoff_alt_m = msg.param7 if ok else None
            self._ack(msg, accepted if ok else denied)
        elif msg.command == mavlink.MAV_CMD_REQUEST_MESSAGE:
            if int(msg.param1) == mavlink.MAVLINK_MSG_ID_HOME_POSITION and self.send_home:
                self._home()
            self._ack(msg, accepted)
        else:
            self._ack(msg, accepted)

    def _step(self) -> None:
        if not self.copter and self.custom_mode == OFFBOARD and self._setpoints_lost():
            self._mode(LOITER)
        while self._arrived and self._arrived[0][0] <= self._k:
            self._setpoint = self._arrived.pop(0)[1]
        sp = self._setpoint
        guided = self.armed and self.custom_mode == self.modes["guided"]
        if self.frozen:
            self.v = [0.0, 0.0, 0.0]
        elif guided and self.takeoff_alt_m is not None:
            self.v = [0.0, 0.0, -TAKEOFF_CLIMB_MPS]
            if ORIGIN_OFFSET[2] - self.p[2] >= self.takeoff_alt_m:
                self.takeoff_alt_m = None
        elif guided and sp is not None and (not self.copter or self.p[2] < ORIGIN_OFFSET[2]):
            target = (sp.x, sp.y, sp.z)
            feed = (sp.vx, sp.vy, sp.vz)
            self.v = [sv + (t - p) / TAU_S for sv, t, p in zip(feed, target, self.p, strict=True)]
            self.yaw = sp.yaw
        elif self.armed and self.custom_mode == self.modes["land"]:
            self.v = [0.0, 0.0, LAND_SPEED_MPS]
        else:
            self.v = [0.0, 0.0, 0.0]
        self.p = [p + v * TS_S for p, v in zip(self.p, self.v, strict=True)]
        if self.p[2] >= ORIGIN_OFFSET[2]:
            self.p[2] = ORIGIN_OFFSET[2]
            self.v[2] = min(self.v[2], 0.0)
            if self.custom_mode == self.modes["land"] and self.armed:
                self.armed = False
                self._mode(self.modes["ready"])

    def _setpoints_lost(self) -> bool:
        """PX4's COM_OF_LOSS_T, 0.5 s of its time; and WALL_LOSS_S of the wall clock, so that a test
        machine busy for a few tens of milliseconds is not taken for a companion that stopped."""
        wall = time.monotonic() - self._last_setpoint_wall
        return self.t_s - self._last_setpoint_s > 0.5 and wall > WALL_LOSS_S

    def _home(self) -> None:
        lat, lon, alt = HOME
        self.conn.mav.home_position_send(
            int(lat * 1e7), int(lon * 1e7), int(alt * 1000), *ORIGIN_OFFSET, [1.0, 0.0, 0.0, 0.0], 0, 0, 0
        )

    def _send(self, k: int) -> None:
        boot_ms = round(1000.0 * self.t_s)
        mav = self.conn.mav
        if k % 50 == 0:
            armed = mavlink.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0
            base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | armed
            mav.heartbeat_send(
                mavlink.MAV_TYPE_HELICOPTER,
                mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA if self.copter else mavlink.MAV_AUTOPILOT_PX4,
                base, self.custom_mode,
                mavlink.MAV_STATE_ACTIVE,
            )
        if not self.send_position:
            return
        mav.local_position_ned_send(boot_ms, *self.p, *self.v)
        mav.attitude_send(boot_ms, 0.0, 0.0, self.yaw, 0.0, 0.0, 0.0)
        sp = self._setpoint
        if self.echo and sp is not None and self.custom_mode == self.modes["guided"]:
            mav.position_target_local_ned_send(
                boot_ms, sp.coordinate_frame, sp.type_mask, sp.x, sp.y, sp.z, sp.vx, sp.vy, sp.vz,
                0.0, 0.0, 0.0, sp.yaw, 0.0,
            )
        if k % 10 == 0:
            on_ground = self.p[2] >= ORIGIN_OFFSET[2] - 0.01
            landed = mavlink.MAV_LANDED_STATE_ON_GROUND if on_ground else mavlink.MAV_LANDED_STATE_IN_AIR
            mav.extended_sys_state_send(0, landed)
