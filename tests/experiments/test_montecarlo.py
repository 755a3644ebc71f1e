"""A Monte Carlo study flown for real on the hover mission: an interrupted study resumed gives the
runs.csv of an uninterrupted one, a local pool and a Dask LocalCluster give the same bytes, a
resume with other settings is refused, kept logs reproduce their rows."""

from __future__ import annotations

import dataclasses
import io
import signal
from pathlib import Path

import pytest

from smoothflight.experiments.draws import parse_vary
from smoothflight.experiments.montecarlo import MonteCarloError, MonteCarloOptions, run_montecarlo
from smoothflight.experiments.outcomes import FIGURES, McJob, McResult, fly_job, log_figures
from smoothflight.experiments.runner import DaskCluster, LocalPool
from smoothflight.formats import load_mission
from smoothflight.sim.log import read_log

HOVER = str(Path(__file__).resolve().parents[2] / "examples" / "hover.yaml")
RUNS = 4


@pytest.fixture
def time_bound():
    """Fail, rather than hang, a test that runs past two minutes."""
    def expire(signum, frame):
        raise TimeoutError("test ran past its time bound")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(120)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def options(out: Path, **changes) -> MonteCarloOptions:
    base = MonteCarloOptions(
        load_mission(HOVER), HOVER, RUNS, out, LocalPool(1), vary=(parse_vary("mass=normal(0,0.05)"),),
        seed0=3,
    )
    return dataclasses.replace(base, **changes)


class StopAfter:
    """A run function that flies ``count`` runs, then is interrupted as Ctrl-C would."""

    def __init__(self, count: int) -> None:
        self.left = count

    def __call__(self, job: McJob) -> McResult:
        if self.left == 0:
            raise KeyboardInterrupt
        self.left -= 1
        return fly_job(job)


def test_a_resumed_study_writes_the_runs_csv_of_an_uninterrupted_one(tmp_path, time_bound):
    whole = run_montecarlo(options(tmp_path / "whole"), io.StringIO())
    assert whole.flown == RUNS and [r.seed for r in whole.results] == [3, 4, 5, 6]
    with pytest.raises(KeyboardInterrupt):
        run_montecarlo(options(tmp_path / "cut"), io.StringIO(), run_fn=StopAfter(2))
    partial = (tmp_path / "cut" / "runs.csv").read_text().splitlines()
    assert len(partial) == 1 + 2  # the header and the two finished runs
    resumed = run_montecarlo(options(tmp_path / "cut"), io.StringIO())
    assert (resumed.flown, resumed.resumed) == (RUNS - 2, 2)
    assert (tmp_path / "cut" / "runs.csv").read_bytes() == (tmp_path / "whole" / "runs.csv").read_bytes()


def test_local_processes_and_a_dask_cluster_write_the_same_runs_csv(tmp_path, time_bound):
    from distributed import LocalCluster

    run_montecarlo(options(tmp_path / "local", backend=LocalPool(2)), io.StringIO())
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        dask = DaskCluster(cluster.scheduler_address)
        run_montecarlo(options(tmp_path / "dask", backend=dask), io.StringIO())
    local = (tmp_path / "local" / "runs.csv").read_bytes()
    assert local == (tmp_path / "dask" / "runs.csv").read_bytes()
    assert len(local.splitlines()) == 1 + RUNS


def test_a_resume_with_other_settings_is_refused_in_one_line(tmp_path, time_bound):
    run_montecarlo(options(tmp_path, runs=1), io.StringIO())
    with pytest.raises(MonteCarloError) as caught:
        run_montecarlo(options(tmp_path, runs=1, wind_mps=2.0), io.StringIO())
    assert "other settings (wind_mps)" in str(caught.value) and "\n" not in str(caught.value)


def test_kept_logs_are_the_worst_runs_and_give_their_rows_figures(tmp_path, time_bound):
    outcome = run_montecarlo(options(tmp_path, runs=3, keep_logs=1), io.StringIO())
    worst = outcome.worst[0]
    logs = list((tmp_path / "logs").iterdir())
    assert [p.name for p in logs] == [f"run-{worst.run}-sr.npz"]
    figures = log_figures(read_log(logs[0]), load_mission(HOVER))
    assert all(figures[name] == worst.figures[name] for name in FIGURES if name != "flight_time_s")
    assert worst.figures["max_deviation_m"] == max(r.figures["max_deviation_m"] for r in outcome.results)
    for name in ("summary.md", "summary.html", "figures/cdf.png", "figures/histogram.png"):
        assert (tmp_path / name).is_file()
