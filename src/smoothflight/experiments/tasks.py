"""The pieces of a campaign's output that are independent of each other — each figure's PNG, each
interactive plot, each view page — computed together on local processes, the costliest first, so
that the workers finish together and no piece waits for another kind to be done."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from smoothflight.experiments.runner import LocalPool


@dataclass(frozen=True)
class Task:
    """``function(*args)`` (a picklable module-level function), filed under ``name``; ``cost`` is
    its expected share of the work, only to order the tasks."""

    name: str
    function: Callable[..., Any]
    args: tuple
    cost: float


def _named(task: Task) -> tuple[str, Any]:
    return task.name, task.function(*task.args)


def run_tasks(tasks: Sequence[Task], workers: int) -> dict[str, Any]:
    """Every task's result by its name, computed on ``workers`` local processes (in this process
    for one)."""
    names = [task.name for task in tasks]
    if len(set(names)) != len(names):
        raise ValueError(f"task names must be unique: {names}")
    if not tasks:
        return {}
    ordered = sorted(tasks, key=lambda task: -task.cost)
    return dict(LocalPool(workers).run(_named, ordered))
