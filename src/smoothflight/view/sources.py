"""The files ``smoothflight view`` reads, by their suffix: smoothflight flight logs (``.csv``,
``.npz``, ``sim.log``) and MAVLink telemetry logs (``.tlog``, ``view.tlog``)."""

from __future__ import annotations

from pathlib import Path

from smoothflight.errors import SmoothflightError
from smoothflight.sim.log import read_log
from smoothflight.view.tlog import track_from_tlog
from smoothflight.view.track import Track, read_mission_of, track_from_log

__all__ = ["LOG_SUFFIXES", "read_track"]

LOG_SUFFIXES = (".csv", ".npz", ".tlog")


def read_track(path: str | Path, label: str | None = None) -> tuple[Track, str | None]:
    """The track of the log at ``path`` and, for a flight log whose mission file is not found, a
    note saying so (its waypoints are then not drawn)."""
    source = Path(path)
    suffix = source.suffix.lower()
    name = label or source.stem
    if suffix == ".tlog":
        return track_from_tlog(source, name), None
    if suffix not in LOG_SUFFIXES:
        raise SmoothflightError(
            f"{source}: not a log the viewer reads (the file must end in {', '.join(LOG_SUFFIXES)})"
        )
    log = read_log(source)
    if len(log) == 0:
        raise SmoothflightError(f"{source}: the log has no samples")
    try:
        mission = read_mission_of(log, source)
        track = track_from_log(log, name, mission)
    except KeyError as error:
        raise SmoothflightError(f"{source}: the log's metadata has no {error}") from None
    except ValueError as error:
        raise SmoothflightError(f"{source}: a value the viewer cannot draw ({error})") from None
    note = None
    if mission is None:
        source_file = log.meta.get("source", "?")
        note = f"{name}: mission file {source_file} not found or not a mission: no waypoints drawn"
    return track, note
