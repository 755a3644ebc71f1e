"""The campaign's report: what was run, the claims of §7 with their verdicts, and per family of
trajectories the tables of E and control effort (mean ± sample standard deviation over the seeds)
with the figures like Figs. 6–18."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from smoothflight.experiments import figures, interactive
from smoothflight.experiments.claims import ClaimResult, Verdict
from smoothflight.experiments.document import Block, Bullets, Heading, Image, Paragraph, Table
from smoothflight.experiments.quantities import (
    ANGLES,
    EFFORT_QUANTITIES,
    QUANTITIES,
    STATE_QUANTITIES,
    SYMBOLS,
    UNITS,
)
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import GROUP_TITLES, GROUPS, RunKey, Scenario
from smoothflight.experiments.table import MetricTable
from smoothflight.experiments.tasks import Task

MAX_LISTED_COMPARISONS = 12
"""A claim with more comparisons lists only those that fail (up to this many)."""

PATH_CONFIGS = ("nn", "ss")
"""Figs. 10–12 and 16 compare the non-smooth and the smooth cases."""
SCHEDULE_SCENARIO, SCHEDULE_CONFIGS = "circle-50", ("sr", "ss")
"""Fig. 13: the 50 m circle's schedule for the ramp-like and smooth speeds."""
PATH_FIGURES = {"circle-10": "Fig. 10", "circle-30": "Fig. 11", "circle-50": "Fig. 12", "complex": "Fig. 16"}
ERROR_FIGURES = {"line": "Fig. 6", "square": "Fig. 8", "circle": "Fig. 14", "complex": "Fig. 17"}
EFFORT_FIGURES = {"line": "Fig. 7", "square": "Fig. 9", "circle": "Fig. 15", "complex": "Fig. 18"}


@dataclass(frozen=True)
class RunInfo:
    """How the campaign ran, for the report's first section."""

    suite: str
    seeds: int
    backend: str
    ends: str
    wall_s: float
    cached: int
    estimator: str = "none"
    variant: str = "smoothflight"
    """``fsm.variant``'s name of the heading, takeoff and rendering flown."""


def format_value(quantity: str, mean: float, spread: float, seeds: int) -> str:
    scale = math.degrees(1.0) if quantity in ANGLES else 1.0
    if math.isnan(mean):
        return "n/a"
    text = f"{mean * scale:.3g}"
    return text + (f" ± {spread * scale:.2g}" if seeds > 1 else "")


def _header(quantity: str) -> str:
    unit = "°" if quantity in ANGLES else UNITS[quantity]
    return f"{SYMBOLS[quantity]} ({unit})" if unit != "1" else SYMBOLS[quantity]


def quantity_table(table: MetricTable, scenarios: Sequence[str], quantities: Sequence[str]) -> Table:
    rows = []
    for s in scenarios:
        for c in table.configs:
            if table.has(s, c, quantities[0]):
                rows.append(
                    (
                        s,
                        c,
                        *(
                            format_value(q, table.mean(s, c, q), table.spread(s, c, q), len(table.seeds))
                            for q in quantities
                        ),
                    )
                )
    return Table(("scenario", "config", *(_header(q) for q in quantities)), tuple(rows))


def claim_blocks(results: Sequence[ClaimResult]) -> list[Block]:
    blocks: list[Block] = [
        Heading(2, "Claims of §7"),
        Paragraph(
            'Each claim is tested by comparisons of trajectory means ("A < B"); a comparison is '
            "within the seeds' noise when the mean of its paired per-seed differences is below twice "
            'its standard error. Reproduced: all comparisons hold (claims about "most cases": more '
            "than half); partly: more than half (a quarter); not reproduced: fewer. A claim not "
            "reproduced is a finding about this simulation: the failing comparisons say where it "
            "differs from the paper. With one seed there is no noise estimate: the comparisons are "
            "shown as measured, and no claim gets a verdict."
        ),
        Table(
            ("claim", "where", "statement", "verdict", "evidence"),
            tuple(
                (r.claim.ident, r.claim.where, r.claim.sentence, r.verdict.value, r.summary())
                for r in results
            ),
        ),
    ]
    for r in results:
        if r.verdict is Verdict.UNTESTED:
            continue
        blocks.append(Heading(3, f"{r.claim.ident} — {r.verdict.value}"))
        blocks.append(Paragraph(f"{r.claim.sentence} ({r.claim.where}.) {r.summary()}"))
        listed = list(r.comparisons)
        if len(listed) > MAX_LISTED_COMPARISONS:
            failed = [c for c in listed if not c.holds]
            listed = failed[:MAX_LISTED_COMPARISONS]
            if len(failed) > len(listed):
                blocks.append(Paragraph(f"First {len(listed)} of the {len(failed)} failing comparisons:"))
            elif failed:
                blocks.append(Paragraph("The failing comparisons:"))
        if listed:
            blocks.append(Bullets(tuple(c.text() for c in listed)))
    return blocks


