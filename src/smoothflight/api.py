"""The Python API, ``import smoothflight as sf``: a mission file to a plan, a flight and its §7
metrics in a few calls, with the same defaults and the same errors as the command line (each a
:class:`~smoothflight.errors.SmoothflightError` that names the setting, never a flag).

    mission = sf.load_mission(sf.example("square-30"))
    plan = sf.plan(mission, position="catmull-rom", speed="ramp")
    flight = sf.fly(plan, config="sr", seed=1, wind=1.0)
    flight.completed, flight.metrics.position_error_m, flight.log["x"]
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from smoothflight.errors import SmoothflightError, UnknownNameError
from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig
from smoothflight.fsm.variant import Variant, variant_by_name
from smoothflight.mission import Mission, check_turns
from smoothflight.plant.trim import TrimPoint
from smoothflight.sim.configurations import CATMULL_ROM_ALPHA, configuration
from smoothflight.sim.estimator import EstimatorKind, EstimatorSettings
from smoothflight.sim.log import FlightLog
from smoothflight.sim.loop import Flight as SimFlight
from smoothflight.sim.loop import SimSettings
from smoothflight.sim.loop import fly as fly_plan
from smoothflight.sim.metrics import Metrics, flight_metrics
from smoothflight.sim.vehicle import Vehicle, load_vehicle
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan, PlanOptions, PositionMode

__all__ = ["ApiError", "Flight", "campaign", "fly", "load_mission", "montecarlo", "plan", "trim"]

POSITIONS = ("linear", "catmull-rom", "cardinal")
"""``position`` of :func:`plan`: straight lines, Catmull-Rom (cardinal with α = ½), or a cardinal
spline of tension ``alpha``."""


ESTIMATORS = tuple(kind.value for kind in EstimatorKind)
"""What a flight flies on: the true state (the paper's tests) or the EKF's estimate."""


class ApiError(SmoothflightError):
    """Arguments of an API call that do not fit together or name nothing known."""


def _mission(source: Mission | str | Path) -> Mission:
    mission = source if isinstance(source, Mission) else load_mission(source)
    check_turns(mission)
    return mission


def plan_options(
    position: str = "catmull-rom", speed: str = "ramp", ends: str = "extrapolate", alpha: float | None = None
) -> PlanOptions:
    """The :class:`PlanOptions` of :func:`plan`'s arguments (``alpha`` only with ``cardinal``)."""
    if position not in POSITIONS:
        raise ApiError(f"position: unknown value {position!r} (choose one of {', '.join(POSITIONS)})")
    if alpha is not None and position != "cardinal":
        raise ApiError(f"alpha: a tension is for position 'cardinal', not {position!r}")
    mode = PositionMode.LINEAR if position == "linear" else PositionMode.CARDINAL
    tension = CATMULL_ROM_ALPHA if alpha is None else alpha
    return PlanOptions(position=mode, alpha=tension, ends=ends, speed=speed)  # type: ignore[arg-type]  # PlanOptions takes a mode's name and refuses an unknown one


def plan(
    mission: Mission | str | Path,
    position: str = "catmull-rom",
    speed: str = "ramp",
    ends: str = "extrapolate",
    alpha: float | None = None,
) -> Plan:
    """The smoothed plan (§5) of a mission or a mission file, as ``smoothflight plan`` builds it,
    refused (MissionError) where the autopilot could not follow it (``trajectory.feasibility``)."""
    return flyable_plan(_mission(mission), plan_options(position, speed, ends, alpha))


@dataclass(frozen=True)
class Flight:
    """A flown mission: the simulator's flight (its log, end, states) and Eq. 7's metrics."""

    flown: SimFlight

    @property
    def completed(self) -> bool:
        """The mission ended as planned."""
        return self.flown.completed

    @property
    def log(self) -> FlightLog:
        """One row per tick; ``log["x"]`` is a numpy column, ``log.columns`` their names."""
        return self.flown.log

    @property
    def states(self) -> tuple[str, ...]:
        return self.flown.states

    @property
    def duration_s(self) -> float:
        return self.flown.duration_s

    @cached_property
    def metrics(self) -> Metrics:
        """E per quantity (Eq. 7), the control effort and ``position_error_m``."""
        return flight_metrics(self.flown.log)


def _smoothing(options: PlanOptions) -> str:
    shape = "straight lines" if options.position is PositionMode.LINEAR else f"cardinal α {options.alpha:g}"
    return f"{shape}, {options.speed.value} speed"


def _variant(name: str) -> Variant:
    try:
        return variant_by_name(name)
    except UnknownNameError as error:
        raise ApiError(f"variant: {error}") from None


def _plan_for(what: Plan | Mission | str | Path, config: str | None, variant: Variant) -> Plan:
    if not isinstance(what, Plan):
        options = configuration(config).options() if config is not None else plan_options()
        return flyable_plan(_mission(what), variant.plan_options(options))
    if what.options.takeoff is not variant.takeoff:
        raise ApiError(
            f"variant: {variant.name!r} takes off {variant.takeoff.value}; the plan's takeoff is "
            f"{what.options.takeoff.value}"
        )
    if config is not None:
        wanted, given = configuration(config).options(what.options.ends), what.options
        if (wanted.position, wanted.speed) != (given.position, given.speed) or (
            given.position is PositionMode.CARDINAL and given.alpha != wanted.alpha
        ):
            raise ApiError(f"config: {config!r} flies {_smoothing(wanted)}; the plan has {_smoothing(given)}")
    return what


def fly(
    what: Plan | Mission | str | Path,
    config: str | None = None,
    seed: int = 0,
    wind: float = 1.0,
    estimator: str = "none",
    params: str | Path | None = None,
    gains: str | Path | None = None,
    vehicle: Vehicle | None = None,
    variant: str = "smoothflight",
) -> Flight:
    """Fly a plan, a mission or a mission file on the X-Cell model in the paper's turning wind of
    ``wind`` m/s seeded by ``seed``, as ``smoothflight fly`` does. ``config`` names a §7.1
    configuration (nn, nr, sn, sr, ss): it smooths a mission, and a plan must have been smoothed
    that way. ``params`` and ``gains`` (files) or ``vehicle`` (:func:`load_vehicle`) fly another
    vehicle; ``estimator="ekf"`` flies on the Kalman filter's estimate; ``variant="paper"`` flies the
    paper's heading, takeoff and rendering (``fsm.variant``)."""
    if vehicle is not None and (params is not None or gains is not None):
        raise ApiError("vehicle: give either vehicle or params and gains, not both")
    if estimator not in ESTIMATORS:
        choices = ", ".join(ESTIMATORS)
        raise ApiError(f"estimator: unknown estimator {estimator!r} (choose one of {choices})")
    chosen = vehicle if vehicle is not None else load_vehicle(params, gains)
    flown_variant = _variant(variant)
    settings = SimSettings(
        wind_mps=wind, seed=seed, estimator=EstimatorSettings(EstimatorKind(estimator)),
        fsm=flown_variant.fsm_config(FsmConfig()),
    )
    plan = _plan_for(what, config, flown_variant)
    flown = fly_plan(plan, settings, autopilot=chosen.autopilot, params=chosen.params)
    return Flight(flown)


def trim(speed: float = 0.0, params: str | Path | None = None) -> TrimPoint:
    """The trim in level flight at ``speed`` m/s (0: hover) of the packaged X-Cell or of the
    vehicle file ``params``, as ``smoothflight trim`` prints it."""
    from smoothflight.plant.params import load_params, to_array
    from smoothflight.plant.trim import trim as trim_plant

    return trim_plant(float(speed), to_array(load_params(params)))


def campaign(
    suite: str = "quick",
    out: str | Path = "campaign",
    seeds: int | None = None,
    workers: int | None = None,
    dask: str | None = None,
    ends: str = "repeat",
    estimator: str = "none",
    params: str | Path | None = None,
    gains: str | Path | None = None,
    examples: str | Path | None = None,
    variant: str = "smoothflight",
):
    """Fly a §7 campaign and write metrics.csv, the figures and the reports into ``out``, as
    ``smoothflight campaign`` does; returns its ``CampaignOutcome`` (records, table, claims).
    ``dask`` is a scheduler address (needs the ``smoothflight[dask]`` extra); ``variant`` as for
    :func:`fly`."""
    from smoothflight.experiments.campaign import CampaignOptions, run_campaign
    from smoothflight.experiments.runner import DaskCluster, LocalPool, default_workers
    from smoothflight.experiments.scenarios import default_examples_dir, suite_by_name

    if dask is not None and workers is not None:
        raise ApiError("workers: not used with dask (the cluster decides its workers)")
    if workers is not None and workers < 1:
        raise ApiError(f"workers: must be at least 1, got {workers}")
    if estimator not in ESTIMATORS:
        choices = ", ".join(ESTIMATORS)
        raise ApiError(f"estimator: unknown estimator {estimator!r} (choose one of {choices})")
    chosen = suite_by_name(suite)
    backend = DaskCluster(dask) if dask is not None else LocalPool(workers or default_workers())
    options = CampaignOptions(
        chosen,
        seeds if seeds is not None else chosen.seeds,
        Path(out),
        backend,
        Path(examples) if examples is not None else default_examples_dir(),
        PlanOptions(ends=ends).ends,  # type: ignore[arg-type]  # PlanOptions takes a mode's name and refuses an unknown one
        estimator,
        load_vehicle(params, gains),
        _variant(variant),
    )
    return run_campaign(options)


def montecarlo(
    mission: str | Path,
    runs: int,
    out: str | Path = "montecarlo",
    configs: tuple[str, ...] = ("sr",),
    wind: float = 1.0,
    turbulence: str | None = None,
    vary: tuple[str, ...] = (),
    seed0: int = 0,
    workers: int | None = None,
    dask: str | None = None,
    estimator: str = "none",
    keep_logs: int = 0,
):
    """Fly a Monte Carlo study of the mission file ``mission`` and write runs.csv and the summaries
    into ``out``, as ``smoothflight montecarlo`` does; returns its ``McOutcome`` (every run's
    figures, the worst runs and their replay commands). ``turbulence`` is light, moderate or
    severe; ``vary`` holds ``NAME=DIST`` items (``"mass=normal(0,0.05)"``)."""
    import sys

    from smoothflight.experiments.draws import check_items, parse_vary
    from smoothflight.experiments.montecarlo import MonteCarloOptions, run_montecarlo
    from smoothflight.experiments.runner import DaskCluster, LocalPool, default_workers
    from smoothflight.sim.faults import TURBULENCE_LEVELS, Faults, Turbulence

    if dask is not None and workers is not None:
        raise ApiError("workers: not used with dask (the cluster decides its workers)")
    if workers is not None and workers < 1:
        raise ApiError(f"workers: must be at least 1, got {workers}")
    if estimator not in ESTIMATORS:
        raise ApiError(f"estimator: unknown estimator {estimator!r} (choose one of {', '.join(ESTIMATORS)})")
    if turbulence is not None and turbulence not in TURBULENCE_LEVELS:
        levels = ", ".join(TURBULENCE_LEVELS)
        raise ApiError(f"turbulence: unknown level {turbulence!r} (choose one of {levels})")
    for name in configs:
        configuration(name)
    items = tuple(parse_vary(text) for text in vary)
    check_items(items)
    faults = Faults(turbulence=Turbulence(TURBULENCE_LEVELS[turbulence]) if turbulence is not None else None)
    flags = ("--turbulence", turbulence) if turbulence is not None else ()
    backend = DaskCluster(dask) if dask is not None else LocalPool(workers or default_workers())
    options = MonteCarloOptions(
        _mission(mission), str(mission), runs, Path(out), backend, tuple(configs), wind, faults, flags, items,
        seed0, estimator, keep_logs=keep_logs,
    )
    return run_montecarlo(options, sys.stderr)
