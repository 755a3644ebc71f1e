"""Mission writers for every format the loader reads; the format follows the output's extension.

Every file goes through :mod:`smoothflight.atomic`, so a failed write leaves no file behind. A
conversion whose file would not load back as the same plan is refused, naming what the format
cannot carry (CSV, ``.plan`` and WPL files hold no name and no settings); the writers return notes
on what changes without changing the plan (a CSV keeps no home), which ``smoothflight convert``
prints on stderr.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import yaml

from smoothflight.atomic import atomic_write_text
from smoothflight.errors import MissionError
from smoothflight.formats import qgc_plan, wpl
from smoothflight.mission import SETTING_KEYS, WAYPOINT_KEYS, Home, Mission, Settings

FORMAT_BY_SUFFIX = {
    ".yaml": "yaml",
    ".yml": "yaml",
    ".json": "json",
    ".csv": "csv",
    ".plan": "plan",
    ".waypoints": "wpl",
    ".txt": "wpl",
}
"""Output extension → format. ``.waypoints`` is Mission Planner's name for WPL files."""

GEODETIC_FORMATS = frozenset({"plan", "wpl"})


def format_of(path: str | Path) -> str:
    """The format ``path``'s extension names; refuses any other extension."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMAT_BY_SUFFIX:
        known = ", ".join(FORMAT_BY_SUFFIX)
        raise MissionError(str(path), f"unknown output extension {suffix or '(none)'!r} (known: {known})")
    return FORMAT_BY_SUFFIX[suffix]


def mission_mapping(mission: Mission) -> dict:
    """The README schema mapping of ``mission`` (what the YAML/JSON readers take)."""
    data: dict = {"name": mission.name}
    if mission.home is not None:
        home = mission.home
        data["home"] = {"lat": home.lat_deg, "lon": home.lon_deg, "alt": home.alt_amsl_m}
    for key, field_name in SETTING_KEYS.items():
        data[key] = getattr(mission.settings, field_name)
    data["waypoints"] = [{key: getattr(point, key) for key in WAYPOINT_KEYS} for point in mission.waypoints]
    return data


def yaml_text(mission: Mission) -> str:
    return yaml.safe_dump(mission_mapping(mission), sort_keys=False, default_flow_style=None)


def json_text(mission: Mission) -> str:
    return json.dumps(mission_mapping(mission), indent=2) + "\n"


def csv_text(mission: Mission) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(WAYPOINT_KEYS)
    for point in mission.waypoints:
        writer.writerow([repr(float(getattr(point, key))) for key in WAYPOINT_KEYS])
    return buffer.getvalue()


NAMED_BY_FILE = frozenset({"csv", "plan", "wpl"})
"""Formats with no name and no settings: a mission read from them is named after the file and
flies the default settings."""


def check_kept(mission: Mission, path: Path, kind: str) -> None:
    """Refuse a conversion whose file would not load back as ``mission``'s plan: a name or a
    setting the format cannot carry is named, with the format that carries it."""
    if kind not in NAMED_BY_FILE:
        return
    if mission.name != path.stem:
        raise MissionError(
            str(path),
            f"a {kind} file is named after the file, so the name {mission.name!r} would be lost "
            f"(write it to {mission.name}{path.suffix}, or to .yaml or .json)",
        )
    defaults = Settings()
    for key, field_name in SETTING_KEYS.items():
        value, default = getattr(mission.settings, field_name), getattr(defaults, field_name)
        if value != default:
            raise MissionError(
                str(path),
                f"a {kind} file cannot carry '{key}' {value:g}: it would load with the default {default:g}"
                " (write .yaml or .json, which carry every setting)",
            )


def _notes(mission: Mission, path: Path, kind: str) -> tuple[str, ...]:
    """What the file keeps differently without changing the plan: the home (no part of the plan)."""
    notes = []
    if kind == "csv" and mission.home is not None:
        notes.append("the geodetic home is not kept by csv files")
    start = mission.waypoints[0]
    if kind in GEODETIC_FORMATS and (start.x, start.y) != (0.0, 0.0):
        notes.append(
            f"the home written is the ground start ({start.x} m N, {start.y} m E of the local origin):"
            " the autopilots take off from home"
        )
    return tuple(notes)


def write_mission(path: str | Path, mission: Mission) -> tuple[str, ...]:
    """Write ``mission`` to ``path`` in the format of its extension; returns what it could not keep.

    The geodetic formats (``.plan``, WPL) need the mission's home; a mission without one is refused
    (``smoothflight convert --home`` gives it one).
    """
    target = Path(path)
    kind = format_of(target)
    check_kept(mission, target, kind)
    if kind in GEODETIC_FORMATS:
        home: Home | None = mission.home
        if home is None:
            raise MissionError(
                str(target),
                f"a {kind} file is geodetic and the mission has no home"
                " (give one: convert --home LAT,LON,ALT)",
            )
        text = qgc_plan.dumps(mission, home) if kind == "plan" else wpl.dumps(mission, home)
    elif kind == "yaml":
        text = yaml_text(mission)
    elif kind == "json":
        text = json_text(mission)
    else:
        text = csv_text(mission)
    atomic_write_text(target, text)
    return _notes(mission, target, kind)
