"""FSM benchmark: the cost of one ``step`` per tick over a whole render of the complex mission.

Every tick of a render (Off to End, ``examples/complex.yaml``'s waypoints, every report met) is
timed on its own with ``perf_counter_ns`` around ``step`` only, the garbage collector paused; the
figures are the median and 99th percentile over all ticks of the best of REPEATS renders (by
median), so they include the timer's own ~0.1 µs. The goal is ≤ 10 µs per tick (docs/performance.md).
"""

from __future__ import annotations

import gc
import time

import numpy as np

from smoothflight.fsm import FsmConfig, Mode, initial_state, step
from smoothflight.fsm.render import met_report, tick_budget
from smoothflight.mission import Mission, Waypoint, make_mission
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.render import RenderMode

REPEATS = 3
COMPLEX_WAYPOINTS = (
    (0, 0, 0, 0, 0), (0, 0, 10, 0, 5), (40, 0, 10, 4, 0), (80, 0, 10, 0, 5), (100, 30, 10, 4, 0),
    (80, 60, 10, 4, 0), (40, 70, 10, 0, 5), (20, 40, 10, 4, 0), (0, 60, 10, 0, 5), (-20, 30, 10, 4, 0),
    (0, 0, 10, 0, 5), (0, 0, 0, 0, 0),
)
"""(x, y, alt, v, hover) of ``examples/complex.yaml`` (§7.3, Fig. 16)."""


def complex_mission() -> Mission:
    return make_mission("bench-complex", [Waypoint(*(float(v) for v in w)) for w in COMPLEX_WAYPOINTS])


def tick_times_ns(config: FsmConfig) -> np.ndarray:
    """The time of every ``step`` of one render (ns)."""
    plan = build_plan(complex_mission())
    state = initial_state(plan, config)
    outputs = state.outputs
    times = np.empty(tick_budget(plan, config), dtype=np.int64)
    clock = time.perf_counter_ns
    count = 0
    enabled = gc.isenabled()
    gc.disable()
    try:
        while not (state.mode is Mode.END and outputs.vx == outputs.vy == outputs.vz == 0.0):
            report = met_report(outputs)
            start = clock()
            state, outputs = step(state, report)
            times[count] = clock() - start
            count += 1
    finally:
        if enabled:
            gc.enable()
    return times[:count]


def _best(config: FsmConfig) -> np.ndarray:
    runs = [tick_times_ns(config) for _ in range(REPEATS)]
    return min(runs, key=lambda times: float(np.median(times)))


def measure() -> dict[str, float]:
    exact = _best(FsmConfig(render=RenderMode.ARC_LENGTH))
    paper = _best(FsmConfig(render=RenderMode.PAPER))
    return {
        "fsm_ticks_complex": float(exact.size),
        "fsm_tick_us_median": float(np.median(exact)) / 1e3,
        "fsm_tick_us_p99": float(np.percentile(exact, 99)) / 1e3,
        "fsm_tick_paper_us_median": float(np.median(paper)) / 1e3,
        "fsm_tick_paper_us_p99": float(np.percentile(paper, 99)) / 1e3,
    }
