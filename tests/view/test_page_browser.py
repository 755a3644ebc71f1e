"""The viewer's pages in headless Chromium: drawn without console errors, every plot and trace
there, the slider moving the vehicle to where the log has it, hover labels with units."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from smoothflight.cli.main import main
from smoothflight.fsm.modes import LABELS, Mode
from smoothflight.sim.log import read_log
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY
from smoothflight.view.drawing import DISPLAY_DECIMALS
from smoothflight.view.tlog import track_from_tlog
from tests.view.browser import WAIT_S, hover_label, open_page, start_browser, trace_counts
from tests.view.tlogs import write_tlog

EXAMPLES = "examples"
SHARED_3D = 3
"""Ground plane, numbered waypoints, hover marks (line-5 hovers at its far end)."""
LOG_3D = 6
"""Flown path, reference, vehicle marker, three triad axes."""
LOG_TIME = 17
"""|e| 1, altitude 2, speed 2, attitude 6, δ 5, Ω 1."""
TLOG_3D, TLOG_TIME = 5, 10
"""A tlog: no reference, no |e|, no schedule, no attitude references, no Ω."""


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """One flight of line-5 by the command line: its log and the page ``fly --view`` wrote."""
    folder = tmp_path_factory.mktemp("view")
    log, page = folder / "line-5.csv", folder / "line-5.html"
    code = main(["fly", f"{EXAMPLES}/line-5.yaml", "--config", "sr", "--log", str(log), "--view", str(page)])
    assert code == 0
    return folder, log, page


@pytest.fixture(scope="module")
def browser():
    driver = start_browser()
    yield driver
    driver.quit()


def _states(log) -> int:
    return len({LABELS[Mode(int(m))] for m in log["m0"]})


def _expected_position(log, t: float) -> np.ndarray:
    """The vehicle point (skids, NED) of the log's last sample at or before t."""
    k = int(np.searchsorted(log["t"], t, side="right")) - 1
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    return np.array([log["x"][k], log["y"][k], log["z"][k] + offset])


def _click_slider(driver, share: float) -> None:
    """A real mouse click on the slider's rail at ``share`` of its length."""
    rail = driver.find_element(By.CSS_SELECTOR, ".slider-rail-rect")
    width = rail.size["width"]
    ActionChains(driver).move_to_element_with_offset(rail, round((share - 0.5) * width), 0).click().perform()


def check_single_flight_page(browser, page: Path, log, screenshot: Path) -> None:
    """The page of one flight log with its waypoints: no console errors, every plot and trace, the
    slider moving the marker to the log's position and every cursor to the step's time, hover
    with units. (Run on any such page: ``python -m tests.view.test_page_browser PAGE LOG``.)"""
    errors = open_page(browser, page, plots=2)
    assert errors == []
    # The 3-D view; the time plots with the δ limits and one band trace per state visited.
    assert trace_counts(browser) == [SHARED_3D + LOG_3D, LOG_TIME + 1 + _states(log)]
    for share in (0.3, 0.72):
        before = browser.execute_script("return window.smoothflightView.step")
        _click_slider(browser, share)
        WebDriverWait(browser, WAIT_S).until(
            lambda d, b=before: d.execute_script(
                "var s = window.smoothflightView; return s.step !== arguments[0] && !s.playing;", b
            )
        )
        state = browser.execute_script("return window.smoothflightView")
        t = state["time_s"]
        assert abs(t / log["t"][-1] - share) < 0.05
        assert t in set(log["t"].tolist())
        drawn = np.array(state["markers_ned_m"][0])
        assert np.abs(drawn - _expected_position(log, t)).max() <= 0.5 * 10.0**-DISPLAY_DECIMALS + 1e-9
        cursors = browser.execute_script(
            "return document.getElementById('timeline').layout.shapes.map(s => [s.x0, s.x1, s.xref])"
        )
        assert [c[2] for c in cursors] == ["x"] + [f"x{k}" for k in range(2, 8)]
        assert [c[0] for c in cursors if c[0] == c[1]] == [t] * 7
    browser.save_screenshot(str(screenshot))
    label = hover_label(browser, 1, 0, 100, "xy")
    assert " m" in label and " s" in label and "|x − x_fsm|" in label


def test_fly_view_page_draws_every_plot_and_moves_the_vehicle_to_the_logged_position(
    flown, browser, tmp_path_factory
):
    _, log_path, page = flown
    check_single_flight_page(browser, page, read_log(log_path), tmp_path_factory.mktemp("shots") / "view.png")


def test_view_command_overlays_a_flight_log_and_a_tlog(flown, browser, tmp_path_factory):
    folder, log_path, _ = flown
    log = read_log(log_path)
    tlog = folder / "line-5-telemetry.tlog"
    write_tlog(tlog, log)
    page = folder / "both.html"
    assert main(["view", str(log_path), str(tlog), "--out", str(page)]) == 0
    assert open_page(browser, page, plots=2) == []
    # Several logs: one legend entry per log; the tlog's band adds PX4's MISSION and READY.
    timeline = (LOG_TIME + 1) + (TLOG_TIME + 1) + 1 + _states(log) + 2
    assert trace_counts(browser) == [SHARED_3D + LOG_3D + TLOG_3D, timeline]
    _click_slider(browser, 0.5)
    WebDriverWait(browser, WAIT_S).until(
        lambda d: d.execute_script("var s = window.smoothflightView; return s.step > 0 && !s.playing;")
    )
    state = browser.execute_script("return window.smoothflightView")
    assert state["labels"] == ["line-5", "line-5-telemetry"]
    flight, telemetry = (np.array(m) for m in state["markers_ned_m"])
    expected_position = _expected_position(log, state["time_s"])
    assert np.abs(flight - expected_position).max() <= 0.5e-3 + 1e-9
    # The tlog's marker is its own last position at or before t (test_tlog checks those against the log).
    track = track_from_tlog(tlog)
    k = int(np.searchsorted(track.t_s, state["time_s"], side="right")) - 1
    assert np.abs(telemetry - track.position_ned_m[k]).max() <= 0.5e-3 + 1e-9
    browser.save_screenshot(str(tmp_path_factory.mktemp("shots") / "overlay.png"))


if __name__ == "__main__":
    import sys

    driver = start_browser()
    try:
        check_single_flight_page(
            driver, Path(sys.argv[1]), read_log(sys.argv[2]), Path(sys.argv[1]).with_suffix(".png")
        )
    finally:
        driver.quit()
    print(f"{sys.argv[1]}: passed")
