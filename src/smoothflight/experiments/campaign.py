"""One campaign, end to end: load the suite's scenarios, fly (or read from the cache) every run,
write metrics.csv, the figures, report.md and report.html into the output folder. report.html's
figures are interactive plots and it links a view page per scenario (``views/``), unless the
options ask for the static report (the PNG figures only, as report.md)."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.experiments import flight
from smoothflight.experiments.cache import RunCache
from smoothflight.experiments.claims import ClaimResult, evaluate_all
from smoothflight.experiments.document import Image, to_html, to_markdown
from smoothflight.experiments.figures import save_png
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.report import RunInfo, drawn, figure_tasks, report_blocks
from smoothflight.experiments.runner import (
    Backend,
    DaskCluster,
    LocalPool,
    RunFunction,
    default_workers,
    run_all,
)
from smoothflight.experiments.scenarios import RunKey, Suite, load_suite, run_keys
from smoothflight.experiments.table import MetricTable, table_from_records, write_metrics_csv
from smoothflight.experiments.tasks import run_tasks
from smoothflight.experiments.views import view_tasks, write_views
from smoothflight.fsm.variant import Variant
from smoothflight.sim.vehicle import Vehicle
from smoothflight.trajectory.plan import DEFAULT_ENDS, EndTangents

TRACE_SEED = 0
"""The seed whose flights the path and schedule figures draw."""


@dataclass(frozen=True)
class CampaignOptions:
    suite: Suite
    seeds: int
    out_dir: Path
    backend: Backend
    examples_dir: Path
    ends: EndTangents = DEFAULT_ENDS
    estimator: str = "none"
    """What every run flies on: "none" (the true state, §7) or "ekf" (the estimate)."""
    vehicle: Vehicle = field(default_factory=Vehicle)
    """The plant's parameters and autopilot every run flies (default: the packaged X-Cell)."""
    variant: Variant = field(default_factory=Variant)
    """The heading, takeoff and rendering every run flies (``fsm.variant``)."""
    static: bool = False
    """report.html with the PNG figures only: no plotly, no view pages."""


@dataclass(frozen=True)
class CampaignOutcome:
    keys: tuple[RunKey, ...]
    records: dict[RunKey, RunRecord]
    table: MetricTable
    claims: tuple[ClaimResult, ...]
    wall_s: float


def backend_label(backend: Backend) -> str:
    if isinstance(backend, DaskCluster):
        return f"Dask cluster at {backend.address}"
    return f"local process pool, {backend.workers} worker{'s' if backend.workers != 1 else ''}"


def run_campaign(
    options: CampaignOptions, stream: TextIO | None = None, run_fn: RunFunction | None = None
) -> CampaignOutcome:
    """Fly the campaign of ``options`` and write its outputs; returns what it wrote them from.
    ``run_fn`` defaults to ``flight.run_one`` and ``stream`` (the progress bar) to stderr."""
    stream = stream if stream is not None else sys.stderr
    run_fn = run_fn if run_fn is not None else flight.run_one
    start = time.monotonic()
    scenarios = load_suite(options.suite, options.examples_dir)
    keys = run_keys(options.suite, options.seeds)
    out = output_folder(options.out_dir)
    cache = RunCache(out / "cache")
    records, cached = run_all(
        keys, scenarios, run_fn, cache, options.backend, stream, options.ends, TRACE_SEED, options.estimator,
        options.vehicle, options.variant,
    )
    write_metrics_csv(out / "metrics.csv", keys, records, options.variant.name)
    table = table_from_records(keys, records)
    claims = evaluate_all(table)
    wall = time.monotonic() - start
    info = RunInfo(
        options.suite.name, options.seeds, backend_label(options.backend), options.ends.value, wall, cached,
        options.estimator, options.variant.name,
    )
    blocks = report_blocks(info, table, claims, records, scenarios, TRACE_SEED)
    tasks = figure_tasks(blocks, plots=not options.static)
    if not options.static:
        tasks += view_tasks(scenarios, options.suite.configs, records, TRACE_SEED)
    drawers = options.backend.workers if isinstance(options.backend, LocalPool) else default_workers()
    results = run_tasks(tasks, drawers)
    report, plots = drawn(blocks, results)
    output_folder(out / "figures")
    for block in report:
        if isinstance(block, Image):
            save_png(block.png, out / "figures" / block.name)
    atomic_write_text(out / "report.md", to_markdown(report))
    title = "smoothflight campaign: §7 reproduced"
    if options.static:
        atomic_write_text(out / "report.html", to_html(report, title))
    else:
        from plotly.offline import get_plotlyjs

        links = write_views(out, list(scenarios), results)
        text = f"Flights of seed {TRACE_SEED}, every configuration overlaid, in the viewer:"
        atomic_write_text(out / "report.html", to_html(report, title, plots, get_plotlyjs(), links, text))
    return CampaignOutcome(keys, records, table, claims, wall)
