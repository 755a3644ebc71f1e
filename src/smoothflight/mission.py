"""Missions (§5): the waypoint sequence X = {x_1 … x_(n+1)}, x_i = ⟨x_i, y_i, z_i, v_i⟩, with the
hover times T_h, and every rule a flyable mission must keep.

Positions are given as a user writes them (x north, y east, altitude up, metres); the NED ``z``
the rest of the system uses is ``-alt``. The first waypoint is the startup ground position; the
second sits straight above it and ends the vertical takeoff in a hover. A last waypoint on the
ground straight below a hover waypoint means "land here".
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from smoothflight import envelope
from smoothflight.errors import MissionError

V_EPSILON = 0.01
"""v_ε of §5 (m/s): speeds at or below it are zero, and zero speeds in time integrals become it."""

MAX_COORDINATE_M = 1.0e7
"""Largest |x|, |y| or alt (m). The local frame is a plane about its origin, meaningless beyond an Earth
radius (6.4e6 m); the bound also keeps every product in the spline algebra finite."""

WAYPOINT_KEYS = ("x", "y", "alt", "v", "hover")
REQUIRED_WAYPOINT_KEYS = ("x", "y", "alt", "v")


@dataclass(frozen=True)
class Settings:
    """Mission-level limits; every field has a unit in its name and a sensible default."""

    max_speed_mps: float = 10.0
    endurance_s: float = 1800.0
    reserve_s: float = 120.0
    takeoff_speed_mps: float = 1.0
    landing_speed_mps: float = 0.5
    max_lateral_accel_mps2: float = 2.0
    """a_lat of the tightest turn, R = v² / a_lat: a third of the 6 m/s² the autopilot's velocity
    loops may command (``smoothflight.envelope``), the rest kept for tracking; about an 11.5° bank."""
    descent_height_m: float = 1.0
    """The landing hands over from the landing segment (WP_land) to Descent at this height (§6.5)."""
    descent_speed_mps: float = 0.3
    """Descent's sink rate, held until touchdown is reported."""
    descent_ramp_mps2: float = 0.5
    """How fast Descent changes its sink rate from the landing segment's speed to ``descent_speed``."""


SETTING_KEYS = {
    "max_speed": "max_speed_mps",
    "endurance": "endurance_s",
    "reserve": "reserve_s",
    "takeoff_speed": "takeoff_speed_mps",
    "landing_speed": "landing_speed_mps",
    "max_lateral_accel": "max_lateral_accel_mps2",
    "descent_height": "descent_height_m",
    "descent_speed": "descent_speed_mps",
    "descent_ramp": "descent_ramp_mps2",
}
"""File key → ``Settings`` field. File keys carry no unit suffix; the README gives the units."""


@dataclass(frozen=True)
class Home:
    """Geodetic origin of the local frame (WGS-84 degrees, metres above mean sea level)."""

    lat_deg: float
    lon_deg: float
    alt_amsl_m: float = 0.0


@dataclass(frozen=True)
class Waypoint:
    """x_i = ⟨x_i, y_i, z_i, v_i⟩ and its hover time t_hi (§5)."""

    x: float
    y: float
    alt: float
    v: float
    hover: float = 0.0

    @property
    def z(self) -> float:
        """NED down coordinate (m)."""
        return -self.alt

    @property
    def position(self) -> tuple[float, float, float]:
        """NED position (x, y, z) in metres."""
        return (self.x, self.y, -self.alt)


@dataclass(frozen=True)
class Mission:
    """A validated mission. Build it with :func:`mission_from_mapping` or :func:`make_mission`."""

    name: str
    waypoints: tuple[Waypoint, ...]
    settings: Settings = field(default_factory=Settings)
    home: Home | None = None
    source: str = "<mission>"
    labels: tuple[str, ...] = ()

    @property
    def hover_times(self) -> tuple[float, ...]:
        """T_h = {t_h1 … t_h(n+1)} (§5)."""
        return tuple(w.hover for w in self.waypoints)

    @property
    def lands(self) -> bool:
        """True when the last waypoint is on the ground: the mission ends with a landing."""
        return len(self.waypoints) >= 3 and self.waypoints[-1].alt == 0.0

    def label(self, index: int) -> str:
        """How messages name waypoint ``index`` (0-based): its source item, or 'waypoint k'."""
        if self.labels:
            return self.labels[index]
        return f"waypoint {index + 1}"


