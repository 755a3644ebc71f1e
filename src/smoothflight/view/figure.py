"""The viewer's plotly figure of one or more tracks: the 3-D path beside linked time plots, and a
time slider with a play button that moves each vehicle marker, its body-axes triad and a cursor
on every time plot (plotly frames: one per slider step).

The 3-D view is east, north, up (x_ned's y, x, −z): right-handed, altitude up, at equal scale.
The drawn series are decimated to at most ``MAX_DRAWN`` samples per track (every k-th sample and
the last); the markers of the frames are the track's own samples, the last one at or before the
step's time, so a marker sits where the log says the vehicle was at that time.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots
from scipy.spatial.transform import Rotation

from smoothflight.view.track import Marks, Track

__all__ = [
    "DISPLAY_DECIMALS",
    "MAX_DRAWN",
    "MAX_STEPS",
    "TIME_PLOTS",
    "ViewFigure",
    "cursors",
    "drawn_rows",
    "enu",
    "step_rows",
    "view_figure",
]

MAX_DRAWN = 3000
"""Samples drawn per series and track: a 500 s flight at 50 Hz is drawn every 0.18 s."""
MAX_STEPS = 300
"""Slider steps (frames) over the longest track."""
DISPLAY_DECIMALS = 3
"""Marker positions are given to the page in mm (and shown so on hover)."""
TRIAD_SHARE = 0.04
"""Body-axes triad length as a share of the path's largest extent (at least ``TRIAD_MIN_M``)."""
TRIAD_MIN_M = 1.0
FIGURE_HEIGHT_PX = 860
PLAY_FRAME_MS = 100
"""The play button's pace: a frame every 0.1 s (the browser may take longer to draw one)."""
MIN_HEIGHT_SHARE = 0.3
"""The 3-D view's height is at least this share of its width (the altitude axis is then stretched)."""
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
TRACK_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")
COMPONENT_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#7f7f7f")
COMPONENT_DASHES = ("solid", "dash", "dot", "dashdot", "longdash")
AXIS_COLOURS = ("#e41a1c", "#4daf4a", "#377eb8")
"""Body x (forward), y (right), z (down) of the triad."""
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
FSM_ORDER = (
    "Off",
    "Ground",
    "Runup",
    "Takeoff",
    "Hover",
    "WP_follow",
    "WP_land",
    "Descent",
    "Pilot_assist",
    "End",
)
"""The FSM's states in the order of its mode codes: their colours do not depend on the flight."""


@dataclass(frozen=True)
class ViewFigure:
    """The 3-D figure (with the slider and its frames) and the time plots, and what the page's
    script needs: the vehicle markers' trace indices, the slider steps' times (s) and the
    markers' NED positions (m) at each step, per track."""

    scene: go.Figure
    timeline: go.Figure
    marker_traces: tuple[int, ...]
    step_times_s: tuple[float, ...]
    markers_ned_m: tuple[tuple[tuple[float, float, float], ...], ...]
    labels: tuple[str, ...]


def enu(ned: np.ndarray) -> np.ndarray:
    """NED positions (…, 3) as the 3-D view's east, north, up."""
    return np.stack([ned[..., 1], ned[..., 0], -ned[..., 2]], axis=-1)


def drawn_rows(n: int, limit: int = MAX_DRAWN) -> np.ndarray:
    """Indices of the samples drawn of a series of ``n``: every k-th (k = ⌈n / limit⌉) and the last."""
    if n <= limit:
        return np.arange(n)
    rows = np.arange(0, n, math.ceil(n / limit))
    return rows if rows[-1] == n - 1 else np.append(rows, n - 1)


def step_rows(t_s: np.ndarray, step_times_s: np.ndarray) -> np.ndarray:
    """For each step time, the track's last sample at or before it (its first before it starts)."""
    return np.clip(np.searchsorted(t_s, step_times_s, side="right") - 1, 0, len(t_s) - 1)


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


