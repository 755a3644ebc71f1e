"""The scenarios of §7.1–7.3 (the example missions), the suites that group them, and the runs.

A run is one (scenario, configuration, seed). The order of runs is fixed by the catalogue, the
configuration order nn, nr, sn, sr, ss and the seed, so every output sorted by it is
deterministic however the runs were scheduled.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from smoothflight.errors import SmoothflightError, UnknownNameError
from smoothflight.example_missions import examples_dir
from smoothflight.formats import load_mission, read_text
from smoothflight.mission import Mission

SCENARIO_NAMES = (
    "line-1",
    "line-3",
    "line-5",
    "square-10",
    "square-30",
    "square-50",
    "circle-10",
    "circle-30",
    "circle-50",
    "complex",
)
"""Every scenario of §7, named after its packaged example mission ``examples/<name>.yaml``."""

CONFIG_NAMES = ("nn", "nr", "sn", "sr", "ss")
"""The five smoothing configurations of §7.1: position (n)on-smooth/(s)mooth, speed (n)on-smooth,
(r)amp or (s)mooth."""

GROUPS = {
    "line": ("line-1", "line-3", "line-5"),
    "square": ("square-10", "square-30", "square-50"),
    "circle": ("circle-10", "circle-30", "circle-50"),
    "complex": ("complex",),
}
"""Scenario families as the paper plots them: Figs. 6–7, 8–9, 14–15, 17–18."""

GROUP_TITLES = {
    "line": "Linear trajectory (§7.1, Figs. 6–7)",
    "square": "Rectangular trajectories (§7.2, Figs. 8–9)",
    "circle": "Circular trajectories (§7.2, Figs. 14–15)",
    "complex": "Complex trajectory (§7.3, Figs. 17–18)",
}

DEFAULT_SEEDS = 5


class ScenarioError(SmoothflightError):
    """A campaign's runs asked for with settings they cannot have."""


@dataclass(frozen=True)
class Suite:
    """Which scenarios and configurations a campaign runs, and its default number of seeds."""

    name: str
    scenarios: tuple[str, ...]
    configs: tuple[str, ...]
    seeds: int


SUITES = {
    "paper": Suite("paper", SCENARIO_NAMES, CONFIG_NAMES, DEFAULT_SEEDS),
    # One of each family at its smallest size (the shortest flights) with every configuration,
    # so the quick report still draws every figure and tests every claim it can.
    "quick": Suite("quick", ("line-3", "square-10", "circle-10"), CONFIG_NAMES, 1),
}


@dataclass(frozen=True)
class Scenario:
    """One example mission: its name, the mission, and the SHA-256 of its file's text."""

    name: str
    mission: Mission
    text_sha256: str


@dataclass(frozen=True)
class RunKey:
    """One flight of the campaign."""

    scenario: str
    config: str
    seed: int

    @property
    def label(self) -> str:
        return f"{self.scenario}/{self.config}/seed-{self.seed}"


def default_examples_dir() -> Path:
    """The packaged example missions (``smoothflight examples``)."""
    return examples_dir()


def load_scenario(examples_dir: Path, name: str) -> Scenario:
    """Read ``examples_dir/<name>.yaml`` (a MissionError names the file if it is missing or bad)."""
    path = examples_dir / f"{name}.yaml"
    text = read_text(path)
    return Scenario(name, load_mission(path), hashlib.sha256(text.encode("utf-8")).hexdigest())


def load_suite(suite: Suite, examples_dir: Path) -> dict[str, Scenario]:
    """Every scenario of ``suite``, read from ``examples_dir``."""
    return {name: load_scenario(examples_dir, name) for name in suite.scenarios}


def suite_by_name(name: str) -> Suite:
    """The suite called ``name``; UnknownNameError lists the suites."""
    try:
        return SUITES[name]
    except KeyError:
        raise UnknownNameError("suite", name, tuple(SUITES)) from None


def run_keys(suite: Suite, seeds: int) -> tuple[RunKey, ...]:
    """Every run of ``suite`` with seeds 0 … seeds − 1, ordered by the suite's scenarios, then
    configurations, then seed: the order of metrics.csv."""
    if seeds < 1:
        raise ScenarioError(f"seeds: must be at least 1, got {seeds}")
    return tuple(RunKey(s, c, seed) for s in suite.scenarios for c in suite.configs for seed in range(seeds))
