"""Headless Chromium driven by selenium, for the tests that open generated pages from disk.

The browser is a dependency of the test suite (``make test`` installs Debian's chromium and
chromium-driver when missing): without it these tests fail, they do not skip."""

from __future__ import annotations

from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
VIEWPORT = (1600, 1000)
PAGE_TIMEOUT_S = 60
SCRIPT_TIMEOUT_S = 20
WAIT_S = 20


def start_browser() -> webdriver.Chrome:
    if not (CHROMIUM.is_file() and CHROMEDRIVER.is_file()):
        pytest.fail(
            f"the browser tests need {CHROMIUM} and {CHROMEDRIVER}: apt-get install chromium chromium-driver"
        )
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for argument in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader",
        "--disable-dev-shm-usage",
    ):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    driver.set_page_load_timeout(PAGE_TIMEOUT_S)
    driver.set_script_timeout(SCRIPT_TIMEOUT_S)
    width, height = VIEWPORT
    driver.execute_cdp_cmd(
        "Emulation.setDeviceMetricsOverride",
        {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
    )
    return driver


def open_page(driver: webdriver.Chrome, path: Path, plots: int) -> list[dict]:
    """Load ``path`` from disk, wait until its ``plots`` plotly plots are drawn; returns the
    browser's console entries of level SEVERE (errors) logged while loading."""
    driver.get_log("browser")
    driver.get(path.resolve().as_uri())
    WebDriverWait(driver, WAIT_S).until(
        lambda d: d.execute_script(
            "var g = document.querySelectorAll('.js-plotly-plot');"
            "return g.length === arguments[0] && Array.from(g).every(p => p._fullLayout && p.data);",
            plots,
        )
    )
    return [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def trace_counts(driver: webdriver.Chrome) -> list[int]:
    return driver.execute_script(
        "return Array.from(document.querySelectorAll('.js-plotly-plot')).map(g => g.data.length);"
    )


def hover_label(driver: webdriver.Chrome, plot: int, curve: int, point: int, subplot: str) -> str:
    """Hover a point with plotly's own hover (Plotly.Fx.hover) and return the label's text."""
    driver.execute_script(
        "document.querySelectorAll('.js-plotly-plot').forEach(g => Plotly.Fx.unhover(g));"
        "var g = document.querySelectorAll('.js-plotly-plot')[arguments[0]];"
        "Plotly.Fx.hover(g, [{curveNumber: arguments[1], pointNumber: arguments[2]}], arguments[3]);",
        plot,
        curve,
        point,
        subplot,
    )
    WebDriverWait(driver, WAIT_S).until(
        lambda d: d.execute_script("return !!document.querySelector('.hovertext')")
    )
    return driver.execute_script(
        "return Array.from(document.querySelectorAll('.hovertext')).map(e => e.textContent).join(' | ');"
    )
