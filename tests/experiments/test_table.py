"""metrics.csv: exact round trip, fixed order, refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.experiments.quantities import QUANTITIES
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import RunKey
from smoothflight.experiments.table import (
    MetricsFileError,
    metrics_csv_text,
    read_metrics_csv,
    table_from_records,
    write_metrics_csv,
)

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@given(st.lists(finite, min_size=len(QUANTITIES), max_size=len(QUANTITIES)))
def test_values_read_back_bit_for_bit(tmp_path_factory, values):
    key = RunKey("line-1", "nn", 3)
    records = {key: RunRecord(key, dict(zip(QUANTITIES, values, strict=True)), None, 0.0)}
    path = tmp_path_factory.mktemp("csv") / "metrics.csv"
    write_metrics_csv(path, [key], records)
    table = read_metrics_csv(path)
    for quantity, value in zip(QUANTITIES, values, strict=True):
        back = table.get("line-1", "nn", quantity)
        assert back.tolist() == [value] and math.copysign(1.0, back[0]) == math.copysign(1.0, value)


def test_rows_follow_the_key_order_then_the_quantities():
    keys = [RunKey("square-10", "ss", 1), RunKey("line-1", "nn", 0)]
    records = {k: RunRecord(k, dict.fromkeys(QUANTITIES, 0.5), None, 0.0) for k in keys}
    lines = metrics_csv_text(keys, records).splitlines()
    assert lines[0] == "variant,scenario,config,seed,quantity,value"
    assert len(lines) == 1 + 2 * len(QUANTITIES)
    assert lines[1] == "smoothflight,square-10,ss,1,E_x,0.5"
    assert lines[1 + len(QUANTITIES)] == "smoothflight,line-1,nn,0,E_x,0.5"
    assert [line.split(",")[4] for line in lines[1 : 1 + len(QUANTITIES)]] == list(QUANTITIES)
    named = metrics_csv_text(keys, records, "heading=paper").splitlines()
    assert named[1] == "heading=paper,square-10,ss,1,E_x,0.5"


def test_table_means_and_spreads_over_seeds():
    keys = [RunKey("line-3", "sr", s) for s in (0, 1, 2)]
    records = {
        k: RunRecord(k, dict.fromkeys(QUANTITIES, 1.0) | {"E_x": [1.0, 2.0, 6.0][k.seed]}, None, 0.0)
        for k in keys
    }
    table = table_from_records(keys, records)
    assert table.mean("line-3", "sr", "E_x") == 3.0
    assert table.spread("line-3", "sr", "E_x") == pytest.approx(np.sqrt(7.0))  # ((4 + 1 + 9) / 2) ** 0.5
    assert table.seeds == (0, 1, 2)


def test_a_missing_quantity_is_refused():
    key = RunKey("line-1", "nn", 0)
    records = {key: RunRecord(key, {"E_x": 1.0}, None, 0.0)}
    with pytest.raises(MetricsFileError, match="line-1/nn/seed-0: no value for E_y"):
        metrics_csv_text([key], records)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a,b\n", "line 1: the header"),
        ("scenario,config,seed,quantity,value\nline-1,nn,0,E_x,1.0\n", "line 1: the header"),
        ("variant,scenario,config,seed,quantity,value\npaper,line-1,nn,x,E_x,1.0\n", "line 2: expected"),
        ("variant,scenario,config,seed,quantity,value\npaper,line-1,nn,0,E_x\n", "line 2: expected"),
        (
            "variant,scenario,config,seed,quantity,value\npaper,line-1,nn,0,E_x,inf\n",
            "line 2: value must be finite",
        ),
    ],
)
def test_malformed_files_name_the_line(tmp_path, text, message):
    path = tmp_path / "metrics.csv"
    path.write_text(text)
    with pytest.raises(MetricsFileError, match=message):
        read_metrics_csv(path)
