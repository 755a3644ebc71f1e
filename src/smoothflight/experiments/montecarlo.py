"""A Monte Carlo study: one mission flown ``runs`` times per configuration, each run with its own
seed and drawn parameters, summarised as runs.csv, summary.md and summary.html.

Run i flies with seed ``seed0 + i``: the seed of the turning wind, the turbulence and gusts (the
fly command's ``--seed``) and of the run's draws (``draws``, their own SeedSequence child of the
seed). Every configuration flies the same seeds and draws, so configurations are compared on the
same weather. The draws are made, and checked against the parameter rules, before any flight.

Outputs in ``out``: ``runs.csv`` (``runs_csv``), rewritten atomically as runs finish (at most every
``WRITE_INTERVAL_S``) and when the study stops or is interrupted; ``montecarlo.json``, the
settings, which a rerun into the same folder must match to resume (runs already in runs.csv are
kept, the rest are flown; ``runs`` may grow); ``summary.md``, ``summary.html`` and
``figures/``; ``replay/``, the drawn parameter files the worst runs' replay commands pass to
``fly``; ``logs/``, the logs of the ``keep_logs`` worst runs, flown again here and checked
against their rows.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import shlex
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.control.autopilot import AutopilotConfig
from smoothflight.errors import SmoothflightError
from smoothflight.experiments.cache import code_fingerprint
from smoothflight.experiments.document import Image, to_html, to_markdown
from smoothflight.experiments.draws import Perturbed, VaryItem, apply_draws, check_items, draw
from smoothflight.experiments.figures import save_png
from smoothflight.experiments.outcomes import (
    FIGURES,
    McJob,
    McResult,
    fly_job,
    log_figures,
    prepare_worker,
    replay_flight,
)
from smoothflight.experiments.progress import Progress
from smoothflight.experiments.runner import Backend, DaskCluster, LocalPool
from smoothflight.experiments.runs_csv import read_runs, write_runs_csv
from smoothflight.experiments.summary import StudyText, summary_blocks, worst_runs
from smoothflight.mission import Mission
from smoothflight.plant.params import FIELD_NAMES, XCellParams, load_params
from smoothflight.sensors.params import SECTIONS, SensorParams, load_sensor_params
from smoothflight.sim.configurations import configuration
from smoothflight.sim.estimator import EstimatorKind, EstimatorSettings
from smoothflight.sim.faults import Faults
from smoothflight.sim.log import write_log
from smoothflight.sim.loop import SimSettings
from smoothflight.sim.vehicle import load_vehicle
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan

__all__ = ["McOutcome", "MonteCarloError", "MonteCarloOptions", "replay_command", "run_montecarlo"]

WRITE_INTERVAL_S = 2.0
SETTINGS_FILE = "montecarlo.json"


class MonteCarloError(SmoothflightError):
    """A study that cannot run as asked (a resume with other settings, a bad draw)."""


@dataclass(frozen=True)
class MonteCarloOptions:
    """A study: the mission (and the path a replay command names), runs per configuration, the
    output folder, the backend, and what every run flies with.

    ``fault_flags`` are the fly command's options that give ``faults`` (``--turbulence moderate``
    …), written into each replay command as they are.
    """

    mission: Mission
    mission_path: str
    runs: int
    out_dir: Path
    backend: Backend
    configs: tuple[str, ...] = ("sr",)
    wind_mps: float = 1.0
    faults: Faults = field(default_factory=Faults)
    fault_flags: tuple[str, ...] = ()
    vary: tuple[VaryItem, ...] = ()
    seed0: int = 0
    estimator: str = EstimatorKind.NONE.value
    params_path: str | None = None
    gains_path: str | None = None
    sensors_path: str | None = None
    keep_logs: int = 0
    worst: int = 5

    def __post_init__(self) -> None:
        if self.runs < 1:
            raise MonteCarloError(f"runs: must be at least 1, got {self.runs}")
        if self.seed0 < 0:
            raise MonteCarloError(f"seed0: must be an integer >= 0, got {self.seed0}")
        if not self.configs or len(set(self.configs)) != len(self.configs):
            given = ", ".join(self.configs)
            raise MonteCarloError(f"configs: must name each configuration once, got {given}")
        if self.keep_logs < 0:
            raise MonteCarloError(f"keep_logs: must be >= 0, got {self.keep_logs}")
        check_items(self.vary)
        sensor_items = [item.text for item in self.vary if item.sensor]
        if sensor_items and self.estimator != EstimatorKind.EKF.value:
            raise MonteCarloError(
                f"{sensor_items[0]}: sensor parameters act only on the estimate (estimator ekf)"
            )
        if self.sensors_path is not None and self.estimator != EstimatorKind.EKF.value:
            raise MonteCarloError("sensors: only used with estimator ekf")


@dataclass(frozen=True)
class McOutcome:
    results: tuple[McResult, ...]
    flown: int
    resumed: int
    wall_s: float
    replay: dict[tuple[int, str], str]
    worst: tuple[McResult, ...]


def settings_record(options: MonteCarloOptions) -> dict:
    """What a resumed study must share with the one that wrote the folder (not ``runs``, the
    backend or the outputs' extent)."""
    def digest(path: str | None) -> str | None:
        return None if path is None else hashlib.sha256(Path(path).read_bytes()).hexdigest()

    return {
        "mission": options.mission_path,
        "mission_sha256": digest(options.mission_path),
        "configs": list(options.configs),
        "wind_mps": options.wind_mps,
        "faults": options.faults.describe(),
        "fault_flags": list(options.fault_flags),
        "vary": [item.text for item in options.vary],
        "seed0": options.seed0,
        "estimator": options.estimator,
        "params_sha256": digest(options.params_path),
        "gains_sha256": digest(options.gains_path),
        "sensors_sha256": digest(options.sensors_path),
        "code": code_fingerprint(),
    }


def _check_resume(out: Path, record: dict) -> None:
    path = out / SETTINGS_FILE
    if path.is_file():
        try:
            stored = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            stored = None
        if not isinstance(stored, dict):
            raise MonteCarloError(f"{path}: unreadable; use another folder or remove it")
        differ = [key for key in record if stored.get(key) != record[key]]
        if differ:
            raise MonteCarloError(
                f"{out}: holds a study with other settings ({', '.join(differ)}); "
                "use another --out or remove the folder to start again"
            )
    atomic_write_text(path, json.dumps(record, indent=2, sort_keys=True) + "\n")


def yaml_float(value: float) -> str:
    """A float as YAML 1.1 reads it back bit for bit (PyYAML needs a dot before an exponent)."""
    text = repr(float(value))
    if "e" in text and "." not in text:
        text = text.replace("e", ".0e")
    return text


def params_yaml(params: XCellParams, note: str) -> str:
    lines = [f"# {note}"]
    for name in FIELD_NAMES:
        lines.append(f"{name}: {{value: {yaml_float(getattr(params, name))}, source: {json.dumps(note)}}}")
    return "\n".join(lines) + "\n"


def sensors_yaml(sensors: SensorParams, note: str) -> str:
    lines = [f"# {note}"]
    for section in SECTIONS:
        lines.append(f"{section}:")
        for spec in dataclasses.fields(getattr(sensors, section)):
            lines.append(f"  {spec.name}: {yaml_float(getattr(getattr(sensors, section), spec.name))}")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Study:
    """A study made ready to fly: its plans, the base vehicle and every run's draws."""

    plans: dict[str, Plan]
    base_params: XCellParams
    base_sensors: SensorParams | None
    autopilot: AutopilotConfig | None
    draws: tuple[tuple[float, ...], ...]
    perturbed: tuple[Perturbed, ...]


def prepare(options: MonteCarloOptions) -> Study:
    """Plans per configuration, the base vehicle, and every run's draws, checked before flying."""
    plans = {c: flyable_plan(options.mission, configuration(c).options()) for c in options.configs}
    vehicle = load_vehicle(options.params_path, options.gains_path)
    base = vehicle.params or load_params()
    ekf = options.estimator == EstimatorKind.EKF.value
    sensors = load_sensor_params(options.sensors_path) if ekf else None
    draws, perturbed = [], []
    for run in range(options.runs):
        seed = options.seed0 + run
        values = tuple(draw(item, seed) for item in options.vary)
        try:
            perturbed.append(apply_draws(options.vary, values, base, sensors))
        except SmoothflightError as error:
            raise MonteCarloError(f"run {run} (seed {seed}): {error}") from None
        draws.append(values)
    return Study(plans, base, sensors, vehicle.autopilot, tuple(draws), tuple(perturbed))


def make_job(options: MonteCarloOptions, study: Study, run: int, config: str) -> McJob:
    seed = options.seed0 + run
    perturbed = study.perturbed[run]
    kind = EstimatorKind(options.estimator)
    sensors = perturbed.sensors or study.base_sensors
    settings = SimSettings(
        wind_mps=options.wind_mps, seed=seed, faults=options.faults,
        estimator=EstimatorSettings(kind, sensors),
    )
    params = perturbed.params or (study.base_params if options.params_path is not None else None)
    return McJob(run, seed, config, study.plans[config], settings, params, study.draws[run], study.autopilot)


def replay_command(options: MonteCarloOptions, study: Study, result: McResult, out: Path) -> str:
    """The fly command line that flies ``result``'s run again; drawn parameters go into files under
    ``out/replay`` (written here)."""
    words = ["smoothflight", "fly", options.mission_path, "--config", result.config,
             "--wind", repr(options.wind_mps), "--seed", str(result.seed), *options.fault_flags]
    if options.estimator != EstimatorKind.NONE.value:
        words += ["--estimator", options.estimator]
    perturbed = study.perturbed[result.run]
    note = f"drawn for run {result.run} (seed {result.seed}): " + ", ".join(i.text for i in options.vary)
    def drawn(kind: str, text: str) -> str:
        path = output_folder(out / "replay") / f"run-{result.run}.{kind}.yaml"
        atomic_write_text(path, text)
        return str(path)

    if perturbed.params is not None:
        words += ["--params", drawn("params", params_yaml(perturbed.params, note))]
    elif options.params_path is not None:
        words += ["--params", options.params_path]
    if options.gains_path is not None:
        words += ["--gains", options.gains_path]
    if perturbed.sensors is not None:
        words += ["--sensors", drawn("sensors", sensors_yaml(perturbed.sensors, note))]
    elif options.sensors_path is not None:
        words += ["--sensors", options.sensors_path]
    return shlex.join(words)


def _same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


def keep_logs(options: MonteCarloOptions, study: Study, worst: list[McResult], out: Path) -> None:
    """Fly the worst runs again, write their logs, and check each reproduces its row."""
    folder = output_folder(out / "logs")
    for result in worst:
        flight = replay_flight(make_job(options, study, result.run, result.config))
        figures = {"flight_time_s": flight.duration_s, **log_figures(flight.log, options.mission)}
        differ = [name for name in FIGURES if not _same(figures[name], result.figures[name])]
        if differ or flight.end.value != result.end_reason or flight.completed != result.completed:
            raise MonteCarloError(
                f"run {result.run} ({result.config}): flown again, it gives other figures "
                f"({', '.join(differ) or 'end reason'})"
            )
        write_log(flight.log, folder / f"run-{result.run}-{result.config}.npz")


def _settings_text(
    options: MonteCarloOptions, results: list[McResult], wall_s: float, flown: int
) -> tuple[str, ...]:
    backend = (f"Dask cluster at {options.backend.address}" if isinstance(options.backend, DaskCluster)
               else f"{options.backend.workers} local worker{'s' if options.backend.workers != 1 else ''}")
    disturbance = f"turning wind {options.wind_mps:g} m/s"
    if options.fault_flags:
        disturbance += " with " + " ".join(options.fault_flags)
    parts = [
        f"mission {options.mission_path}",
        f"{options.runs} runs per configuration ({', '.join(options.configs)}), seeds {options.seed0}…"
        f"{options.seed0 + options.runs - 1}",
        disturbance,
        f"estimator {options.estimator}",
        "varied: " + (", ".join(item.text for item in options.vary) or "nothing"),
        f"{flown} runs flown in {wall_s:.1f} s on {backend}, {len(results) - flown} read from runs.csv",
    ]
    return tuple(parts)


def run_montecarlo(
    options: MonteCarloOptions, stream: TextIO, run_fn: Callable[[McJob], McResult] | None = None
) -> McOutcome:
    """Fly the study of ``options`` (module docstring) with ``run_fn`` (default ``fly_job``) and
    write its outputs; the progress bar goes to ``stream``. Interrupted (KeyboardInterrupt), the
    runs finished so far are in runs.csv."""
    run_fn = run_fn if run_fn is not None else fly_job
    start = time.monotonic()
    study = prepare(options)
    out = output_folder(options.out_dir)
    _check_resume(out, settings_record(options))
    names = tuple(item.name for item in options.vary)
    runs_path = out / "runs.csv"
    wanted = {(run, config) for run in range(options.runs) for config in options.configs}
    kept = [r for r in read_runs(runs_path, names) if (r.run, r.config) in wanted]
    results = {(r.run, r.config): r for r in kept}
    jobs = [make_job(options, study, run, config) for run in range(options.runs) for config in options.configs
            if (run, config) not in results]
    progress = Progress(len(wanted), len(results), stream, label="montecarlo")
    progress.show()
    written = time.monotonic()
    if jobs and isinstance(options.backend, LocalPool) and options.backend.workers > 1:
        prepare_worker(jobs[0])
    try:
        if jobs:
            with contextlib.closing(options.backend.run(run_fn, jobs)) as finished:
                for result in finished:
                    results[(result.run, result.config)] = result
                    progress.advance()
                    if time.monotonic() - written >= WRITE_INTERVAL_S:
                        write_runs_csv(runs_path, results.values(), names, options.configs)
                        written = time.monotonic()
    finally:
        write_runs_csv(runs_path, results.values(), names, options.configs)
    ordered = sorted(results.values(), key=lambda r: (r.run, options.configs.index(r.config)))
    worst = worst_runs(ordered, max(options.worst, options.keep_logs))
    replay = {(r.run, r.config): replay_command(options, study, r, out) for r in worst}
    if options.keep_logs:
        keep_logs(options, study, worst[:options.keep_logs], out)
    wall = time.monotonic() - start
    text = StudyText(
        f"Monte Carlo: {options.mission.name}", _settings_text(options, ordered, wall, len(jobs)), replay,
        names, options.worst,
    )
    local = options.backend.workers if isinstance(options.backend, LocalPool) else 1
    blocks = summary_blocks(ordered, options.configs, text, local)
    output_folder(out / "figures")
    for block in blocks:
        if isinstance(block, Image):
            save_png(block.png, out / "figures" / block.name)
    atomic_write_text(out / "summary.md", to_markdown(blocks))
    atomic_write_text(out / "summary.html", to_html(blocks, text.title))
    return McOutcome(tuple(ordered), len(jobs), len(kept), wall, replay, tuple(worst[:options.worst]))
