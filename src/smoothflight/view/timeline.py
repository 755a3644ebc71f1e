"""The viewer's time plots, one shared time axis: position error |x − x_fsm|, altitude and its
reference, speed and the schedule, φ θ ψ and their references, δ with the ±1 limits, rotor speed
Ω, and the state band (one row per track). A vertical cursor on each marks the slider's time."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from smoothflight.fsm.modes import Mode
from smoothflight.view.drawing import FIGURE_HEIGHT_PX, TRACK_COLOURS, drawn_rows, f32
from smoothflight.view.track import Track

__all__ = ["TIME_PLOTS", "cursors", "timeline_figure"]

TIME_PLOTS = ("error", "altitude", "speed", "attitude", "inputs", "rotor", "state")
"""The time plots, top to bottom."""

TIME_TITLES = {
    "error": "|x − x_fsm| (m)",
    "altitude": "altitude (m)",
    "speed": "speed (m/s)",
    "attitude": "φ θ ψ (°)",
    "inputs": "δ",
    "rotor": "Ω (rad/s)",
    "state": "state",
}

COMPONENT_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#7f7f7f")

COMPONENT_DASHES = ("solid", "dash", "dot", "dashdot", "longdash")

STATE_COLOURS = (
    "#c7c7c7",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#1f77b4",
    "#ff7f0e",
    "#9467bd",
    "#d62728",
    "#7f7f7f",
    "#aec7e8",
    "#98df8a",
)

OTHER_STATE_COLOURS = ("#fdb462", "#80b1d3", "#b3de69", "#fccde5", "#bebada", "#ffffb3", "#8dd3c7", "#fb8072")

ANGLES = ("φ", "θ", "ψ")

INPUTS = ("δ_col", "δ_lon", "δ_lat", "δ_ped", "δ_t")

FSM_ORDER = tuple(mode.label for mode in Mode)
"""The FSM's states in the order of its mode codes: their colours do not depend on the flight."""


def _broken(degrees: np.ndarray) -> np.ndarray:
    """An angle series with a gap (NaN) where it wraps from ±180° to ∓180°, so no line crosses the plot."""
    out = degrees.astype(float).copy()
    jumps = np.flatnonzero(np.abs(np.diff(out)) > 180.0)
    out[jumps] = np.nan
    return out


def _style(track: int, tracks: int, component: int) -> tuple[str, str]:
    """Colour and dash: one track colours its components; several are told apart by colour, their
    components by dash."""
    if tracks == 1:
        return COMPONENT_COLOURS[component % len(COMPONENT_COLOURS)], "solid"
    return TRACK_COLOURS[track % len(TRACK_COLOURS)], COMPONENT_DASHES[component % len(COMPONENT_DASHES)]


def _time_trace(
    track: Track,
    rows: np.ndarray,
    values: np.ndarray,
    name: str,
    unit: str,
    colour: str,
    dash: str,
    group: str,
    legend: bool,
    width: float = 1.3,
) -> go.Scatter:
    decimals = 2 if unit in ("°", "") else 3
    drawn = _broken(values[rows]) if unit == "°" else values[rows]
    return go.Scatter(
        x=f32(track.t_s[rows]),
        y=f32(drawn),
        mode="lines",
        name=name,
        legendgroup=group,
        showlegend=legend,
        line={"color": colour, "dash": dash, "width": width},
        hovertemplate=f"{name} %{{y:.{decimals}f}}{(' ' + unit) if unit and unit != '°' else unit}"
        f"<br>t %{{x:.2f}} s<extra>{track.label}</extra>",
    )


def _state_colours(tracks: Sequence[Track]) -> dict[str, str]:
    """The FSM's states in their fixed colours and order, then any other state names (a
    telemetry log's modes) in colours of their own."""
    seen = {b.state for t in tracks for b in t.bands}
    fixed = {s: STATE_COLOURS[k] for k, s in enumerate(FSM_ORDER) if s in seen}
    others = sorted(seen - set(fixed))
    return fixed | {s: OTHER_STATE_COLOURS[k % len(OTHER_STATE_COLOURS)] for k, s in enumerate(others)}


Placed = tuple[go.Scatter | go.Bar, str]
"""A trace and the time plot it goes in."""


def timeline_figure(tracks: Sequence[Track], t_cursor: float) -> go.Figure:
    """The time plots of ``tracks`` sharing one time axis, the cursor at ``t_cursor``."""
    timeline = make_subplots(rows=len(TIME_PLOTS), cols=1, shared_xaxes=True, vertical_spacing=0.018)
    row_of = {name: k + 1 for k, name in enumerate(TIME_PLOTS)}
    t_end = max(float(track.t_s[-1]) for track in tracks)
    t_start = min(float(track.t_s[0]) for track in tracks)
    placed: list[Placed] = []
    for k, track in enumerate(tracks):
        placed += _time_traces(track, k, len(tracks), drawn_rows(len(track.t_s)))
    placed.append(_limits(t_start, t_end))
    placed += _bands(tracks)
    # One call for every trace: adding them one at a time re-checks the figure's data each time.
    timeline.add_traces([trace for trace, _ in placed], rows=[row_of[plot] for _, plot in placed], cols=1)
    _timeline_layout(timeline, row_of, t_cursor, t_start, t_end)
    return timeline


