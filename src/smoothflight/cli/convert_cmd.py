"""``smoothflight convert MISSION OUT``: any mission format to any other (by OUT's extension)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys

from smoothflight.atomic import require_folder
from smoothflight.errors import MissionError
from smoothflight.formats import import_mission
from smoothflight.formats.writers import FORMAT_BY_SUFFIX, format_of, write_mission
from smoothflight.mission import Home


def parse_home(text: str) -> Home:
    """``LAT,LON[,ALT]`` in degrees and metres above mean sea level."""
    parts = [part.strip() for part in text.split(",")]
    if len(parts) not in (2, 3):
        raise MissionError("--home", f"must be LAT,LON,ALT (degrees, metres AMSL), got {text!r}")
    try:
        values = [float(part) for part in parts]
    except ValueError:
        raise MissionError("--home", f"must be LAT,LON,ALT numbers, got {text!r}") from None
    if not all(math.isfinite(value) for value in values):
        raise MissionError("--home", f"must be finite numbers, got {text!r}")
    lat, lon = values[0], values[1]
    if not -90.0 <= lat <= 90.0 or not -180.0 <= lon <= 180.0:
        raise MissionError("--home", f"latitude {lat} / longitude {lon} out of range")
    return Home(lat, lon, values[2] if len(values) == 3 else 0.0)


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "convert",
        help="convert a mission between YAML, JSON, CSV, QGroundControl .plan and QGC WPL 110",
        description="Output format by OUT's extension: " + ", ".join(FORMAT_BY_SUFFIX) + ".",
    )
    parser.add_argument("mission", metavar="MISSION", help="mission file (format chosen by content)")
    parser.add_argument("out", metavar="OUT", help="output file")
    parser.add_argument(
        "--strict", action="store_true", help="refuse a file with items smoothflight does not fly"
    )
    parser.add_argument(
        "--home",
        metavar="LAT,LON,ALT",
        help="place the mission's local frame here (degrees, metres AMSL; write --home=LAT,... when LAT is"
        " negative), replacing any home it has",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    format_of(args.out)
    require_folder(args.out)
    home = parse_home(args.home) if args.home is not None else None
    imported = import_mission(args.mission, strict=args.strict)
    for warning in imported.warnings:
        print(f"smoothflight convert: warning: {args.mission}: {warning}", file=sys.stderr)
    mission = imported.mission
    if home is not None:
        mission = dataclasses.replace(mission, home=home)
    for note in write_mission(args.out, mission):
        print(f"smoothflight convert: note: {args.out}: {note}", file=sys.stderr)
    print(f"wrote {args.out} ({len(mission.waypoints)} waypoints, {format_of(args.out)})")
    return 0
