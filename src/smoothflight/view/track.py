"""What the viewer draws of one flight, from the whole log: a ``Track``.

Every series is at the log's full rate (the drawing decimates, ``view.figure``); positions are of
the mission frame's vehicle point (the skids, as x_fsm: the c.g.'s z plus the log's
``reference_point_below_cg_m``), NED in metres; angles in radians. A series the source does not
carry (a telemetry log has no reference) is None and its plot is left out for that track.

The header's figures (outcome, Eq. 7's E) are computed here from the full log, never from the
drawn samples.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from smoothflight.angles import wrap_pi_array
from smoothflight.errors import SmoothflightError
from smoothflight.fsm.modes import LABELS, Mode
from smoothflight.mission import V_EPSILON, Mission
from smoothflight.sim.describe import estimator_text, faults_text, outcome, wind_text
from smoothflight.sim.log import FlightLog
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, flight_metrics, ned_velocity, tracking_errors

__all__ = [
    "SERIES",
    "Band",
    "Marks",
    "Track",
    "band_segments",
    "decimated",
    "track_arrays",
    "track_from_arrays",
    "track_from_log",
    "waypoint_marks",
]


@dataclass(frozen=True)
class Band:
    """A run of samples in one state: [t0, t1) and the state's name."""

    t0_s: float
    t1_s: float
    state: str


@dataclass(frozen=True)
class Marks:
    """The mission's waypoints: NED positions (m, (n, 3)), hover time (s) and whether each is a
    hover waypoint (v ≤ v_ε)."""

    position_ned_m: np.ndarray
    hover_s: np.ndarray
    hovers: np.ndarray


@dataclass(frozen=True)
class Track:
    """One flight as the viewer draws it.

    ``t_s`` (n,); ``position_ned_m`` (n, 3) the vehicle point; ``attitude_rad`` (n, 3) φ, θ, ψ;
    ``speed_mps`` (n,) |v|; optional: ``reference_ned_m`` x_fsm, ``schedule_mps`` |v_fsm|,
    ``attitude_ref_rad`` φ_ref, θ_ref, ψ_fsm, ``error_m`` |x − x_fsm| (Eq. 6), ``inputs`` δ (n, 5),
    ``rotor_rad_s`` Ω; ``bands`` the FSM's states over time; ``header`` the page's lines about it.
    """

    label: str
    t_s: np.ndarray
    position_ned_m: np.ndarray
    attitude_rad: np.ndarray
    speed_mps: np.ndarray
    reference_ned_m: np.ndarray | None = None
    schedule_mps: np.ndarray | None = None
    attitude_ref_rad: np.ndarray | None = None
    error_m: np.ndarray | None = None
    inputs: np.ndarray | None = None
    rotor_rad_s: np.ndarray | None = None
    bands: tuple[Band, ...] = ()
    header: tuple[str, ...] = ()
    marks: Marks | None = None
    mission: str = ""
    source: str = field(default="", compare=False)


def band_segments(t_s: np.ndarray, states: Sequence[str]) -> tuple[Band, ...]:
    """The runs of equal consecutive states; each lasts until the next one starts (the last one
    until the last sample)."""
    if len(t_s) == 0:
        return ()
    starts = [0] + [k for k in range(1, len(states)) if states[k] != states[k - 1]]
    ends = [*starts[1:], len(t_s) - 1]
    return tuple(Band(float(t_s[a]), float(t_s[b]), states[a]) for a, b in zip(starts, ends, strict=True))


def waypoint_marks(mission: Mission) -> Marks:
    """The waypoints of ``mission`` for the 3-D view."""
    points = np.array([w.position for w in mission.waypoints], dtype=float).reshape(-1, 3)
    hover = np.array([w.hover for w in mission.waypoints], dtype=float)
    hovers = np.array([w.v <= V_EPSILON for w in mission.waypoints], dtype=bool)
    return Marks(points, hover, hovers)


def _figure(value: float, scale: float = 1.0, digits: int = 3) -> str:
    return f"{value * scale:.{digits}f}" if math.isfinite(value) else "n/a"