_SHOWN = reprlib.Repr()
_SHOWN.maxlevel, _SHOWN.maxstring, _SHOWN.maxother = 2, 40, 40


def _shown(value: object) -> str:
    """A short repr for messages: a YAML alias bomb's full repr would never finish."""
    return _SHOWN.repr(value)


def _number(value: object, source: str, item: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise MissionError(source, f"'{key}' must be a number, got {_shown(value)}", item)
    try:
        number = float(value)
    except OverflowError:
        rule = f"'{key}' must be finite, got an integer too large for a float"
        raise MissionError(source, rule, item) from None
    if not math.isfinite(number):
        raise MissionError(source, f"'{key}' must be finite, got {value!r}", item)
    return number


def mission_from_mapping(data: object, source: str, default_name: str = "mission") -> Mission:
    """Build and validate a mission from the parsed YAML/JSON document (README schema)."""
    if not isinstance(data, Mapping):
        raise MissionError(source, "the document must be a mapping with a 'waypoints' list", "document")
    known = {"name", "waypoints", "home", *SETTING_KEYS}
    unknown = sorted(str(k) for k in data if k not in known)
    if unknown:
        rule = f"unknown key {unknown[0]!r} (known: {', '.join(sorted(known))})"
        raise MissionError(source, rule, "document")
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise MissionError(source, f"'name' must be a non-empty string, got {_shown(name)}", "name")
    raw_points = data.get("waypoints")
    if not isinstance(raw_points, list):
        raise MissionError(source, "'waypoints' must be a list of waypoint mappings", "waypoints")
    waypoints = []
    for index, raw in enumerate(raw_points):
        item = f"waypoint {index + 1}"
        if not isinstance(raw, Mapping):
            raise MissionError(source, f"must be a mapping with keys x, y, alt, v, got {_shown(raw)}", item)
        waypoints.append(waypoint_from_mapping(raw, source, item))
    settings = {
        field_name: _number(data[key], source, "settings", key)
        for key, field_name in SETTING_KEYS.items()
        if key in data
    }
    home = _home_from_mapping(data["home"], source) if "home" in data else None
    return make_mission(name, waypoints, Settings(**settings), home=home, source=source)


def waypoint_from_mapping(raw: Mapping, source: str, item: str) -> Waypoint:
    """One waypoint from a mapping with keys x, y, alt, v and optionally hover."""
    unknown = sorted(str(k) for k in raw if k not in WAYPOINT_KEYS)
    if unknown:
        raise MissionError(source, f"unknown key {unknown[0]!r} (known: x, y, alt, v, hover)", item)
    for key in REQUIRED_WAYPOINT_KEYS:
        if key not in raw:
            raise MissionError(source, f"missing '{key}'", item)
    values = {key: _number(raw[key], source, item, key) for key in WAYPOINT_KEYS if key in raw}
    return Waypoint(**values)


def _home_from_mapping(raw: object, source: str) -> Home:
    if not isinstance(raw, Mapping):
        raise MissionError(source, "'home' must be a mapping with keys lat, lon, alt", "home")
    unknown = sorted(str(k) for k in raw if k not in ("lat", "lon", "alt"))
    if unknown:
        raise MissionError(source, f"unknown key {unknown[0]!r} (known: lat, lon, alt)", "home")
    for key in ("lat", "lon"):
        if key not in raw:
            raise MissionError(source, f"missing '{key}'", "home")
    lat = _number(raw["lat"], source, "home", "lat")
    lon = _number(raw["lon"], source, "home", "lon")
    alt = _number(raw.get("alt", 0.0), source, "home", "alt")
    if not -90.0 <= lat <= 90.0:
        raise MissionError(source, f"'lat' must be within [-90, 90] degrees, got {lat}", "home")
    if not -180.0 <= lon <= 180.0:
        raise MissionError(source, f"'lon' must be within [-180, 180] degrees, got {lon}", "home")
    return Home(lat, lon, alt)


def make_mission(
    name: str,
    waypoints: Sequence[Waypoint],
    settings: Settings | None = None,
    *,
    home: Home | None = None,
    source: str = "<mission>",
    labels: Sequence[str] = (),
) -> Mission:
    """Validate and freeze a mission; raises :class:`MissionError` naming the first broken rule."""
    mission = Mission(
        name=name,
        waypoints=tuple(waypoints),
        settings=settings or Settings(),
        home=home,
        source=source,
        labels=tuple(labels),
    )
    validate(mission)
    return mission


def _validate_settings(settings: Settings, source: str) -> None:
    for key, field_name in SETTING_KEYS.items():
        value = getattr(settings, field_name)
        if not math.isfinite(value):
            raise MissionError(source, f"'{key}' must be finite, got {value}", "settings")
        if key in ("reserve", "descent_height"):
            if value < 0.0:
                raise MissionError(source, f"'{key}' must not be negative, got {value}", "settings")
        elif value <= 0.0:
            raise MissionError(source, f"'{key}' must be positive, got {value}", "settings")
    if settings.max_speed_mps > envelope.MAX_SPEED_MPS:
        raise MissionError(
            source,
            f"'max_speed' {settings.max_speed_mps} m/s is above the {envelope.MAX_SPEED_MPS:g} m/s the"
            " autopilot's gains are designed up to (the X-Cell's fastest level trim)",
            "settings",
        )
    if settings.reserve_s >= settings.endurance_s:
        raise MissionError(
            source,
            f"'reserve' ({settings.reserve_s} s) must be below 'endurance' ({settings.endurance_s} s)",
            "settings",
        )
    for key in ("takeoff_speed", "landing_speed", "descent_speed"):
        value = getattr(settings, SETTING_KEYS[key])
        if value > settings.max_speed_mps:
            raise MissionError(
                source,
                f"'{key}' {value} m/s is above 'max_speed' {settings.max_speed_mps} m/s",
                "settings",
            )


def validate(mission: Mission) -> None:
    """Check every rule of §5 and the project's own; the first broken one raises."""
    source, points, limits = mission.source, mission.waypoints, mission.settings
    _validate_settings(limits, source)
    if mission.labels and len(mission.labels) != len(points):
        raise ValueError("labels must name every waypoint")
    if len(points) < 2:
        raise MissionError(
            source,
            f"a flight needs at least 2 waypoints (ground start and top of takeoff), got {len(points)}",
            "waypoints",
        )
    for index, point in enumerate(points):
        item = mission.label(index)
        for key in WAYPOINT_KEYS:
            if not math.isfinite(getattr(point, key)):
                raise MissionError(source, f"'{key}' must be finite", item)
        for key in ("x", "y", "alt"):
            value = getattr(point, key)
            if abs(value) > MAX_COORDINATE_M:
                rule = f"'{key}' {value:g} m is beyond ±{MAX_COORDINATE_M:g} m of the local origin"
                raise MissionError(source, rule, item)
        if point.v < 0.0:
            raise MissionError(source, f"speed v must not be negative, got {point.v}", item)
        if point.hover < 0.0:
            raise MissionError(source, f"hover time must not be negative, got {point.hover}", item)
        if 0.0 < point.v <= V_EPSILON:
            # §5 treats speeds at or below v_ε as zero; the validation would pass such a waypoint as
            # moving while the plan and the FSM stop there, so it is refused, not reinterpreted.
            raise MissionError(
                source, f"speed v = {point.v} m/s is neither 0 (a stop) nor above v_ε = {V_EPSILON} m/s", item
            )
        if point.hover > 0.0 and point.v != 0.0:
            raise MissionError(
                source, f"a hover time needs speed v = 0, got v = {point.v} with hover {point.hover}", item
            )
        if point.v > limits.max_speed_mps:
            raise MissionError(
                source, f"speed {point.v} m/s is above the maximum {limits.max_speed_mps} m/s", item
            )
        if point.alt < 0.0:
            raise MissionError(source, f"altitude {point.alt} m is below the ground (alt 0)", item)
    _validate_takeoff(mission)
    _validate_flight(mission)
    _validate_range(mission)


def _validate_takeoff(mission: Mission) -> None:
    source, points = mission.source, mission.waypoints
    start, top = points[0], points[1]
    if start.alt != 0.0:
        raise MissionError(
            source, f"the first waypoint is the ground start and needs alt 0, got {start.alt}",
            mission.label(0),
        )
    if start.v != 0.0 or start.hover != 0.0:
        raise MissionError(source, "the ground start needs v 0 and no hover time", mission.label(0))
    if (top.x, top.y) != (start.x, start.y) or top.alt <= 0.0:
        raise MissionError(
            source,
            "the takeoff is vertical: the second waypoint must be straight above the first, alt > 0",
            mission.label(1),
        )
    if top.v != 0.0:
        raise MissionError(
            source, f"the takeoff ends in a hover: the second waypoint needs v 0, got {top.v}",
            mission.label(1),
        )


def _validate_flight(mission: Mission) -> None:
    source, points = mission.source, mission.waypoints
    last = len(points) - 1
    for index in range(2, len(points)):
        point, previous = points[index], points[index - 1]
        item = mission.label(index)
        if point.position == previous.position:
            fix = " (two stops in one place: merge them into one waypoint with `hover: T`)"
            rule = f"same position as {mission.label(index - 1)}: a segment needs length"
            raise MissionError(source, rule + (fix if point.v == 0.0 and previous.v == 0.0 else ""), item)
        if point.alt == 0.0:
            if index != last:
                raise MissionError(
                    source, "only the last waypoint may be on the ground (alt 0): it means land", item
                )
            if (point.x, point.y) != (previous.x, previous.y) or previous.v != 0.0:
                raise MissionError(
                    source,
                    "the landing is vertical: a ground waypoint must be straight below a hover waypoint",
                    item,
                )
            if point.v != 0.0 or point.hover != 0.0:
                raise MissionError(source, "the landing waypoint needs v 0 and no hover time", item)
            continue
        if point.v == 0.0 and previous.v == 0.0:
            raise MissionError(
                source,
                f"two successive zero-speed flight waypoints ({mission.label(index - 1)} and this one)"
                " are not allowed (§5): merge them into one waypoint with `hover: T`, or give one of them"
                " a speed",
                item,
            )


def _validate_range(mission: Mission) -> None:
    """§5 endurance as a bound no plan can beat: a segment is at least as long as its chord and no
    scheduled speed exceeds max_speed, so chords / max_speed plus the hovers underestimate the time."""
    source, points, limits = mission.source, mission.waypoints, mission.settings
    available = limits.endurance_s - limits.reserve_s
    elapsed = points[0].hover
    for index in range(1, len(points)):
        point = points[index]
        elapsed += math.dist(points[index - 1].position, point.position) / limits.max_speed_mps + point.hover
        if elapsed > available:
            raise MissionError(
                source,
                f"the endurance runs out here: straight legs at max_speed {limits.max_speed_mps:g} m/s"
                f" and the hovers already take {elapsed:.6g} s, more than endurance"
                f" {limits.endurance_s:g} s less reserve {limits.reserve_s:g} s",
                mission.label(index),
            )


def check_turns(mission: Mission) -> None:
    """Every leg leaves the vehicle room to turn (rule of this project, not of the paper).

    At a flight waypoint with speed v > v_ε the tightest turn has radius R = v² / a_lat
    (``max_lateral_accel``); an arc of radius R tangent to both legs starts R·tan(θ/2) before the
    waypoint and ends as far after it, θ being the angle between the legs. A leg gives all its
    length to a turn when its other end is a stop (v ≤ v_ε), else half: the turn at that end needs
    its share. A reversal at speed (θ = 180°) never fits.
    """
    source, points, limits = mission.source, mission.waypoints, mission.settings
    for index in range(2, len(points) - 1):
        before, point, after = points[index - 1], points[index], points[index + 1]
        if point.v <= V_EPSILON:
            continue
        incoming = [b - a for a, b in zip(before.position, point.position, strict=True)]
        outgoing = [b - a for a, b in zip(point.position, after.position, strict=True)]
        cross = math.hypot(
            incoming[1] * outgoing[2] - incoming[2] * outgoing[1],
            incoming[2] * outgoing[0] - incoming[0] * outgoing[2],
            incoming[0] * outgoing[1] - incoming[1] * outgoing[0],
        )
        dot = sum(a * b for a, b in zip(incoming, outgoing, strict=True))
        theta = math.atan2(cross, dot)
        radius = point.v**2 / limits.max_lateral_accel_mps2
        need = radius * math.tan(theta / 2.0)
        rooms = [
            math.hypot(*leg) * (1.0 if end.v <= V_EPSILON else 0.5)
            for leg, end in ((incoming, before), (outgoing, after))
        ]
        room = min(rooms)
        if need > room:
            raise MissionError(
                source,
                f"leg too short to turn: turning {math.degrees(theta):.1f}° at {point.v:g} m/s (radius"
                f" v²/max_lateral_accel = {radius:.3g} m) takes {need:.3g} m of each leg, a leg gives"
                f" {room:.3g} m",
                mission.label(index),
            )
