"""metrics.csv (one row per run and quantity) and the table of metric values over seeds.

Values are written with ``repr``, the shortest text that reads back as the same double, so the
file is exact and byte-identical for identical runs whatever scheduled them.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smoothflight.atomic import atomic_write_text
from smoothflight.errors import SmoothflightError
from smoothflight.experiments.quantities import ESTIMATE_QUANTITIES, QUANTITIES
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import RunKey

COLUMNS = ("variant", "scenario", "config", "seed", "quantity", "value")
DEFAULT_VARIANT = "smoothflight"
"""The variant column of a campaign flown with every command's defaults (``fsm.variant``)."""


class MetricsFileError(SmoothflightError):
    """A metrics.csv that cannot be read back."""


def metrics_csv_text(
    keys: Iterable[RunKey], records: Mapping[RunKey, RunRecord], variant: str = DEFAULT_VARIANT
) -> str:
    """The CSV text: rows in the order of ``keys``, then of QUANTITIES, each naming ``variant``."""
    return variants_csv_text([(variant, keys, records)])


def variants_csv_text(parts: Iterable[tuple[str, Iterable[RunKey], Mapping[RunKey, RunRecord]]]) -> str:
    """The CSV text of several variants' runs, one (variant, keys, records) after another."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for variant, keys, records in parts:
        _write_rows(writer, variant, keys, records)
    return buffer.getvalue()


def _write_rows(writer, variant: str, keys: Iterable[RunKey], records: Mapping[RunKey, RunRecord]) -> None:
    for key in keys:
        metrics = records[key].metrics
        missing = [q for q in QUANTITIES if q not in metrics]
        if missing:
            raise MetricsFileError(f"run {key.label}: no value for {', '.join(missing)}")
        for quantity in QUANTITIES + tuple(q for q in ESTIMATE_QUANTITIES if q in metrics):
            writer.writerow(
                (variant, key.scenario, key.config, key.seed, quantity, repr(float(metrics[quantity])))
            )


def write_metrics_csv(
    path: Path, keys: Iterable[RunKey], records: Mapping[RunKey, RunRecord], variant: str = DEFAULT_VARIANT
) -> None:
    atomic_write_text(path, metrics_csv_text(keys, records, variant))


@dataclass(frozen=True)
class MetricTable:
    """value[(scenario, config, quantity)] = the values over the seeds, in seed order."""

    values: Mapping[tuple[str, str, str], np.ndarray]
    seeds: tuple[int, ...]

    def has(self, scenario: str, config: str, quantity: str) -> bool:
        return (scenario, config, quantity) in self.values

    def get(self, scenario: str, config: str, quantity: str) -> np.ndarray:
        return self.values[(scenario, config, quantity)]

    def mean(self, scenario: str, config: str, quantity: str) -> float:
        return float(np.mean(self.get(scenario, config, quantity)))

    def spread(self, scenario: str, config: str, quantity: str) -> float:
        """Sample standard deviation over the seeds (0 with one seed)."""
        values = self.get(scenario, config, quantity)
        return float(np.std(values, ddof=1)) if values.size > 1 else 0.0

    def total(self, scenario: str, config: str, quantities: Iterable[str]) -> np.ndarray:
        """Per-seed sum of several quantities (of one unit)."""
        return np.sum([self.get(scenario, config, q) for q in quantities], axis=0)

    @property
    def scenarios(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(s for s, _, _ in self.values))

    @property
    def configs(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(c for _, c, _ in self.values))


def table_from_rows(rows: Iterable[tuple[str, str, int, str, float]]) -> MetricTable:
    """Group (scenario, config, seed, quantity, value) rows by run and quantity, ordered by seed."""
    grouped: dict[tuple[str, str, str], dict[int, float]] = {}
    seeds: set[int] = set()
    for scenario, config, seed, quantity, value in rows:
        grouped.setdefault((scenario, config, quantity), {})[seed] = value
        seeds.add(seed)
    values = {k: np.array([v[s] for s in sorted(v)], dtype=np.float64) for k, v in grouped.items()}
    return MetricTable(values, tuple(sorted(seeds)))


def table_from_records(keys: Iterable[RunKey], records: Mapping[RunKey, RunRecord]) -> MetricTable:
    return table_from_rows(
        (k.scenario, k.config, k.seed, q, records[k].metrics[q]) for k in keys for q in QUANTITIES
    )


def read_metrics_csv(path: Path, variant: str | None = None) -> MetricTable:
    """The table of a metrics.csv written by :func:`write_metrics_csv`: of ``variant`` (needed when
    the file holds several, as an ablation's does)."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise MetricsFileError(f"{source}: cannot read: {error.strerror}") from None
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header is None or tuple(header) != COLUMNS:
        raise MetricsFileError(f"{source}: line 1: the header must be {','.join(COLUMNS)}")
    rows = []
    variants: set[str] = set()
    for number, row in enumerate(reader, start=2):
        try:
            name, scenario, config, seed, quantity, value = row
            parsed = float(value)
            parsed_row = (scenario, config, int(seed), quantity, parsed)
        except ValueError:
            raise MetricsFileError(
                f"{source}: line {number}: expected {','.join(COLUMNS)} "
                "with an integer seed and a number value"
            ) from None
        if not math.isfinite(parsed) and not math.isnan(parsed):
            raise MetricsFileError(f"{source}: line {number}: value must be finite or nan")
        variants.add(name)
        if variant is None or name == variant:
            rows.append(parsed_row)
    if variant is None and len(variants) > 1:
        names = ", ".join(sorted(variants))
        raise MetricsFileError(f"{source}: holds the variants {names}: name one to read")
    if variant is not None and variant not in variants:
        raise MetricsFileError(f"{source}: no rows of the variant {variant!r}")
    return table_from_rows(rows)
