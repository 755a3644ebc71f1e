"""Campaign speed (§7): the quick and the paper suites flown from an empty result cache.

- ``campaign_quick_s`` / ``campaign_paper_s``: wall time of ``run_campaign`` (every flight, the
  figures and the report) into a fresh temporary folder, so no run is read from the cache, on
  ``campaign_workers`` local processes; numba's cache is warm after the first flight.
- ``campaign_paper_cpu_s``: CPU seconds (user and system) of the same paper run, this process and
  its worker processes together: what the run costs whatever else the machine is doing; on an
  otherwise idle machine ``campaign_paper_s`` is about this over ``campaign_workers``.
- ``campaign_paper_flights`` and ``campaign_paper_simulated_s``: what the paper suite flies.
- ``campaign_paper_rtf``: simulated seconds per wall second of the whole paper suite.

Measured only when asked (``bench --only campaign``, ``bench --markdown``): it takes a minute.
"""

from __future__ import annotations

import io
import resource
import tempfile
import time
from pathlib import Path

from smoothflight.experiments.campaign import CampaignOptions, run_campaign
from smoothflight.experiments.runner import LocalPool, default_workers
from smoothflight.experiments.scenarios import SUITES, default_examples_dir


def _cpu_s() -> float:
    """CPU seconds of this process and of its finished child processes."""
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(suite: str, workers: int) -> tuple[float, float, int, float]:
    """(wall s, CPU s, flights, simulated s) of one suite from an empty result cache."""
    with tempfile.TemporaryDirectory() as scratch:
        options = CampaignOptions(
            SUITES[suite], SUITES[suite].seeds, Path(scratch), LocalPool(workers), default_examples_dir()
        )
        start, cpu = time.perf_counter(), _cpu_s()
        outcome = run_campaign(options, io.StringIO())
        wall, cpu = time.perf_counter() - start, _cpu_s() - cpu
    simulated = sum(record.metrics["flight_time"] for record in outcome.records.values())
    return wall, cpu, len(outcome.records), simulated


def measure() -> dict[str, float]:
    workers = default_workers()
    quick_s, _, _, _ = _timed("quick", workers)
    paper_s, paper_cpu_s, flights, simulated = _timed("paper", workers)
    return {
        "campaign_workers": float(workers),
        "campaign_quick_s": quick_s,
        "campaign_paper_s": paper_s,
        "campaign_paper_cpu_s": paper_cpu_s,
        "campaign_paper_flights": float(flights),
        "campaign_paper_simulated_s": simulated,
        "campaign_paper_rtf": simulated / paper_s,
    }