def _f32(values: np.ndarray) -> np.ndarray:
    """Drawn values as float32 (a µm at a km, 30 µs at 500 s): half the page of float64."""
    return np.asarray(values, dtype=np.float32)


def _body_axes(attitude_rad: np.ndarray) -> np.ndarray:
    """(3, 3) columns: the body x, y, z axes in NED for φ, θ, ψ (Z-Y-X Euler angles, Fig. 1)."""
    phi, theta, psi = attitude_rad
    return Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()


def _triad(position_ned: np.ndarray, attitude_rad: np.ndarray, length_m: float) -> list[dict]:
    """The three axis segments of the triad at one sample, as 3-D trace data (east, north, up)."""
    axes = _body_axes(attitude_rad)
    segments = []
    for k in range(3):
        ends = enu(np.vstack([position_ned, position_ned + length_m * axes[:, k]]))
        segments.append(
            {
                "type": "scatter3d",
                "x": [round(float(v), DISPLAY_DECIMALS) for v in ends[:, 0]],
                "y": [round(float(v), DISPLAY_DECIMALS) for v in ends[:, 1]],
                "z": [round(float(v), DISPLAY_DECIMALS) for v in ends[:, 2]],
            }
        )
    return segments


def _marker(position_ned: np.ndarray) -> dict:
    e, n, u = (round(float(v), DISPLAY_DECIMALS) for v in enu(position_ned))
    return {"type": "scatter3d", "x": [e], "y": [n], "z": [u]}


def _extent(tracks: Sequence[Track], marks: Sequence[Marks]) -> tuple[np.ndarray, np.ndarray]:
    points = [enu(track.position_ned_m) for track in tracks]
    points += [enu(track.reference_ned_m) for track in tracks if track.reference_ned_m is not None]
    points += [enu(m.position_ned_m) for m in marks]
    stacked = np.vstack(points)
    stacked = stacked[np.all(np.isfinite(stacked), axis=1)]
    return stacked.min(axis=0), stacked.max(axis=0)


def _ground(low: np.ndarray, high: np.ndarray) -> go.Surface:
    margin = 0.1 * max(float(np.max(high[:2] - low[:2])), 10.0)
    xs = [low[0] - margin, high[0] + margin]
    ys = [low[1] - margin, high[1] + margin]
    return go.Surface(
        x=xs,
        y=ys,
        z=[[0.0, 0.0], [0.0, 0.0]],
        colorscale=[[0, "#b5c99a"], [1, "#b5c99a"]],
        showscale=False,
        opacity=0.45,
        hoverinfo="skip",
        name="ground",
        showlegend=False,
    )


def _waypoint_traces(marks: Marks, mission: str) -> list[go.Scatter3d]:
    points = enu(marks.position_ned_m)
    numbers = [str(k + 1) for k in range(len(points))]
    hover = [
        f"{mission} waypoint {k + 1}<br>x {p[0]:.2f} m, y {p[1]:.2f} m, alt {-p[2]:.2f} m"
        + (f"<br>hover {h:g} s" if h > 0 else "")
        for k, (p, h) in enumerate(zip(marks.position_ned_m, marks.hover_s, strict=True))
    ]
    traces = [
        go.Scatter3d(
            x=points[:, 0],
            y=points[:, 1],
            z=points[:, 2],
            mode="markers+text",
            text=numbers,
            textposition="top center",
            hovertext=hover,
            hoverinfo="text",
            name="waypoints (numbered)",
            marker={"size": 4, "color": "black"},
            textfont={"size": 11},
        )
    ]
    held = (marks.hover_s > 0) | marks.hovers
    if held.any():
        traces.append(
            go.Scatter3d(
                x=points[held, 0],
                y=points[held, 1],
                z=points[held, 2],
                mode="markers",
                hovertext=[h for h, keep in zip(hover, held, strict=True) if keep],
                hoverinfo="text",
                name="hover waypoints",
                marker={
                    "size": 8,
                    "color": "rgba(0,0,0,0)",
                    "line": {"color": "#d62728", "width": 3},
                    "symbol": "diamond",
                },
            )
        )
    return traces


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
        x=_f32(track.t_s[rows]),
        y=_f32(drawn),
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


