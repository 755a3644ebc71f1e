"""Running a campaign's flights: cached ones are read back, the rest go to a backend, results are
cached as they arrive and returned keyed by run, so their order never depends on scheduling.

Backends: ``LocalPool`` (a process pool; one worker flies in this process) and ``DaskCluster``
(a ``dask.distributed`` scheduler address). Both call the same picklable run function
``run_fn(spec) -> RunRecord`` (``flight.run_one``); the records are written to the
cache here, by the process that owns the output folder, never by a worker.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Generator, Iterable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import TextIO, TypeVar

from smoothflight.errors import SmoothflightError, UsageError
from smoothflight.experiments.cache import RunCache, code_fingerprint, run_fingerprint
from smoothflight.experiments.flight import RunSpec
from smoothflight.experiments.progress import Progress
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import RunKey, Scenario
from smoothflight.fsm.variant import Variant
from smoothflight.sim.vehicle import Vehicle
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import DEFAULT_ENDS, EndTangents

RunFunction = Callable[[RunSpec], RunRecord]
Job = TypeVar("Job")
Result = TypeVar("Result")
"""A backend flies any picklable job with any picklable function (a campaign's RunSpec, a Monte
Carlo study's McJob)."""


class CampaignError(SmoothflightError):
    """A run that failed; the runs finished before it stay cached."""


@dataclass(frozen=True)
class LocalPool:
    """Local processes; ``workers = 1`` flies every run in this process."""

    workers: int

    def run(self, run_fn: Callable[[Job], Result], jobs: list[Job]) -> Generator[Result, None, None]:
        if self.workers == 1:
            for job in jobs:
                yield run_fn(job)
            return
        with ProcessPoolExecutor(max_workers=min(self.workers, len(jobs))) as pool:
            pending = {pool.submit(run_fn, job) for job in jobs}
            try:
                while pending:
                    done, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for future in done:
                        yield future.result()
            finally:
                for future in pending:
                    future.cancel()


@dataclass(frozen=True)
class DaskCluster:
    """A running ``dask.distributed`` scheduler at ``address`` (e.g. ``tcp://host:8786``)."""

    address: str
    connect_timeout_s: float = 10.0

    def run(self, run_fn: Callable[[Job], Result], jobs: list[Job]) -> Generator[Result, None, None]:
        try:
            from distributed import Client, as_completed
        except ImportError:
            raise CampaignError(
                "a Dask cluster needs dask.distributed, which is not installed: "
                "pip install 'smoothflight[dask]'"
            ) from None

        try:
            client = Client(self.address, timeout=self.connect_timeout_s, set_as_default=False)
        except (OSError, TimeoutError) as error:
            raise UsageError(f"--dask: cannot reach a Dask scheduler at {self.address}: {error}") from None
        with client:
            futures = client.map(run_fn, jobs, pure=False)
            try:
                for future in as_completed(futures, loop=client.loop):
                    yield future.result()
            finally:
                client.cancel(futures)


Backend = LocalPool | DaskCluster


def default_workers() -> int:
    """All cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def run_all(
    keys: Iterable[RunKey],
    scenarios: dict[str, Scenario],
    run_fn: RunFunction,
    cache: RunCache,
    backend: Backend,
    stream: TextIO,
    ends: EndTangents = DEFAULT_ENDS,
    trace_seed: int = 0,
    estimator: str = "none",
    vehicle: Vehicle | None = None,
    variant: Variant | None = None,
) -> tuple[dict[RunKey, RunRecord], int]:
    """Every run of ``keys`` and how many came from the cache: a run is read back where its
    fingerprint matches, else flown on ``backend`` and cached. Runs with seed ``trace_seed``
    keep a trace for the figures; every run flies ``vehicle`` on ``estimator`` in ``variant``
    (RunSpec). The longest missions are sent first, so no long flight is left running alone at the end."""
    code = code_fingerprint()
    records: dict[RunKey, RunRecord] = {}
    todo: list[RunSpec] = []
    fingerprints: dict[RunKey, str] = {}
    for key in keys:
        spec = RunSpec(
            scenarios[key.scenario], key.config, key.seed, ends, key.seed == trace_seed, estimator,
            vehicle or Vehicle(), variant or Variant(),
        )
        fingerprint = run_fingerprint(spec, code)
        cached = cache.load(key, fingerprint)
        if cached is None:
            todo.append(spec)
            fingerprints[key] = fingerprint
        else:
            records[key] = cached
    progress = Progress(len(records) + len(todo), len(records), stream)
    progress.show()
    from_cache = len(records)
    if not todo:
        return records, from_cache
    expected_s = {name: build_plan(scenario.mission).total_time_s for name, scenario in scenarios.items()}
    jobs = sorted(todo, key=lambda spec: -expected_s[spec.scenario.name])
    try:
        with contextlib.closing(backend.run(run_fn, jobs)) as results:
            for record in results:
                if record.key not in fingerprints:
                    raise CampaignError(
                        f"the run function returned {record.key.label}, which was not asked for"
                    )
                cache.store(record, fingerprints[record.key])
                records[record.key] = record
                progress.advance()
    except (CampaignError, UsageError):
        raise
    except SmoothflightError as error:
        raise CampaignError(f"a run failed: {error}") from None
    return records, from_cache
