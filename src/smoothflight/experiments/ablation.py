"""The ablation: the campaign under each single design choice taken from the paper, and all three.

Each variant of ``ABLATION`` flies the whole suite (its runs cached under ``cache/<slug>/``, so a
rerun flies only what changed), its claims are evaluated as the campaign's, and ``ablation.md`` /
``ablation.html`` set the verdicts side by side. For every claim whose verdict differs from the
default's, each comparison that flipped is listed with its effect (the paired per-seed difference
lower − upper under both variants, mean ± standard error: the seeds' noise). Each claim gets one
line naming the design choice its verdict rests on: the single changes that alter it.
"""

from __future__ import annotations

import math
import resource
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

import numpy as np

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.experiments import flight
from smoothflight.experiments.cache import RunCache
from smoothflight.experiments.campaign import backend_label
from smoothflight.experiments.claims import YAW_RANGE_DEG, ClaimResult, Comparison, evaluate_all
from smoothflight.experiments.document import Block, Bullets, Heading, Paragraph, Table, to_html, to_markdown
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.runner import Backend, RunFunction, run_all
from smoothflight.experiments.scenarios import GROUPS, RunKey, Suite, load_suite, run_keys
from smoothflight.experiments.table import MetricTable, table_from_records, variants_csv_text
from smoothflight.fsm.variant import ABLATION_VARIANTS, Variant
from smoothflight.sim.vehicle import Vehicle
from smoothflight.trajectory.plan import DEFAULT_ENDS, EndTangents

__all__ = ["ABLATION", "AblationOptions", "AblationOutcome", "AblationStep", "run_ablation"]


@dataclass(frozen=True)
class AblationStep:
    """One variant of the ablation: its folder name, the choice it makes, and the variant."""

    slug: str
    choice: str
    variant: Variant


CHOICES = {
    "smoothflight": "this implementation's defaults",
    "heading": "the paper's heading: atan2 of each step (§6.4)",
    "takeoff": "the ground start in the spline (Fig. 5, §7.1)",
    "render": "the paper's rendering u = l / l_i (§6.2)",
    "paper": "all three from the paper",
}

ABLATION = tuple(AblationStep(slug, CHOICES[slug], variant) for slug, variant in ABLATION_VARIANTS.items())
"""The default first (the reference every flip is measured from), the single changes, then all three."""

SINGLE = ("heading", "takeoff", "render")
TITLE = "smoothflight ablation: what each claim rests on"


@dataclass(frozen=True)
class AblationOptions:
    suite: Suite
    seeds: int
    out_dir: Path
    backend: Backend
    examples_dir: Path
    ends: EndTangents = DEFAULT_ENDS
    vehicle: Vehicle = field(default_factory=Vehicle)
    steps: tuple[AblationStep, ...] = ABLATION


@dataclass(frozen=True)
class AblationOutcome:
    tables: dict[str, MetricTable]
    claims: dict[str, tuple[ClaimResult, ...]]
    flown: int
    cached: int
    wall_s: float
    cpu_s: float


def _cpu_s() -> float:
    """CPU time of this process and its finished children (the local worker processes)."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run_ablation(
    options: AblationOptions, stream: TextIO | None = None, run_fn: RunFunction | None = None
) -> AblationOutcome:
    """Fly (or read back) every variant's campaign and write metrics.csv, ablation.md and .html."""
    stream = stream if stream is not None else sys.stderr
    run_fn = run_fn if run_fn is not None else flight.run_one
    start, cpu_start = time.monotonic(), _cpu_s()
    scenarios = load_suite(options.suite, options.examples_dir)
    keys = run_keys(options.suite, options.seeds)
    out = output_folder(options.out_dir)
    records: dict[str, dict[RunKey, RunRecord]] = {}
    cached = 0
    for step in options.steps:
        stream.write(f"ablation: {step.slug} ({step.variant.name})\n")
        records[step.slug], from_cache = run_all(
            keys, scenarios, run_fn, RunCache(out / "cache" / step.slug), options.backend, stream,
            options.ends, -1, "none", options.vehicle, step.variant,
        )
        cached += from_cache
    tables = {slug: table_from_records(keys, runs) for slug, runs in records.items()}
    claims = {slug: evaluate_all(table) for slug, table in tables.items()}
    atomic_write_text(
        out / "metrics.csv",
        variants_csv_text([(step.variant.name, keys, records[step.slug]) for step in options.steps]),
    )
    outcome = AblationOutcome(
        tables, claims, len(keys) * len(options.steps) - cached, cached,
        time.monotonic() - start, _cpu_s() - cpu_start,
    )
    blocks = ablation_blocks(options, outcome, backend_label(options.backend))
    atomic_write_text(out / "ablation.md", to_markdown(blocks))
    atomic_write_text(out / "ablation.html", to_html(blocks, TITLE))
    return outcome


def _short(result: ClaimResult) -> str:
    """A verdict cell: the verdict and how many comparisons hold."""
    if not result.comparisons:
        return result.verdict.value
    return f"{result.verdict.value} ({result.held}/{len(result.comparisons)})"


def _paired(table: MetricTable, comparison: Comparison) -> tuple[float, float]:
    """Mean and standard error of the per-seed difference lower − upper (display units)."""
    measure = comparison.measure
    difference = table.total(*comparison.lower, measure.quantities) - table.total(
        *comparison.upper, measure.quantities
    )
    spread = math.nan
    if difference.size > 1:
        spread = float(np.std(difference, ddof=1)) / math.sqrt(difference.size)
    return float(np.mean(difference)) * measure.scale, spread * measure.scale


