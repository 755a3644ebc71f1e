"""The viewer's two plotly figures of one or more tracks: the 3-D view with a time slider and a
play button that move each vehicle marker and its body axes (``view.scene``), and the linked time
plots beside it (``view.timeline``), whose cursors the page moves with the slider."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import plotly.graph_objects as go

from smoothflight.view.scene import scene_figure
from smoothflight.view.timeline import timeline_figure
from smoothflight.view.track import Marks, Track

__all__ = ["MAX_STEPS", "ViewFigure", "step_times", "view_figure"]

MAX_STEPS = 300
"""Slider steps (frames) over the longest track."""


@dataclass(frozen=True)
class ViewFigure:
    """The 3-D figure (with the slider and its frames) and the time plots, and what the page's
    script needs: the vehicle markers' trace indices, the slider steps' times (s) and the
    markers' NED positions (m) at each step, per track."""

    scene: dict[str, Any]
    """The 3-D figure as plotly.js's figure spec (data, layout, frames)."""
    timeline: go.Figure
    marker_traces: tuple[int, ...]
    step_times_s: tuple[float, ...]
    markers_ned_m: tuple[tuple[tuple[float, float, float], ...], ...]
    labels: tuple[str, ...]


def step_times(tracks: Sequence[Track]) -> np.ndarray:
    """The slider's steps: at most MAX_STEPS of the longest track's own sample times, evenly spread."""
    longest = max(tracks, key=lambda track: float(track.t_s[-1]))
    picks = np.linspace(0, len(longest.t_s) - 1, min(MAX_STEPS, len(longest.t_s))).round().astype(int)
    return longest.t_s[np.unique(picks)]


def view_figure(tracks: Sequence[Track], marks: Sequence[tuple[str, Marks]] = ()) -> ViewFigure:
    """The figures of ``tracks`` with the waypoints of ``marks`` (mission name, waypoints)."""
    steps = step_times(tracks)
    scene, marker_traces, markers = scene_figure(tracks, marks, steps)
    timeline = timeline_figure(tracks, float(steps[0]))
    return ViewFigure(
        scene,
        timeline,
        tuple(marker_traces),
        tuple(float(t) for t in steps),
        markers,
        tuple(t.label for t in tracks),
    )
