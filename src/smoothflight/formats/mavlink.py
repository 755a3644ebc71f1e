"""MAVLink mission items (MAV_CMD, MAV_FRAME) and their translation to and from a project Mission.

Both QGroundControl formats (``.plan`` and ``QGC WPL 110``) hold the same MISSION_ITEM list; the
readers turn their text into :class:`MissionItem` values and :func:`translate` flies that list as
the autopilots would (ArduCopter's mode_auto semantics, which PX4 shares for these commands) to get
the waypoint sequence X and the hover times T_h of §5. :func:`mission_items` is the way back.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import IntEnum
from typing import cast

from smoothflight.errors import MissionError
from smoothflight.formats import geodesy
from smoothflight.mission import Home, Mission, Waypoint, make_mission


class MavCmd(IntEnum):
    """MAV_CMD ids (MAVLink common.xml) this module flies or names when it reports an item."""

    NAV_WAYPOINT = 16
    NAV_LOITER_UNLIM = 17
    NAV_LOITER_TURNS = 18
    NAV_LOITER_TIME = 19
    NAV_RETURN_TO_LAUNCH = 20
    NAV_LAND = 21
    NAV_TAKEOFF = 22
    NAV_LAND_LOCAL = 23
    NAV_TAKEOFF_LOCAL = 24
    NAV_FOLLOW = 25
    NAV_CONTINUE_AND_CHANGE_ALT = 30
    NAV_LOITER_TO_ALT = 31
    DO_FOLLOW = 32
    DO_ORBIT = 34
    NAV_ROI = 80
    NAV_SPLINE_WAYPOINT = 82
    NAV_VTOL_TAKEOFF = 84
    NAV_VTOL_LAND = 85
    NAV_GUIDED_ENABLE = 92
    NAV_DELAY = 93
    NAV_PAYLOAD_PLACE = 94
    CONDITION_DELAY = 112
    CONDITION_CHANGE_ALT = 113
    CONDITION_DISTANCE = 114
    CONDITION_YAW = 115
    DO_SET_MODE = 176
    DO_JUMP = 177
    DO_CHANGE_SPEED = 178
    DO_SET_HOME = 179
    DO_SET_PARAMETER = 180
    DO_SET_RELAY = 181
    DO_REPEAT_RELAY = 182
    DO_SET_SERVO = 183
    DO_REPEAT_SERVO = 184
    DO_FLIGHTTERMINATION = 185
    DO_CHANGE_ALTITUDE = 186
    DO_LAND_START = 189
    DO_REPOSITION = 192
    DO_PAUSE_CONTINUE = 193
    DO_SET_ROI_LOCATION = 195
    DO_SET_ROI_WPNEXT_OFFSET = 196
    DO_SET_ROI_NONE = 197
    DO_CONTROL_VIDEO = 200
    DO_SET_ROI = 201
    DO_DIGICAM_CONFIGURE = 202
    DO_DIGICAM_CONTROL = 203
    DO_MOUNT_CONFIGURE = 204
    DO_MOUNT_CONTROL = 205
    DO_SET_CAM_TRIGG_DIST = 206
    DO_FENCE_ENABLE = 207
    DO_PARACHUTE = 208
    DO_GRIPPER = 211
    DO_AUTOTUNE_ENABLE = 212
    DO_SET_CAM_TRIGG_INTERVAL = 214
    SET_CAMERA_MODE = 530
    DO_GIMBAL_MANAGER_PITCHYAW = 1000
    IMAGE_START_CAPTURE = 2000
    IMAGE_STOP_CAPTURE = 2001
    VIDEO_START_CAPTURE = 2500
    VIDEO_STOP_CAPTURE = 2501
    DO_VTOL_TRANSITION = 3000


class MavFrame(IntEnum):
    """MAV_FRAME values (MAVLink common.xml); 13–19 are reserved."""

    GLOBAL = 0
    LOCAL_NED = 1
    MISSION = 2
    GLOBAL_RELATIVE_ALT = 3
    LOCAL_ENU = 4
    GLOBAL_INT = 5
    GLOBAL_RELATIVE_ALT_INT = 6
    LOCAL_OFFSET_NED = 7
    BODY_NED = 8
    BODY_OFFSET_NED = 9
    GLOBAL_TERRAIN_ALT = 10
    GLOBAL_TERRAIN_ALT_INT = 11
    BODY_FRD = 12
    LOCAL_FRD = 20
    LOCAL_FLU = 21


AMSL_FRAMES = frozenset({MavFrame.GLOBAL, MavFrame.GLOBAL_INT})
"""Latitude, longitude, altitude above mean sea level. The files hold degrees even for the _INT frames
(the 1e7 scaling is a detail of MISSION_ITEM_INT on the wire)."""

RELATIVE_FRAMES = frozenset({MavFrame.GLOBAL_RELATIVE_ALT, MavFrame.GLOBAL_RELATIVE_ALT_INT})
"""Latitude, longitude, altitude above home."""

GLOBAL_FRAMES = AMSL_FRAMES | RELATIVE_FRAMES

POSITION_COMMANDS = frozenset(
    {
        MavCmd.NAV_WAYPOINT,
        MavCmd.NAV_SPLINE_WAYPOINT,
        MavCmd.NAV_LOITER_TIME,
        MavCmd.NAV_LAND,
        MavCmd.NAV_TAKEOFF,
    }
)
"""Commands whose params 5–7 this module reads as a position."""

WAYPOINT_COMMANDS = frozenset({MavCmd.NAV_WAYPOINT, MavCmd.NAV_SPLINE_WAYPOINT, MavCmd.NAV_LOITER_TIME})
"""The commands a list may start with when the vehicle takes off by itself (``takeoff_alt_m``)."""

FLOWN_COMMANDS = POSITION_COMMANDS | {
    MavCmd.NAV_RETURN_TO_LAUNCH,
    MavCmd.DO_JUMP,
    MavCmd.DO_CHANGE_SPEED,
}
"""Every command :func:`translate` flies; any other item is a warning (an error when strict)."""

SPEED_TYPE_AIRSPEED = 0
SPEED_TYPE_GROUNDSPEED = 1
SPEED_NO_CHANGE = -1.0
"""DO_CHANGE_SPEED param 2: keep the current speed."""
SPEED_DEFAULT = -2.0
"""DO_CHANGE_SPEED param 2: back to the mission's default speed."""

