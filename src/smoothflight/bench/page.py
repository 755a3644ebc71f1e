"""docs/performance.md from one ``bench`` run: the machine, every figure with the command that
measures it and its goal, and the comparisons the docs make as ratios side by side.

``smoothflight bench --markdown > docs/performance.md`` regenerates the whole page.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass

Figures = Mapping[str, float | str | int]


@dataclass(frozen=True)
class Figure:
    """One measured figure: its key in ``bench --json``, what it is, the layer that measures it,
    and its goal (a comparison and a bound), if it has one."""

    key: str
    what: str
    layer: str
    goal: tuple[str, float] | None = None


@dataclass(frozen=True)
class Comparison:
    """A claim that one figure is so many times another: ratio = numerator / denominator."""

    what: str
    numerator: str
    denominator: str
    reading: str


PAPER_BUDGET_US = 200.0
"""§7.4: FSM and control under 1 % of a 300 MHz CPU at 50 Hz, i.e. under 1 % of Ts = 20 ms."""

FIGURES = (
    Figure("plan_10k_waypoints_ms", "plan a random 10,000-waypoint mission (default options)", "trajectory",
           ("<", 50.0)),
    Figure("plan_10k_waypoints_hermite_ms", "the same with Hermite speeds", "trajectory"),
    Figure("render_100k_samples_ms", "render 100,000 arc-length samples of the 360-point circle",
           "trajectory", ("<", 50.0)),
    Figure("render_100k_samples_10k_plan_ms", "render 100,000 samples of the 10,000-waypoint plan",
           "trajectory"),
    Figure("fsm_ticks_complex", "ticks of complex.yaml's render (the sample the FSM figures take)", "fsm"),
    Figure("fsm_tick_us_median", "FSM step per tick, arc-length rendering, median", "fsm", ("<=", 10.0)),
    Figure("fsm_tick_us_p99", "the same, 99th percentile", "fsm", ("<=", 10.0)),
    Figure("fsm_tick_paper_us_median", "FSM step per tick, the paper's rendering, median", "fsm"),
    Figure("fsm_tick_paper_us_p99", "the same, 99th percentile", "fsm"),
    Figure("plant_derivs_per_s", "plant derivative evaluations per second (cold inflow start)", "plant"),
    Figure("plant_derivs_warm_per_s", "the same, inflow warm-started as the integrator chains it", "plant"),
    Figure("plant_rtf", "plant alone, RK4 at 0.005 s, simulated s per wall s", "plant", (">=", 5000.0)),
    Figure("plant_rtf_cpu", "the same per CPU second of the process", "plant"),
    Figure("plant_tick_us", "plant per 0.02 s tick (4 sub-steps), one Python call", "plant"),
    Figure("plant_tick_rtf", "the same as a real-time factor", "plant"),
    Figure("plant_compile_s", "plant import and first call with an empty numba cache", "plant"),
    Figure("control_tick_us_median", "FSM + autopilot per tick on complex.yaml's states, median", "control",
           ("<=", 20.0)),
    Figure("control_tick_us_p99", "the same, 99th percentile", "control"),
    Figure("closed_loop_rtf", "closed loop on complex.yaml (sr, 4 sub-steps), simulated s per wall s", "sim",
           (">=", 1000.0)),
    Figure("closed_loop_rtf_cpu", "the same per CPU second of the process", "sim", (">=", 4000.0)),
    Figure("closed_loop_tick_us", "the same run's wall time per tick", "sim"),
    Figure("closed_loop_rtf_2substeps", "the closed loop with 2 sub-steps of 0.01 s", "sim"),
    Figure("ekf_step_us_median", "EKF step per IMU sample, median", "estimation"),
    Figure("ekf_step_us_p99", "the same, 99th percentile", "estimation"),
    Figure("sensors_sense_us_median", "the sensor suite's readings per IMU sample, median", "estimation"),
    Figure("serve_rtf", "serve at --speedup max on complex.yaml (sr), no client, simulated s per wall s",
           "link"),
    Figure("serve_fly_rtf", "fly on the same mission in the same run", "link"),
    Figure("serve_rtf_share", "serve's real-time factor as a share of fly's", "link", (">=", 0.5)),
    Figure("campaign_workers", "local worker processes of the campaign figures", "campaign"),
    Figure("campaign_quick_s", "quick suite from an empty result cache, wall", "campaign"),
    Figure("campaign_paper_s", "paper suite from an empty result cache, wall (figures and report included)",
           "campaign", ("<", 10.0)),
    Figure("campaign_paper_cpu_s", "the same run's CPU time, the process and its workers", "campaign"),
    Figure("campaign_paper_flights", "flights of the paper suite", "campaign"),
    Figure("campaign_paper_simulated_s", "simulated seconds of the paper suite", "campaign"),
    Figure("campaign_paper_rtf", "the paper suite's simulated s per wall s", "campaign"),
    Figure("montecarlo_workers", "local worker processes of the Monte Carlo figures", "montecarlo"),
    Figure("montecarlo_runs", "runs of square-30 sr under moderate turbulence", "montecarlo"),
    Figure("montecarlo_runs_per_s", "the study's runs per wall s (start-up, runs.csv and summary included)",
           "montecarlo", (">=", 15.0)),
    Figure("montecarlo_rtf", "the study's simulated s per wall s, both workers", "montecarlo"),
    Figure("montecarlo_cpu_s_per_run", "CPU s of the study (workers included) per run", "montecarlo"),
)

COMPARISONS = (
    Comparison("FSM + autopilot against the paper's §7.4 budget", "paper_budget_us", "control_tick_us_median",
               "times under 200 µs a tick (1 % of a 300 MHz CPU at 50 Hz)"),
    Comparison("FSM tick: the paper's rendering against arc-length", "fsm_tick_paper_us_median",
               "fsm_tick_us_median", "cost of the paper's rendering per arc-length tick"),
    Comparison("planning: Hermite speeds against the default", "plan_10k_waypoints_hermite_ms",
               "plan_10k_waypoints_ms", "cost of Hermite planning per default planning"),
    Comparison("plant: CPU against wall real-time factor", "plant_rtf_cpu", "plant_rtf",
               "above 1 when the process waited for a core"),
    Comparison("closed loop: CPU against wall real-time factor", "closed_loop_rtf_cpu", "closed_loop_rtf",
               "above 1 when the process waited for a core"),
    Comparison("closed loop: 2 sub-steps against 4", "closed_loop_rtf_2substeps", "closed_loop_rtf",
               "speed-up from halving the plant's sub-steps"),
    Comparison("paper campaign: CPU time against wall time", "campaign_paper_cpu_s", "campaign_paper_s",
               "cores kept busy on average (at most the workers, less when the process waited for one)"),
    Comparison("plant alone against the closed loop", "plant_rtf", "closed_loop_rtf",
               "the loop's cost (FSM, autopilot, log, checks) beyond the plant's"),
)

_GOALS: dict[str, Callable[[float, float], bool]] = {
    "<": operator.lt, "<=": operator.le, ">=": operator.ge, ">": operator.gt,
}
_GOAL_SIGNS = {"<": "<", "<=": "≤", ">=": "≥", ">": ">"}


def format_value(key: str, value: float | str | int) -> str:
    """The figure with its unit, read off its key's suffix."""
    if isinstance(value, str):
        return value
    value = float(value)
    if not math.isfinite(value):
        return str(value)
    if "_us" in key:
        return f"{value:,.0f} µs" if abs(value) >= 1000 else f"{value:.3g} µs"
    if key.endswith("_ms"):
        return f"{value:.3g} ms"
    if key.endswith(("_rtf", "_rtf_cpu", "_2substeps")):
        return f"{value:,.0f}×"
    if key.endswith("_per_s"):
        exponent = math.floor(math.log10(abs(value))) if value else 0
        return f"{value / 10**exponent:.2f} × 10^{exponent} /s"
    if key.endswith("_simulated_s"):
        return f"{value:,.0f} s"
    if key.endswith("_s"):
        return f"{value:.3g} s"
    return f"{value:,.0f}" if value == int(value) else f"{value:.3g}"


