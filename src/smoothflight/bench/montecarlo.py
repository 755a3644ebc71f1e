"""Monte Carlo speed: square-30 in configuration sr under moderate turbulence, ``RUNS`` runs on
two local worker processes into a fresh folder (``smoothflight montecarlo``'s whole study: the
workers' start, every flight, runs.csv and the summary with its plots).

- ``montecarlo_runs_per_s``: runs per wall second of the whole study, start-up included;
- ``montecarlo_rtf``: simulated seconds per wall second, the two workers together;
- ``montecarlo_cpu_s_per_run``: CPU seconds of this process and its workers per run, which other
  processes on a shared machine do not inflate as they do the wall time.

Measured only when asked (``bench --only montecarlo``, ``bench --markdown``): it takes a minute.
"""

from __future__ import annotations

import io
import resource
import tempfile
import time
from pathlib import Path

from smoothflight.example_missions import example
from smoothflight.experiments.montecarlo import MonteCarloOptions, run_montecarlo
from smoothflight.experiments.runner import LocalPool
from smoothflight.formats import load_mission
from smoothflight.sim.faults import TURBULENCE_LEVELS, Faults, Turbulence

RUNS = 40
WORKERS = 2


def _cpu_s() -> float:
    """User + system CPU seconds of this process and of its finished children."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def measure() -> dict[str, float]:
    path = example("square-30")
    turbulence = Faults(turbulence=Turbulence(TURBULENCE_LEVELS["moderate"]))
    with tempfile.TemporaryDirectory() as scratch:
        options = MonteCarloOptions(
            load_mission(path), str(path), RUNS, Path(scratch), LocalPool(WORKERS), ("sr",), 1.0, turbulence,
            ("--turbulence", "moderate"),
        )
        start, cpu = time.perf_counter(), _cpu_s()
        outcome = run_montecarlo(options, io.StringIO())
        wall, cpu = time.perf_counter() - start, _cpu_s() - cpu
    simulated = sum(result.figures["flight_time_s"] for result in outcome.results)
    return {
        "montecarlo_workers": float(WORKERS),
        "montecarlo_runs": float(RUNS),
        "montecarlo_runs_per_s": RUNS / wall,
        "montecarlo_rtf": simulated / wall,
        "montecarlo_cpu_s_per_run": cpu / RUNS,
    }
