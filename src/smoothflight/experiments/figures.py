"""The figures of §7, drawn from the campaign's table and traces, written atomically as PNG.

- ``error_figure``: Figs. 6, 8, 14, 17 — E of each state (rows position, attitude, speed), bars per
  configuration grouped by scenario, with the seeds' spread as error bars;
- ``effort_figure``: Figs. 7, 9, 15, 18 — σ and max |δ| of each input;
- both shade the baseline band of §7.1: from the best to the worst straight-line case of each
  quantity, as the paper keeps "the best (sr at 1 m/s) and worst (nn at 5 m/s)" for every plot;
- ``path_figure``: Figs. 10–12 and 16 — the rendered path x_fsm against the flown one, from above;
- ``schedule_figure``: Fig. 13 — the scheduled speed |v_fsm| and the flown speed against time.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from smoothflight.atomic import atomic_save
from smoothflight.experiments.quantities import ANGLES, ATTITUDE, INPUTS, POSITION, SYMBOLS, VELOCITY
from smoothflight.experiments.record import Trace
from smoothflight.experiments.scenarios import GROUPS
from smoothflight.experiments.table import MetricTable
from smoothflight.mission import V_EPSILON, Mission

DPI = 110
CONFIG_COLOURS = {"nn": "#d62728", "nr": "#ff7f0e", "sn": "#9467bd", "sr": "#2ca02c", "ss": "#1f77b4"}
BAND_COLOUR = "0.85"
BAND_CUT_RATIO = 1.5
"""The y axis stops at 1.5 × the tallest bar (or the band's floor) when the band reaches higher."""
GROUP_AXIS = {"line": "line speed", "square": "square side", "circle": "circle radius", "complex": ""}
FLIGHT_MODES = (3, 4, 5, 6, 7, 8)
"""m₀ drawn in the figures: Takeoff … Pilot_assist, as sim.metrics averages."""


@dataclass(frozen=True)
class Band:
    """Per quantity, the lowest and highest straight-line case mean and which cases they are."""

    low: Mapping[str, tuple[float, str]]
    high: Mapping[str, tuple[float, str]]


def baseline_band(table: MetricTable, quantities: Sequence[str]) -> Band | None:
    """§7.1's shaded area from the straight-line cases present in ``table`` (None if there are none)."""
    lines = [s for s in GROUPS["line"] if s in table.scenarios]
    if not lines:
        return None
    low, high = {}, {}
    for q in quantities:
        cases = [
            (table.mean(s, c, q), f"{c} @ {s}") for s in lines for c in table.configs if table.has(s, c, q)
        ]
        low[q], high[q] = min(cases), max(cases)
    return Band(low, high)


def display_scale(quantity: str) -> float:
    return math.degrees(1.0) if quantity in ANGLES else 1.0


def display_unit(quantity: str) -> str:
    if quantity in ANGLES:
        return "deg"
    if quantity in POSITION:
        return "m"
    if quantity in VELOCITY:
        return "m/s"
    return ""


def tick_label(scenario: str) -> str:
    family, _, size = scenario.partition("-")
    units = {"line": " m/s", "square": " m", "circle": " m"}
    return f"{size}{units.get(family, '')}" if size else scenario


def _bars(
    axes,
    table: MetricTable,
    scenarios: Sequence[str],
    configs: Sequence[str],
    quantity: str,
    band: Band | None,
) -> None:
    scale = display_scale(quantity)
    width = 0.8 / len(configs)
    top = 0.0
    for j, config in enumerate(configs):
        present = [k for k, s in enumerate(scenarios) if table.has(s, config, quantity)]
        means = [table.mean(scenarios[k], config, quantity) * scale for k in present]
        spreads = [table.spread(scenarios[k], config, quantity) * scale for k in present]
        top = max([top, *(m + e for m, e in zip(means, spreads, strict=True))])
        offsets = np.array(present) - 0.4 + width * (j + 0.5)
        axes.bar(
            offsets,
            means,
            width,
            yerr=spreads if len(table.seeds) > 1 else None,
            color=CONFIG_COLOURS.get(config, "0.5"),
            label=config,
            zorder=2,
            error_kw={"elinewidth": 0.7, "capsize": 1.5},
        )
    if band is not None:
        low, high = band.low[quantity][0] * scale, band.high[quantity][0] * scale
        axes.axhspan(low, high, color=BAND_COLOUR, zorder=0, linewidth=0)
        # A band far above the bars would flatten them: cut it and say where it ends.
        limit = BAND_CUT_RATIO * max(top, low)
        if high > limit > 0.0:
            axes.set_ylim(0.0, limit)
            axes.annotate(
                f"band to {high:.3g}",
                (0.98, 0.97),
                xycoords="axes fraction",
                ha="right",
                va="top",
                fontsize=6,
                color="0.35",
            )
    axes.set_xticks(range(len(scenarios)), [tick_label(s) for s in scenarios], fontsize=7)
    axes.tick_params(axis="y", labelsize=7)
    unit = display_unit(quantity)
    axes.set_title(f"{SYMBOLS[quantity]}" + (f" ({unit})" if unit else ""), fontsize=8)
    axes.grid(True, axis="y", linewidth=0.3, zorder=1)


def _legend(figure: Figure, axes, band: Band | None) -> None:
    handles, labels = axes.get_legend_handles_labels()
    if band is not None:
        from matplotlib.patches import Patch

        handles.append(Patch(color=BAND_COLOUR))
        labels.append("straight-line best–worst")
    figure.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=7, frameon=False)


