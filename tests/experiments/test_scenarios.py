"""The scenario catalogue against the example files and the paper's §7 lists."""

from __future__ import annotations

from pathlib import Path

import pytest

import smoothflight
from smoothflight.errors import MissionError, UnknownNameError
from smoothflight.experiments.scenarios import (
    CONFIG_NAMES,
    SCENARIO_NAMES,
    SUITES,
    ScenarioError,
    default_examples_dir,
    load_suite,
    run_keys,
    suite_by_name,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_catalogue_is_the_papers_trajectories():
    # §7.1: lines at 1, 3, 5 m/s; §7.2: squares 10/30/50 m, circles of radius 10/30/50 m; §7.3: complex.
    scenarios = load_suite(SUITES["paper"], EXAMPLES)
    assert tuple(scenarios) == SCENARIO_NAMES
    line_speeds = [max(w.v for w in scenarios[f"line-{v}"].mission.waypoints) for v in (1, 3, 5)]
    assert line_speeds == [1, 3, 5]
    for side in (10, 30, 50):
        wps = scenarios[f"square-{side}"].mission.waypoints
        assert max(w.x for w in wps) - min(w.x for w in wps) == side
        assert sorted({w.v for w in wps if w.v > 0}) == [1, 2]
    for radius in (10, 30, 50):
        wps = scenarios[f"circle-{radius}"].mission.waypoints
        on_circle = [w for w in wps if w.alt > 0]
        assert all(abs((w.x**2 + w.y**2) ** 0.5 - radius) < 1e-9 for w in on_circle)
        assert max(w.v for w in wps) == 3.5
    assert max(w.v for w in scenarios["complex"].mission.waypoints) == 4


def test_default_examples_dir_is_the_packaged_one_the_checkout_links_to():
    assert default_examples_dir() == Path(smoothflight.__file__).parent / "examples"
    assert default_examples_dir() == EXAMPLES.resolve()


def test_paper_suite_order_and_size():
    keys = run_keys(SUITES["paper"], 5)
    assert len(keys) == 10 * 5 * 5
    assert [k.label for k in keys[:6]] == [
        "line-1/nn/seed-0",
        "line-1/nn/seed-1",
        "line-1/nn/seed-2",
        "line-1/nn/seed-3",
        "line-1/nn/seed-4",
        "line-1/nr/seed-0",
    ]
    assert keys[-1].label == "complex/ss/seed-4"
    assert len(set(keys)) == len(keys)


def test_quick_suite_is_a_one_seed_subset():
    quick = suite_by_name("quick")
    assert quick.seeds == 1
    assert set(quick.scenarios) < set(SCENARIO_NAMES)
    assert quick.configs == CONFIG_NAMES


def test_refusals():
    # Library refusals name the setting, not a command-line flag.
    with pytest.raises(ScenarioError, match=r"^seeds: must be at least 1"):
        run_keys(SUITES["quick"], 0)
    with pytest.raises(UnknownNameError, match=r"^unknown suite 'full' \(choose one of paper, quick\)"):
        suite_by_name("full")


def test_missing_scenario_file_names_the_file(tmp_path):
    with pytest.raises(MissionError, match=r"line-1\.yaml: no such file"):
        load_suite(SUITES["paper"], tmp_path)
