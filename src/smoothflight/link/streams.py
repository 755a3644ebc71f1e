"""Telemetry: the messages the vehicle streams, at PX4 simulator rates on the simulated clock.

:class:`Streams` is the schedule (message id → interval, changed by SET_MESSAGE_INTERVAL);
:class:`Telemetry` builds each message from the live vehicle's state. Every time field is the
vehicle's simulated boot time (``time_boot_ms = round(1000 t)``), so a client at any speedup sees
rates and timestamps that agree with each other.

Positions: the vehicle flies in the mission's local NED frame at home; GLOBAL_POSITION_INT and
HOME_POSITION carry it as WGS-84 through ``formats.geodesy`` (pymap3d), altitudes above mean sea
level and relative to home. With the EKF on board, GLOBAL_POSITION_INT and LOCAL_POSITION_NED
report the estimate x̂ (what a PX4 vehicle reports: its own belief), without it the true state.

Sensors: SYS_STATUS has the GPS, gyro, accelerometer, magnetometer and barometer present and
enabled, and healthy unless a fault of the flight makes them unavailable or wrong
(sim/sensor_health.py). GPS_RAW_INT carries the simulated receiver's fix (sim/live_gps.py): the
noisy reading, 3D fix or none in an outage, time_usec its time of validity, eph and epv the model's
HDOP and VDOP × 100, h_acc, v_acc and vel_acc its 1σ errors (horizontal as √2 σ per axis).

Fuel: the plant burns fuel mass; BATTERY_STATUS (function PROPULSION, type UNKNOWN, no cell
voltages) and SYS_STATUS.battery_remaining give the fuel left as a percentage of a full tank, the
propulsion-energy figure ground stations show.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from pymavlink.dialects.v20 import common as m

from smoothflight import __version__
from smoothflight.formats.geodesy import to_geodetic
from smoothflight.link.modes import COPTER_MODES, custom_mode
from smoothflight.mission import Home
from smoothflight.sim.live import FlightMode, LiveVehicle
from smoothflight.sim.live_shown import Shown

__all__ = [
    "DEFAULT_RATES_HZ",
    "PX4_SITL_HOME",
    "SENSOR_BITS",
    "LocalGeodesy",
    "Streams",
    "Telemetry",
]

PX4_SITL_HOME = Home(47.397742, 8.545594, 488.0)
"""PX4's simulator default home, for a mission without one."""

DEFAULT_RATES_HZ = {
    m.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
    m.MAVLINK_MSG_ID_SYS_STATUS: 1.0,
    m.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 1.0,
    m.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 5.0,
    m.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 1.0,
    m.MAVLINK_MSG_ID_ATTITUDE: 15.0,
    m.MAVLINK_MSG_ID_VFR_HUD: 4.0,
    m.MAVLINK_MSG_ID_HOME_POSITION: 0.5,
    m.MAVLINK_MSG_ID_BATTERY_STATUS: 0.5,
    m.MAVLINK_MSG_ID_RAW_RPM: 2.0,
    m.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW: 1.0,
    # PX4's mission manager sends MISSION_CURRENT by itself, not as a configured stream.
    m.MAVLINK_MSG_ID_MISSION_CURRENT: 1.0,
    m.MAVLINK_MSG_ID_GPS_RAW_INT: 1.0,
}
"""PX4's simulator defaults (its MAVLink "normal" mode) for the messages this vehicle has."""

SENSOR_BITS = {
    "gyro": m.MAV_SYS_STATUS_SENSOR_3D_GYRO,
    "accel": m.MAV_SYS_STATUS_SENSOR_3D_ACCEL,
    "mag": m.MAV_SYS_STATUS_SENSOR_3D_MAG,
    "baro": m.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE,
    "gps": m.MAV_SYS_STATUS_SENSOR_GPS,
}
"""The live vehicle's sensor names → SYS_STATUS bits."""

CAPABILITIES = (
    m.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
    | m.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
    | m.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
    | m.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    | m.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    | m.MAV_PROTOCOL_CAPABILITY_MAVLINK2
)
"""AUTOPILOT_VERSION.capabilities: what the vehicle implements."""

UINT16_MAX = 65535
PWM_CENTRE_US = 1500.0
PWM_HALF_RANGE_US = 500.0
"""δ ∈ [−1, 1] shown as a servo pulse of 1000…2000 µs."""


def _version_word() -> int:
    """PX4's version packing: major << 24 | minor << 16 | patch << 8 | 255 (a release)."""
    parts = [int(p) if p.isdigit() else 0 for p in __version__.split(".")[:3]]
    parts += [0] * (3 - len(parts))
    return parts[0] << 24 | parts[1] << 16 | parts[2] << 8 | 255