def log_header(log: FlightLog) -> tuple[str, ...]:
    """The page's lines about a flight log: mission, configuration, seed, wind, outcome, Eq. 7."""
    meta = log.meta
    ended = outcome(meta)
    metrics = flight_metrics(log)
    degrees = math.degrees(1.0)
    errors = (
        ", ".join(f"E_{key} {_figure(metrics.E[key])} m" for key in ("x", "y", "z"))
        + ", "
        + ", ".join(f"E_{key} {_figure(metrics.E[key], degrees, 2)}°" for key in ("phi", "theta", "psi"))
        + ", "
        + ", ".join(f"E_{key} {_figure(metrics.E[key])} m/s" for key in ("vx", "vy", "vz"))
    )
    return (
        f"mission {meta.get('mission', '?')}, configuration {meta.get('configuration', '?')}, "
        f"{wind_text(meta)}; {estimator_text(meta)}; {faults_text(meta)}",
        f"outcome: {ended.kind}: {ended.why}",
        f"Eq. 7 over {metrics.samples} samples: position error "
        f"{_figure(metrics.position_error_m)} m; {errors}",
    )


def track_from_log(log: FlightLog, label: str, mission: Mission | None = None) -> Track:
    """The track of a smoothflight flight log (``sim.log``); ``mission`` gives the waypoints."""
    if len(log) == 0:
        raise SmoothflightError(f"{label}: the log has no samples")
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    v_n, v_e, v_d = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    errors = tracking_errors(log)
    # The label of each code once: a log has a few codes over thousands of ticks.
    names = {code: LABELS[Mode(int(code))] for code in np.unique(log["m0"]).tolist()}
    modes = [names[code] for code in log["m0"].tolist()]
    return Track(
        label=label,
        t_s=log["t"].copy(),
        position_ned_m=np.column_stack([log["x"], log["y"], log["z"] + offset]),
        attitude_rad=np.column_stack([log["phi"], log["theta"], wrap_pi_array(log["psi"])]),
        speed_mps=np.sqrt(v_n * v_n + v_e * v_e + v_d * v_d),
        reference_ned_m=np.column_stack([log["x_fsm"], log["y_fsm"], log["z_fsm"]]),
        schedule_mps=np.sqrt(log["vx_fsm"] ** 2 + log["vy_fsm"] ** 2 + log["vz_fsm"] ** 2),
        attitude_ref_rad=np.column_stack([log["phi_ref"], log["theta_ref"], log["psi_fsm"]]),
        error_m=np.sqrt(errors["x"] ** 2 + errors["y"] ** 2 + errors["z"] ** 2),
        inputs=log.inputs.copy(),
        rotor_rad_s=log["Omega"].copy(),
        bands=band_segments(log["t"], modes),
        header=log_header(log),
        marks=waypoint_marks(mission) if mission is not None else None,
        mission=str(log.meta.get("mission", "")),
    )


def read_mission_of(log: FlightLog, log_path: Path) -> Mission | None:
    """The mission a log was flown from (its ``source`` metadata, as given or beside the log), or
    None when that file is not there or no longer reads as a mission."""
    from smoothflight.formats import load_mission

    source = log.meta.get("source")
    if not source:
        return None
    for candidate in (Path(source), log_path.parent / Path(source).name):
        if candidate.is_file():
            try:
                return load_mission(candidate)
            except SmoothflightError:
                return None
    return None


SERIES = (
    "t_s",
    "position_ned_m",
    "attitude_rad",
    "speed_mps",
    "reference_ned_m",
    "schedule_mps",
    "attitude_ref_rad",
    "error_m",
    "inputs",
    "rotor_rad_s",
)
"""The per-sample arrays of a Track, in the order :func:`track_arrays` gives them."""


def decimated(track: Track, every: int) -> Track:
    """``track`` with every ``every``-th sample and its last one (the bands and header, computed
    from the whole flight, unchanged)."""
    n = len(track.t_s)
    rows = np.arange(0, n, every)
    if rows[-1] != n - 1:
        rows = np.append(rows, n - 1)
    kept: dict[str, Any] = {}
    for name in SERIES:
        values = getattr(track, name)
        kept[name] = None if values is None else values[rows].copy()
    return replace(track, **kept)


def track_arrays(track: Track) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A track (without its waypoints) as named arrays and a JSON-ready description, to store."""
    arrays = {name: getattr(track, name) for name in SERIES if getattr(track, name) is not None}
    described = {
        "label": track.label,
        "mission": track.mission,
        "header": list(track.header),
        "bands": [[b.t0_s, b.t1_s, b.state] for b in track.bands],
    }
    return arrays, described


def track_from_arrays(arrays: Mapping[str, np.ndarray], described: Mapping[str, Any]) -> Track:
    """The track :func:`track_arrays` stored."""
    series: dict[str, Any] = {name: np.asarray(arrays[name]) if name in arrays else None for name in SERIES}
    return Track(
        label=str(described["label"]),
        mission=str(described["mission"]),
        header=tuple(str(line) for line in described["header"]),
        bands=tuple(Band(float(a), float(b), str(s)) for a, b, s in described["bands"]),
        **series,
    )
