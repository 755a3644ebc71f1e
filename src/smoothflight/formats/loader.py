"""Choose a reader by content and turn any file problem into a one-line ``MissionError``."""

from __future__ import annotations

from pathlib import Path

from smoothflight.errors import MissionError
from smoothflight.formats.mavlink import ImportedMission
from smoothflight.mission import Mission, check_turns
from smoothflight.user_files import read_user_text

MAX_FILE_BYTES = 16 * 1024 * 1024
"""Mission files are small; anything larger is refused before it is read whole."""


def read_text(path: str | Path) -> str:
    """The file's text as UTF-8 (a BOM is allowed), refusing missing, huge or undecodable files."""
    return read_user_text(path, MissionError, "mission file", MAX_FILE_BYTES)


def import_mission(path: str | Path, strict: bool = False) -> ImportedMission:
    """Read and validate the mission in ``path`` with the items it does not fly (QGC formats only).

    The reader is chosen by content: ``QGC WPL`` first line, a JSON object with ``"fileType"``
    (QGroundControl ``.plan``), the CSV header, other JSON, else YAML. With ``strict`` an item that
    is not flown is an error instead of a warning.
    """
    from smoothflight.formats import csv_format, document, qgc_plan, wpl

    source = str(path)
    text = read_text(path)
    stripped = text.lstrip()
    if not stripped:
        raise MissionError(source, "file is empty")
    default_name = Path(path).stem
    if wpl.looks_like_wpl(stripped):
        return wpl.parse(text, source, default_name, strict)
    if qgc_plan.looks_like_plan(stripped):
        return qgc_plan.parse(text, source, default_name, strict)
    if csv_format.looks_like_csv(stripped):
        return ImportedMission(csv_format.parse(text, source, default_name))
    if stripped.startswith(("{", "[")):
        return ImportedMission(document.parse_json(text, source, default_name))
    return ImportedMission(document.parse_yaml(text, source, default_name))


def load_mission(path: str | Path) -> Mission:
    """Read and validate the mission in ``path`` (YAML, JSON, CSV, ``.plan`` or WPL; by content) for
    flight: unlike a conversion it also needs room to turn at every leg (:func:`check_turns`)."""
    mission = import_mission(path).mission
    check_turns(mission)
    return mission
