"""Campaign speed (§7): the quick and the paper suites flown from an empty result cache.

- ``campaign_quick_s`` / ``campaign_paper_s``: wall time of ``run_campaign`` (every flight, the
  figures and the report) into a fresh temporary folder, so no run is read from the cache, on
  ``campaign_workers`` local processes; numba's cache is warm after the first flight.
- ``campaign_paper_flights`` and ``campaign_paper_simulated_s``: what the paper suite flies.
- ``campaign_paper_rtf``: simulated seconds per wall second of the whole paper suite.

Measured only when asked (``bench --only campaign``, ``bench --markdown``): it takes a minute.
"""

from __future__ import annotations

import io
import tempfile
import time
from pathlib import Path

from smoothflight.experiments.campaign import CampaignOptions, run_campaign
from smoothflight.experiments.runner import LocalPool, default_workers
from smoothflight.experiments.scenarios import SUITES, default_examples_dir


def _timed(suite: str, workers: int) -> tuple[float, int, float]:
    """(wall s, flights, simulated s) of one suite from an empty result cache."""
    with tempfile.TemporaryDirectory() as scratch:
        options = CampaignOptions(
            SUITES[suite], SUITES[suite].seeds, Path(scratch), LocalPool(workers), default_examples_dir()
        )
        start = time.perf_counter()
        outcome = run_campaign(options, io.StringIO())
        wall = time.perf_counter() - start
    simulated = sum(record.metrics["flight_time"] for record in outcome.records.values())
    return wall, len(outcome.records), simulated


def measure() -> dict[str, float]:
    workers = default_workers()
    quick_s, _, _ = _timed("quick", workers)
    paper_s, flights, simulated = _timed("paper", workers)
    return {
        "campaign_workers": float(workers),
        "campaign_quick_s": quick_s,
        "campaign_paper_s": paper_s,
        "campaign_paper_flights": float(flights),
        "campaign_paper_simulated_s": simulated,
        "campaign_paper_rtf": simulated / paper_s,
    }