def _traces(records: Mapping[RunKey, RunRecord], scenario: str, configs: Sequence[str], seed: int):
    found = {c: records.get(RunKey(scenario, c, seed)) for c in configs}
    traces = {c: r.trace for c, r in found.items() if r is not None and r.trace is not None}
    return traces if len(traces) == len(configs) else None


@dataclass(frozen=True)
class Drawing:
    """A figure still to draw: ``figures.<function>(*args)``, saved as ``name`` with ``caption``;
    its interactive plot is ``interactive.<PLOTS[function]>(*args, *plot_args)``."""

    name: str
    function: str
    args: tuple
    caption: str
    plot_args: tuple = ()


PLOTS = {
    "error_figure": "error_plot",
    "effort_figure": "effort_plot",
    "path_figure": "path_plot",
    "schedule_figure": "schedule_plot",
}
"""Each PNG figure's interactive counterpart in ``experiments.interactive``."""


DRAWING_COSTS = {"error_figure": 1.2, "effort_figure": 1.1, "path_figure": 0.4, "schedule_figure": 0.35}
"""CPU seconds a PNG figure takes to draw, about: the grids of bars cost most."""
PLOT_COST = 0.1
"""CPU seconds of an interactive plot, about."""


def _png(drawing: Drawing) -> bytes:
    return figures.png_bytes(getattr(figures, drawing.function)(*drawing.args))


def _plot(drawing: Drawing, div_id: str) -> str:
    plot = getattr(interactive, PLOTS[drawing.function])(*drawing.args, *drawing.plot_args)
    return interactive.plot_div(plot, div_id)


def figure_tasks(blocks: Sequence[Block | Drawing], plots: bool = False) -> list[Task]:
    """The tasks that draw every Drawing of ``blocks`` as PNG (``png/<name>``) and with ``plots``
    as an interactive plot too (``plot/<name>``); :func:`drawn` takes their results."""
    tasks = []
    for k, d in enumerate(b for b in blocks if isinstance(b, Drawing)):
        tasks.append(Task(f"png/{d.name}", _png, (d,), DRAWING_COSTS[d.function]))
        if plots:
            tasks.append(Task(f"plot/{d.name}", _plot, (d, f"plot-{k}"), PLOT_COST))
    return tasks


def drawn(
    blocks: Sequence[Block | Drawing], results: Mapping[str, Any]
) -> tuple[list[Block], dict[str, str]]:
    """``blocks`` with every Drawing replaced by its Image, and the interactive plots by figure
    name (those drawn), from the results of :func:`figure_tasks`."""
    images: list[Block] = [
        Image(b.name, results[f"png/{b.name}"], b.caption) if isinstance(b, Drawing) else b for b in blocks
    ]
    names = [b.name for b in blocks if isinstance(b, Drawing)]
    plots = {name: results[f"plot/{name}"] for name in names if f"plot/{name}" in results}
    return images, plots


