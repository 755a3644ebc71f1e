"""The ablation's machinery with a deterministic run function whose yaw errors depend on the
heading: the verdicts side by side, the claim that rests on the heading, the flip with its effect,
the per-variant cache, one metrics.csv holding every variant."""

from __future__ import annotations

import dataclasses
import io
import math
import re
import shutil
from pathlib import Path

import pytest

from smoothflight.experiments.ablation import ABLATION, AblationOptions, run_ablation
from smoothflight.experiments.flight import RunSpec
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.runner import LocalPool
from smoothflight.experiments.scenarios import Suite
from smoothflight.experiments.table import MetricsFileError, read_metrics_csv
from smoothflight.fsm.config import HeadingMode
from smoothflight.fsm.variant import Variant
from smoothflight.trajectory.plan import TakeoffMode
from tests.experiments.doubles import synthetic_metrics

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SUITE = Suite("squares", ("square-10", "square-30", "square-50"), ("nn", "nr", "sn", "sr", "ss"), 2)
SMOOTH_YAW_RAD, ROUGH_YAW_RAD, STEPPED_YAW_RAD = 0.004, 0.005, math.radians(15.0)


class YawRun:
    """E_ψ of the non-smooth configurations is 15° under the paper's heading, else a little above the
    smooth ones' (a seed adds 1e-5 rad); every run flown is counted as (variant, run)."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, str]] = []

    def __call__(self, spec: RunSpec) -> RunRecord:
        self.calls.append((spec.variant.name, spec.key.label))
        metrics = synthetic_metrics(spec)
        rough = spec.config in ("nn", "nr")
        yaw = SMOOTH_YAW_RAD
        if rough:
            yaw = STEPPED_YAW_RAD if spec.variant.heading is HeadingMode.PAPER else ROUGH_YAW_RAD
        metrics["E_psi"] = yaw + 1e-5 * spec.seed
        return RunRecord(spec.key, metrics, None, 0.001)


def ablate(out: Path, run: YawRun, steps=ABLATION):
    options = AblationOptions(SUITE, SUITE.seeds, out, LocalPool(1), EXAMPLES, steps=steps)
    return run_ablation(options, io.StringIO(), run)


@pytest.fixture(scope="module")
def ablated(tmp_path_factory):
    out = tmp_path_factory.mktemp("ablation")
    run = YawRun()
    return out, run, ablate(out, run)


def test_every_variant_flies_the_suite_once(ablated):
    _, run, outcome = ablated
    assert len(run.calls) == len(set(run.calls)) == 5 * 3 * 5 * 2
    assert outcome.flown == 150 and outcome.cached == 0
    assert {name for name, _ in run.calls} == {
        "smoothflight", "heading=paper", "takeoff=in-spline", "render=paper", "paper",
    }


def test_the_verdicts_side_by_side_and_what_c8_rests_on(ablated):
    out, _, outcome = ablated
    verdicts = {
        slug: {r.claim.ident: r.verdict.value for r in results} for slug, results in outcome.claims.items()
    }
    # Smooth below rough in every comparison, but 0.29° is not 10-20°: partly; 15° is: reproduced.
    assert [verdicts[s]["C8"] for s in ("smoothflight", "heading", "takeoff", "render", "paper")] == [
        "partly reproduced", "reproduced", "partly reproduced", "partly reproduced", "reproduced",
    ]
    text = (out / "ablation.md").read_text()
    assert "| C8 | partly reproduced (18/18) | reproduced (18/18) | partly reproduced (18/18) |" in text
    assert "- C8 (§7.2, Fig. 8): rests on heading (reproduced with the paper's)." in text
    assert "- C1 (§7.1, Fig. 6): not tested in this suite." in text
    # The flip names the claim and the note that changed; no comparison flipped (all held before).
    assert "C8 under heading: partly reproduced → reproduced (18 → 18 of 18 comparisons hold" in text
    assert "0 of 6 within 10–20°. → Non-smooth E_ψ: nn @ square-10 15.0°" in text
    # The C8 table: E_ψ of nn at square-10, mean ± sd over the two seeds, in degrees.
    mean = math.degrees(STEPPED_YAW_RAD + 0.5e-5)
    sd = math.degrees(1e-5 / math.sqrt(2.0))
    assert f"| heading | {mean:.2f} ± {sd:.2f} |" in text
    html = (out / "ablation.html").read_text()
    assert "<table" in html and "rests on heading" in html


def test_a_flipped_comparison_reports_both_paired_differences_and_the_effect(tmp_path):
    """A step whose E_ψ of nn exceeds the smooth configurations' only under the paper's heading:
    sn − nn flips from failing to holding, with the paired difference before and after."""

    class Flip(YawRun):
        def __call__(self, spec: RunSpec) -> RunRecord:
            record = super().__call__(spec)
            if spec.config == "nn" and spec.variant.heading is HeadingMode.RATE_LIMITED:
                record.metrics["E_psi"] = 0.003 + 1e-5 * spec.seed
            return record

    ablate(tmp_path, Flip(), (ABLATION[0], ABLATION[1]))
    text = (tmp_path / "ablation.md").read_text()
    before = math.degrees(SMOOTH_YAW_RAD - 0.003)
    after = math.degrees(SMOOTH_YAW_RAD - STEPPED_YAW_RAD)
    # The seeds differ by the same 1e-5 rad in both cases: the paired difference has no spread
    # beyond rounding.
    noise = r" ± [0-9.e+-]+°"
    line = (
        re.escape(f"- E_ψ: sn @ square-10 − nn @ square-10 = {before:+.3g}") + noise
        + re.escape(f" (fails) → {after:+.3g}") + noise
        + re.escape(f" (holds); effect {after - before:+.3g}°")
    )
    assert re.search(line, text)


def test_a_rerun_flies_only_the_variant_that_changed(ablated, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(ablated[0], out)
    changed = tuple(
        dataclasses.replace(step, variant=Variant(render="paper", takeoff=TakeoffMode.IN_SPLINE))
        if step.slug == "render" else step
        for step in ABLATION
    )
    again = YawRun()
    outcome = ablate(out, again, changed)
    assert outcome.cached == 120 and outcome.flown == 30
    assert {name for name, _ in again.calls} == {"takeoff=in-spline + render=paper"}


def test_metrics_csv_holds_every_variant_and_reads_back_one(ablated):
    out, _, outcome = ablated
    with pytest.raises(MetricsFileError, match=r"holds the variants .*: name one to read"):
        read_metrics_csv(out / "metrics.csv")
    table = read_metrics_csv(out / "metrics.csv", "heading=paper")
    assert table.mean("square-30", "nr", "E_psi") == pytest.approx(STEPPED_YAW_RAD + 0.5e-5, rel=1e-15)
    assert table.values.keys() == outcome.tables["heading"].values.keys()
    with pytest.raises(MetricsFileError, match="no rows of the variant 'nothing'"):
        read_metrics_csv(out / "metrics.csv", "nothing")
