"""What the viewer takes from a flight log, and the choices of what it draws: decimation, the
sample in force at a slider step, the body axes, and a long flight's page size."""

from __future__ import annotations

import json
import math

import numpy as np
import plotly.graph_objects as go
import plotly.io
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.sim.log import INDEX, FlightLog
from smoothflight.view.drawing import MAX_DRAWN, drawn_rows, step_rows
from smoothflight.view.figure import view_figure
from smoothflight.view.page import page_html
from smoothflight.view.track import Band, Marks, band_segments, track_from_log
from tests.view.logs import OFFSET_M, made_log


def test_band_segments_are_the_runs_of_equal_states():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    assert band_segments(t, ["a", "a", "b", "b", "a"]) == (
        Band(0.0, 2.0, "a"),
        Band(2.0, 4.0, "b"),
        Band(4.0, 4.0, "a"),
    )
    assert band_segments(np.array([]), []) == ()


@given(st.integers(1, 40_000), st.integers(2, 5000))
def test_drawn_rows_keep_the_ends_at_a_constant_stride_within_the_limit(n, limit):
    rows = drawn_rows(n, limit)
    assert rows[0] == 0 and rows[-1] == n - 1
    assert len(rows) <= limit + 1
    steps = np.diff(rows)
    assert (steps > 0).all() and len(set(steps[:-1].tolist())) <= 1


@given(
    st.lists(st.floats(0.0, 100.0), min_size=1, max_size=50, unique=True),
    st.lists(st.floats(-10.0, 110.0), min_size=1, max_size=20),
)
def test_step_rows_pick_the_last_sample_at_or_before_each_time(times, steps):
    t = np.sort(np.array(times))
    rows = step_rows(t, np.array(steps))
    for step, row in zip(steps, rows, strict=True):
        before = [k for k in range(len(t)) if t[k] <= step]
        assert row == (before[-1] if before else 0)


def test_a_track_is_the_vehicle_point_and_the_errors_of_the_log():
    log = made_log(200)
    track = track_from_log(log, "made")
    assert np.array_equal(track.position_ned_m[:, 2], log["z"] + OFFSET_M)
    assert np.array_equal(track.position_ned_m[:, :2], np.column_stack([log["x"], log["y"]]))
    # Level body axes rotated by ψ: the speed is |u| whatever the angles (v = w = 0).
    assert np.allclose(track.speed_mps, np.abs(log["u"]), rtol=1e-12)
    hand = np.sqrt(
        (log["x"] - log["x_fsm"]) ** 2
        + (log["y"] - log["y_fsm"]) ** 2
        + (log["z"] + OFFSET_M - log["z_fsm"]) ** 2
    )
    assert np.allclose(track.error_m, hand, rtol=1e-12)
    assert [b.state for b in track.bands] == ["Ground", "WP_follow"] and track.bands[1].t0_s == log["t"][10]
    assert "mission made, configuration ss" in track.header[0] and "seed 3" in track.header[0]
    assert track.header[2].startswith("Eq. 7 over 190 samples: position error ")


def test_the_triad_points_the_body_nose_along_the_heading():
    log = made_log(20)
    data = log.data.copy()
    for name in ("phi", "theta"):
        data[:, INDEX[name]] = 0.0
    data[:, INDEX["psi"]] = math.pi / 2  # heading east: the nose (body x) points east, body y south
    view = view_figure([track_from_log(FlightLog(data, log.meta), "east")])
    nose, right, down = view.scene["frames"][5]["data"][1:4]
    start = (nose["x"][0], nose["y"][0], nose["z"][0])
    assert nose["x"][1] > start[0] and abs(nose["y"][1] - start[1]) < 1e-3
    assert abs(nose["z"][1] - start[2]) < 1e-3
    assert right["y"][1] < right["y"][0] and abs(right["x"][1] - right["x"][0]) < 1e-3  # body y: south
    assert down["z"][1] < down["z"][0]  # body z: down


def _as_json(figure) -> dict:
    return json.loads(plotly.io.to_json(figure, validate=False))


def test_the_scene_spec_is_what_plotly_makes_of_it():
    # Plotly checks every property of the spec, frames included, and changes none of them.
    log = made_log(400)
    track = track_from_log(log, "made")
    points = np.array([[0.0, 0.0, -10.0], [5.0, 2.0, -12.0]])
    marks = Marks(points, np.array([0.0, 3.0]), np.array([False, True]))
    view = view_figure([track, track_from_log(made_log(300, seed=1), "other")], [("made", marks)])
    checked = go.Figure(view.scene)
    assert len(checked.frames) == len(view.step_times_s)
    assert _as_json(checked) == _as_json(view.scene)


def test_the_markers_of_each_step_are_the_log_positions_in_force():
    log = made_log(3000)
    view = view_figure([track_from_log(log, "made")])
    rows = step_rows(log["t"], np.array(view.step_times_s))
    expected = np.column_stack([log["x"], log["y"], log["z"] + OFFSET_M])[rows]
    assert np.abs(np.array(view.markers_ned_m[0]) - expected).max() <= 0.5e-3 + 1e-12


def test_a_500_s_flight_page_stays_under_10_mb_and_draws_at_most_max_drawn_samples():
    log = made_log(25_001)
    track = track_from_log(log, "long")
    page = page_html([track])
    assert len(page.encode()) < 10_000_000
    view = view_figure([track])
    assert max(len(trace.x) for trace in view.timeline.data if trace.type == "scatter") <= MAX_DRAWN + 1