def error_figure(table: MetricTable, group: str, band: Band | None) -> Figure:
    """E of every state for one family (Figs. 6, 8, 14, 17)."""
    scenarios = [s for s in GROUPS[group] if s in table.scenarios]
    figure = Figure(figsize=(9.0, 7.5), dpi=DPI)
    # A fixed layout: the constrained engine costs more than drawing the bars.
    figure.subplots_adjust(left=0.07, right=0.98, top=0.93, bottom=0.1, hspace=0.4, wspace=0.25)
    grid = figure.subplots(3, 3)
    for row, quantities in enumerate((POSITION, ATTITUDE, VELOCITY)):
        for col, quantity in enumerate(quantities):
            _bars(grid[row, col], table, scenarios, table.configs, quantity, band)
    if GROUP_AXIS[group]:
        for axes in grid[-1]:
            axes.set_xlabel(GROUP_AXIS[group], fontsize=7)
    figure.suptitle(f"{group}: average error E (Eq. 7); bars mean over seeds, whiskers ±1 sd", fontsize=9)
    _legend(figure, grid[0, 0], band)
    return figure


def effort_figure(table: MetricTable, group: str, band: Band | None) -> Figure:
    """σ and max |δ| of every input for one family (Figs. 7, 9, 15, 18)."""
    scenarios = [s for s in GROUPS[group] if s in table.scenarios]
    figure = Figure(figsize=(10.0, 5.0), dpi=DPI)
    figure.subplots_adjust(left=0.06, right=0.98, top=0.9, bottom=0.14, hspace=0.4, wspace=0.3)
    grid = figure.subplots(2, 4)
    for row, stat in enumerate(("std", "max")):
        for col, name in enumerate(INPUTS):
            _bars(grid[row, col], table, scenarios, table.configs, f"{stat}_{name}", band)
    figure.suptitle(f"{group}: control effort, σ and max |δ| of each input (§7.1)", fontsize=9)
    _legend(figure, grid[0, 0], band)
    return figure


def _flight(trace: Trace) -> np.ndarray:
    return np.isin(trace.mode, FLIGHT_MODES)


def path_figure(mission: Mission, traces: Mapping[str, Trace], title: str) -> Figure:
    """Rendered (x_fsm) and flown paths from above, one panel per configuration (Figs. 10–12, 16)."""
    figure = Figure(figsize=(4.6 * len(traces), 4.8), dpi=DPI, layout="constrained")
    panels = np.atleast_1d(figure.subplots(1, len(traces)))
    points = np.array([(w.x, w.y) for w in mission.waypoints])
    hover = np.array([w.v <= V_EPSILON for w in mission.waypoints])
    for axes, (config, trace) in zip(panels, traces.items(), strict=True):
        keep = _flight(trace)
        axes.plot(
            trace.reference_ned_m[keep, 1],
            trace.reference_ned_m[keep, 0],
            color="0.45",
            linewidth=1.0,
            linestyle="--",
            label="rendered x_fsm",
        )
        axes.plot(
            trace.flown_ned_m[keep, 1],
            trace.flown_ned_m[keep, 0],
            color=CONFIG_COLOURS.get(config, "k"),
            linewidth=1.2,
            label="flown",
        )
        axes.plot(points[~hover, 1], points[~hover, 0], "o", color="k", markersize=3.5, label="waypoint")
        axes.plot(points[hover, 1], points[hover, 0], "*", color="tab:red", markersize=9, label="hover (*)")
        axes.set_title(config, fontsize=9)
        axes.set_xlabel("east y (m)", fontsize=8)
        axes.set_aspect("equal", adjustable="datalim")
        axes.grid(True, linewidth=0.3)
        axes.tick_params(labelsize=7)
    panels[0].set_ylabel("north x (m)", fontsize=8)
    panels[0].legend(fontsize=7, loc="best")
    figure.suptitle(title, fontsize=9)
    return figure


def schedule_figure(traces: Mapping[str, Trace], title: str) -> Figure:
    """Scheduled horizontal speed |v_fsm| and the flown speed against time (Fig. 13)."""
    figure = Figure(figsize=(9.0, 3.2 * len(traces)), dpi=DPI, layout="constrained")
    panels = np.atleast_1d(figure.subplots(len(traces), 1, sharex=True))
    for axes, (config, trace) in zip(panels, traces.items(), strict=True):
        keep = _flight(trace)
        axes.plot(
            trace.t_s[keep],
            trace.reference_speed_mps[keep],
            color="0.3",
            linewidth=1.2,
            label="scheduled |v_fsm|",
        )
        axes.plot(
            trace.t_s[keep],
            trace.speed_mps[keep],
            color=CONFIG_COLOURS.get(config, "k"),
            linewidth=1.0,
            label="flown",
        )
        axes.set_ylabel(f"{config}: speed (m/s)", fontsize=8)
        axes.grid(True, linewidth=0.3)
        axes.tick_params(labelsize=7)
        axes.legend(fontsize=7, loc="upper right")
    panels[-1].set_xlabel("time t (s)", fontsize=8)
    figure.suptitle(title, fontsize=9)
    return figure


def png_bytes(figure: Figure) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return buffer.getvalue()


def save_png(data: bytes, path: Path) -> None:
    atomic_save(path, lambda handle: handle.write(data))
