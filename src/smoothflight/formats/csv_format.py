"""CSV missions: header ``x,y,alt,v,hover``, one waypoint a row; the name is the file's stem."""

from __future__ import annotations

import csv
import io

from smoothflight.errors import MissionError
from smoothflight.formats.numbers import decimal
from smoothflight.mission import WAYPOINT_KEYS, Mission, Waypoint, make_mission

HEADER = ",".join(WAYPOINT_KEYS)


def looks_like_csv(stripped: str) -> bool:
    """True when the first line reads like the CSV header: it starts with the column ``x`` and
    has more columns (spaces around names allowed); :func:`parse` then checks it exactly."""
    first = stripped.splitlines()[0]
    names = [name.strip() for name in first.split(",")]
    return len(names) > 1 and names[0] == "x"


def parse(text: str, source: str, default_name: str) -> Mission:
    """Parse CSV text into a validated mission; messages name the 1-based waypoint and line."""
    reader = csv.reader(io.StringIO(text, newline=None))
    try:
        rows = [(reader.line_num, row) for row in reader]
    except csv.Error as error:
        raise MissionError(source, f"not valid CSV: {error}", f"line {reader.line_num}") from None
    rows = [(line_number, row) for line_number, row in rows if any(cell.strip() for cell in row)]
    header_line, first = rows[0]
    header = [name.strip() for name in first]
    if header != list(WAYPOINT_KEYS):
        got = ",".join(header)
        raise MissionError(
            source, f"the header must be exactly '{HEADER}', got '{got}'", f"line {header_line}"
        )
    waypoints: list[Waypoint] = []
    labels = []
    for line_number, row in rows[1:]:
        item = f"waypoint {len(waypoints) + 1} (line {line_number})"
        if len(row) != len(header):
            raise MissionError(source, f"needs {len(header)} fields, got {len(row)}", item)
        values = {
            key: decimal(cell.strip(), f"'{key}'", source, item)
            for key, cell in zip(header, row, strict=True)
        }
        waypoints.append(Waypoint(**values))
        labels.append(item)
    return make_mission(default_name, waypoints, source=source, labels=labels)
