"""The statistics of a Monte Carlo summary against closed forms, and runs.csv's exact round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from smoothflight.experiments.outcomes import FIGURES, McResult
from smoothflight.experiments.runs_csv import read_runs, runs_csv_text
from smoothflight.experiments.summary import (
    completion_interval,
    distribution_pngs,
    figure_percentiles,
    worst_runs,
)


@pytest.mark.parametrize("n", [1, 10, 1000])
def test_clopper_pearson_at_no_and_at_every_success_is_the_closed_form(n):
    # k = 0: the upper bound solves (1 − p)^n = α/2; k = n: the lower bound solves p^n = α/2.
    low, high = completion_interval(0, n)
    assert low == 0.0 and high == pytest.approx(1.0 - 0.025 ** (1.0 / n), rel=1e-9)
    low, high = completion_interval(n, n)
    assert high == 1.0 and low == pytest.approx(0.025 ** (1.0 / n), rel=1e-9)


def test_clopper_pearson_bounds_leave_half_alpha_in_each_binomial_tail():
    k, n = 937, 1000
    low, high = completion_interval(k, n)
    assert stats.binom.sf(k - 1, n, low) == pytest.approx(0.025, rel=1e-6)
    assert stats.binom.cdf(k, n, high) == pytest.approx(0.025, rel=1e-6)
    assert low < k / n < high


def test_percentiles_leave_out_nan_and_count_it():
    values = [float(v) for v in range(1, 102)] + [math.nan, math.nan]
    (p50, p90, p99, top), missing = figure_percentiles(values)
    # 101 evenly spaced order statistics: the p-th percentile is the value 1 + p.
    assert (p50, p90, p99, top, missing) == (51.0, 91.0, 100.0, 101.0, 2)
    assert all(math.isnan(v) for v in figure_percentiles([math.nan])[0])


def _result(run: int, completed: bool, deviation: float) -> McResult:
    figures = dict.fromkeys(FIGURES, 0.0)
    figures["max_deviation_m"] = deviation
    return McResult(run, "sr", run, (), completed, "completed" if completed else "lost",
                    "end" if completed else "distance", figures)


def test_worst_runs_are_the_failures_then_the_largest_deviation():
    results = [_result(0, True, 0.5), _result(1, False, 0.1), _result(2, True, 2.0)]
    results.append(_result(3, True, math.nan))
    assert [r.run for r in worst_runs(results, 3)] == [1, 3, 2]


figure_values = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.lists(figure_values, min_size=len(FIGURES), max_size=len(FIGURES)),
                       st.floats(allow_nan=False, width=64), st.booleans()), min_size=1, max_size=6)
)
def test_runs_csv_reads_back_bit_for_bit_and_rewrites_the_same_text(rows):
    results = []
    for run, (values, d, completed) in enumerate(rows):
        figures = dict(zip(FIGURES, values, strict=True))
        figures["wp_misses"] = float(run)
        results.append(McResult(run, "sr", 7 + run, (d,), completed, "safe landing", "end", figures))
    text = runs_csv_text(reversed(results), ["mass"], ["sr"])
    back = read_runs_text(text)
    assert runs_csv_text(back, ["mass"], ["sr"]) == text
    for a, b in zip(results, back, strict=True):
        for name in ("run", "seed", "draws", "completed", "outcome", "end_reason"):
            assert getattr(a, name) == getattr(b, name)
        assert np.array_equal(
            np.array([a.figures[f] for f in FIGURES]), np.array([b.figures[f] for f in FIGURES]),
            equal_nan=True,
        )


def read_runs_text(text: str) -> list[McResult]:
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "runs.csv"
        path.write_text(text, encoding="utf-8")
        return read_runs(path, ["mass"])


def test_figures_drawn_on_two_processes_are_the_ones_drawn_here():
    rng = np.random.default_rng(7)
    groups = {
        config: [McResult(k, config, k, (), True, "completed", "end",
                          {name: float(rng.lognormal()) for name in FIGURES}) for k in range(30)]
        for config in ("sr", "nr")
    }
    here = distribution_pngs(groups, workers=1)
    assert distribution_pngs(groups, workers=2) == here
    assert [png[:8] for png in here] == [b"\x89PNG\r\n\x1a\n"] * 2
