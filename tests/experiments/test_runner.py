"""The runner's machinery with a deterministic run function: backends agree byte for byte, the
cache resumes an interrupted campaign and refuses stale entries, progress reaches stderr."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import pytest

from smoothflight.errors import UsageError
from smoothflight.experiments.cache import RunCache
from smoothflight.experiments.runner import CampaignError, DaskCluster, LocalPool, run_all
from smoothflight.experiments.scenarios import Suite, load_suite, run_keys
from smoothflight.experiments.table import metrics_csv_text
from tests.experiments.doubles import CountingRun, synthetic_metrics, synthetic_run

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SUITE = Suite("tiny", ("line-1", "square-10"), ("nn", "sr", "ss"), 2)


def campaign_csv(out: Path, backend, run_fn=synthetic_run, stream=None) -> str:
    scenarios = load_suite(SUITE, EXAMPLES)
    keys = run_keys(SUITE, SUITE.seeds)
    records, _ = run_all(keys, scenarios, run_fn, RunCache(out / "cache"), backend, stream or io.StringIO())
    return metrics_csv_text(keys, records)


def test_local_pool_and_dask_give_identical_metrics_csv(tmp_path):
    from distributed import LocalCluster

    serial = campaign_csv(tmp_path / "serial", LocalPool(1))
    pooled = campaign_csv(tmp_path / "pool", LocalPool(2))
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        dask = campaign_csv(tmp_path / "dask", DaskCluster(cluster.scheduler_address))
    assert serial == pooled == dask
    # The rows are the double's values, in the suite's order: check one by hand.
    rows = serial.splitlines()
    assert len(rows) == 1 + 2 * 3 * 2 * (9 + 8 + 3)  # runs × (E per state, σ and max per input, extras)
    from smoothflight.experiments.flight import RunSpec

    scenarios = load_suite(SUITE, EXAMPLES)
    expected = synthetic_metrics(RunSpec(scenarios["square-10"], "nn", 1))["E_psi"]
    row = next(r for r in rows if r.startswith("smoothflight,square-10,nn,1,E_psi,"))
    assert float(row.rsplit(",", 1)[1]) == expected


def test_interrupted_campaign_resumes_from_the_cache(tmp_path):
    fresh = campaign_csv(tmp_path / "fresh", LocalPool(1))
    failing = CountingRun(fail_on="square-10/nn/seed-0")
    with pytest.raises(CampaignError, match="square-10/nn/seed-0: simulated failure"):
        campaign_csv(tmp_path / "resumed", LocalPool(1), failing)
    # Longest missions go first: line-1 (100 m at 1 m/s) before square-10, so its 6 runs are cached.
    assert len(failing.calls) == 6 and all(c.startswith("line-1/") for c in failing.calls)
    resumed = CountingRun()
    stream = io.StringIO()
    assert campaign_csv(tmp_path / "resumed", LocalPool(1), resumed, stream) == fresh
    assert sorted(resumed.calls) == sorted(f"square-10/{c}/seed-{s}" for c in SUITE.configs for s in (0, 1))
    lines = stream.getvalue().splitlines()
    assert "6/12 runs, 6 cached" in lines[0]
    assert (
        lines[-1].startswith("campaign [")
        and "12/12 runs, 6 cached" in lines[-1]
        and lines[-1].endswith("done")
    )
    again = CountingRun()
    campaign_csv(tmp_path / "resumed", LocalPool(1), again)
    assert again.calls == []


def test_a_changed_mission_or_a_corrupt_entry_is_flown_again(tmp_path):
    campaign_csv(tmp_path, LocalPool(1))
    cache = RunCache(tmp_path / "cache")
    keys = run_keys(SUITE, SUITE.seeds)
    cache.path(keys[0]).write_bytes(b"not an npz archive")
    counting = CountingRun()
    campaign_csv(tmp_path, LocalPool(1), counting)
    assert counting.calls == [keys[0].label]

    edited = tmp_path / "examples"
    edited.mkdir()
    for name in SUITE.scenarios:
        text = (EXAMPLES / f"{name}.yaml").read_text()
        (edited / f"{name}.yaml").write_text(text + ("\n# edited\n" if name == "square-10" else ""))
    counting = CountingRun()
    scenarios = load_suite(SUITE, edited)
    run_all(keys, scenarios, counting, cache, LocalPool(1), io.StringIO())
    assert sorted(counting.calls) == sorted(k.label for k in keys if k.scenario == "square-10")


def test_traces_are_kept_for_seed_zero_only(tmp_path):
    scenarios = load_suite(SUITE, EXAMPLES)
    keys = run_keys(SUITE, SUITE.seeds)
    records, _ = run_all(keys, scenarios, synthetic_run, RunCache(tmp_path), LocalPool(1), io.StringIO())
    assert all((records[k].trace is not None) == (k.seed == 0) for k in keys)
    # And they come back from the cache intact.
    again, cached = run_all(keys, scenarios, synthetic_run, RunCache(tmp_path), LocalPool(1), io.StringIO())
    assert cached == len(keys)
    for k in keys:
        if k.seed == 0:
            for field in dataclasses.fields(records[k].trace):
                assert (getattr(again[k].trace, field.name) == getattr(records[k].trace, field.name)).all()


def test_a_returned_run_that_was_not_asked_for_is_refused(tmp_path):
    def wrong(spec):
        return dataclasses.replace(synthetic_run(spec), key=dataclasses.replace(spec.key, seed=99))

    with pytest.raises(CampaignError, match="returned line-1/nn/seed-99, which was not asked for"):
        campaign_csv(tmp_path, LocalPool(1), wrong)


def test_unreachable_dask_scheduler_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match=r"--dask: cannot reach a Dask scheduler at tcp://127\.0\.0\.1:9"):
        campaign_csv(tmp_path, DaskCluster("tcp://127.0.0.1:9", connect_timeout_s=1.0))
