"""The flight figure: what it draws, checked on hand-made logs whose curves are known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.plant.gusts import Gust
from smoothflight.sim.faults import Faults, StuckActuator
from smoothflight.sim.log import ESTIMATE_COLUMNS, ESTIMATE_INDEX, FlightLog
from smoothflight.sim.plot import (
    FIGURE_SIZE_IN,
    TIME_PANEL_HEIGHT_SHARE,
    TOP_VIEW_WIDTH_IN,
    flight_figure,
    top_view_width_in,
    unwrapped_heading,
)
from tests.sim.synthetic import TS, synthetic_log

RATE_RAD_S = 3.0
"""A spin of 3 rad/s: 0.06 rad a tick, nearly two turns in 200 ticks."""
META = {
    "mission": "hand-made",
    "configuration": "sr",
    "position": "cardinal",
    "speed": "ramp",
    "wind_mps": 1.0,
    "wind_model": "turning",
    "seed": 0,
    "end_reason": "end",
    "end_detail": "End reached at t = 3.98 s",
}


def _wrap(angle):
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


def _spin_log(rows: int = 200, **meta) -> FlightLog:
    """The vehicle spins at RATE_RAD_S while the reference heading turns slowly through ±180°."""
    t = np.arange(rows) * TS
    psi = _wrap(RATE_RAD_S * t)
    psi_fsm = _wrap(math.pi - 0.2 + 0.1 * t)
    log = synthetic_log(
        [
            {"psi": a, "psi_fsm": b, "x": 0.5 * k, "x_fsm": 0.5 * k, "m0": 5.0}
            for k, (a, b) in enumerate(zip(psi, psi_fsm, strict=True))
        ]
    )
    log.meta.update(META, **meta)
    return log


def test_a_spin_is_drawn_as_a_steady_climb_with_no_jump_at_180():
    log = _spin_log()
    t = log["t"]
    psi_fsm, psi = unwrapped_heading(log)
    assert psi_fsm == pytest.approx(math.pi - 0.2 + 0.1 * t, abs=1e-12)
    # The flown heading is continuous and is the spin's angle, turn after turn (it starts at 0).
    assert np.max(np.abs(np.diff(psi))) < 0.1
    assert psi == pytest.approx(RATE_RAD_S * t, abs=1e-9)


def test_an_estimate_nan_before_its_filter_starts_is_unwrapped_after_it():
    log = _spin_log()
    estimate = np.full((len(log), len(ESTIMATE_COLUMNS)), np.nan)
    estimate[50:, ESTIMATE_INDEX["psi_hat"]] = log["psi"][50:]
    log = FlightLog(log.data, log.meta, estimate)
    _, psi_hat = unwrapped_heading(log, "psi_hat")
    assert np.isnan(psi_hat[:50]).all()
    assert np.max(np.abs(np.diff(psi_hat[50:]))) < 0.1


@pytest.mark.parametrize(
    ("east_m", "north_m", "width_in"),
    [
        (0.0, 100.0, TOP_VIEW_WIDTH_IN[0]),  # a line north: the narrowest panel
        (10.0, 10.0, TOP_VIEW_WIDTH_IN[1]),  # a square would want the full height: the widest
        # 30 × 100 m with 6 m margins (6 % of 100 m): (30 + 12) / (100 + 12) of the panel height.
        (30.0, 100.0, TIME_PANEL_HEIGHT_SHARE * FIGURE_SIZE_IN[1] * 42.0 / 112.0),
    ],
)
def test_the_top_view_is_as_wide_as_its_path_at_equal_scale(east_m, north_m, width_in):
    log = synthetic_log(
        [
            {"x": 0.0, "y": 0.0, "x_fsm": 0.0, "y_fsm": 0.0},
            {"x": north_m, "y": east_m, "x_fsm": north_m, "y_fsm": east_m},
        ]
    )
    assert top_view_width_in(log, None) == pytest.approx(width_in)


def _vertical_lines(axes) -> list[float]:
    return sorted(
        float(line.get_xdata()[0])
        for line in axes.lines
        if len(line.get_xdata()) == 2 and line.get_xdata()[0] == line.get_xdata()[1]
    )


def test_each_fault_start_and_the_safe_landing_are_marked_on_every_time_panel():
    faults = Faults(gusts=(Gust(1.0, 3.0),), stuck=(StuckActuator("lat", 2.0),))
    landing = {"t_s": 3.0, "reason": "servo d_lat off"}
    log = _spin_log(faults=faults.describe(), safe_landing=landing, completed=False)
    figure = flight_figure(log)
    top, *panels = figure.axes
    assert len(panels) == 6
    for axes in panels:
        assert _vertical_lines(axes) == [1.0, 2.0, 3.0]
    assert _vertical_lines(top) == []
    labels = [text.get_text() for text in panels[0].texts]
    assert labels == ["gust", "δ_lat stuck", "safe landing"]
    title = figure.get_suptitle()
    assert "faults: gust 3 m/s (1 − cos) from 0° at 1 s; δ_lat servo stuck where it was from 2 s" in title
    assert "safe landing: servo d_lat off at t = 3.00 s" in title


def test_a_run_on_the_estimate_draws_x_hat_beside_x():
    log = _spin_log()
    estimate = np.full((len(log), len(ESTIMATE_COLUMNS)), np.nan)
    for name in ("x", "y", "z", "u", "v", "w", "phi", "theta", "psi"):
        estimate[:, ESTIMATE_INDEX[f"{name}_hat"]] = log[name] + 0.25
    log = FlightLog(log.data, log.meta | {"estimator": "ekf", "sensor_seed": 7}, estimate)
    figure = flight_figure(log)
    top, altitude = figure.axes[:2]
    drawn = {line.get_label(): line for line in top.lines}
    assert np.array_equal(drawn["estimate x̂"].get_ydata(), log["x_hat"])
    assert np.array_equal(drawn["flown x"].get_ydata(), log["x"])
    assert "estimate" in [line.get_label() for line in altitude.lines]
    assert "flown on the EKF estimate (sensor seed 7)" in figure.get_suptitle()
    plain = flight_figure(_spin_log())
    assert not any("estimate" in line.get_label() for axes in plain.axes for line in axes.lines)
