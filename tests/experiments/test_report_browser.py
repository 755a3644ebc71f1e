"""The interactive report and its view pages in headless Chromium: every plot drawn without
console errors, hover naming the scenario, configuration, seed and value."""

from __future__ import annotations

from pathlib import Path

import pytest

from smoothflight.experiments.campaign import CampaignOptions, run_campaign
from smoothflight.experiments.runner import LocalPool
from smoothflight.experiments.scenarios import CONFIG_NAMES, Suite
from tests.experiments.doubles import viewed_run
from tests.view.browser import hover_label, open_page, start_browser, trace_counts

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    suite = Suite("mini", ("line-1",), CONFIG_NAMES, 2)
    run_campaign(CampaignOptions(suite, 2, out, LocalPool(1), EXAMPLES), run_fn=viewed_run)
    return out


def test_report_plots_are_drawn_and_hover_names_scenario_configuration_seed_and_value(
    report, tmp_path_factory
):
    browser = start_browser()
    try:
        figures = sorted(p.name for p in (report / "figures").iterdir())
        assert open_page(browser, report / "report.html", plots=len(figures)) == []
        counts = trace_counts(browser)
        # Error and effort plots: per configuration and panel a bar trace and a trace of seed dots.
        panels = {"error": 9, "effort": 8}
        assert counts == [2 * len(CONFIG_NAMES) * panels[kind] for kind in ("error", "effort")]
        first = 0
        bar = hover_label(browser, first, 0, 0, "xy")
        assert "scenario line-1" in bar and "configuration nn" in bar and "mean over 2 seeds: x " in bar
        dot = hover_label(browser, first, 1, 1, "xy")
        assert "configuration nn" in dot and "seed 1: x " in dot and " m" in dot
        browser.save_screenshot(str(tmp_path_factory.mktemp("shots") / "report.png"))
        assert open_page(browser, report / "views" / "line-1.html", plots=2) == []
        counts = trace_counts(browser)
        # Ground, numbered waypoints, hover marks, then per configuration its flown path,
        # reference, marker and triad; the time plots of five overlaid flights.
        assert counts[0] == 3 + 6 * len(CONFIG_NAMES)
        assert counts[1] == len(CONFIG_NAMES) * (17 + 1) + 1 + 2  # limits; Ground and WP_follow bands
    finally:
        browser.quit()