def family_blocks(
    table: MetricTable,
    records: Mapping[RunKey, RunRecord],
    scenarios: Mapping[str, Scenario],
    trace_seed: int,
) -> list[Block | Drawing]:
    """Tables and figures per trajectory family; the figures as Drawings (:func:`figure_tasks`)."""
    band = figures.baseline_band(table, STATE_QUANTITIES + EFFORT_QUANTITIES)
    blocks: list[Block | Drawing] = [Heading(2, "Results per trajectory family")]
    if band is not None:
        blocks.append(
            Paragraph(
                "The grey band in every bar chart spans, per quantity, the best and the worst "
                "straight-line case (§7.1's baseline): "
                + "; ".join(
                    f"{SYMBOLS[q]} {band.low[q][1]} – {band.high[q][1]}" for q in ("E_x", "E_psi", "std_col")
                )
                + " (and so on for each quantity)."
            )
        )
    for group, members in GROUPS.items():
        present = [s for s in members if s in table.scenarios]
        if not present:
            continue
        blocks.append(Heading(3, GROUP_TITLES[group]))
        blocks.append(Paragraph("Average error E (Eq. 7), mean ± sample standard deviation over the seeds:"))
        blocks.append(quantity_table(table, present, STATE_QUANTITIES))
        blocks.append(
            Drawing(
                f"{group}-error.png",
                "error_figure",
                (table, group, band),
                f"Like {ERROR_FIGURES[group]}: {group} average error per configuration",
            )
        )
        blocks.append(Paragraph("Control effort, σ and max |δ| of each input:"))
        blocks.append(quantity_table(table, present, EFFORT_QUANTITIES))
        blocks.append(
            Drawing(
                f"{group}-effort.png",
                "effort_figure",
                (table, group, band),
                f"Like {EFFORT_FIGURES[group]}: {group} control effort per configuration",
            )
        )
        blocks.append(
            Paragraph(
                "Waypoint miss (mean closest horizontal approach to the waypoints flown at "
                "speed), flight time and completion (1 = End reached as planned):"
            )
        )
        blocks.append(quantity_table(table, present, ("wp_miss", "flight_time", "completed")))
        for s in present:
            traces = _traces(records, s, PATH_CONFIGS, trace_seed)
            if s in PATH_FIGURES and traces is not None:
                title = f"{s}: rendered and flown paths, seed {trace_seed}"
                blocks.append(
                    Drawing(
                        f"{s}-paths.png",
                        "path_figure",
                        (scenarios[s].mission, traces, title),
                        f"Like {PATH_FIGURES[s]}: {title} (nn and ss)",
                        (s, trace_seed),
                    )
                )
        traces = _traces(records, SCHEDULE_SCENARIO, SCHEDULE_CONFIGS, trace_seed)
        if SCHEDULE_SCENARIO in present and traces is not None:
            title = f"{SCHEDULE_SCENARIO}: speed schedule and flown speed, seed {trace_seed}"
            blocks.append(
                Drawing(
                    f"{SCHEDULE_SCENARIO}-schedule.png",
                    "schedule_figure",
                    (traces, title),
                    f"Like Fig. 13: {title} (sr and ss)",
                    (SCHEDULE_SCENARIO, trace_seed),
                )
            )
    return blocks


def summary_blocks(info: RunInfo, table: MetricTable, records: Mapping[RunKey, RunRecord]) -> list[Block]:
    flown = sum(r.metrics["flight_time"] for r in records.values())
    cpu = sum(r.wall_s for r in records.values())
    incomplete = sorted(k.label for k, r in records.items() if r.metrics["completed"] != 1.0)
    lines = [
        f"Suite {info.suite}: {len(table.scenarios)} scenarios × {len(table.configs)} configurations "
        f"({', '.join(table.configs)}) × {info.seeds} seeds = {len(records)} flights, "
        f"{flown:.0f} simulated seconds.",
        "Wind: 1 m/s in a randomly turning direction (plant.wind.TurningWind), seeded by the run's seed; "
        "the seeds are common to every configuration, so configurations are compared on the same winds.",
        f"Spline end tangents: {info.ends}. Variant: {info.variant}. "
        + (
            "Estimation off (true state), as §7.1."
            if info.estimator == "none"
            else f"Flown on the estimate ({info.estimator}: sensors and Kalman filter); "
            "E is the true vehicle's error against the reference."
        ),
        f"Backend: {info.backend}; wall time {info.wall_s:.1f} s ({info.cached} runs from the cache; "
        f"{cpu:.0f} s of flight computation when they were flown).",
        "Quantities (metrics.csv): " + ", ".join(QUANTITIES) + ".",
    ]
    if incomplete:
        lines.append(f"Runs that did not complete: {', '.join(incomplete)}.")
    else:
        lines.append("Every flight completed (End reached as planned).")
    return [Heading(1, "smoothflight campaign: §7 reproduced"), Bullets(tuple(lines))]


def report_blocks(
    info: RunInfo,
    table: MetricTable,
    results: Sequence[ClaimResult],
    records: Mapping[RunKey, RunRecord],
    scenarios: Mapping[str, Scenario],
    trace_seed: int = 0,
) -> list[Block | Drawing]:
    """The whole report, its figures still to draw (:func:`figure_tasks`, :func:`drawn`)."""
    family = family_blocks(table, records, scenarios, trace_seed)
    return summary_blocks(info, table, records) + claim_blocks(results) + family
