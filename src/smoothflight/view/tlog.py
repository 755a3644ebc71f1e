"""A MAVLink telemetry log (``.tlog``: each packet after its 8-byte big-endian µs receive time) as
a ``Track``, read with pymavlink.

Time is the log's receive time from its first packet. The track's samples are the position
messages: LOCAL_POSITION_NED (x, y, z, and the speed from vx, vy, vz), or, in a log without them,
GLOBAL_POSITION_INT about its first fix (north, east, relative altitude). ATTITUDE is interpolated
to those times (ψ unwrapped first), SERVO_OUTPUT_RAW servos 1–5 are read as δ_col, δ_lon, δ_lat,
δ_ped, δ_t on the usual 1000–2000 µs scale (1500 µs is δ = 0), POSITION_TARGET_LOCAL_NED is the
reference when the vehicle reports one, and HEARTBEAT's mode (pymavlink's name for it; READY for
PX4's AUTO.READY, which pymavlink does not name) is the state band. A log without position
messages is refused.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from smoothflight.angles import wrap_pi_array
from smoothflight.errors import SmoothflightError
from smoothflight.formats.geodesy import to_local
from smoothflight.mission import Home
from smoothflight.view.track import Band, Track, band_segments

__all__ = ["TlogError", "track_from_tlog"]

PX4_AUTO_MAIN = 4
PX4_AUTO_READY = 1
SERVO_CENTRE_US = 1500.0
SERVO_HALF_RANGE_US = 500.0
TYPES = (
    "LOCAL_POSITION_NED",
    "GLOBAL_POSITION_INT",
    "ATTITUDE",
    "SERVO_OUTPUT_RAW",
    "HEARTBEAT",
    "POSITION_TARGET_LOCAL_NED",
)


class TlogError(SmoothflightError):
    """A telemetry log that cannot be read or has nothing to draw; the message names the file."""


def _messages(path: Path) -> dict[str, list]:
    from pymavlink import mavutil

    found: dict[str, list] = {name: [] for name in TYPES}
    try:
        connection = mavutil.mavlink_connection(str(path), robust_parsing=True)
    except OSError as error:
        raise TlogError(f"{path}: cannot be read ({error.strerror})") from None
    try:
        while True:
            message = connection.recv_match(type=list(TYPES))
            if message is None:
                break
            if message.get_type() in found:
                found[message.get_type()].append(message)
    finally:
        connection.close()
    return found


def _series(messages: list, fields: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    times = np.array([m._timestamp for m in messages], dtype=float)
    values = np.array([[float(getattr(m, f)) for f in fields] for m in messages], dtype=float)
    return times, values.reshape(len(messages), len(fields))


def _mode_name(heartbeat) -> str:
    """pymavlink's name of the heartbeat's mode; READY for PX4's AUTO.READY (on the ground, ready
    for a mission), which pymavlink's PX4 table lacks."""
    from pymavlink import mavutil

    custom = heartbeat.custom_mode
    if heartbeat.autopilot == mavutil.mavlink.MAV_AUTOPILOT_PX4 and (
        (custom >> 16) & 0xFF == PX4_AUTO_MAIN and (custom >> 24) & 0xFF == PX4_AUTO_READY
    ):
        return "READY"
    return str(mavutil.mode_string_v10(heartbeat))


def _held(times: np.ndarray, at: np.ndarray, values: list[str]) -> list[str]:
    """The value in force at each of ``at`` (the last one received before; the first before it)."""
    index = np.clip(np.searchsorted(times, at, side="right") - 1, 0, len(values) - 1)
    return [values[k] for k in index]


def _interpolated(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(at, times, values[:, k]) for k in range(values.shape[1])])


def track_from_tlog(path: str | Path, label: str | None = None) -> Track:
    """The track of the telemetry log at ``path``."""
    source = Path(path)
    if not source.is_file():
        raise TlogError(f"{source}: cannot be read (no such file)")
    found = _messages(source)
    local, fixes = found["LOCAL_POSITION_NED"], found["GLOBAL_POSITION_INT"]
    if local:
        stamps, values = _series(local, ("x", "y", "z", "vx", "vy", "vz"))
        position, velocity = values[:, :3], values[:, 3:]
    elif fixes:
        stamps, values = _series(fixes, ("lat", "lon", "relative_alt", "vx", "vy", "vz"))
        home = Home(values[0, 0] * 1e-7, values[0, 1] * 1e-7, 0.0)
        north, east, up = to_local(home, values[:, 0] * 1e-7, values[:, 1] * 1e-7, values[:, 2] * 1e-3)
        position = np.column_stack([north, east, -np.asarray(up)])
        velocity = values[:, 3:] * 1e-2
    else:
        raise TlogError(
            f"{source}: no LOCAL_POSITION_NED or GLOBAL_POSITION_INT messages: not a vehicle's tlog"
        )
    order = np.argsort(stamps, kind="stable")
    stamps, position, velocity = stamps[order], position[order], velocity[order]
    start = min(stamps[0], *(m._timestamp for kind in found.values() for m in kind[:1]))
    t = stamps - start
    attitude = np.zeros((len(t), 3))
    if found["ATTITUDE"]:
        at_times, angles = _series(found["ATTITUDE"], ("roll", "pitch", "yaw"))
        angles[:, 2] = np.unwrap(angles[:, 2])
        attitude = _interpolated(at_times - start, angles, t)
        attitude[:, 2] = wrap_pi_array(attitude[:, 2])
    inputs = None
    if found["SERVO_OUTPUT_RAW"]:
        servo_times, pwm = _series(found["SERVO_OUTPUT_RAW"], tuple(f"servo{k}_raw" for k in range(1, 6)))
        inputs = _interpolated(servo_times - start, (pwm - SERVO_CENTRE_US) / SERVO_HALF_RANGE_US, t)
    reference = None
    if found["POSITION_TARGET_LOCAL_NED"]:
        target_times, targets = _series(found["POSITION_TARGET_LOCAL_NED"], ("x", "y", "z"))
        reference = _interpolated(target_times - start, targets, t)
    bands: tuple[Band, ...] = ()
    if found["HEARTBEAT"]:
        beats = found["HEARTBEAT"]
        beat_times = np.array([m._timestamp for m in beats]) - start
        bands = band_segments(t, _held(beat_times, t, [_mode_name(m) for m in beats]))
    counts = ", ".join(f"{len(v)} {k}" for k, v in found.items() if v)
    return Track(
        label=label or source.name,
        t_s=t,
        position_ned_m=position,
        attitude_rad=attitude,
        speed_mps=np.linalg.norm(velocity, axis=1),
        reference_ned_m=reference,
        error_m=None if reference is None else np.linalg.norm(position - reference, axis=1),
        inputs=inputs,
        bands=bands,
        header=(
            f"telemetry log {source.name}: {t[-1]:.1f} s; {counts}",
            "positions as the vehicle reports them; no flight metrics (a tlog has no FSM reference)"
            if reference is None
            else "reference: the vehicle's POSITION_TARGET_LOCAL_NED",
        ),
        source=str(source),
    )
