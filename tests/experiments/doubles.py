"""A deterministic stand-in for ``flight.run_one`` (a test double: the runner's machinery is tested
without flying), and helpers to build suites of it."""

from __future__ import annotations

import hashlib

import numpy as np

from smoothflight.experiments.flight import RunSpec
from smoothflight.experiments.quantities import QUANTITIES
from smoothflight.experiments.record import RunRecord, Trace


def _rng(spec: RunSpec) -> np.random.Generator:
    text = f"{spec.scenario.name}/{spec.config}/{spec.seed}".encode()
    return np.random.default_rng(int.from_bytes(hashlib.sha256(text).digest()[:8], "little"))


def synthetic_metrics(spec: RunSpec) -> dict[str, float]:
    """Values that depend only on the spec, with full double precision (no round numbers)."""
    values = _rng(spec).random(len(QUANTITIES))
    metrics = dict(zip(QUANTITIES, (float(v) for v in values), strict=True))
    metrics["completed"] = 1.0
    return metrics


def synthetic_trace(spec: RunSpec) -> Trace:
    t = np.linspace(0.0, 20.0, 201)
    path = np.column_stack([np.cos(t / 3.0), np.sin(t / 3.0), np.full_like(t, -5.0)]) * 10.0
    wobble = _rng(spec).normal(0.0, 0.1, path.shape)
    return Trace(t, path + wobble, path, np.full_like(t, 1.0), np.full_like(t, 1.0), np.full(t.size, 5))


def synthetic_run(spec: RunSpec) -> RunRecord:
    trace = synthetic_trace(spec) if spec.with_trace else None
    return RunRecord(spec.key, synthetic_metrics(spec), trace, 0.001)


class CountingRun:
    """Counts the runs it flies (in this process: use with ``LocalPool(1)``); fails on ``fail_on``."""

    def __init__(self, fail_on: str | None = None) -> None:
        self.calls: list[str] = []
        self.fail_on = fail_on

    def __call__(self, spec: RunSpec) -> RunRecord:
        from smoothflight.errors import SmoothflightError

        if spec.key.label == self.fail_on:
            raise SmoothflightError(f"{spec.key.label}: simulated failure")
        self.calls.append(spec.key.label)
        return synthetic_run(spec)


def viewed_run(spec: RunSpec) -> RunRecord:
    """``synthetic_run`` that also keeps, for the trace seed, a viewer track of a made-up flight
    (``tests.view.logs``), labelled by the configuration as ``flight.run_one`` labels it."""
    from smoothflight.experiments.flight import TRACE_EVERY
    from smoothflight.view.track import decimated, track_from_log
    from tests.view.logs import made_log

    record = synthetic_run(spec)
    if not spec.with_trace:
        return record
    track = decimated(
        track_from_log(made_log(600, seed=len(spec.config) + ord(spec.config[0])), spec.config), TRACE_EVERY
    )
    return RunRecord(record.key, record.metrics, record.trace, record.wall_s, track)
