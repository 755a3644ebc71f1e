"""One Monte Carlo run: what a worker flies (``McJob``), the figures it returns (``McResult``), and
those figures as pure functions of a flight log, so a replayed log gives the same numbers.

The figures, over the flight samples of Eq. 7 (m₀ Takeoff … Pilot_assist, ``sim.metrics``):

- ``E_x`` … ``E_vz``: Eq. 7's mean errors (m, rad, m/s) and ``position_error_m`` = √(E_x² + E_y² + E_z²);
- ``max_deviation_m``: the largest distance |x − x_fsm| of the vehicle (its skids point, as the
  FSM places it) from the reference;
- ``max_roll_rad``, ``max_pitch_rad``: the largest |φ| and |θ|;
- ``wp_gap_max_m``: over the mission's waypoints, the largest closest approach of the flown path
  (3-D, skids point); ``wp_misses``: how many waypoints it passed farther than ``WP_MISS_M``;
- ``touchdown_sink_mps``, ``touchdown_ground_speed_mps``: the last touchdown (``sim.touchdown``;
  NaN if none);
- ``std_*``, ``max_*``: the control effort of ``sim.metrics`` per input;
- ``flight_time_s``: from Off to the last tick.

A figure with no samples to take it from is NaN. The worker keeps no log: it returns the figures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.control.autopilot import AutopilotConfig
from smoothflight.errors import SmoothflightError
from smoothflight.mission import Mission
from smoothflight.plant.params import XCellParams
from smoothflight.sim.describe import outcome
from smoothflight.sim.log import FlightLog
from smoothflight.sim.loop import Flight, SimSettings, Simulation, fly
from smoothflight.sim.metrics import (
    EFFORT_KEYS,
    ERROR_KEYS,
    REFERENCE_OFFSET_KEY,
    flight_metrics,
    flight_samples,
)
from smoothflight.trajectory.plan import Plan

__all__ = [
    "FIGURES", "WP_MISS_M", "McJob", "McResult", "fly_job", "log_figures", "prepare_worker", "replay_flight",
]

WP_MISS_M = 1.0
"""A waypoint is missed when the flown path never comes closer to it than this (m)."""

FIGURES = (
    "flight_time_s",
    *(f"E_{key}" for key in ERROR_KEYS),
    "position_error_m",
    "max_deviation_m",
    "max_roll_rad",
    "max_pitch_rad",
    "wp_gap_max_m",
    "wp_misses",
    "touchdown_sink_mps",
    "touchdown_ground_speed_mps",
    *(f"{kind}_{key}" for key in EFFORT_KEYS for kind in ("std", "max")),
)
"""The figure columns of runs.csv, in order."""


def _max(values: np.ndarray) -> float:
    return float(values.max()) if values.size else math.nan


def _squared_distance(
    x: np.ndarray, y: np.ndarray, z: np.ndarray, x0: np.ndarray | float, y0: np.ndarray | float,
    z0: np.ndarray | float,
) -> np.ndarray:
    """|p − p₀|² per sample, summed in the order ``numpy.linalg.norm`` sums a row of three."""
    dx, dy, dz = x - x0, y - y0, z - z0
    return (dx * dx + dy * dy) + dz * dz


def log_figures(log: FlightLog, mission: Mission) -> dict[str, float]:
    """Every figure of ``FIGURES`` but ``flight_time_s`` from a flight's log (module docstring)."""
    metrics = flight_metrics(log)
    mask = flight_samples(log)
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    x, y, z = log["x"][mask], log["y"][mask], log["z"][mask] + offset
    figures = {f"E_{key}": metrics.E[key] for key in ERROR_KEYS}
    figures["position_error_m"] = metrics.position_error_m
    # Squared distances, one square root at the extreme: √ is monotonic and correctly rounded, so
    # the figure is the one the largest (smallest) distance gives, without a root per sample.
    figures["max_deviation_m"] = math.sqrt(_max(_squared_distance(
        x, y, z, log["x_fsm"][mask], log["y_fsm"][mask], log["z_fsm"][mask]
    )))
    figures["max_roll_rad"] = _max(np.abs(log["phi"][mask]))
    figures["max_pitch_rad"] = _max(np.abs(log["theta"][mask]))
    waypoints = [w.position for w in mission.waypoints]
    if len(x):
        gaps = np.array([math.sqrt(float(_squared_distance(x, y, z, *w).min())) for w in waypoints])
        figures["wp_gap_max_m"] = float(gaps.max())
        figures["wp_misses"] = float(np.count_nonzero(gaps > WP_MISS_M))
    else:
        figures["wp_gap_max_m"] = math.nan
        figures["wp_misses"] = float(len(waypoints))
    touchdown = log.meta.get("touchdown")
    figures["touchdown_sink_mps"] = math.nan if touchdown is None else float(touchdown["sink_mps"])
    figures["touchdown_ground_speed_mps"] = (
        math.nan if touchdown is None else float(touchdown["ground_speed_mps"])
    )
    for key in EFFORT_KEYS:
        figures[f"std_{key}"], figures[f"max_{key}"] = metrics.effort[key]
    return figures


@dataclass(frozen=True)
class McJob:
    """One run: its index, seed and configuration, the plan, the settings (wind, faults, estimator
    with the run's sensors), the run's vehicle parameters and autopilot (None: the packaged ones)
    and its draws."""

    run: int
    seed: int
    config: str
    plan: Plan
    settings: SimSettings
    params: XCellParams | None
    draws: tuple[float, ...]
    autopilot: AutopilotConfig | None = None


@dataclass(frozen=True)
class McResult:
    """What a worker returns for a job: the run's identity, outcome and figures, no log."""

    run: int
    config: str
    seed: int
    draws: tuple[float, ...]
    completed: bool
    outcome: str
    """How the run ended, as ``fly`` names it (``sim.describe.outcome``): completed, safe landing,
    hard touchdown, pilot abort, stopped, lost."""
    end_reason: str
    figures: dict[str, float]


def replay_flight(job: McJob) -> Flight:
    """The flight of ``job``, with its whole log."""
    return fly(job.plan, job.settings, autopilot=job.autopilot, params=job.params)


def prepare_worker(job: McJob) -> None:
    """Set up ``job``'s flight without flying it: what every run of a study shares is then loaded
    in this process (the packaged vehicle and autopilot files, the turbulence filters' discrete
    form, the compiled functions numba loads on their first call), and worker processes forked
    from it start with it instead of each loading it again."""
    Simulation(job.plan, job.settings, autopilot=job.autopilot, params=job.params)


def fly_job(job: McJob) -> McResult:
    """Fly ``job`` and return its figures (picklable: the local pool and Dask call it)."""
    try:
        flight = replay_flight(job)
    except SmoothflightError as error:
        raise SmoothflightError(f"run {job.run} ({job.config}, seed {job.seed}): {error}") from None
    figures = {"flight_time_s": flight.duration_s, **log_figures(flight.log, job.plan.mission)}
    kind = outcome(flight.log.meta).kind
    return McResult(
        job.run, job.config, job.seed, job.draws, flight.completed, kind, flight.end.value, figures
    )