def _case(side: tuple[str, str]) -> str:
    return f"{side[1]} @ {side[0]}"


def flips(
    base: ClaimResult, other: ClaimResult, base_table: MetricTable, other_table: MetricTable
) -> list[str]:
    """One line per comparison of the claim that holds under one variant and not the other."""
    lines = []
    for a, b in zip(base.comparisons, other.comparisons, strict=True):
        if a.holds == b.holds:
            continue
        unit = a.measure.unit
        mean_a, se_a = _paired(base_table, a)
        mean_b, se_b = _paired(other_table, b)
        lines.append(
            f"{a.measure.name}: {_case(a.lower)} − {_case(a.upper)} = {mean_a:+.3g} ± {se_a:.2g}{unit} "
            f"({'holds' if a.holds else 'fails'}) → {mean_b:+.3g} ± {se_b:.2g}{unit} "
            f"({'holds' if b.holds else 'fails'}); effect {mean_b - mean_a:+.3g}{unit}"
        )
    return lines


def rests_on(ident: str, claims: Mapping[str, Sequence[ClaimResult]], slugs: Sequence[str]) -> str:
    """Which design choices the claim's verdict rests on: the single changes that alter it."""
    index = [r.claim.ident for r in claims["smoothflight"]].index(ident)
    base = claims["smoothflight"][index]
    if not base.comparisons:
        return "not tested in this suite"
    changed = [s for s in slugs if s in SINGLE and claims[s][index].verdict is not base.verdict]
    verdict = {s: claims[s][index].verdict.value for s in slugs}
    if changed:
        return "rests on " + ", ".join(f"{s} ({verdict[s]} with the paper's)" for s in changed)
    if "paper" in claims and claims["paper"][index].verdict is not base.verdict:
        return f"rests on the three together (paper variant: {verdict['paper']}); no single change alters it"
    return "rests on none of the three: the same verdict under every variant"


def _yaw_table(steps: Sequence[AblationStep], tables: Mapping[str, MetricTable]) -> Table | None:
    squares = GROUPS["square"]
    base = tables[steps[0].slug]
    if not all(base.has(s, c, "E_psi") for s in squares for c in ("nn", "nr")):
        return None
    rows = []
    for step in steps:
        table = tables[step.slug]
        cells = [
            f"{math.degrees(table.mean(s, c, 'E_psi')):.2f} ± {math.degrees(table.spread(s, c, 'E_psi')):.2f}"
            for s in squares
            for c in ("nn", "nr")
        ]
        rows.append((step.slug, *cells))
    header = ("variant", *(f"{c} @ {s}" for s in squares for c in ("nn", "nr")))
    return Table(header, tuple(rows))


def ablation_blocks(options: AblationOptions, outcome: AblationOutcome, backend: str) -> list[Block]:
    """The document: what ran, the verdicts side by side, what rests on what, the flips."""
    steps = options.steps
    slugs = [step.slug for step in steps]
    claims, tables = outcome.claims, outcome.tables
    base = claims[slugs[0]]
    runs = len(run_keys(options.suite, options.seeds))
    blocks: list[Block] = [
        Heading(1, "Ablation: what each claim rests on"),
        Paragraph(
            f"Suite {options.suite.name}, {options.seeds} seeds: {runs} flights per variant × {len(steps)} "
            f"variants; {outcome.flown} flown, {outcome.cached} read from the cache. Spline end tangents: "
            f"{options.ends.value}. Backend: {backend}; wall time {outcome.wall_s:.1f} s, CPU time "
            f"{outcome.cpu_s:.1f} s (this process and its worker processes)."
        ),
        Table(
            ("variant", "choice", "heading", "takeoff", "render"),
            tuple(
                (s.slug, s.choice, s.variant.heading.value, s.variant.takeoff.value, s.variant.render.value)
                for s in steps
            ),
        ),
        Heading(2, "Verdicts"),
        Table(
            ("claim", *slugs),
            tuple(
                (result.claim.ident, *(_short(claims[slug][i]) for slug in slugs))
                for i, result in enumerate(base)
            ),
        ),
        Heading(2, "What each claim rests on"),
        Bullets(
            tuple(
                f"{r.claim.ident} ({r.claim.where}): {rests_on(r.claim.ident, claims, slugs)}." for r in base
            )
        ),
    ]
    yaw = _yaw_table(steps, tables)
    if yaw is not None:
        low, high = YAW_RANGE_DEG
        blocks += [
            Heading(2, "C8: yaw error of the non-smooth squares"),
            Paragraph(f"E_ψ (°, mean ± sd over the seeds) of nn and nr; the paper's is {low:g}–{high:g}°."),
            yaw,
        ]
    blocks.append(Heading(2, "The flips"))
    any_flip = False
    for i, result in enumerate(base):
        for slug in slugs[1:]:
            other = claims[slug][i]
            if not result.comparisons or other.verdict is result.verdict:
                continue
            any_flip = True
            lines = flips(result, other, tables[slugs[0]], tables[slug])
            blocks.append(
                Paragraph(
                    f"{result.claim.ident} under {slug}: {result.verdict.value} → {other.verdict.value} "
                    f"({result.held} → {other.held} of {len(result.comparisons)} comparisons hold; "
                    "per comparison, the paired per-seed difference lower − upper, mean ± standard error)."
                )
            )
            if other.note != result.note:
                lines.append(f"note: {result.note or '—'} → {other.note or '—'}")
            blocks.append(Bullets(tuple(lines) if lines else ("no single comparison flipped",)))
    if not any_flip:
        blocks.append(Paragraph("No verdict differs from the default's."))
    return blocks
