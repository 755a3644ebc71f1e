"""The viewer's page: one self-contained HTML file (plotly.js inlined; no CDN, no server) with a
header per track (``Track.header``) above the two figures of ``view.figure``: the 3-D view with
the slider, and the time plots beside it.

Plotly draws and animates everything; a small script links the two: on each slider frame it moves
the time plots' cursors (``Plotly.relayout``), and it keeps ``window.smoothflightView`` current:
the slider step shown (``step``, ``time_s``), each vehicle marker's position as drawn
(``markers_ned_m``: north, east, down in m, read back from the 3-D traces) and whether an
animation is running.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from pathlib import Path

import plotly.io

from smoothflight.atomic import atomic_write_text
from smoothflight.view.drawing import TRACK_COLOURS
from smoothflight.view.figure import view_figure
from smoothflight.view.track import Marks, Track

__all__ = ["SCENE_ID", "TIMELINE_ID", "mission_marks", "page_html", "write_page"]

SCENE_ID = "flight"
TIMELINE_ID = "timeline"
STYLE = """body{font-family:sans-serif;margin:6px 12px;font-size:13px}
h1{font-size:17px;margin:2px 0 4px}.track{margin:1px 0}.swatch{display:inline-block;width:12px;height:12px;
margin-right:5px;vertical-align:middle}.track p{margin:0 0 0 17px;color:#333}.note{color:#555}
.plots{display:flex;gap:8px}.scene{flex:0 0 42%;min-width:0}.timeline{flex:1 1 58%;min-width:0}"""

STATE_SCRIPT = """(function () {
  var scene = document.getElementById(%(scene)s), timeline = document.getElementById(%(timeline)s);
  var markers = %(markers)s, times = %(times)s;
  var state = window.smoothflightView = {step: 0, time_s: times[0], markers_ned_m: [], playing: false,
                                         labels: %(labels)s, step_times_s: times};
  function read() {
    state.markers_ned_m = markers.map(function (k) {
      var trace = scene.data[k];
      return [trace.y[0], trace.x[0], -trace.z[0]];
    });
  }
  function cursor(t) {
    var update = {};
    timeline.layout.shapes.forEach(function (shape, k) {
      update['shapes[' + k + '].x0'] = t; update['shapes[' + k + '].x1'] = t;
    });
    return Plotly.relayout(timeline, update);
  }
  scene.on('plotly_animatingframe', function (event) {
    state.step = Number(event.name); state.time_s = times[state.step]; state.playing = true;
    cursor(state.time_s);
  });
  function settled() { read(); state.playing = false; }
  scene.on('plotly_animated', settled);
  scene.on('plotly_animationinterrupted', settled);
  read();
})();"""
"""Keeps ``window.smoothflightView`` and moves the time plots' cursors with the slider."""


def _header(tracks: Sequence[Track], notes: Sequence[str]) -> str:
    parts = [f"<h1>smoothflight view: {html.escape(', '.join(t.label for t in tracks))}</h1>"]
    for k, track in enumerate(tracks):
        colour = TRACK_COLOURS[k % len(TRACK_COLOURS)]
        lines = "".join(f"<p>{html.escape(line)}</p>" for line in track.header)
        parts.append(
            f'<div class="track"><span class="swatch" style="background:{colour}"></span>'
            f"<b>{html.escape(track.label)}</b>{lines}</div>"
        )
    parts += [f'<p class="note">{html.escape(note)}</p>' for note in notes]
    return "\n".join(parts)


def page_html(
    tracks: Sequence[Track],
    marks: Sequence[tuple[str, Marks]] = (),
    notes: Sequence[str] = (),
    plotlyjs: bool | str = True,
) -> str:
    """The page of ``tracks`` (overlaid), with the waypoints of ``marks`` and extra header lines.
    ``plotlyjs``: True inlines plotly.js; "directory" loads it from plotly.min.js beside the page
    (for a folder of pages that share it)."""
    view = view_figure(tracks, marks)
    config = {"responsive": True, "displaylogo": False}
    # The figures were validated as they were built; a second pass costs seconds a page.
    scene = plotly.io.to_html(
        view.scene, full_html=False, include_plotlyjs=plotlyjs, div_id=SCENE_ID, auto_play=False,
        config=config, validate=False,
    )
    timeline = view.timeline.to_html(
        full_html=False, include_plotlyjs=False, div_id=TIMELINE_ID, config=config, validate=False
    )
    script = STATE_SCRIPT % {
        "scene": json.dumps(SCENE_ID),
        "timeline": json.dumps(TIMELINE_ID),
        "markers": json.dumps(list(view.marker_traces)),
        "times": json.dumps(list(view.step_times_s)),
        "labels": json.dumps(list(view.labels)),
    }
    title = html.escape("smoothflight view: " + ", ".join(t.label for t in tracks))
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{title}</title><style>{STYLE}</style></head><body>\n"
        f'{_header(tracks, notes)}\n<div class="plots"><div class="scene">{scene}</div>'
        f'<div class="timeline">{timeline}</div></div>\n<script>{script}</script>\n</body></html>\n'
    )


def write_page(
    path: str | Path,
    tracks: Sequence[Track],
    marks: Sequence[tuple[str, Marks]] = (),
    notes: Sequence[str] = (),
    plotlyjs: bool | str = True,
) -> None:
    """Write the page of ``tracks`` to ``path`` atomically (``plotlyjs`` as :func:`page_html`)."""
    atomic_write_text(Path(path), page_html(tracks, marks, notes, plotlyjs))


def mission_marks(tracks: Sequence[Track]) -> list[tuple[str, Marks]]:
    """The waypoints to draw: those of each distinct mission among ``tracks``, once."""
    marks: list[tuple[str, Marks]] = []
    for track in tracks:
        if track.marks is not None and track.mission not in (name for name, _ in marks):
            marks.append((track.mission, track.marks))
    return marks
