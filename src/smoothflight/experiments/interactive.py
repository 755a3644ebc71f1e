"""The report's figures as interactive plotly plots, the same content as ``figures``' PNGs, with
hover naming the scenario, the configuration, the seed and the value.

- ``error_plot``, ``effort_plot``: bars of the mean over the seeds (whiskers ±1 sample sd) per
  configuration and scenario, each seed's value as a dot on its bar, the straight-line band as a
  grey rectangle;
- ``path_plot``: the rendered and flown paths from above, one panel per configuration;
- ``schedule_plot``: the scheduled and the flown speed against time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import plotly.graph_objects as go
import plotly.io
from plotly.subplots import make_subplots

from smoothflight.experiments.figures import (
    CONFIG_COLOURS,
    FLIGHT_MODES,
    Band,
    display_scale,
    display_unit,
    tick_label,
)
from smoothflight.experiments.quantities import ATTITUDE, INPUTS, POSITION, SYMBOLS, VELOCITY
from smoothflight.experiments.record import Trace
from smoothflight.experiments.scenarios import GROUPS
from smoothflight.experiments.table import MetricTable
from smoothflight.mission import V_EPSILON, Mission

__all__ = ["effort_plot", "error_plot", "path_plot", "plot_div", "schedule_plot"]

BAND_COLOUR = "rgba(180,180,180,0.35)"
SEED_DOT = {"color": "black", "opacity": 0.6, "size": 4}


@dataclass
class _Panels:
    """What the panels of a grid add to its figure, gathered so that the layout is updated once
    (each add_hrect or update_xaxes walks the whole figure) and the traces written as plotly.js's
    trace specs, in the form and order plotly's own checked traces take (properties sorted, then
    the type and the axes): hundreds of small traces, which plotly would check one at a time."""

    traces: list[dict[str, Any]] = field(default_factory=list)
    shapes: list[dict[str, Any]] = field(default_factory=list)
    axes: dict[str, dict[str, Any]] = field(default_factory=dict)

    def add(self, kind: str, axis: str, properties: dict[str, Any]) -> None:
        ordered = {key: properties[key] for key in sorted(properties)}
        self.traces.append(ordered | {"type": kind, "xaxis": f"x{axis}", "yaxis": f"y{axis}"})


def _bars(
    panels: _Panels,
    axis: str,
    table: MetricTable,
    scenarios: Sequence[str],
    quantity: str,
    band: Band | None,
    legend: bool,
) -> None:
    scale, unit = display_scale(quantity), display_unit(quantity)
    shown = f" {unit}" if unit else ""
    ticks = [tick_label(s) for s in scenarios]
    for config in table.configs:
        present = [s for s in scenarios if table.has(s, config, quantity)]
        if not present:
            continue
        x = [tick_label(s) for s in present]
        means = [table.mean(s, config, quantity) * scale for s in present]
        spreads = [table.spread(s, config, quantity) * scale for s in present]
        colour = CONFIG_COLOURS.get(config, "#7f7f7f")
        panels.add(
            "bar",
            axis,
            {
                "x": x,
                "y": means,
                "name": config,
                "legendgroup": config,
                "showlegend": legend,
                "offsetgroup": config,
                "marker": {"color": colour},
                "error_y": {
                    "array": spreads, "thickness": 1, "type": "data", "visible": len(table.seeds) > 1
                },
                "customdata": [
                    [s, config, len(table.seeds), sd] for s, sd in zip(present, spreads, strict=True)
                ],
                "hovertemplate": f"scenario %{{customdata[0]}}<br>configuration %{{customdata[1]}}<br>"
                f"mean over %{{customdata[2]}} seeds: {SYMBOLS[quantity]} %{{y:.4g}}{shown}"
                + (" ± %{customdata[3]:.2g}" if len(table.seeds) > 1 else "")
                + "<extra></extra>",
            },
        )
        dots_x, dots_y, dots_data = [], [], []
        for s in present:
            for seed, value in zip(table.seeds, table.get(s, config, quantity), strict=True):
                dots_x.append(tick_label(s))
                dots_y.append(float(value) * scale)
                dots_data.append([s, config, seed])
        panels.add(
            "scatter",
            axis,
            {
                "x": dots_x,
                "y": dots_y,
                "mode": "markers",
                "marker": dict(SEED_DOT),
                "offsetgroup": config,
                "legendgroup": config,
                "showlegend": False,
                "customdata": dots_data,
                "name": f"{config} seeds",
                "hovertemplate": f"scenario %{{customdata[0]}}<br>configuration %{{customdata[1]}}<br>seed "
                f"%{{customdata[2]}}: {SYMBOLS[quantity]} %{{y:.4g}}{shown}<extra></extra>",
            },
        )
    if band is not None:
        low, high = band.low[quantity][0] * scale, band.high[quantity][0] * scale
        # add_hrect's rectangle: the panel's whole width, the band's height on its y axis.
        panels.shapes.append(
            {
                "type": "rect",
                "x0": 0,
                "x1": 1,
                "xref": f"x{axis} domain",
                "y0": low,
                "y1": high,
                "yref": f"y{axis}",
                "fillcolor": BAND_COLOUR,
                "line": {"width": 0},
                "layer": "below",
            }
        )
    panels.axes[f"xaxis{axis}"] = {"categoryorder": "array", "categoryarray": ticks, "tickfont": {"size": 9}}
    panels.axes[f"yaxis{axis}"] = {"tickfont": {"size": 9}}


def _grid(
    table: MetricTable, group: str, band: Band | None, grid: Sequence[Sequence[str]], title: str
) -> dict[str, Any]:
    scenarios = [s for s in GROUPS[group] if s in table.scenarios]
    titles = [SYMBOLS[q] + (f" ({display_unit(q)})" if display_unit(q) else "") for row in grid for q in row]
    figure = make_subplots(
        rows=len(grid),
        cols=len(grid[0]),
        subplot_titles=titles,
        vertical_spacing=0.1,
        horizontal_spacing=0.06,
    )
    panels = _Panels()
    for r, quantities in enumerate(grid):
        for c, quantity in enumerate(quantities):
            number = r * len(grid[0]) + c + 1
            # plotly's axis ids: x, y for the first panel, then x2, y2, … row by row.
            axis = str(number) if number > 1 else ""
            _bars(panels, axis, table, scenarios, quantity, band, legend=number == 1)
    if panels.shapes:
        figure.update_layout(shapes=panels.shapes)
    figure.update_layout(panels.axes)
    figure.update_layout(
        title={"text": title, "font": {"size": 13}},
        barmode="group",
        height=260 * len(grid) + 80,
        margin={"l": 40, "r": 10, "t": 60, "b": 30},
        legend={"orientation": "h", "y": -0.06},
        hovermode="closest",
        scattermode="group",
    )
    figure.update_annotations(font_size=11)
    spec = figure.to_dict()
    spec["data"] = panels.traces
    return spec


def error_plot(table: MetricTable, group: str, band: Band | None) -> dict[str, Any]:
    """E of every state for one family (Figs. 6, 8, 14, 17)."""
    title = f"{group}: average error E (Eq. 7); bars mean over seeds, whiskers ±1 sd, dots each seed"
    return _grid(table, group, band, (POSITION, ATTITUDE, VELOCITY), title)


def effort_plot(table: MetricTable, group: str, band: Band | None) -> dict[str, Any]:
    """σ and max |δ| of every input for one family (Figs. 7, 9, 15, 18)."""
    grid = tuple(tuple(f"{stat}_{name}" for name in INPUTS) for stat in ("std", "max"))
    return _grid(table, group, band, grid, f"{group}: control effort, σ and max |δ| of each input (§7.1)")


def _flight(trace: Trace) -> np.ndarray:
    return np.isin(trace.mode, FLIGHT_MODES)


def path_plot(
    mission: Mission, traces: Mapping[str, Trace], title: str, scenario: str, seed: int
) -> go.Figure:
    """Rendered (x_fsm) and flown paths from above, one panel per configuration (Figs. 10–12, 16)."""
    figure = make_subplots(rows=1, cols=len(traces), subplot_titles=list(traces), horizontal_spacing=0.05)
    points = np.array([(w.x, w.y) for w in mission.waypoints])
    hover = np.array([w.v <= V_EPSILON for w in mission.waypoints])
    for c, (config, trace) in enumerate(traces.items(), start=1):
        keep = _flight(trace)
        where = f"scenario {scenario}<br>configuration {config}<br>seed {seed}"
        for name, path, style in (
            ("rendered x_fsm", trace.reference_ned_m, {"color": "#737373", "dash": "dash", "width": 1}),
            ("flown", trace.flown_ned_m, {"color": CONFIG_COLOURS.get(config, "black"), "width": 1.5}),
        ):
            figure.add_trace(
                go.Scatter(
                    x=path[keep, 1],
                    y=path[keep, 0],
                    mode="lines",
                    name=name,
                    line=style,
                    legendgroup=name,
                    showlegend=c == 1,
                    customdata=trace.t_s[keep],
                    hovertemplate=f"{where}<br>{name}: north %{{y:.2f}} m, east %{{x:.2f}} m"
                    "<br>t %{customdata:.1f} s<extra></extra>",
                ),
                row=1,
                col=c,
            )
        for label, mask, marker in (
            ("waypoint", ~hover, {"color": "black", "size": 6}),
            ("hover waypoint", hover, {"color": "#d62728", "size": 11, "symbol": "star"}),
        ):
            figure.add_trace(
                go.Scatter(
                    x=points[mask, 1],
                    y=points[mask, 0],
                    mode="markers",
                    name=label,
                    marker=marker,
                    legendgroup=label,
                    showlegend=c == 1,
                    hovertemplate=f"{label}: north %{{y:.1f}} m, east %{{x:.1f}} m<extra></extra>",
                ),
                row=1,
                col=c,
            )
        figure.update_xaxes(title={"text": "east y (m)"}, row=1, col=c)
        figure.update_yaxes(scaleanchor=f"x{'' if c == 1 else c}", row=1, col=c)
    figure.update_yaxes(title={"text": "north x (m)"}, row=1, col=1)
    figure.update_layout(
        title={"text": title, "font": {"size": 13}},
        height=460,
        margin={"l": 50, "r": 10, "t": 60, "b": 40},
        hovermode="closest",
    )
    return figure


def schedule_plot(traces: Mapping[str, Trace], title: str, scenario: str, seed: int) -> go.Figure:
    """Scheduled horizontal speed |v_fsm| and the flown speed against time (Fig. 13)."""
    figure = make_subplots(rows=len(traces), cols=1, shared_xaxes=True, subplot_titles=list(traces))
    for r, (config, trace) in enumerate(traces.items(), start=1):
        keep = _flight(trace)
        where = f"scenario {scenario}<br>configuration {config}<br>seed {seed}"
        for name, speed, style in (
            ("scheduled |v_fsm|", trace.reference_speed_mps, {"color": "#4d4d4d", "width": 1.5}),
            ("flown", trace.speed_mps, {"color": CONFIG_COLOURS.get(config, "black"), "width": 1}),
        ):
            figure.add_trace(
                go.Scatter(
                    x=trace.t_s[keep],
                    y=speed[keep],
                    mode="lines",
                    name=name,
                    line=style,
                    legendgroup=name,
                    showlegend=r == 1,
                    hovertemplate=f"{where}<br>{name} %{{y:.3f}} m/s<br>t %{{x:.1f}} s<extra></extra>",
                ),
                row=r,
                col=1,
            )
        figure.update_yaxes(title={"text": f"{config}: speed (m/s)"}, row=r, col=1)
    figure.update_xaxes(title={"text": "time t (s)"}, row=len(traces), col=1)
    figure.update_layout(
        title={"text": title, "font": {"size": 13}},
        height=300 * len(traces) + 60,
        margin={"l": 50, "r": 10, "t": 60, "b": 40},
        hovermode="closest",
    )
    return figure


def plot_div(figure: go.Figure | dict[str, Any], div_id: str) -> str:
    """The figure (or its spec) as a ``<div>`` and its script, for a page that loads plotly.js once."""
    return str(
        plotly.io.to_html(  # checked as it was built
            figure, full_html=False, include_plotlyjs=False, div_id=div_id, config={"displaylogo": False},
            validate=False,
        )
    )