def _time_traces(track: Track, k: int, n: int, rows: np.ndarray) -> list[Placed]:
    group = f"track{k}" if n > 1 else None
    colour = TRACK_COLOURS[k % len(TRACK_COLOURS)]
    legend_first = n == 1
    placed: list[Placed] = []

    def add(
        plot: str,
        values: np.ndarray,
        name: str,
        unit: str,
        component: int,
        dash: str | None = None,
        legend: bool = False,
        width: float = 1.3,
    ) -> None:
        c, d = _style(k, n, component)
        trace = _time_trace(track, rows, values, name, unit, c, dash or d, group or name, legend, width)
        placed.append((trace, plot))

    if track.error_m is not None:
        add("error", track.error_m, "|x − x_fsm|", "m", 0)
    add("altitude", -track.position_ned_m[:, 2], "altitude", "m", 0)
    if track.reference_ned_m is not None:
        add(
            "altitude",
            -track.reference_ned_m[:, 2],
            "altitude x_fsm",
            "m",
            1 if n == 1 else 0,
            "dash",
            width=1.0,
        )
    add("speed", track.speed_mps, "speed |v|", "m/s", 0)
    if track.schedule_mps is not None:
        add("speed", track.schedule_mps, "schedule |v_fsm|", "m/s", 1 if n == 1 else 0, "dash", width=1.0)
    degrees = np.degrees(track.attitude_rad)
    for a, name in enumerate(ANGLES):
        add("attitude", degrees[:, a], name, "°", a, legend=legend_first)
        if track.attitude_ref_rad is not None:
            ref = np.degrees(track.attitude_ref_rad[:, a])
            add("attitude", ref, f"{name}_ref", "°", a, "dot", width=1.0)
    if track.inputs is not None:
        for j, name in enumerate(INPUTS):
            add("inputs", track.inputs[:, j], name, "", j, legend=legend_first)
    if track.rotor_rad_s is not None:
        add("rotor", track.rotor_rad_s, "Ω", "rad/s", 0)
    if n > 1:
        # One legend entry per track, on a trace every track has.
        legend_entry = go.Scatter(
            x=[None],
            y=[None],
            mode="lines",
            name=track.label,
            legendgroup=f"track{k}",
            line={"color": colour},
            showlegend=True,
            hoverinfo="skip",
        )
        placed.append((legend_entry, "altitude"))
    return placed


def _limits(t0: float, t1: float) -> Placed:
    limits = go.Scatter(
        x=[t0, t1, None, t0, t1],
        y=[1.0, 1.0, None, -1.0, -1.0],
        mode="lines",
        name="δ limits ±1",
        line={"color": "black", "dash": "dash", "width": 1},
        hovertemplate="limit %{y:.0f}<extra></extra>",
    )
    return limits, "inputs"


def _bands(tracks: Sequence[Track]) -> list[Placed]:
    colours = _state_colours(tracks)
    placed: list[Placed] = []
    for state, colour in colours.items():
        spans = [(t.label, b) for t in tracks for b in t.bands if b.state == state]
        band = go.Bar(
            orientation="h",
            base=[b.t0_s for _, b in spans],
            x=[b.t1_s - b.t0_s for _, b in spans],
            y=[label for label, _ in spans],
            name=state,
            legendgroup="states",
            marker={"color": colour},
            customdata=[[b.t0_s, b.t1_s] for _, b in spans],
            width=0.8,
            hovertemplate=f"{state}<br>%{{customdata[0]:.2f}} – %{{customdata[1]:.2f}} s"
            "<extra>%{y}</extra>",
        )
        placed.append((band, "state"))
    return placed


def _axis(name: str, row: int) -> str:
    """Plotly's axis id of time plot ``row``."""
    return name if row == 1 else f"{name}{row}"


def cursors(t: float, plots: int) -> list[dict]:
    """The time cursor: a vertical line at ``t`` across each of the ``plots`` time plots."""
    return [
        {
            "type": "line",
            "xref": _axis("x", row),
            "yref": f"{_axis('y', row)} domain",
            "x0": t,
            "x1": t,
            "y0": 0,
            "y1": 1,
            "line": {"color": "black", "width": 1},
        }
        for row in range(1, plots + 1)
    ]


def _timeline_layout(figure: go.Figure, row_of: dict[str, int], t: float, t0: float, t1: float) -> None:
    axes: dict[str, dict] = {}
    for name, row in row_of.items():
        title = {"text": TIME_TITLES[name], "font": {"size": 10}}
        axes[f"yaxis{row if row > 1 else ''}"] = {"title": title, "tickfont": {"size": 9}}
        axes[f"xaxis{row if row > 1 else ''}"] = {"range": [t0, t1], "tickfont": {"size": 9}}
    axes[f"yaxis{row_of['inputs']}"]["range"] = [-1.15, 1.15]
    axes[f"yaxis{row_of['state']}"]["autorange"] = "reversed"
    # One update for every axis: each update_xaxes call walks the whole layout.
    figure.update_layout(
        height=FIGURE_HEIGHT_PX,
        margin={"l": 60, "r": 10, "t": 4, "b": 36},
        hovermode="closest",
        legend={"font": {"size": 10}, "tracegroupgap": 4, "y": 0.95},
        shapes=cursors(t, len(row_of)),
        barmode="overlay",
        **axes,
    )
    figure.update_xaxes(title={"text": "t (s)", "font": {"size": 10}}, row=row_of[TIME_PLOTS[-1]], col=1)