def view_figure(tracks: Sequence[Track], marks: Sequence[tuple[str, Marks]] = ()) -> ViewFigure:
    """The figure of ``tracks`` with the waypoints of ``marks`` (mission name, waypoints)."""
    scene = go.Figure()
    timeline = make_subplots(rows=len(TIME_PLOTS), cols=1, shared_xaxes=True, vertical_spacing=0.018)
    row_of = {name: k + 1 for k, name in enumerate(TIME_PLOTS)}
    n = len(tracks)
    low, high = _extent(tracks, [m for _, m in marks])
    triad_m = max(TRIAD_MIN_M, TRIAD_SHARE * float(np.max(high - low)))
    scene.add_trace(_ground(low, high))
    for mission, waypoints in marks:
        for trace in _waypoint_traces(waypoints, mission):
            scene.add_trace(trace)
    marker_traces: list[int] = []
    triad_traces: list[int] = []
    t_end = max(float(track.t_s[-1]) for track in tracks)
    t_start = min(float(track.t_s[0]) for track in tracks)
    longest = max(tracks, key=lambda track: float(track.t_s[-1]))
    picks = np.unique(
        np.linspace(0, len(longest.t_s) - 1, min(MAX_STEPS, len(longest.t_s))).round().astype(int)
    )
    step_times = longest.t_s[picks]
    for k, track in enumerate(tracks):
        colour = TRACK_COLOURS[k % len(TRACK_COLOURS)]
        group = f"track{k}"
        rows = drawn_rows(len(track.t_s))
        path = enu(track.position_ned_m[rows])
        scene.add_trace(
            go.Scatter3d(
                x=_f32(path[:, 0]),
                y=_f32(path[:, 1]),
                z=_f32(path[:, 2]),
                mode="lines",
                name=f"{track.label}: flown",
                legendgroup=group,
                line={"color": colour, "width": 4},
                customdata=_f32(track.t_s[rows]),
                hovertemplate="east %{x:.2f} m<br>north %{y:.2f} m<br>alt %{z:.2f} m<br>t %{customdata:.2f} s"
                f"<extra>{track.label} flown</extra>",
            ),
        )
        if track.reference_ned_m is not None:
            ref = enu(track.reference_ned_m[rows])
            scene.add_trace(
                go.Scatter3d(
                    x=_f32(ref[:, 0]),
                    y=_f32(ref[:, 1]),
                    z=_f32(ref[:, 2]),
                    mode="lines",
                    name=f"{track.label}: reference x_fsm",
                    legendgroup=group,
                    line={"color": colour, "width": 2, "dash": "dash"},
                    opacity=0.6,
                    hovertemplate="east %{x:.2f} m<br>north %{y:.2f} m<br>alt %{z:.2f} m"
                    f"<extra>{track.label} x_fsm</extra>",
                ),
            )
        first = step_rows(track.t_s, step_times[:1])[0]
        marker_traces.append(len(scene.data))
        scene.add_trace(
            go.Scatter3d(
                **{k: v for k, v in _marker(track.position_ned_m[first]).items() if k != "type"},
                mode="markers",
                name=f"{track.label}: vehicle",
                legendgroup=group,
                showlegend=False,
                marker={"size": 6, "color": colour, "line": {"color": "black", "width": 1}},
                hovertemplate="vehicle<br>east %{x:.3f} m<br>north %{y:.3f} m<br>alt %{z:.3f} m"
                f"<extra>{track.label}</extra>",
            ),
        )
        for axis, segment in enumerate(
            _triad(track.position_ned_m[first], track.attitude_rad[first], triad_m)
        ):
            triad_traces.append(len(scene.data))
            scene.add_trace(
                go.Scatter3d(
                    **{k: v for k, v in segment.items() if k != "type"},
                    mode="lines",
                    name=f"body {'xyz'[axis]}",
                    legendgroup=group,
                    showlegend=False,
                    line={"color": AXIS_COLOURS[axis], "width": 6},
                    hoverinfo="skip",
                ),
            )
        _add_time_traces(timeline, track, k, n, rows, row_of)
    _add_limits(timeline, t_start, t_end, row_of["inputs"])
    _add_bands(timeline, tracks, row_of["state"])
    frames, markers = _frames(tracks, step_times, marker_traces, triad_traces, triad_m)
    scene.frames = frames
    _scene_layout(scene, step_times, low, high)
    _timeline_layout(timeline, row_of, float(step_times[0]), t_start, t_end)
    return ViewFigure(
        scene,
        timeline,
        tuple(marker_traces),
        tuple(float(t) for t in step_times),
        markers,
        tuple(t.label for t in tracks),
    )


