"""The statistics of a Monte Carlo study and its summary: the completion rate with its exact
(Clopper–Pearson) confidence interval, percentiles of every figure, CDF and histogram plots, and
the worst runs, as document blocks for summary.md and summary.html.

- Completion: k completed of n runs; the 95 % interval is Clopper–Pearson's, from the binomial
  distribution itself (``scipy.stats.binomtest(k, n).proportion_ci(method="exact")``): it never
  undercovers, which matters at rates near 1 where the normal approximation breaks.
- Percentiles 50, 90, 99 and the maximum of each figure over the runs that have it (a NaN — no
  touchdown, no flight samples — is left out and counted), numpy's linear interpolation between
  order statistics.
- Worst runs: the runs that did not complete first, then by the largest deviation from the
  reference (``max_deviation_m``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, NullLocator
from scipy.stats import binomtest

from smoothflight.experiments.document import Block, Heading, Image, Paragraph, Table
from smoothflight.experiments.figures import CONFIG_COLOURS, DPI, png_bytes
from smoothflight.experiments.outcomes import FIGURES, McResult

__all__ = [
    "CONFIDENCE",
    "PLOTTED",
    "completion_interval",
    "figure_percentiles",
    "summary_blocks",
    "worst_runs",
]

CONFIDENCE = 0.95
PERCENTILES = (50.0, 90.0, 99.0)

DISPLAY = {
    "flight_time_s": ("flight time", "s", 1.0),
    "E_x": ("E_x", "m", 1.0),
    "E_y": ("E_y", "m", 1.0),
    "E_z": ("E_z", "m", 1.0),
    "E_phi": ("E_φ", "deg", math.degrees(1.0)),
    "E_theta": ("E_θ", "deg", math.degrees(1.0)),
    "E_psi": ("E_ψ", "deg", math.degrees(1.0)),
    "E_vx": ("E_vx", "m/s", 1.0),
    "E_vy": ("E_vy", "m/s", 1.0),
    "E_vz": ("E_vz", "m/s", 1.0),
    "position_error_m": ("position error √(E_x²+E_y²+E_z²)", "m", 1.0),
    "max_deviation_m": ("max deviation |x − x_fsm|", "m", 1.0),
    "max_roll_rad": ("max |φ|", "deg", math.degrees(1.0)),
    "max_pitch_rad": ("max |θ|", "deg", math.degrees(1.0)),
    "wp_gap_max_m": ("worst waypoint approach", "m", 1.0),
    "wp_misses": ("waypoints missed (> 1 m)", "", 1.0),
    "touchdown_sink_mps": ("touchdown sink", "m/s", 1.0),
    "touchdown_ground_speed_mps": ("touchdown ground speed", "m/s", 1.0),
    **{f"{kind}_{key}": (f"{'σ' if kind == 'std' else 'max |δ|'} δ_{key}", "", 1.0)
       for key in ("col", "lon", "lat", "ped") for kind in ("std", "max")},
}
"""Each figure's label, display unit and scale from runs.csv's SI units."""

PLOTTED = (
    "position_error_m", "max_deviation_m", "wp_gap_max_m", "max_roll_rad", "touchdown_sink_mps",
    "std_col",
)
"""The figures drawn as CDFs and histograms (the histograms' counts on a log scale)."""


def completion_interval(completed: int, runs: int, level: float = CONFIDENCE) -> tuple[float, float]:
    """Clopper–Pearson interval of the completion rate; (NaN, NaN) without runs."""
    if runs == 0:
        return math.nan, math.nan
    interval = binomtest(completed, runs).proportion_ci(confidence_level=level, method="exact")
    return float(interval.low), float(interval.high)


def figure_percentiles(values: Sequence[float]) -> tuple[tuple[float, ...], int]:
    """(p50, p90, p99, max) of the finite values, and how many were NaN."""
    data = np.asarray(values, dtype=float)
    finite = data[np.isfinite(data)]
    missing = int(data.size - finite.size)
    if not finite.size:
        return (math.nan,) * (len(PERCENTILES) + 1), missing
    return (*(float(v) for v in np.percentile(finite, PERCENTILES)), float(finite.max())), missing


def worst_runs(results: Sequence[McResult], count: int) -> list[McResult]:
    """The ``count`` worst runs (module docstring)."""
    def badness(result: McResult) -> tuple[bool, float, int]:
        deviation = result.figures["max_deviation_m"]
        return result.completed, -(deviation if math.isfinite(deviation) else math.inf), result.run

    return sorted(results, key=badness)[:count]


def _shown(value: float, scale: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{value * scale:.4g}"


def _by_config(results: Sequence[McResult], configs: Sequence[str]) -> dict[str, list[McResult]]:
    return {config: [r for r in results if r.config == config] for config in configs}


def _count_label(value: float, _position: float | None) -> str:
    return f"{value:g}"


def distribution_figure(groups: dict[str, list[McResult]], cumulative: bool) -> Figure:
    """CDFs (``cumulative``) or histograms of ``PLOTTED``, one panel each, a line per configuration."""
    figure = Figure(figsize=(11, 6.5), dpi=DPI)
    # Fixed margins: a layout engine would measure every tick label first, a second rendering of
    # the figure that costs more than the first.
    figure.subplots_adjust(left=0.06, right=0.99, bottom=0.075, top=0.93, wspace=0.24, hspace=0.28)
    panels = figure.subplots(2, 3).ravel()
    for axes, name in zip(panels, PLOTTED, strict=True):
        label, unit, scale = DISPLAY[name]
        series = {}
        for config, rows in groups.items():
            values = np.array([r.figures[name] for r in rows], dtype=float) * scale
            series[config] = np.sort(values[np.isfinite(values)])
        every = np.concatenate(list(series.values()))
        if not every.size:
            continue
        # One set of bins per panel, so the configurations' bars line up.
        edges = np.histogram_bin_edges(every, bins=min(40, max(5, every.size // 25)))
        for config, values in series.items():
            if not values.size:
                continue
            colour = CONFIG_COLOURS.get(config, "k")
            if cumulative:
                fraction = np.arange(values.size + 1) / values.size
                axes.step(np.concatenate([values[:1], values]), fraction, where="post",
                          color=colour, label=f"{config} ({values.size} runs)")
            else:
                axes.hist(values, bins=edges, color=colour, alpha=0.6, label=f"{config} ({values.size} runs)")
        axes.set_xlabel(f"{label} ({unit})" if unit else label, fontsize=8)
        axes.set_ylabel("fraction of runs ≤ x" if cumulative else "runs (log scale)", fontsize=8)
        if not cumulative:
            axes.set_yscale("log")  # the tails, a few runs in a thousand, stay visible beside the bulk
            # Counts as plain numbers at the decades (1, 10, 100), no minor ticks: the default
            # 10ⁿ labels are mathtext, whose parser a fresh process builds first, and the minor
            # ticks are a third of the figure's rendering time.
            axes.yaxis.set_major_formatter(FuncFormatter(_count_label))
            axes.yaxis.set_minor_locator(NullLocator())
        axes.grid(True, linewidth=0.3)
        axes.tick_params(labelsize=7)
        if axes.has_data():
            axes.legend(fontsize=7, loc="lower right" if cumulative else "upper right")
    figure.suptitle("cumulative distribution over the runs" if cumulative else "histogram over the runs",
                    fontsize=10)
    return figure


def _distribution_png(groups: dict[str, list[McResult]], cumulative: bool) -> bytes:
    return png_bytes(distribution_figure(groups, cumulative))


def distribution_pngs(groups: dict[str, list[McResult]], workers: int = 1) -> list[bytes]:
    """The CDF and the histogram figures as PNG, on two local processes when ``workers`` > 1: the
    figures are independent, and drawing them one after the other was a fifth of a 40-run study."""
    kinds = (True, False)
    if workers > 1:
        with ProcessPoolExecutor(max_workers=len(kinds)) as pool:
            return list(pool.map(_distribution_png, [groups] * len(kinds), kinds))
    return [_distribution_png(groups, kind) for kind in kinds]


@dataclass(frozen=True)
class StudyText:
    """What the summary says about the study besides its runs."""

    title: str
    settings: tuple[str, ...]
    replay: dict[tuple[int, str], str]
    """The fly command that replays each of the worst runs, by (run, config)."""
    vary_names: tuple[str, ...]
    worst: int


def summary_blocks(
    results: Sequence[McResult], configs: Sequence[str], text: StudyText, workers: int = 1
) -> list[Block]:
    """The summary's blocks: settings, completion, percentiles, plots (``distribution_pngs`` on
    ``workers``), the worst runs."""
    groups = _by_config(results, configs)
    blocks: list[Block] = [Heading(1, text.title), Paragraph("; ".join(text.settings) + ".")]
    rows = []
    for config, group in groups.items():
        k, n = sum(r.completed for r in group), len(group)
        low, high = completion_interval(k, n)
        ends: dict[str, int] = {}
        for r in group:
            ends[r.outcome] = ends.get(r.outcome, 0) + 1
        rate = f"{100.0 * k / n:.2f} %" if n else "n/a"
        interval = f"[{100.0 * low:.2f} %, {100.0 * high:.2f} %]" if n else "n/a"
        reasons = ", ".join(f"{reason} {count}" for reason, count in sorted(ends.items()))
        rows.append((config, str(n), str(k), rate, interval, reasons))
    blocks += [
        Heading(2, "Completion"),
        Paragraph(f"A run completes when the FSM reaches End along the plan with a soft touchdown; the "
                  f"outcomes are those fly prints (a safe landing: the onboard monitor landed the vehicle "
                  f"before the mission's end). Interval: Clopper–Pearson, {100 * CONFIDENCE:.0f} % "
                  "confidence."),
        Table(("config", "runs", "completed", "rate", f"{100 * CONFIDENCE:.0f} % interval", "outcomes"),
              tuple(rows)),
        Heading(2, "Figures over the runs"),
        Paragraph("Percentiles over the runs that have the figure (NaN: no touchdown or no flight "
                  "samples, counted in the last column). Angles in degrees."),
    ]
    for config, group in groups.items():
        table = []
        for name in FIGURES:
            label, unit, scale = DISPLAY[name]
            values, missing = figure_percentiles([r.figures[name] for r in group])
            table.append((label, unit, *(_shown(v, scale) for v in values), str(missing)))
        blocks += [Heading(3, f"configuration {config}"),
                   Table(("figure", "unit", "p50", "p90", "p99", "max", "n/a"), tuple(table))]
    cdf, histogram = distribution_pngs(groups, workers)
    blocks += [
        Image("cdf.png", cdf, "Cumulative distributions of six figures over the runs"),
        Image("histogram.png", histogram, "Histograms of the same figures"),
        Heading(2, "Worst runs"),
        Paragraph("Runs that did not complete first, then the largest deviation from the reference. "
                  "Each command flies the run again with the same seed and drawn parameters."),
    ]
    worst = worst_runs(results, text.worst)
    head = ("run", "config", "seed", *text.vary_names, "outcome", "max deviation (m)",
            "position error (m)", "replay")
    blocks.append(Table(head, tuple(
        (str(r.run), r.config, str(r.seed), *(f"{d:.4g}" for d in r.draws), r.outcome,
         _shown(r.figures["max_deviation_m"], 1.0), _shown(r.figures["position_error_m"], 1.0),
         text.replay[(r.run, r.config)])
        for r in worst
    )))
    return blocks