class Streams:
    """Which message ids are due at simulated time t; each id has an interval or is off."""

    def __init__(self, rates_hz: dict[int, float]) -> None:
        self._default = {msg_id: 1.0 / hz for msg_id, hz in rates_hz.items()}
        self._interval = dict(self._default)
        self._next = dict.fromkeys(self._interval, 0.0)
        self._earliest = 0.0

    def interval_s(self, msg_id: int) -> float:
        """The interval of ``msg_id``'s stream, 0.0 when it is off."""
        return self._interval.get(msg_id, 0.0)

    def set_interval(self, msg_id: int, interval_us: float, now_s: float) -> None:
        """SET_MESSAGE_INTERVAL: −1 stops the stream, 0 restores the default, else the interval in µs."""
        if interval_us < 0:
            self._interval.pop(msg_id, None)
            self._next.pop(msg_id, None)
        else:
            interval = self._default.get(msg_id, 0.0) if interval_us == 0 else interval_us * 1e-6
            if interval <= 0.0:
                self._interval.pop(msg_id, None)
                self._next.pop(msg_id, None)
            else:
                self._interval[msg_id] = interval
                self._next[msg_id] = now_s
        self._earliest = min(self._next.values(), default=math.inf)

    @property
    def next_due_s(self) -> float:
        """The simulated time the next stream is due at (inf with every stream off)."""
        return self._earliest

    def due(self, now_s: float) -> list[int]:
        """The ids due at ``now_s``, each scheduled one interval on (or from now, if it fell behind)."""
        if now_s < self._earliest:
            return []
        due = []
        for msg_id, at in self._next.items():
            if at <= now_s:
                due.append(msg_id)
                interval = self._interval[msg_id]
                following = at + interval
                self._next[msg_id] = following if following > now_s else now_s + interval
        self._earliest = min(self._next.values(), default=math.inf)
        return due


class LocalGeodesy:
    """WGS-84 latitude and longitude of local positions, for telemetry at stream rates.

    ``formats.geodesy.to_geodetic`` (pymap3d) is exact and costs about half a millisecond; the
    telemetry uses it at an anchor point and its derivatives there (central differences over
    ``STEP_M``), and moves the anchor once the vehicle is ``REANCHOR_M`` from it. The linear step
    is off by about d² / R (the earth's radius): under 20 µm within 10 m of the anchor.
    """

    REANCHOR_M = 10.0
    STEP_M = 1.0

    def __init__(self, home: Home) -> None:
        self.home = home
        self._anchor = (math.inf, math.inf)
        self._at = (0.0, 0.0)
        self._jacobian = (0.0, 0.0, 0.0, 0.0)

    def _reanchor(self, x: float, y: float) -> None:
        h = self.STEP_M
        # The anchor and its four neighbours in one call: pymap3d's cost is per call, not per point.
        lat, lon, _ = to_geodetic(
            self.home, np.array([x, x + h, x - h, x, x]), np.array([y, y, y, y + h, y - h]), 0.0
        )
        points = zip(np.asarray(lat).tolist(), np.asarray(lon).tolist(), strict=True)
        at, north_plus, north_minus, east_plus, east_minus = points
        self._anchor, self._at = (x, y), at
        self._jacobian = (
            (north_plus[0] - north_minus[0]) / (2 * h), (east_plus[0] - east_minus[0]) / (2 * h),
            (north_plus[1] - north_minus[1]) / (2 * h), (east_plus[1] - east_minus[1]) / (2 * h),
        )

    def lat_lon_deg(self, x: float, y: float) -> tuple[float, float]:
        """(lat, lon) in degrees of the local point (x north, y east) in metres."""
        dx, dy = x - self._anchor[0], y - self._anchor[1]
        if not dx * dx + dy * dy <= self.REANCHOR_M**2:
            self._reanchor(x, y)
            return self._at
        lat_n, lat_e, lon_n, lon_e = self._jacobian
        return self._at[0] + lat_n * dx + lat_e * dy, self._at[1] + lon_n * dx + lon_e * dy


