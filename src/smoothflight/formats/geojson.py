"""GeoJSON (RFC 7946) view of a mission: its waypoints, the smooth path and optionally the flown path.

Positions are WGS-84 ``[longitude, latitude]`` (RFC 7946 §3.1.1 order). The optional third
coordinate of RFC 7946 is a height above the ellipsoid, which a mission's AMSL altitudes are not,
so altitudes travel in properties instead: ``alt_m`` (above home) and ``alt_amsl_m`` on every point,
and per-vertex lists of both on each path.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import cast

import numpy as np

from smoothflight.atomic import atomic_write_text
from smoothflight.errors import MissionError
from smoothflight.formats import geodesy
from smoothflight.mission import Home, Mission


def _kind(mission: Mission, index: int) -> str:
    point = mission.waypoints[index]
    if index == 0:
        return "ground start"
    if index == len(mission.waypoints) - 1 and mission.lands:
        return "touchdown"
    return "hover" if point.v == 0.0 else "speed"


def _path_array(path_ned: object, name: str) -> np.ndarray:
    array = np.asarray(path_ned, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3 or len(array) < 2:
        raise ValueError(f"{name} must be an (N >= 2, 3) array of NED points, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} holds non-finite points")
    return array


def _line(mission: Mission, path_ned: np.ndarray, name: str) -> dict:
    home = cast(Home, mission.home)  # geojson_document refuses a mission without one
    lat, lon, alt_amsl = cast(
        "tuple[np.ndarray, ...]", geodesy.to_geodetic(home, path_ned[:, 0], path_ned[:, 1], -path_ned[:, 2])
    )
    return {
        "type": "Feature",
        "geometry": {
            "type": "LineString",
            "coordinates": [[float(a), float(b)] for a, b in zip(lon, lat, strict=True)],
        },
        "properties": {
            "name": name,
            "alt_m": [float(-z) for z in path_ned[:, 2]],
            "alt_amsl_m": [float(h) for h in alt_amsl],
        },
    }


def geojson_document(
    mission: Mission, planned_path_ned: object, flown_path_ned: object | None = None
) -> dict:
    """The FeatureCollection: one Point per waypoint, then the planned and (if given) flown paths."""
    home = mission.home
    if home is None:
        raise MissionError(mission.source, "GeoJSON needs a geodetic home: the mission has none")
    planned = _path_array(planned_path_ned, "planned_path_ned")
    features: list[dict] = []
    points = mission.waypoints
    lat, lon, alt_amsl = cast("tuple[np.ndarray, ...]", geodesy.to_geodetic(
        home,
        np.array([p.x for p in points]),
        np.array([p.y for p in points]),
        np.array([p.alt for p in points]),
    ))
    for index, point in enumerate(points):
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [float(lon[index]), float(lat[index])]},
                "properties": {
                    "name": mission.label(index),
                    "index": index,
                    "kind": _kind(mission, index),
                    "alt_m": point.alt,
                    "alt_amsl_m": float(alt_amsl[index]),
                    "v_mps": point.v,
                    "hover_s": point.hover,
                },
            }
        )
    features.append(_line(mission, planned, "planned path"))
    if flown_path_ned is not None:
        features.append(_line(mission, _path_array(flown_path_ned, "flown_path_ned"), "flown path"))
    return {"type": "FeatureCollection", "name": mission.name, "features": features}


def write_geojson(
    path: str | Path,
    mission: Mission,
    planned_path_ned: Sequence[Sequence[float]] | np.ndarray,
    flown_path_ned: Sequence[Sequence[float]] | np.ndarray | None = None,
) -> None:
    """Write the GeoJSON view of ``mission`` to ``path`` (atomically); NED paths in metres about home."""
    text = json.dumps(geojson_document(mission, planned_path_ned, flown_path_ned), allow_nan=False)
    atomic_write_text(path, text + "\n")
