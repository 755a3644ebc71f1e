"""``QGC WPL 110`` waypoint files (Mission Planner, QGroundControl's plain-text export).

The first line is ``QGC WPL 110``; each further line is one MISSION_ITEM of 12 tab-separated fields
``INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT/X LON/Y ALT/Z AUTOCONTINUE`` (MAVLink's file-format
page). Line 2 is the home position (index 0, frame 0, altitude AMSL); items are named by index and
line ("item 3 (line 5)"). Any run of spaces or tabs separates fields, as Mission Planner reads them.
"""

from __future__ import annotations

import math

from smoothflight.errors import MissionError
from smoothflight.formats import mavlink
from smoothflight.formats.numbers import decimal, is_whole
from smoothflight.mission import Home, Mission

HEADER = "QGC WPL 110"
FIELD_COUNT = 12


def looks_like_wpl(stripped: str) -> bool:
    return stripped.startswith("QGC WPL")


def _whole(text: str, name: str, source: str, where: str) -> int:
    try:
        if is_whole(text):
            return int(text)
    except ValueError:
        pass
    raise MissionError(source, f"{name} must be a whole number, got {text!r}", where)


def _fields(line: str, line_number: int, source: str) -> tuple[int, int, int, tuple[float, ...]]:
    where = f"line {line_number}"
    fields = line.split()
    if len(fields) != FIELD_COUNT:
        raise MissionError(source, f"needs {FIELD_COUNT} fields, got {len(fields)}", where)
    index = _whole(fields[0], "INDEX (field 1)", source, where)
    frame = _whole(fields[2], "COORD_FRAME (field 3)", source, where)
    command = _whole(fields[3], "COMMAND (field 4)", source, where)
    params = tuple(
        decimal(text, f"PARAM{number} (field {number + 4})", source, where)
        for number, text in enumerate(fields[4:11], start=1)
    )
    _whole(fields[1], "CURRENT_WP (field 2)", source, where)
    _whole(fields[11], "AUTOCONTINUE (field 12)", source, where)
    return index, frame, command, params


def parse(text: str, source: str, default_name: str, strict: bool = False) -> mavlink.ImportedMission:
    """Read a WPL file and translate it into a validated mission."""
    lines = text.splitlines()
    first = next((number for number, line in enumerate(lines) if line.strip()), 0)
    header = lines[first].strip() if lines else ""
    if header != HEADER:
        raise MissionError(source, f"the header must be '{HEADER}', got {header!r}", f"line {first + 1}")
    home: Home | None = None
    home_seen = False
    items: list[mavlink.MissionItem] = []
    for line_number, line in enumerate(lines[first + 1 :], start=first + 2):
        if not line.strip():
            continue
        index, frame, command, params = _fields(line, line_number, source)
        if not home_seen:
            if index != 0:
                raise MissionError(
                    source,
                    f"the first item must be the home position (index 0), got index {index}",
                    f"line {line_number}",
                )
            if frame != mavlink.MavFrame.GLOBAL:
                raise MissionError(
                    source,
                    f"the home position must be in frame 0 (global, AMSL), got frame {frame}",
                    f"line {line_number}",
                )
            lat, lon, alt = params[4:7]
            if not -90.0 <= lat <= 90.0 or not -180.0 <= lon <= 180.0:
                raise MissionError(
                    source, f"home latitude {lat} / longitude {lon} out of range", f"line {line_number}"
                )
            # Mission Planner writes 0, 0 when it knows no home: global items are then refused.
            home = None if (lat, lon) == (0.0, 0.0) else Home(lat, lon, alt)
            home_seen = True
            continue
        expected = len(items) + 1
        where = f"item {index} (line {line_number})"
        if index != expected:
            raise MissionError(
                source, f"INDEX {index} is out of sequence, expected {expected}", f"line {line_number}"
            )
        mavlink.check_frame(frame, source, where)
        items.append(mavlink.MissionItem(where, command, frame, params, index))
    if not home_seen:
        raise MissionError(
            source, "no home line (index 0) after the header: the file has no home", f"line {first + 2}"
        )
    src = mavlink.MissionSource(tuple(items), home, source, default_name, mavlink.QGC_HOVER_SPEED_MPS)
    return mavlink.translate(src, strict)


def _field(value: float) -> str:
    # Yaw "unchanged" (NaN, a .plan null) is 0 here: Mission Planner reads no NaN.
    return "0" if math.isnan(value) else repr(float(value))


def dumps(mission: Mission, home: Home) -> str:
    """The WPL text of ``mission`` placed at ``home``; speeds start from QGC's default hover speed."""
    origin = mavlink.export_home(mission, home)
    if (origin.lat_deg, origin.lon_deg) == (0.0, 0.0):
        raise MissionError(mission.source, "WPL reads a home at lat = lon = 0 as 'no home': cannot write it")
    rows = [f"0\t1\t0\t16\t0\t0\t0\t0\t{origin.lat_deg!r}\t{origin.lon_deg!r}\t{origin.alt_amsl_m!r}\t1"]
    items = mavlink.mission_items(mission, home, mavlink.QGC_HOVER_SPEED_MPS)
    for index, item in enumerate(items, start=1):
        fields = [str(index), "0", str(int(item.frame)), str(int(item.command))]
        fields += [_field(value) for value in item.params]
        fields.append("1")
        rows.append("\t".join(fields))
    return HEADER + "\n" + "\n".join(rows) + "\n"