QGC_HOVER_SPEED_MPS = 5.0
"""QGroundControl's default ``hoverSpeed`` (its plan-file documentation); WPL files hold no speed."""

MAX_EXECUTED_ITEMS = 10_000
"""DO_JUMP loops are expanded; a mission that runs more items than this is refused as absurd."""

SAME_POINT_M = 1e-3
"""Successive items closer than this are one waypoint (a hold at the current position, say)."""

TAKEOFF_OFFSET_M = 1.0
"""A NAV_TAKEOFF position further than this from home is reported: the takeoff climbs above home."""


class ItemParamError(MissionError):
    """A mission item whose param ``param`` (1-7; 5-7 are x, y, z) breaks a rule."""

    def __init__(self, source: str, rule: str, item: str | None, param: int) -> None:
        super().__init__(source, rule, item)
        self.param = param


class ItemFrameError(MissionError):
    """A mission item in a frame that is not defined or cannot place its command."""


@dataclass(frozen=True)
class MissionItem:
    """One MISSION_ITEM as a file holds it; ``params`` are the 7 values, NaN where the file has null."""

    label: str
    command: int
    frame: int
    params: tuple[float, ...]
    jump_id: int
    complex_type: str = ""


@dataclass(frozen=True)
class MissionSource:
    """What a reader hands :func:`translate`: the items, the home and the mission-wide defaults."""

    items: tuple[MissionItem, ...]
    home: Home | None
    source: str
    name: str
    speed_mps: float = QGC_HOVER_SPEED_MPS
    home_where: str = "home"
    takeoff_alt_m: float | None = None
    """None: the list must start with a NAV_TAKEOFF. A height (m): a list whose first navigation
    item is a waypoint takes off first, vertically above home, to this height or the item's
    altitude if higher (PX4's mission rule for a vehicle on the ground)."""


@dataclass(frozen=True)
class ImportedMission:
    """A validated mission and the items of its file that smoothflight does not fly."""

    mission: Mission
    warnings: tuple[str, ...] = ()
    waypoint_items: tuple[tuple[int, ...], ...] = ()
    """Per waypoint of ``mission``, the indices into the source's items of the navigation items
    that put it there (a waypoint merges the items at one place; empty for the points the
    translation adds: the ground start, a mid-leg point, the point above a landing). Empty when
    the mission was not translated from items."""


def command_name(command: int) -> str:
    """'NAV_LOITER_UNLIM (17)' for a known id, 'command 31010' for any other."""
    try:
        return f"{MavCmd(command).name} ({command})"
    except ValueError:
        return f"command {command}"


