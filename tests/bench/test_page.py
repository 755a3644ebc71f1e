"""docs/performance.md as ``bench --markdown`` prints it: the machine, each figure with its command
and goal verdict, and the ratios of the comparisons from the figures given."""

from __future__ import annotations

import pytest

from smoothflight.bench import machine
from smoothflight.bench.page import FIGURES, PAPER_BUDGET_US, format_value, markdown


def _row(page: str, key: str) -> list[str]:
    (line,) = [line for line in page.splitlines() if f"`{key}`" in line and line.startswith("|")]
    return [cell.strip() for cell in line.strip("|").split("|")]


def test_the_machine_is_described_once_with_its_versions():
    described = machine()
    page = markdown(described)
    assert page.count("## Machine") == 1
    for key in ("machine_python", "machine_numpy", "machine_numba"):
        assert f"| {described[key]} |" in page
    assert f"{described['machine_cores']} cores" in page
    assert f"| load average (1 min) | {described['machine_load_start']} when the run started, ? when" in page


@pytest.mark.parametrize(
    ("key", "value", "verdict"),
    [
        ("plan_10k_waypoints_ms", 49.0, "< 50 ms, met"),
        ("plan_10k_waypoints_ms", 50.0, "< 50 ms, **not met**"),
        ("fsm_tick_us_median", 10.0, "≤ 10 µs, met"),
        ("closed_loop_rtf", 999.0, "≥ 1,000×, **not met**"),
        ("closed_loop_rtf", 1000.0, "≥ 1,000×, met"),
    ],
)
def test_each_goal_is_judged_at_its_bound(key, value, verdict):
    figure, command = _row(markdown({key: value}), key)[3:5]
    layer = next(f.layer for f in FIGURES if f.key == key)
    assert figure == verdict
    assert command == f"`smoothflight bench --only {layer}`"


def test_a_comparison_is_the_ratio_of_its_two_figures_side_by_side():
    page = markdown({"closed_loop_rtf": 1000.0, "closed_loop_rtf_2substeps": 1500.0})
    (line,) = [line for line in page.splitlines() if line.startswith("| closed loop: 2 sub-steps against 4")]
    cells = [cell.strip() for cell in line.strip("|").split("|")]
    assert cells[1:4] == ["1,500×", "1,000×", "1.5"]


def test_the_paper_budget_is_one_percent_of_a_tick():
    assert pytest.approx(0.01 * 0.02 * 1e6) == PAPER_BUDGET_US
    page = markdown({"control_tick_us_median": 8.0})
    (line,) = [line for line in page.splitlines() if line.startswith("| FSM + autopilot against")]
    assert "| 200 µs | 8 µs | 25 |" in line


def test_only_what_was_measured_is_shown_and_unknown_figures_are_kept():
    page = markdown({"plant_rtf": 6000.0, "new_figure_ms": 2.5})
    assert "`plant_rtf`" in page and "`closed_loop_rtf`" not in page
    assert _row(page, "new_figure_ms")[2] == "2.5 ms"
    assert "## Comparisons" not in page


@pytest.mark.parametrize(
    ("key", "value", "shown"),
    [
        ("plant_derivs_per_s", 4.75e6, "4.75 × 10^6 /s"),
        ("campaign_paper_simulated_s", 71648.0, "71,648 s"),
        ("plant_compile_s", 9.31, "9.31 s"),
        ("fsm_ticks_complex", 27956.0, "27,956"),
        ("ekf_step_us_p99", 12600.0, "12,600 µs"),
    ],
)
def test_values_carry_the_unit_their_key_names(key, value, shown):
    assert format_value(key, value) == shown