def _wrap_pi(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class Telemetry:
    """Builds the vehicle's messages from its state now; ``build(msg_id)`` is None for an id it has not."""

    def __init__(
        self,
        vehicle: LiveVehicle,
        home: Home,
        system_id: int,
        mission_current: Callable[[], Any],
        ardupilot: bool = False,
    ) -> None:
        self.vehicle: LiveVehicle | Shown = vehicle
        self.ardupilot = ardupilot
        """HEARTBEAT as ArduPilot Copter (autopilot ARDUPILOTMEGA, Copter mode numbers)."""
        self.home = home
        self.system_id = system_id
        self._builders: dict[int, Callable[[], Any]] = {
            m.MAVLINK_MSG_ID_HEARTBEAT: self.heartbeat,
            m.MAVLINK_MSG_ID_SYS_STATUS: self.sys_status,
            m.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: self.extended_sys_state,
            m.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: self.global_position_int,
            m.MAVLINK_MSG_ID_LOCAL_POSITION_NED: self.local_position_ned,
            m.MAVLINK_MSG_ID_ATTITUDE: self.attitude,
            m.MAVLINK_MSG_ID_VFR_HUD: self.vfr_hud,
            m.MAVLINK_MSG_ID_HOME_POSITION: self.home_position,
            m.MAVLINK_MSG_ID_BATTERY_STATUS: self.battery_status,
            m.MAVLINK_MSG_ID_RAW_RPM: self.raw_rpm,
            m.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW: self.servo_output_raw,
            m.MAVLINK_MSG_ID_MISSION_CURRENT: mission_current,
            m.MAVLINK_MSG_ID_AUTOPILOT_VERSION: self.autopilot_version,
            m.MAVLINK_MSG_ID_GPS_RAW_INT: self.gps_raw_int,
            m.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED: self.position_target_local_ned,
        }
        self._geodesy = LocalGeodesy(home)
        self._home_e7 = (round(home.lat_deg * 1e7), round(home.lon_deg * 1e7))

    def has(self, msg_id: int) -> bool:
        return msg_id in self._builders

    def build(self, msg_id: int) -> Any | None:
        builder = self._builders.get(msg_id)
        return None if builder is None else builder()

    def build_at(self, msg_ids: list[int], shown: Shown) -> list[Any]:
        """The messages ``msg_ids`` as the vehicle showed itself at an earlier tick
        (``LiveVehicle.shown_at``), by the same builders."""
        live, self.vehicle = self.vehicle, shown
        try:
            built = [self.build(msg_id) for msg_id in msg_ids]
        finally:
            self.vehicle = live
        return [msg for msg in built if msg is not None]

    # the clock
    def _ms(self) -> int:
        return round(1000.0 * self.vehicle.time_s)

    def _us(self) -> int:
        return round(1e6 * self.vehicle.time_s)

    def _position(self) -> tuple[float, float, float]:
        estimate = self.vehicle.estimate_ned_m
        x, y, z = self.vehicle.position_ned_m if estimate is None else estimate
        return float(x), float(y), float(z)

    def _fuel_percent(self) -> int:
        capacity = self.vehicle.fuel_capacity_kg
        if capacity <= 0.0:
            return -1
        return max(0, min(100, round(100.0 * self.vehicle.fuel_kg / capacity)))

    # the messages
    def heartbeat(self) -> Any:
        v = self.vehicle
        base = m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (m.MAV_MODE_FLAG_SAFETY_ARMED if v.armed else 0)
        status = m.MAV_STATE_EMERGENCY if v.lost else m.MAV_STATE_ACTIVE if v.armed else m.MAV_STATE_STANDBY
        if self.ardupilot:
            autopilot, mode = m.MAV_AUTOPILOT_ARDUPILOTMEGA, COPTER_MODES[v.flight_mode]
        else:
            autopilot, mode = m.MAV_AUTOPILOT_PX4, custom_mode(v.flight_mode)
        return m.MAVLink_heartbeat_message(m.MAV_TYPE_HELICOPTER, autopilot, base, mode, status, 3)

    def sys_status(self) -> Any:
        present = 0
        healthy = 0
        for name, ok in self.vehicle.sensors_healthy.items():
            bit = SENSOR_BITS.get(name, 0)
            present |= bit
            healthy |= bit if ok else 0
        return m.MAVLink_sys_status_message(
            present, present, healthy, 0, UINT16_MAX, -1, self._fuel_percent(), 0, 0, 0, 0, 0, 0
        )

    def extended_sys_state(self) -> Any:
        landed = int(self.vehicle.landed_state)
        return m.MAVLink_extended_sys_state_message(m.MAV_VTOL_STATE_UNDEFINED, landed)

    def global_position_int(self) -> Any:
        x, y, z = self._position()
        lat, lon = self._geodesy.lat_lon_deg(x, y)
        alt = self.home.alt_amsl_m - z
        v = self.vehicle
        vx, vy, vz = v.velocity_ned_mps
        heading = math.degrees(v.attitude_rad[2]) % 360.0
        return m.MAVLink_global_position_int_message(
            self._ms(), round(lat * 1e7), round(lon * 1e7), round(alt * 1000.0),
            round(-z * 1000.0), round(vx * 100.0), round(vy * 100.0), round(vz * 100.0),
            round(heading * 100.0) % 36000,
        )

    def local_position_ned(self) -> Any:
        x, y, z = self._position()
        vx, vy, vz = self.vehicle.velocity_ned_mps
        return m.MAVLink_local_position_ned_message(self._ms(), x, y, z, vx, vy, vz)

    def attitude(self) -> Any:
        v = self.vehicle
        phi, theta, psi = v.attitude_rad
        p, q, r = v.rates_rad_s
        return m.MAVLink_attitude_message(self._ms(), phi, theta, _wrap_pi(psi), p, q, r)

    def vfr_hud(self) -> Any:
        v = self.vehicle
        vx, vy, vz = v.velocity_ned_mps
        ground = math.hypot(vx, vy)
        heading = round(math.degrees(v.attitude_rad[2]) % 360.0) % 360
        # The collective is what sets the lift: shown as the throttle a multirotor pilot reads.
        collective = v.controls[0]
        throttle = max(0, min(100, round(50.0 * (collective + 1.0))))
        _, _, z = self._position()
        return m.MAVLink_vfr_hud_message(ground, ground, heading, throttle, self.home.alt_amsl_m - z, -vz)

    def position_target_local_ned(self) -> Any | None:
        """The setpoint OFFBOARD flies (as PX4 reports it, position, velocity and yaw), None
        outside OFFBOARD or before any setpoint."""
        v = self.vehicle
        last = v.setpoints.last
        if last is None or v.flight_mode is not FlightMode.OFFBOARD:
            return None
        r = last.reference
        mask = (
            m.POSITION_TARGET_TYPEMASK_AX_IGNORE | m.POSITION_TARGET_TYPEMASK_AY_IGNORE
            | m.POSITION_TARGET_TYPEMASK_AZ_IGNORE | m.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
        )
        return m.MAVLink_position_target_local_ned_message(
            self._ms(), m.MAV_FRAME_LOCAL_NED, mask, r.x, r.y, r.z, r.vx, r.vy, r.vz, 0.0, 0.0, 0.0,
            r.psi, 0.0,
        )

    def home_position(self) -> Any:
        lat, lon = self._home_e7
        return m.MAVLink_home_position_message(
            lat, lon, round(self.home.alt_amsl_m * 1000.0), 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0],
            0.0, 0.0, 0.0, self._us(),
        )

    def battery_status(self) -> Any:
        return m.MAVLink_battery_status_message(
            0, m.MAV_BATTERY_FUNCTION_PROPULSION, m.MAV_BATTERY_TYPE_UNKNOWN, 32767, [UINT16_MAX] * 10,
            -1, -1, -1, self._fuel_percent(),
        )

    def raw_rpm(self) -> Any:
        return m.MAVLink_raw_rpm_message(0, float(self.vehicle.rotor_speed_rad_s) * 60.0 / (2.0 * math.pi))

    def servo_output_raw(self) -> Any:
        pulses = [
            max(0, min(UINT16_MAX, round(PWM_CENTRE_US + PWM_HALF_RANGE_US * float(d))))
            for d in list(self.vehicle.controls)[:5]
        ]
        pulses += [0] * (8 - len(pulses))
        return m.MAVLink_servo_output_raw_message(self._us() % 2**32, 0, *pulses)

    def autopilot_version(self) -> Any:
        return m.MAVLink_autopilot_version_message(
            CAPABILITIES, _version_word(), 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, self.system_id
        )

    def gps_raw_int(self) -> Any:
        gps = self.vehicle.gps_reading
        t_us = round(1e6 * gps.valid_s)
        if not gps.fix:
            return m.MAVLink_gps_raw_int_message(
                t_us, m.GPS_FIX_TYPE_NO_FIX, 0, 0, 0, UINT16_MAX, UINT16_MAX, UINT16_MAX, UINT16_MAX, 0
            )
        x, y, z = gps.position_ned_m
        # The position's anchor serves the fix too: the fix is metres from the position, not tens.
        lat, lon = self._geodesy.lat_lon_deg(x, y)
        vx, vy, _ = gps.velocity_ned_mps
        course = math.degrees(math.atan2(vy, vx)) % 360.0
        alt_mm = round((self.home.alt_amsl_m - z) * 1000.0)
        return m.MAVLink_gps_raw_int_message(
            t_us, m.GPS_FIX_TYPE_3D_FIX, round(lat * 1e7), round(lon * 1e7), alt_mm,
            min(UINT16_MAX - 1, round(100.0 * gps.hdop)), min(UINT16_MAX - 1, round(100.0 * gps.vdop)),
            round(100.0 * math.hypot(vx, vy)), round(100.0 * course) % 36000, gps.satellites,
            0, round(1000.0 * gps.horizontal_std_m), round(1000.0 * gps.vertical_std_m),
            round(1000.0 * gps.speed_std_mps),
        )
