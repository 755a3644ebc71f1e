"""The interactive report: report.md as the static one writes it, report.html with a plotly plot
for each figure, and a view page per scenario of its seed-0 flights overlaid."""

from __future__ import annotations

import re
from pathlib import Path

from smoothflight.experiments.campaign import CampaignOptions, run_campaign
from smoothflight.experiments.record import from_npz, to_npz_bytes
from smoothflight.experiments.runner import LocalPool
from smoothflight.experiments.scenarios import CONFIG_NAMES, RunKey, Suite
from tests.experiments.doubles import viewed_run

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SUITE = Suite("mini", ("line-1",), CONFIG_NAMES, 1)


def _without_wall_time(text: str) -> str:
    return re.sub(r"wall time [0-9.]+ s", "wall time", text)


def test_interactive_report_keeps_report_md_and_draws_each_figure_as_a_plot(tmp_path):
    static, interactive = tmp_path / "static", tmp_path / "interactive"
    run_campaign(CampaignOptions(SUITE, 1, static, LocalPool(1), EXAMPLES, static=True), run_fn=viewed_run)
    run_campaign(CampaignOptions(SUITE, 1, interactive, LocalPool(1), EXAMPLES), run_fn=viewed_run)
    assert _without_wall_time((static / "report.md").read_text()) == _without_wall_time(
        (interactive / "report.md").read_text()
    )
    assert sorted(p.name for p in (static / "figures").iterdir()) == sorted(
        p.name for p in (interactive / "figures").iterdir()
    )
    html = (interactive / "report.html").read_text()
    figures = len(list((interactive / "figures").iterdir()))
    assert len(re.findall(r'<figure class="plot"><div[^>]*>\s*<div id="plot-\d+"', html)) == figures
    assert "<img " not in html and not re.search(r"<script [^>]*src=", html)
    assert re.findall(r'href="(views/[^"]+)"', html) == ["views/line-1.html"]
    assert sorted(p.name for p in (interactive / "views").iterdir()) == ["line-1.html", "plotly.min.js"]
    page = (interactive / "views" / "line-1.html").read_text()
    assert re.search(r'<script [^>]*src="plotly.min.js"', page)
    assert all(f"<b>{config}</b>" in page for config in CONFIG_NAMES)


def test_a_record_keeps_its_view_track_through_the_cache_file(tmp_path):
    from smoothflight.experiments.flight import RunSpec
    from smoothflight.experiments.scenarios import load_suite
    from tests.experiments.doubles import synthetic_run  # noqa: F401  (the double's inputs)

    scenario = load_suite(SUITE, EXAMPLES)["line-1"]
    record = viewed_run(RunSpec(scenario, "sr", 0, with_trace=True))
    path = tmp_path / "r.npz"
    path.write_bytes(to_npz_bytes(record, "f"))
    with path.open("rb") as handle:
        back, fingerprint = from_npz(handle)
    assert fingerprint == "f" and back.key == RunKey("line-1", "sr", 0)
    assert back.view is not None and record.view is not None
    assert back.view.header == record.view.header and back.view.bands == record.view.bands
    for name in ("t_s", "position_ned_m", "inputs", "error_m"):
        assert (getattr(back.view, name) == getattr(record.view, name)).all()


def test_the_bar_grids_are_what_plotly_makes_of_their_specs():
    # Plotly checks every property of the traces written as specs and changes none of them.
    import json

    import plotly.graph_objects as go
    import plotly.io

    from smoothflight.experiments.figures import baseline_band
    from smoothflight.experiments.flight import RunSpec
    from smoothflight.experiments.interactive import effort_plot, error_plot
    from smoothflight.experiments.quantities import QUANTITIES
    from smoothflight.experiments.scenarios import load_suite, run_keys
    from smoothflight.experiments.table import table_from_records

    suite = Suite("mini", ("line-1", "line-3", "square-10"), CONFIG_NAMES, 3)
    scenarios = load_suite(suite, EXAMPLES)
    keys = run_keys(suite, 3)
    records = {k: viewed_run(RunSpec(scenarios[k.scenario], k.config, k.seed)) for k in keys}
    table = table_from_records(keys, records)
    band = baseline_band(table, QUANTITIES)
    for plot in (error_plot(table, "line", band), effort_plot(table, "square", band)):
        checked = go.Figure(plot)
        assert len(checked.data) == len(plot["data"])
        assert len(checked.layout.shapes) == len(plot["layout"]["shapes"]) > 0
        assert json.loads(plotly.io.to_json(checked, validate=False)) == json.loads(
            plotly.io.to_json(plot, validate=False)
        )
