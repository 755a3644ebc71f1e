"""The viewer's 3-D figure, east, north, up (x_ned's y, x, −z): right-handed, altitude up. Each
track's flown path and reference, the waypoints numbered and the hover waypoints marked, the
ground plane, and per track a vehicle marker with its body-axes triad, moved by a slider and a
play button (plotly frames, one per step).

The figure is returned as plotly.js's figure spec (a JSON-ready dict): the traces and the layout
are built and checked by plotly's figure objects, the frames (a few thousand small traces) are
written as plain dicts in the same form, which plotly would otherwise check one property at a time."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import plotly.graph_objects as go
from scipy.spatial.transform import Rotation

from smoothflight.view.drawing import (
    DISPLAY_DECIMALS,
    FIGURE_HEIGHT_PX,
    TRACK_COLOURS,
    drawn_rows,
    f32,
    step_rows,
)
from smoothflight.view.track import Marks, Track

__all__ = ["enu", "scene_figure"]

TRIAD_SHARE = 0.04
"""Body-axes triad length as a share of the path's largest extent (at least ``TRIAD_MIN_M``)."""

TRIAD_MIN_M = 1.0

PLAY_FRAME_MS = 100
"""The play button's pace: a frame every 0.1 s (the browser may take longer to draw one)."""

MIN_HEIGHT_SHARE = 0.3
"""The 3-D view's height is at least this share of its width (the altitude axis is then stretched)."""

AXIS_COLOURS = ("#e41a1c", "#4daf4a", "#377eb8")
"""Body x (forward), y (right), z (down) of the triad."""


def enu(ned: np.ndarray) -> np.ndarray:
    """NED positions (…, 3) as the 3-D view's east, north, up."""
    return np.stack([ned[..., 1], ned[..., 0], -ned[..., 2]], axis=-1)


def _body_axes(attitude_rad: np.ndarray) -> np.ndarray:
    """(n, 3, 3) columns: the body x, y, z axes in NED for each row φ, θ, ψ of ``attitude_rad``
    (n, 3) (Z-Y-X Euler angles, Fig. 1)."""
    return Rotation.from_euler("ZYX", attitude_rad[:, ::-1]).as_matrix()


def _triads(position_ned: np.ndarray, attitude_rad: np.ndarray, length_m: float) -> list[list[dict]]:
    """The three axis segments of the triad at each sample (rows of the (n, 3) arguments), as 3-D
    trace data (east, north, up)."""
    axes = _body_axes(attitude_rad)
    starts = enu(position_ned).tolist()
    tips = [enu(position_ned + length_m * axes[:, :, k]).tolist() for k in range(3)]
    return [
        [
            {
                "x": [round(start[0], DISPLAY_DECIMALS), round(tip[j][0], DISPLAY_DECIMALS)],
                "y": [round(start[1], DISPLAY_DECIMALS), round(tip[j][1], DISPLAY_DECIMALS)],
                "z": [round(start[2], DISPLAY_DECIMALS), round(tip[j][2], DISPLAY_DECIMALS)],
                "type": "scatter3d",
            }
            for tip in tips
        ]
        for j, start in enumerate(starts)
    ]


def _marker(position_ned: np.ndarray) -> dict:
    e, n, u = (round(float(v), DISPLAY_DECIMALS) for v in enu(position_ned))
    return {"x": [e], "y": [n], "z": [u], "type": "scatter3d"}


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


def scene_figure(
    tracks: Sequence[Track], marks: Sequence[tuple[str, Marks]], step_times: np.ndarray
) -> tuple[dict[str, Any], list[int], tuple[tuple[tuple[float, float, float], ...], ...]]:
    """The 3-D figure's spec with its slider steps at ``step_times``; also the vehicle markers'
    trace indices and each marker's NED position (m, to the mm) at each step, per track."""
    low, high = _extent(tracks, [m for _, m in marks])
    triad_m = max(TRIAD_MIN_M, TRIAD_SHARE * float(np.max(high - low)))
    traces: list[go.Scatter3d | go.Surface] = [_ground(low, high)]
    for mission, waypoints in marks:
        traces += _waypoint_traces(waypoints, mission)
    marker_traces: list[int] = []
    triad_traces: list[int] = []
    for k, track in enumerate(tracks):
        colour = TRACK_COLOURS[k % len(TRACK_COLOURS)]
        group = f"track{k}"
        rows = drawn_rows(len(track.t_s))
        path = enu(track.position_ned_m[rows])
        traces.append(
            go.Scatter3d(
                x=f32(path[:, 0]),
                y=f32(path[:, 1]),
                z=f32(path[:, 2]),
                mode="lines",
                name=f"{track.label}: flown",
                legendgroup=group,
                line={"color": colour, "width": 4},
                customdata=f32(track.t_s[rows]),
                hovertemplate="east %{x:.2f} m<br>north %{y:.2f} m<br>alt %{z:.2f} m<br>t %{customdata:.2f} s"
                f"<extra>{track.label} flown</extra>",
            ),
        )
        if track.reference_ned_m is not None:
            ref = enu(track.reference_ned_m[rows])
            traces.append(
                go.Scatter3d(
                    x=f32(ref[:, 0]),
                    y=f32(ref[:, 1]),
                    z=f32(ref[:, 2]),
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
        marker_traces.append(len(traces))
        traces.append(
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
        at_first = slice(first, first + 1)
        triad = _triads(track.position_ned_m[at_first], track.attitude_rad[at_first], triad_m)[0]
        for axis, segment in enumerate(triad):
            triad_traces.append(len(traces))
            traces.append(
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
    scene = go.Figure()
    # One call for every trace: adding them one at a time re-checks the figure's data each time.
    scene.add_traces(traces)
    _scene_layout(scene, step_times, low, high)
    spec = scene.to_dict()
    spec["frames"], markers = _frames(tracks, step_times, marker_traces, triad_traces, triad_m)
    return spec, marker_traces, markers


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


def _frames(
    tracks: Sequence[Track],
    step_times: np.ndarray,
    marker_traces: list[int],
    triad_traces: list[int],
    triad_m: float,
) -> tuple[list[dict[str, Any]], tuple[tuple[tuple[float, float, float], ...], ...]]:
    """One frame spec per slider step: each track's marker and triad at its sample in force."""
    indices = [step_rows(track.t_s, step_times) for track in tracks]
    triads = [
        _triads(track.position_ned_m[rows], track.attitude_rad[rows], triad_m)
        for track, rows in zip(tracks, indices, strict=True)
    ]
    frames, markers = [], []
    for j in range(len(step_times)):
        data: list[dict] = []
        traces: list[int] = []
        at_step = []
        for k, track in enumerate(tracks):
            row = indices[k][j]
            data.append(_marker(track.position_ned_m[row]))
            traces.append(marker_traces[k])
            data.extend(triads[k][j])
            traces.extend(triad_traces[3 * k : 3 * k + 3])
            at_step.append(tuple(round(float(v), DISPLAY_DECIMALS) for v in track.position_ned_m[row]))
        markers.append(tuple(at_step))
        frames.append({"data": data, "name": str(j), "traces": traces})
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
