"""``smoothflight campaign`` and the report it writes, with the deterministic run function."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import pytest

from smoothflight.cli.main import main
from smoothflight.experiments import flight
from smoothflight.experiments.campaign import CampaignOptions, run_campaign
from smoothflight.experiments.runner import LocalPool
from smoothflight.experiments.scenarios import CONFIG_NAMES, Suite
from tests.experiments.doubles import synthetic_run

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_static_report_figures_are_inline_in_the_html_and_linked_from_the_markdown(tmp_path):
    suite = Suite("mini", ("line-1", "circle-50"), CONFIG_NAMES, 1)
    options = CampaignOptions(suite, 1, tmp_path, LocalPool(1), EXAMPLES, static=True)
    outcome = run_campaign(options, run_fn=synthetic_run)
    names = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert names == [
        "circle-50-paths.png",
        "circle-50-schedule.png",
        "circle-effort.png",
        "circle-error.png",
        "line-effort.png",
        "line-error.png",
    ]
    html = (tmp_path / "report.html").read_text()
    inline = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert sorted(base64.b64decode(data) for data in inline) == sorted(
        (tmp_path / "figures" / name).read_bytes() for name in names
    )
    markdown = (tmp_path / "report.md").read_text()
    for name in names:
        assert f"(figures/{name})" in markdown
    assert "## Claims of §7" in markdown and "| C1 |" in markdown
    assert len(outcome.claims) == 18


def test_figures_drawn_on_two_processes_are_the_bytes_drawn_on_one(tmp_path):
    suite = Suite("mini", ("line-1", "circle-50"), CONFIG_NAMES, 1)
    folders = {workers: tmp_path / f"workers-{workers}" for workers in (1, 2)}
    for workers, folder in folders.items():
        # The synthetic run is the same in every process, so the pool's size only changes where
        # the figures are drawn (campaign.py draws them on the local pool's workers).
        run_campaign(CampaignOptions(suite, 1, folder, LocalPool(workers), EXAMPLES), run_fn=synthetic_run)
    one, two = (sorted((folder / "figures").iterdir()) for folder in folders.values())
    assert [p.name for p in one] == [p.name for p in two] and len(one) == 6
    assert all(a.read_bytes() == b.read_bytes() for a, b in zip(one, two, strict=True))


def test_campaign_command_runs_the_quick_suite(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(flight, "run_one", synthetic_run)
    code = main(["campaign", "--suite", "quick", "--out", str(tmp_path), "--workers", "1"])
    out, err = capsys.readouterr()
    assert code == 0
    assert out.startswith("15 runs in ")  # quick: 3 scenarios × 5 configurations × 1 seed
    assert "campaign [" in err and err.rstrip().endswith("done")
    assert len((tmp_path / "metrics.csv").read_text().splitlines()) == 1 + 15 * 20
    # One seed: no noise estimate, so no claim is judged, and none is "not reproduced".
    verdicts = out.splitlines()[0].partition("claims: ")[2]
    assert set(re.findall(r"\d+ ([a-z ()]+?)(?:,|$)", verdicts)) == {"no verdict (one seed)", "not tested"}
    report = (tmp_path / "report.md").read_text()
    assert "one seed: no noise estimate" in report and "are within the seeds' noise" not in report


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--seeds", "0"], "--seeds: must be at least 1, got 0"),
        (["--workers", "0"], "--workers: must be at least 1, got 0"),
        (["--workers", "2", "--dask", "tcp://127.0.0.1:9"], "--workers: not used with --dask"),
        (["--examples", "/nonexistent"], "/nonexistent/line-3.yaml: no such file"),
    ],
)
def test_refusals_are_one_line_and_exit_2(tmp_path, capsys, argv, message):
    code = main(["campaign", "--suite", "quick", "--out", str(tmp_path / "out"), *argv])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err and "Traceback" not in err
    assert not (tmp_path / "out" / "metrics.csv").exists()


def test_an_output_folder_in_a_missing_folder_is_refused_in_one_line(tmp_path, capsys):
    out = tmp_path / "out" / "campaign"
    assert main(["campaign", "--suite", "quick", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    reason = f"cannot write: the folder {out.parent} does not exist"
    assert err == f"smoothflight campaign: error: {out}: {reason}\n"
    assert list(tmp_path.iterdir()) == []
