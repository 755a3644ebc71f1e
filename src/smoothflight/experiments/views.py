"""The campaign's view pages: per scenario, its flights of the figures' seed in every configuration
overlaid (``view``), drawn from the tracks the runs keep (``RunRecord.view``). The pages share one
plotly.js file in their folder, so a folder of them stays small and works offline."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from smoothflight.atomic import atomic_write_text, output_folder
from smoothflight.experiments.record import RunRecord
from smoothflight.experiments.scenarios import RunKey, Scenario
from smoothflight.experiments.tasks import Task
from smoothflight.view.page import page_html
from smoothflight.view.track import Marks, Track, waypoint_marks

__all__ = ["PLOTLY_JS", "VIEWS_FOLDER", "view_tasks", "write_views"]

VIEWS_FOLDER = "views"
PLOTLY_JS = "plotly.min.js"
"""The name plotly's pages load the library by when it is not inlined."""


VIEW_COST = 0.6
"""CPU seconds of a view page of five flights, about (``tasks.Task.cost``)."""


def _page(tracks: Sequence[Track], marks: Sequence[tuple[str, Marks]], note: str) -> str:
    return page_html(tracks, marks, [note], plotlyjs="directory")


def view_tasks(
    scenarios: Mapping[str, Scenario],
    configs: Sequence[str],
    records: Mapping[RunKey, RunRecord],
    seed: int,
) -> list[Task]:
    """The task of each scenario's view page (``view/<scenario>``, its HTML), for every scenario
    with kept tracks; :func:`write_views` writes their results."""
    tasks = []
    for name, scenario in scenarios.items():
        found = (records.get(RunKey(name, config, seed)) for config in configs)
        tracks = [record.view for record in found if record is not None and record.view is not None]
        if not tracks:
            continue
        note = f"{name}: seed {seed}, configurations {', '.join(t.label for t in tracks)}"
        marks = [(scenario.mission.name, waypoint_marks(scenario.mission))]
        tasks.append(Task(f"view/{name}", _page, (tracks, marks, note), VIEW_COST))
    return tasks


def write_views(out: Path, scenarios: Sequence[str], results: Mapping[str, Any]) -> list[tuple[str, str]]:
    """Write ``out/views/<scenario>.html`` for every scenario whose page is in ``results`` (of
    :func:`view_tasks`); returns each scenario's name and its page's address relative to ``out``."""
    from plotly.offline import get_plotlyjs

    pages = []
    for name in scenarios:
        page = results.get(f"view/{name}")
        if page is None:
            continue
        folder = output_folder(out / VIEWS_FOLDER)
        atomic_write_text(folder / f"{name}.html", page)
        pages.append((name, f"{VIEWS_FOLDER}/{name}.html"))
    if pages:
        atomic_write_text(out / VIEWS_FOLDER / PLOTLY_JS, get_plotlyjs())
    return pages
