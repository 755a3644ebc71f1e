"""``run_one``: one flight of the campaign, a pure function of its spec (§7).

It builds the configuration's plan of the scenario's mission, flies it in the paper's wind (1 m/s
turning at random, seeded by the run's seed; ``sim.loop``), and returns Eq. 7's E per state and the
control effort of ``sim.metrics``, the mean waypoint miss, the flight time and whether the mission
completed; for the seed the figures draw, a trace and the viewer's track (its header's figures from
the whole flight) decimated to ``TRACE_EVERY`` ticks. No I/O: the
runner caches what it returns.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field

import numpy as np

from smoothflight.errors import SmoothflightError
from smoothflight.experiments.record import RunRecord, Trace
from smoothflight.experiments.scenarios import RunKey, Scenario
from smoothflight.fsm.config import FsmConfig
from smoothflight.fsm.variant import Variant
from smoothflight.mission import V_EPSILON, Mission
from smoothflight.sim.configurations import configuration
from smoothflight.sim.estimator import EstimatorKind, EstimatorSettings
from smoothflight.sim.log import FlightLog
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import (
    REFERENCE_OFFSET_KEY,
    estimate_metrics,
    flight_metrics,
    flight_samples,
    ned_velocity,
)
from smoothflight.sim.vehicle import Vehicle
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import DEFAULT_ENDS, EndTangents, Plan, PlanOptions
from smoothflight.view.track import decimated, track_from_log

PAPER_WIND_MPS = 1.0
"""§7: "a wind perturbation of 1 m/s in a randomly changing direction"."""

TRACE_EVERY = 5
"""Keep every 5th tick (10 Hz at T_s = 0.02 s) in a trace: enough for a path drawn at metre scale."""


@dataclass(frozen=True)
class RunSpec:
    """What one run flies: the scenario, the configuration's name, the wind seed, the spline's end
    tangents, whether to keep a trace, and what the FSM and autopilot fly on ("none", the
    true state as §7, or "ekf", the estimate; the sensors' seed derives from the run's)."""

    scenario: Scenario
    config: str
    seed: int
    ends: EndTangents = DEFAULT_ENDS
    with_trace: bool = False
    estimator: str = EstimatorKind.NONE.value
    vehicle: Vehicle = field(default_factory=Vehicle)
    """The plant's parameters and the autopilot flown (default: the packaged X-Cell)."""
    variant: Variant = field(default_factory=Variant)
    """The heading, takeoff and rendering flown (``fsm.variant``; default smoothflight's)."""

    @property
    def key(self) -> RunKey:
        return RunKey(self.scenario.name, self.config, self.seed)


def speed_waypoints(mission: Mission) -> np.ndarray:
    """(m, 2) north/east positions of the waypoints passed at speed (v > v_ε)."""
    return np.array([(w.x, w.y) for w in mission.waypoints if w.v > V_EPSILON], dtype=float).reshape(-1, 2)


def waypoint_miss_m(log: FlightLog, mission: Mission) -> float:
    """Mean over the speed waypoints of the flown path's closest horizontal approach (m)."""
    points = speed_waypoints(mission)
    if points.size == 0:
        return 0.0
    flown = flight_samples(log)
    north = log["x"][flown][:, None] - points[None, :, 0]
    east = log["y"][flown][:, None] - points[None, :, 1]
    # The root of the least square is the least distance, and only one root per waypoint is taken.
    return float(np.sqrt((north * north + east * east).min(axis=0)).mean())


def flight_trace(log: FlightLog) -> Trace:
    """The log's positions (skids point, as x_fsm) and horizontal speeds every TRACE_EVERY ticks."""
    rows = slice(None, None, TRACE_EVERY)
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    v_n, v_e, _ = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    flown = np.column_stack([log["x"], log["y"], log["z"] + offset])
    reference = np.column_stack([log["x_fsm"], log["y_fsm"], log["z_fsm"]])
    return Trace(
        t_s=log["t"][rows].copy(),
        flown_ned_m=flown[rows].copy(),
        reference_ned_m=reference[rows].copy(),
        speed_mps=np.hypot(v_n, v_e)[rows].copy(),
        reference_speed_mps=np.hypot(log["vx_fsm"], log["vy_fsm"])[rows].copy(),
        mode=log["m0"][rows].astype(np.int64),
    )


@functools.lru_cache(maxsize=64)
def _plan(mission: Mission, options: PlanOptions) -> Plan:
    """The plan of a mission in one configuration, built once per process: a campaign flies each
    one with several seeds."""
    return build_plan(mission, options)


def fly_spec(spec: RunSpec):
    """The simulator's Flight of ``spec`` (for the runner and for tests that keep the whole log)."""
    options = spec.variant.plan_options(configuration(spec.config).options(spec.ends))
    plan = _plan(spec.scenario.mission, options)
    estimator = EstimatorSettings(EstimatorKind(spec.estimator))
    settings = SimSettings(
        wind_mps=PAPER_WIND_MPS, seed=spec.seed, estimator=estimator, fsm=spec.variant.fsm_config(FsmConfig())
    )
    return fly(plan, settings, autopilot=spec.vehicle.autopilot, params=spec.vehicle.params)


def run_one(spec: RunSpec) -> RunRecord:
    """Fly ``spec`` and return its metrics (metrics.csv's quantities) and, if asked, its trace."""
    start = time.perf_counter()
    try:
        flight = fly_spec(spec)
    except SmoothflightError as error:
        raise SmoothflightError(f"{spec.key.label}: {error}") from None
    metrics = flight_metrics(flight.log)
    values = {f"E_{key}": value for key, value in metrics.E.items()}
    for key, (sigma, peak) in metrics.effort.items():
        values[f"std_{key}"] = sigma
        values[f"max_{key}"] = peak
    values["wp_miss"] = waypoint_miss_m(flight.log, spec.scenario.mission)
    values["flight_time"] = flight.duration_s
    values["completed"] = 1.0 if flight.completed else 0.0
    estimated = estimate_metrics(flight.log)
    if estimated is not None:
        values.update({f"Ehat_{key}": value for key, value in estimated.E_hat.items()})
        values["est_pos_rms"] = estimated.position_rms_m
        values["est_vel_rms"] = estimated.velocity_rms_m_s
        values["est_att_rms"] = estimated.attitude_rms_rad
        values["nees_mean"] = estimated.nees_mean
    trace = flight_trace(flight.log) if spec.with_trace else None
    view = decimated(track_from_log(flight.log, spec.config), TRACE_EVERY) if spec.with_trace else None
    return RunRecord(spec.key, values, trace, time.perf_counter() - start, view)