def _add_time_traces(
    figure: go.Figure, track: Track, k: int, n: int, rows: np.ndarray, row_of: dict[str, int]
) -> None:
    group = f"track{k}" if n > 1 else None
    colour = TRACK_COLOURS[k % len(TRACK_COLOURS)]
    legend_first = n == 1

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
        figure.add_trace(
            _time_trace(track, rows, values, name, unit, c, dash or d, group or name, legend, width),
            row=row_of[plot],
            col=1,
        )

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
        figure.add_trace(
            go.Scatter(
                x=[None],
                y=[None],
                mode="lines",
                name=track.label,
                legendgroup=f"track{k}",
                line={"color": colour},
                showlegend=True,
                hoverinfo="skip",
            ),
            row=row_of["altitude"],
            col=1,
        )


def _add_limits(figure: go.Figure, t0: float, t1: float, row: int) -> None:
    figure.add_trace(
        go.Scatter(
            x=[t0, t1, None, t0, t1],
            y=[1.0, 1.0, None, -1.0, -1.0],
            mode="lines",
            name="δ limits ±1",
            line={"color": "black", "dash": "dash", "width": 1},
            hovertemplate="limit %{y:.0f}<extra></extra>",
        ),
        row=row,
        col=1,
    )


def _add_bands(figure: go.Figure, tracks: Sequence[Track], row: int) -> None:
    colours = _state_colours(tracks)
    for state, colour in colours.items():
        spans = [(t.label, b) for t in tracks for b in t.bands if b.state == state]
        figure.add_trace(
            go.Bar(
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
            ),
            row=row,
            col=1,
        )


def _aspect(low: np.ndarray, high: np.ndarray) -> dict[str, float]:
    """Equal scale on east and north; altitude at that scale too, but stretched to at least
    ``MIN_HEIGHT_SHARE`` of the wider side, so a flight low over a long path still shows its climb."""
    span = np.maximum(high - low, 1.0)
    wide = float(max(span[0], span[1]))
    return {
        "x": float(span[0]) / wide,
        "y": float(span[1]) / wide,
        "z": max(float(span[2]) / wide, MIN_HEIGHT_SHARE),
    }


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


def _frames(
    tracks: Sequence[Track],
    step_times: np.ndarray,
    marker_traces: list[int],
    triad_traces: list[int],
    triad_m: float,
) -> tuple[list[go.Frame], tuple[tuple[tuple[float, float, float], ...], ...]]:
    """One frame per slider step: each track's marker and triad at its sample in force."""
    indices = [step_rows(track.t_s, step_times) for track in tracks]
    frames, markers = [], []
    for j in range(len(step_times)):
        data: list[dict] = []
        traces: list[int] = []
        at_step = []
        for k, track in enumerate(tracks):
            row = indices[k][j]
            data.append(_marker(track.position_ned_m[row]))
            traces.append(marker_traces[k])
            data.extend(_triad(track.position_ned_m[row], track.attitude_rad[row], triad_m))
            traces.extend(triad_traces[3 * k : 3 * k + 3])
            at_step.append(tuple(round(float(v), DISPLAY_DECIMALS) for v in track.position_ned_m[row]))
        markers.append(tuple(at_step))
        frames.append(go.Frame(name=str(j), data=data, traces=traces))
    return frames, tuple(zip(*markers, strict=True))