def frame_name(frame: int) -> str:
    try:
        return f"{MavFrame(frame).name} ({frame})"
    except ValueError:
        return f"frame {frame}"


def check_frame(frame: int, source: str, where: str) -> None:
    """Refuse a frame number MAVLink does not define (reserved ones included)."""
    if frame not in MavFrame._value2member_map_:
        raise ItemFrameError(source, f"unknown frame {frame} (MAV_FRAME defines 0-12, 20, 21)", where)


@dataclass
class _Point:
    x: float
    y: float
    alt: float
    v: float
    hover: float
    label: str
    items: tuple[int, ...] = ()


@dataclass
class _Track:
    """The waypoints flown so far; merges and pass-through points keep §5's rules."""

    points: list[_Point] = field(default_factory=list)

    @property
    def current(self) -> _Point | None:
        return self.points[-1] if self.points else None

    def takeoff(self, alt: float, label: str, items: tuple[int, ...]) -> None:
        self.points = [
            _Point(0.0, 0.0, 0.0, 0.0, 0.0, f"{label} (ground start)"),
            _Point(0.0, 0.0, alt, 0.0, 0.0, f"{label} (top of takeoff)", items),
        ]

    def add(
        self,
        x: float,
        y: float,
        alt: float,
        v: float,
        hover: float,
        label: str,
        speed: float,
        items: tuple[int, ...] = (),
    ) -> None:
        """Fly to (x, y, alt) with speed v (0 = stop there for ``hover`` seconds); ``items`` are
        the indices of the items this point comes from."""
        last = self.points[-1]
        if math.dist((last.x, last.y, last.alt), (x, y, alt)) < SAME_POINT_M:
            if v == 0.0 or last.v == 0.0:
                last.v, last.hover = 0.0, last.hover + hover
            else:
                last.v = v
            last.label = f"{last.label} + {label}"
            last.items += items
        else:
            self.points.append(_Point(x, y, alt, v, hover, label, items))
        self._pass_between_stops(speed)

    def land(self, x: float, y: float, label: str, speed: float, items: tuple[int, ...]) -> None:
        """Fly at the current altitude to above (x, y), stop, and descend to the ground; the
        touchdown is the point of the landing item."""
        self.add(x, y, self.points[-1].alt, 0.0, 0.0, label, speed)
        above = self.points[-1]
        self.points.append(_Point(above.x, above.y, 0.0, 0.0, 0.0, f"{label} (touchdown)", items))

    def _pass_between_stops(self, speed: float) -> None:
        # §5: two successive flight waypoints cannot both have zero speed; the vehicle still flies
        # from one stop to the next, so the leg gets a pass-through point at the current speed.
        if len(self.points) < 3:
            return
        before, last = self.points[-2], self.points[-1]
        if before.v == 0.0 and last.v == 0.0:
            middle = _Point(
                (before.x + last.x) / 2,
                (before.y + last.y) / 2,
                (before.alt + last.alt) / 2,
                speed,
                0.0,
                f"{last.label} (mid-leg)",
            )
            self.points.insert(len(self.points) - 1, middle)


def _finite(value: float) -> float:
    return 0.0 if math.isnan(value) else value


def _position(
    item: MissionItem, current: _Point | None, home: Home | None, src: MissionSource
) -> tuple[float, float, float]:
    """(x, y, alt) of a positional item; lat = lon = 0 and alt = 0 mean 'where the vehicle is'
    in the global frames, as ArduCopter's loc_from_cmd reads them."""
    p5, p6, p7 = item.params[4:7]
    frame = item.frame
    if frame in GLOBAL_FRAMES:
        if home is None:
            raise MissionError(
                src.source, f"{frame_name(frame)} is geodetic but the file has no home position", item.label
            )
        lat, lon = _finite(p5), _finite(p6)
        if not -90.0 <= lat <= 90.0:
            raise ItemParamError(src.source, f"latitude {lat} / longitude {lon} out of range", item.label, 5)
        if not -180.0 <= lon <= 180.0:
            raise ItemParamError(src.source, f"latitude {lat} / longitude {lon} out of range", item.label, 6)
        if lat == 0.0 and lon == 0.0:
            x, y = (current.x, current.y) if current is not None else (0.0, 0.0)
        else:
            x, y, _ = cast("tuple[float, ...]", geodesy.to_local(home, lat, lon, home.alt_amsl_m))
            x, y = local_metres(float(x)), local_metres(float(y))
        alt = _finite(p7)
        if alt == 0.0 and current is not None:
            alt = current.alt
        elif frame in AMSL_FRAMES:
            alt -= home.alt_amsl_m
        return float(x), float(y), alt
    if frame in (MavFrame.LOCAL_NED, MavFrame.LOCAL_ENU):
        for number, value in zip((5, 6, 7), (p5, p6, p7), strict=True):
            if math.isnan(value):
                raise ItemParamError(
                    src.source, f"param {number} must be a number in a local frame", item.label, number
                )
        if frame == MavFrame.LOCAL_NED:
            return p5, p6, -p7
        return p6, p5, p7
    if frame in (MavFrame.GLOBAL_TERRAIN_ALT, MavFrame.GLOBAL_TERRAIN_ALT_INT):
        raise ItemFrameError(
            src.source,
            f"{frame_name(frame)}: altitude above terrain needs a terrain model; not supported",
            item.label,
        )
    raise ItemFrameError(
        src.source, f"{frame_name(frame)} cannot place {command_name(item.command)}", item.label
    )


