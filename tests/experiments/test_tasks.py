"""Independent output tasks on local processes: results filed by name, the same on any number of
workers, the costliest started first."""

from __future__ import annotations

import os

import pytest

from smoothflight.experiments.tasks import Task, run_tasks


def _power(base: int, exponent: int) -> int:
    return base**exponent


def _process(_: int) -> int:
    return os.getpid()


def test_results_are_filed_by_name_and_do_not_depend_on_the_workers():
    tasks = [Task(f"p{k}", _power, (k, 3), float(k % 4)) for k in range(12)]
    expected = {f"p{k}": k**3 for k in range(12)}
    assert run_tasks(tasks, 1) == expected
    assert run_tasks(tasks, 2) == expected


def test_the_costliest_task_runs_first():
    tasks = [Task("cheap", _power, (2, 2), 0.1), Task("dear", _power, (3, 2), 5.0)]
    tasks.append(Task("mid", _power, (4, 2), 1.0))
    # In this process the results come in the order the tasks ran.
    assert list(run_tasks(tasks, 1)) == ["dear", "mid", "cheap"]


def test_two_workers_are_other_processes():
    pids = set(run_tasks([Task(f"t{k}", _process, (k,), 1.0) for k in range(4)], 2).values())
    assert os.getpid() not in pids


def test_names_must_be_unique_and_no_tasks_is_no_results():
    with pytest.raises(ValueError, match="unique"):
        run_tasks([Task("a", _power, (1, 1), 1.0), Task("a", _power, (2, 1), 1.0)], 1)
    assert run_tasks([], 2) == {}
