"""Closed-loop speed: simulated seconds per wall second on the complex example.

- ``closed_loop_rtf``: ``sim.loop.fly`` on ``examples/complex.yaml`` (sr, 1 m/s turning wind,
  seed 0, 4 RK4 sub-steps per 0.02 s tick), logging included, best of three runs after one
  warm-up flight (numba functions loaded), on the one core the process runs on.
- ``closed_loop_rtf_cpu``: the same per CPU second of the process (best of the same runs): what
  one core delivers when the machine's cores are shared (time the process waits for a core
  counts in wall time, not in its CPU time).
- ``closed_loop_tick_us``: the same run's wall time per tick.
- ``closed_loop_rtf_2substeps``: the same with 2 RK4 sub-steps of 0.01 s (S1's own step, the
  plant's largest accepted sub-step).
"""

from __future__ import annotations

import time

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.sim.configurations import configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.trajectory.build import build_plan

MISSION = example("complex")
RUNS = 3


def _best_of(plan, settings: SimSettings) -> tuple[float, int, float, float]:
    """(simulated s, ticks, best wall s, best CPU s) over RUNS flights after a warm-up flight."""
    fly(plan, settings)
    best = best_cpu = float("inf")
    for _ in range(RUNS):
        start, start_cpu = time.perf_counter(), time.process_time()
        flight = fly(plan, settings)
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - start_cpu)
    return flight.duration_s, len(flight.log), best, best_cpu


def measure() -> dict[str, float]:
    """closed_loop_rtf, closed_loop_rtf_cpu, closed_loop_tick_us, closed_loop_rtf_2substeps."""
    plan = build_plan(load_mission(MISSION), configuration("sr").options())
    simulated, ticks, wall, cpu = _best_of(plan, SimSettings(seed=0))
    simulated_2, _, wall_2, _ = _best_of(plan, SimSettings(seed=0, substeps=2))
    return {
        "closed_loop_rtf": simulated / wall,
        "closed_loop_rtf_cpu": simulated / cpu,
        "closed_loop_tick_us": 1e6 * wall / ticks,
        "closed_loop_rtf_2substeps": simulated_2 / wall_2,
    }