def _hold(item: MissionItem, src: MissionSource) -> float:
    hold = _finite(item.params[0])
    if hold < 0.0:
        raise ItemParamError(
            src.source, f"hold time (param 1) must not be negative, got {hold}", item.label, 1
        )
    return hold


def _jump_target(item: MissionItem, targets: dict[int, int], src: MissionSource) -> tuple[int, int]:
    target, repeat = item.params[0], item.params[1]
    if math.isnan(target) or target != int(target) or int(target) not in targets:
        raise ItemParamError(
            src.source, f"DO_JUMP target {target} is not an item of this mission", item.label, 1
        )
    if math.isnan(repeat) or repeat != int(repeat):
        raise ItemParamError(
            src.source, f"DO_JUMP repeat count must be a whole number, got {repeat}", item.label, 2
        )
    if repeat < 0:
        raise ItemParamError(
            src.source,
            f"DO_JUMP repeat {int(repeat)} repeats forever: a finite plan cannot fly it",
            item.label,
            2,
        )
    return targets[int(target)], int(repeat)


def _new_speed(item: MissionItem, speed: float, src: MissionSource) -> float | None:
    """The speed after a DO_CHANGE_SPEED, or None if it sets a climb/descent speed (not flown)."""
    kind, value = _finite(item.params[0]), item.params[1]
    if kind not in (SPEED_TYPE_AIRSPEED, SPEED_TYPE_GROUNDSPEED):
        return None
    if math.isnan(value) or value == SPEED_NO_CHANGE:
        return speed
    if value == SPEED_DEFAULT:
        return src.speed_mps
    if value <= 0.0:
        raise ItemParamError(
            src.source, f"DO_CHANGE_SPEED speed (param 2) must be positive, got {value}", item.label, 2
        )
    return value


