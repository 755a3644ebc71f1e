"""What one run leaves behind: its metrics and, for the seed the figures draw, a decimated trace
and the viewer's track of the flight (``view.track``, decimated as the trace; the report's view
pages are drawn from it).

A record is stored as one ``.npz`` file (no pickles), so a cache can be read by any version of
numpy and checked by hand.
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from smoothflight.experiments.scenarios import RunKey
from smoothflight.view.track import Track, track_arrays, track_from_arrays


@dataclass(frozen=True)
class Trace:
    """The flight as the path and schedule figures need it, one row per kept tick.

    ``t_s`` time (s); ``flown_ned_m`` and ``reference_ned_m`` the vehicle's and the FSM's
    positions x, x_fsm (m); ``speed_mps`` and ``reference_speed_mps`` their horizontal speeds (m/s);
    ``mode`` the FSM's m₀.
    """

    t_s: np.ndarray
    flown_ned_m: np.ndarray
    reference_ned_m: np.ndarray
    speed_mps: np.ndarray
    reference_speed_mps: np.ndarray
    mode: np.ndarray


TRACE_FIELDS = ("t_s", "flown_ned_m", "reference_ned_m", "speed_mps", "reference_speed_mps", "mode")


@dataclass(frozen=True)
class RunRecord:
    """One run's key, metrics (quantity → value), optional trace and view track, and the run's
    wall time."""

    key: RunKey
    metrics: dict[str, float]
    trace: Trace | None
    wall_s: float
    view: Track | None = None


def to_npz_bytes(record: RunRecord, fingerprint: str) -> bytes:
    """The record as the bytes of an ``.npz`` archive, with the fingerprint it was computed for."""
    header = {
        "scenario": record.key.scenario,
        "config": record.key.config,
        "seed": record.key.seed,
        "fingerprint": fingerprint,
        "wall_s": record.wall_s,
    }
    names = list(record.metrics)
    arrays: dict[str, Any] = {
        "header": np.array(json.dumps(header, sort_keys=True)),
        "metric_names": np.array(names),
        "metric_values": np.array([record.metrics[n] for n in names], dtype=np.float64),
    }
    if record.trace is not None:
        arrays.update({f"trace_{f}": getattr(record.trace, f) for f in TRACE_FIELDS})
    if record.view is not None:
        series, described = track_arrays(record.view)
        arrays.update({f"view_{name}": values for name, values in series.items()})
        arrays["view"] = np.array(json.dumps(described, sort_keys=True))
    buffer = io.BytesIO()
    # Not compressed: deflating the traces' floats would cost the process that owns the cache a
    # second of CPU time over the paper suite, to save a quarter of the bytes.
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def from_npz(handle) -> tuple[RunRecord, str]:
    """Read a record written by :func:`to_npz_bytes`; returns it with its fingerprint."""
    with np.load(handle, allow_pickle=False) as archive:
        header = json.loads(str(archive["header"]))
        names = [str(n) for n in archive["metric_names"]]
        values = archive["metric_values"]
        metrics = {n: float(v) for n, v in zip(names, values, strict=True)}
        trace = None
        if "trace_t_s" in archive.files:
            trace = Trace(**{f: archive[f"trace_{f}"] for f in TRACE_FIELDS})
        view = None
        if "view" in archive.files:
            series = {f[5:]: archive[f] for f in archive.files if f.startswith("view_")}
            view = track_from_arrays(series, json.loads(str(archive["view"])))
    key = RunKey(header["scenario"], header["config"], int(header["seed"]))
    return RunRecord(key, metrics, trace, float(header["wall_s"]), view), header["fingerprint"]