def _scene_layout(figure: go.Figure, step_times: np.ndarray, low: np.ndarray, high: np.ndarray) -> None:
    animate = {"mode": "immediate", "frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0}}
    play = {
        "mode": "immediate",
        "fromcurrent": True,
        "frame": {"duration": PLAY_FRAME_MS, "redraw": True},
        "transition": {"duration": 0},
    }
    steps = [
        {"method": "animate", "label": f"{t:.1f}", "args": [[str(j)], animate]}
        for j, t in enumerate(step_times)
    ]
    figure.update_layout(
        height=FIGURE_HEIGHT_PX,
        margin={"l": 0, "r": 0, "t": 0, "b": 0},
        legend={"x": 0.0, "y": 1.0, "font": {"size": 10}, "bgcolor": "rgba(255,255,255,0.6)"},
        scene={
            "domain": {"x": [0.0, 1.0], "y": [0.09, 1.0]},
            "xaxis": {"title": {"text": "east (m)"}},
            "yaxis": {"title": {"text": "north (m)"}},
            "zaxis": {"title": {"text": "alt (m)"}},
            "aspectmode": "manual",
            "aspectratio": _aspect(low, high),
            "camera": {"eye": {"x": -1.3, "y": -1.5, "z": 0.9}},
        },
        sliders=[
            {
                "active": 0,
                "steps": steps,
                "x": 0.12,
                "len": 0.86,
                "y": 0.07,
                "yanchor": "top",
                "currentvalue": {
                    "prefix": "t = ",
                    "suffix": " s",
                    "xanchor": "right",
                    "font": {"size": 12, "color": "#222"},
                },
                "pad": {"t": 0, "b": 0},
                "ticklen": 0,
                "minorticklen": 0,
                "font": {"size": 1, "color": "rgba(0,0,0,0)"},
            }
        ],
        updatemenus=[
            {
                "type": "buttons",
                "showactive": False,
                "direction": "left",
                "x": 0.0,
                "y": 0.07,
                "yanchor": "top",
                "xanchor": "left",
                "pad": {"t": 0, "r": 0},
                "buttons": [
                    {"label": "▶", "method": "animate", "args": [None, play]},
                    {"label": "❚❚", "method": "animate", "args": [[None], animate]},
                ],
            }
        ],
    )


def _timeline_layout(figure: go.Figure, row_of: dict[str, int], t: float, t0: float, t1: float) -> None:
    figure.update_layout(
        height=FIGURE_HEIGHT_PX,
        margin={"l": 60, "r": 10, "t": 4, "b": 36},
        hovermode="closest",
        legend={"font": {"size": 10}, "tracegroupgap": 4, "y": 0.95},
        shapes=cursors(t, len(row_of)),
        barmode="overlay",
    )
    for name, row in row_of.items():
        figure.update_yaxes(
            title={"text": TIME_TITLES[name], "font": {"size": 10}}, row=row, col=1, tickfont={"size": 9}
        )
        figure.update_xaxes(range=[t0, t1], row=row, col=1, tickfont={"size": 9})
    figure.update_xaxes(title={"text": "t (s)", "font": {"size": 10}}, row=row_of[TIME_PLOTS[-1]], col=1)
    figure.update_yaxes(row=row_of["inputs"], col=1, range=[-1.15, 1.15])
    figure.update_yaxes(row=row_of["state"], col=1, autorange="reversed")
