"""runs.csv of a Monte Carlo study: one row per run and configuration, sorted by run then by the
order the configurations were given, so the file never depends on which worker finished first.

Columns: ``run``, ``config``, ``seed``, one column per ``--vary`` item (the draw d, named as the
item), ``completed`` (1 or 0), ``outcome`` (as ``fly`` names it: completed, safe landing, hard
touchdown, …), ``end_reason`` (``sim.loop.EndReason``), then
``outcomes.FIGURES``. Numbers are written with Python's shortest round-trip repr, so reading a
row back gives the same floats bit for bit (a study that resumes rewrites the same bytes).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from pathlib import Path

from smoothflight.atomic import atomic_write_text
from smoothflight.errors import SmoothflightError
from smoothflight.experiments.outcomes import FIGURES, McResult

__all__ = ["COUNTS", "header", "read_runs", "runs_csv_text", "write_runs_csv"]

COUNTS = frozenset({"wp_misses"})
"""Figures written as whole numbers."""


class RunsFileError(SmoothflightError):
    """A runs.csv that cannot be resumed from."""


def header(vary_names: Sequence[str]) -> list[str]:
    return ["run", "config", "seed", *vary_names, "completed", "outcome", "end_reason", *FIGURES]


def _cell(name: str, value: float) -> str:
    return str(int(value)) if name in COUNTS and value == value else repr(float(value))


def runs_csv_text(results: Iterable[McResult], vary_names: Sequence[str], configs: Sequence[str]) -> str:
    """The file's text for ``results`` (any order in, sorted out)."""
    order = {config: k for k, config in enumerate(configs)}
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header(vary_names))
    for result in sorted(results, key=lambda r: (r.run, order[r.config])):
        writer.writerow([
            result.run, result.config, result.seed, *(repr(d) for d in result.draws),
            int(result.completed), result.outcome, result.end_reason,
            *(_cell(name, result.figures[name]) for name in FIGURES),
        ])
    return buffer.getvalue()


def write_runs_csv(
    path: Path, results: Iterable[McResult], vary_names: Sequence[str], configs: Sequence[str]
) -> None:
    atomic_write_text(path, runs_csv_text(results, vary_names, configs))


def read_runs(path: Path, vary_names: Sequence[str]) -> list[McResult]:
    """The rows of a runs.csv this study wrote (same columns), as results; none if there is no file."""
    if not path.is_file():
        return []
    expected = header(vary_names)
    with path.open(encoding="utf-8", newline="") as handle:
        rows = list(csv.reader(handle))
    if not rows or rows[0] != expected:
        raise RunsFileError(f"{path}: its columns are not this study's; use another --out or remove the file")
    results = []
    n_vary = len(vary_names)
    for number, row in enumerate(rows[1:], start=2):
        try:
            values = dict(zip(expected, row, strict=True))
            results.append(McResult(
                run=int(values["run"]), config=values["config"], seed=int(values["seed"]),
                draws=tuple(float(values[name]) for name in expected[3:3 + n_vary]),
                completed=values["completed"] == "1", outcome=values["outcome"],
                end_reason=values["end_reason"],
                figures={name: float(values[name]) for name in FIGURES},
            ))
        except (ValueError, KeyError):
            raise RunsFileError(f"{path}: line {number}: not a row of this study") from None
    return results