def translate(src: MissionSource, strict: bool = False) -> ImportedMission:
    """Fly the item list as an autopilot would and return the validated mission (§5).

    DO_JUMP loops are expanded with their repeat counts (each jump keeps its own counter for the
    whole mission, as ArduPilot and PX4 do); items smoothflight does not fly become warnings, or
    the first of them an error when ``strict``.
    """
    items = src.items
    targets = {item.jump_id: index for index, item in enumerate(items)}
    track = _Track()
    speed = src.speed_mps
    jumps_done: dict[int, int] = {}
    passes = [0] * len(items)
    unflown: dict[int, str] = {}
    landed = False
    executed = 0
    index = 0
    last_jump: MissionItem | None = None
    while index < len(items):
        item = items[index]
        executed += 1
        if executed > MAX_EXECUTED_ITEMS:
            culprit = last_jump.label if last_jump else item.label
            raise MissionError(
                src.source,
                f"DO_JUMP expansion runs past {MAX_EXECUTED_ITEMS} mission items; refusing an absurd mission",
                culprit,
            )
        passes[index] += 1
        label = item.label if passes[index] == 1 else f"{item.label} pass {passes[index]}"
        command = item.command
        if item.complex_type:
            unflown.setdefault(index, f"{item.label}: ComplexItem '{item.complex_type}' is not flown")
        elif landed:
            unflown.setdefault(
                index, f"{item.label}: {command_name(command)} comes after the landing: not flown"
            )
        elif command == MavCmd.DO_JUMP:
            target, repeat = _jump_target(item, targets, src)
            done = jumps_done.get(index, 0)
            if done < repeat:
                jumps_done[index] = done + 1
                last_jump = item
                index = target
                continue
        elif command == MavCmd.DO_CHANGE_SPEED:
            changed = _new_speed(item, speed, src)
            if changed is None:
                unflown.setdefault(
                    index, f"{item.label}: climb/descent speed of DO_CHANGE_SPEED is not flown"
                )
            else:
                speed = changed
        elif command == MavCmd.NAV_TAKEOFF and track.current is None:
            warning = _takeoff(item, track, src, label, index)
            if warning:
                unflown.setdefault(index, warning)
        elif command in POSITION_COMMANDS or command == MavCmd.NAV_RETURN_TO_LAUNCH:
            if track.current is None and src.takeoff_alt_m is not None and command in WAYPOINT_COMMANDS:
                unflown.setdefault(-1, _implicit_takeoff(item, track, src))
            if track.current is None:
                raise MissionError(
                    src.source,
                    f"{command_name(command)} before any NAV_TAKEOFF: the mission must take off first",
                    item.label,
                )
            if command == MavCmd.NAV_TAKEOFF:
                unflown.setdefault(index, f"{item.label}: a second NAV_TAKEOFF while flying is not flown")
            else:
                landed = _fly(item, track, speed, src, label, index)
        else:
            unflown.setdefault(index, f"{item.label}: {command_name(command)} is not flown")
        index += 1
    warnings = tuple(unflown[key] for key in sorted(unflown))
    notes = warnings[1:] if -1 in unflown else warnings
    if strict and notes:
        raise MissionError(src.source, f"{notes[0]} (strict: every item must be flown)")
    if track.current is None:
        raise MissionError(src.source, "the mission has no NAV_TAKEOFF: nothing to fly")
    points = track.points
    waypoints = [Waypoint(p.x, p.y, p.alt, p.v, p.hover) for p in points]
    mission = make_mission(
        src.name, waypoints, home=src.home, source=src.source, labels=[p.label for p in points]
    )
    return ImportedMission(mission, warnings, tuple(p.items for p in points))


def _implicit_takeoff(item: MissionItem, track: _Track, src: MissionSource) -> str:
    """The vertical takeoff above home of a list that starts with a waypoint (``takeoff_alt_m``)."""
    minimum = cast("float", src.takeoff_alt_m)
    _, _, alt = _position(item, None, src.home, src)
    top = max(minimum, alt)
    track.takeoff(top, "takeoff", ())
    return f"no NAV_TAKEOFF: takes off to {top:g} m above home first (at least {minimum:g} m)"


def _takeoff(item: MissionItem, track: _Track, src: MissionSource, label: str, index: int) -> str:
    """Ground start at home and the top of the vertical takeoff; returns a warning or ''."""
    x, y, alt = _position(item, None, src.home, src)
    if alt <= 0.0:
        raise ItemParamError(
            src.source, f"takeoff altitude must be above home, got {alt} m", item.label, 7
        )
    track.takeoff(alt, label, (index,))
    offset = math.hypot(x, y)
    if offset > TAKEOFF_OFFSET_M:
        return (
            f"{item.label}: NAV_TAKEOFF position is {offset:.1f} m from home; the climb is flown above home"
        )
    return ""


def _fly(
    item: MissionItem, track: _Track, speed: float, src: MissionSource, label: str, index: int
) -> bool:
    """One navigation item (``items[index]``) after the takeoff; True when it ends the flight on
    the ground."""
    current = track.points[-1]
    command = item.command
    if command == MavCmd.NAV_RETURN_TO_LAUNCH:
        track.land(0.0, 0.0, label, speed, (index,))
        return True
    x, y, alt = _position(item, current, src.home, src)
    if command == MavCmd.NAV_LAND:
        track.land(x, y, label, speed, (index,))
        return True
    if command == MavCmd.NAV_LOITER_TIME:
        track.add(x, y, alt, 0.0, _hold(item, src), label, speed, (index,))
        return False
    hold = _hold(item, src)
    if command == MavCmd.NAV_SPLINE_WAYPOINT:
        label = f"{label} (spline)"
    if hold > 0.0:
        track.add(x, y, alt, 0.0, hold, label, speed, (index,))
    else:
        track.add(x, y, alt, speed, 0.0, label, speed, (index,))
    return False


