"""YAML and JSON missions (README schema). Duplicate keys are refused in both."""

from __future__ import annotations

import json

from smoothflight.errors import MissionError
from smoothflight.mission import Mission, mission_from_mapping
from smoothflight.user_files import parse_strict_yaml

MAX_YAML_CHARS = 1 << 20
"""A YAML mission is limited to 1 Mi characters (about 30,000 flow-style waypoints): PyYAML builds
the document in Python, 6.5 s for 1 MiB measured on a loaded 2-core machine (docs/robustness.md).
Larger missions are written as JSON or CSV, which parse in C."""


def parse_yaml(text: str, source: str, default_name: str) -> Mission:
    """Parse YAML text into a validated mission."""
    if len(text) > MAX_YAML_CHARS:
        raise MissionError(
            source, f"a YAML mission is limited to {MAX_YAML_CHARS} characters, this one has {len(text)}"
            " (write large missions as JSON or CSV)"
        )
    data = parse_strict_yaml(text, source, MissionError)
    return mission_from_mapping(data, source, default_name)


def _integer(text: str) -> int | float:
    """An integer literal; one longer than Python converts (4300 digits) is read as the float it
    overflows to, so that the number checks refuse it naming its key and item."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def _refuse_duplicates(pairs: list[tuple[str, object]]) -> dict:
    mapping: dict = {}
    for key, value in pairs:
        if key in mapping:
            raise ValueError(f"duplicate key {key!r}")
        mapping[key] = value
    return mapping


def load_json(text: str, source: str) -> object:
    """The JSON document with duplicate keys refused. NaN and Infinity literals, which JSON does
    not have, stay floats so that validation refuses them naming the key and the item."""
    try:
        return json.loads(text, object_pairs_hook=_refuse_duplicates, parse_int=_integer)
    except json.JSONDecodeError as error:
        raise MissionError(source, f"not valid JSON: {error.msg}", f"line {error.lineno}") from None
    except ValueError as error:
        raise MissionError(source, f"not valid JSON: {error}") from None
    except RecursionError:
        raise MissionError(source, "not valid JSON: nested too deeply") from None


def parse_json(text: str, source: str, default_name: str) -> Mission:
    """Parse JSON text into a validated mission (:func:`load_json`)."""
    return mission_from_mapping(load_json(text, source), source, default_name)
