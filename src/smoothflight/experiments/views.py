"""The campaign's view pages: per scenario, its flights of the figures' seed in every configuration
overlaid (``view``), drawn from the tracks the runs keep (``RunRecord.view``). The pages share one
plotly.js file in their folder, so a folder of them stays small and works offline."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import RunKey, Scenario
from smoothflight.view.page import write_page
from smoothflight.view.track import waypoint_marks

__all__ = ["PLOTLY_JS", "VIEWS_FOLDER", "write_views"]

VIEWS_FOLDER = "views"
PLOTLY_JS = "plotly.min.js"
"""The name plotly's pages load the library by when it is not inlined."""


def write_views(
    out: Path,
    scenarios: Mapping[str, Scenario],
    configs: Sequence[str],
    records: Mapping[RunKey, RunRecord],
    seed: int,
) -> list[tuple[str, str]]:
    """Write ``out/views/<scenario>.html`` for every scenario with kept tracks; returns each
    scenario's name and its page's address relative to ``out``."""
    from plotly.offline import get_plotlyjs

    pages = []
    for name, scenario in scenarios.items():
        found = (records.get(RunKey(name, config, seed)) for config in configs)
        tracks = [record.view for record in found if record is not None and record.view is not None]
        if not tracks:
            continue
        folder = output_folder(out / VIEWS_FOLDER)
        note = f"{name}: seed {seed}, configurations {', '.join(t.label for t in tracks)}"
        marks = [(scenario.mission.name, waypoint_marks(scenario.mission))]
        write_page(folder / f"{name}.html", tracks, marks, [note], plotlyjs="directory")
        pages.append((name, f"{VIEWS_FOLDER}/{name}.html"))
    if pages:
        atomic_write_text(out / VIEWS_FOLDER / PLOTLY_JS, get_plotlyjs())
    return pages