@dataclass(frozen=True)
class ExportItem:
    """One MISSION_ITEM to write: params hold NaN where QGroundControl writes null (default yaw)."""

    command: int
    frame: int
    params: tuple[float, ...]


GEODETIC_RESOLUTION_M = 1e-6
"""Local coordinates read from latitude and longitude are rounded to the micrometre: a float64
degree resolves 1e-9 m and the geodesy's round trip errs by about that, so the digits below it
are noise (a waypoint written at y = 0 read back as -1.5e-11 m), and no mission means them."""


def local_metres(value: float) -> float:
    """``value`` (m) rounded to GEODETIC_RESOLUTION_M, with no negative zero."""
    return round(value, 6) + 0.0


def _at(
    home: Home, point: Waypoint, previous: Waypoint, source: str, item: str
) -> tuple[float, float, float]:
    lat, lon, _ = geodesy.to_geodetic(home, point.x, point.y, 0.0)
    if lat == 0.0 and lon == 0.0 and (point.x, point.y) != (previous.x, previous.y):
        raise MissionError(source, "sits at lat = lon = 0, which the autopilots read as 'stay here'", item)
    return float(lat), float(lon), point.alt


def _nav(command: MavCmd, param1: float, position: tuple[float, float, float]) -> ExportItem:
    lat, lon, alt = position
    return ExportItem(command, MavFrame.GLOBAL_RELATIVE_ALT, (param1, 0.0, 0.0, math.nan, lat, lon, alt))


def cruise_speed(mission: Mission) -> float:
    """The speed a writer declares as the mission default: the first non-zero waypoint speed."""
    return next((w.v for w in mission.waypoints if w.v > 0.0), QGC_HOVER_SPEED_MPS)


def export_home(mission: Mission, home: Home) -> Home:
    """The home the exported file declares: the ground start, since the autopilots take off from home."""
    start = mission.waypoints[0]
    if (start.x, start.y) == (0.0, 0.0):
        return home
    lat, lon, alt = geodesy.to_geodetic(home, start.x, start.y, 0.0)
    return Home(float(lat), float(lon), float(alt))


def mission_items(mission: Mission, home: Home, speed_mps: float) -> tuple[ExportItem, ...]:
    """The MISSION_ITEM list that :func:`translate` reads back as ``mission``, about ``home``, for a
    reader whose default speed is ``speed_mps``.

    NAV_TAKEOFF (plus NAV_LOITER_TIME for a hover at its top), then per waypoint: a speed change
    becomes DO_CHANGE_SPEED + NAV_WAYPOINT, a hover NAV_WAYPOINT with its hold time (NAV_LOITER_TIME
    0 for a stop without hold), and a final ground waypoint NAV_LAND.
    """
    source = mission.source
    start = mission.waypoints[0]
    shifted = [Waypoint(w.x - start.x, w.y - start.y, w.alt, w.v, w.hover) for w in mission.waypoints]
    origin = export_home(mission, home)
    top = shifted[1]
    items = [_nav(MavCmd.NAV_TAKEOFF, 0.0, (origin.lat_deg, origin.lon_deg, top.alt))]
    if top.hover > 0.0:
        items.append(_nav(MavCmd.NAV_LOITER_TIME, top.hover, (origin.lat_deg, origin.lon_deg, top.alt)))
    speed = speed_mps
    last = len(shifted) - 1
    for index in range(2, len(shifted)):
        point = shifted[index]
        position = _at(origin, point, shifted[index - 1], source, mission.label(index))
        if index == last and mission.lands:
            items.append(_nav(MavCmd.NAV_LAND, 0.0, (position[0], position[1], 0.0)))
        elif point.v > 0.0:
            if point.v != speed:
                speed = point.v
                items.append(
                    ExportItem(
                        MavCmd.DO_CHANGE_SPEED,
                        MavFrame.MISSION,
                        (SPEED_TYPE_GROUNDSPEED, speed, SPEED_NO_CHANGE, 0.0, 0.0, 0.0, 0.0),
                    )
                )
            items.append(_nav(MavCmd.NAV_WAYPOINT, 0.0, position))
        elif point.hover > 0.0:
            items.append(_nav(MavCmd.NAV_WAYPOINT, point.hover, position))
        else:
            items.append(_nav(MavCmd.NAV_LOITER_TIME, 0.0, position))
    return tuple(items)


def params_tuple(values: Sequence[float | None]) -> tuple[float, ...]:
    """Seven params with None (JSON null) as NaN."""
    return tuple(math.nan if value is None else float(value) for value in values)