def _goal_cell(figure: Figure, value: float | str | int | None) -> str:
    if figure.goal is None:
        return ""
    sign, bound = figure.goal
    text = f"{_GOAL_SIGNS[sign]} {format_value(figure.key, bound)}"
    if isinstance(value, int | float):
        text += ", met" if _GOALS[sign](float(value), bound) else ", **not met**"
    return text


def _machine(figures: Figures) -> list[str]:
    rows = [
        ("CPU", f"{figures.get('machine_cpu', '?')} ({figures.get('machine_arch', '?')}), "
                f"{figures.get('machine_cores', '?')} cores"),
        ("system", str(figures.get("machine_system", "?"))),
        ("Python", str(figures.get("machine_python", "?"))),
        ("numpy", str(figures.get("machine_numpy", "?"))),
        ("numba", str(figures.get("machine_numba", "?"))),
        ("load average (1 min)", f"{figures.get('machine_load_start', '?')} when the run started, "
                                 f"{figures.get('machine_load_end', '?')} when it ended"),
    ]
    return ["| | |", "|---|---|", *(f"| {name} | {text} |" for name, text in rows)]


def markdown(figures: Figures) -> str:
    """The page for ``figures`` (a ``run_all`` result): only what was measured is shown."""
    known = {figure.key for figure in FIGURES}
    values: dict[str, float | str | int] = {"paper_budget_us": PAPER_BUDGET_US, **figures}
    lines = [
        "# Performance",
        "",
        "Every figure below comes from one run of `smoothflight bench --markdown`, which measured them",
        "and printed this page (`smoothflight bench --markdown > docs/performance.md` regenerates it);",
        "the command column names the part of `bench` that measures each figure on its own. A figure",
        "is a median or a best of several runs, as each benchmark's docstring says",
        "(`src/smoothflight/bench/`). Wall-clock figures move with whatever else the machine runs;",
        "the `_cpu` figures count the process's own CPU time, which a shared machine's other load",
        "does not enter; the load average below says how busy the machine was. `bench --json` gives",
        "the same figures by key.",
        "",
        "Memory is not a `bench` figure: `render` keeps a float per column per sample, measured on",
        "a 20,000-waypoint mission in",
        "[trajectory](trajectory.md#rendered-time--planned-time-smoothflight-render).",
        "Two source trees' closed loops are compared side by side, alternating fresh processes, by",
        "`python tools/compare_rtf.py BASE_TREE NEW_TREE` from a checkout.",
        "",
        "## Machine",
        "",
        *_machine(figures),
        "",
        "## Figures",
        "",
        "| figure | key | measured | goal | command |",
        "|---|---|---|---|---|",
    ]
    for figure in FIGURES:
        if figure.key in figures:
            value = figures[figure.key]
            lines.append(
                f"| {figure.what} | `{figure.key}` | {format_value(figure.key, value)} | "
                f"{_goal_cell(figure, value)} | `smoothflight bench --only {figure.layer}` |"
            )
    other = [key for key in figures if key not in known and not key.startswith("machine_")]
    for key in other:
        lines.append(f"| | `{key}` | {format_value(key, figures[key])} | | `smoothflight bench` |")
    shown = [c for c in COMPARISONS if c.numerator in values and c.denominator in values]
    if shown:
        lines += [
            "",
            "## Comparisons",
            "",
            "Each ratio is of two figures of the same run, given side by side.",
            "",
            "| comparison | numerator | denominator | ratio | reads as |",
            "|---|---|---|---|---|",
        ]
        for c in shown:
            top, bottom = float(values[c.numerator]), float(values[c.denominator])
            ratio = f"{top / bottom:.3g}" if bottom else "—"
            lines.append(
                f"| {c.what} | {format_value(c.numerator, top)} | {format_value(c.denominator, bottom)} | "
                f"{ratio} | {c.reading} |"
            )
    return "\n".join(lines) + "\n"
