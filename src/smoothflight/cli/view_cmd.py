"""``smoothflight view LOG [LOG ...]``: one self-contained interactive page of flights (``view``).

Reads smoothflight flight logs (``.csv``, ``.npz``) and MAVLink telemetry logs (``.tlog``); several
are overlaid. Every log is read before the page is written: a log that cannot be read is one line
on stderr, exit 2, and no page.
"""

from __future__ import annotations

import argparse
import webbrowser
from pathlib import Path

from smoothflight.atomic import require_folder
from smoothflight.errors import UsageError

PAGE_SUFFIX = ".html"


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "view",
        help="draw flight logs as one interactive page: 3-D path, time slider, linked time plots",
        description="Write one self-contained HTML page (works offline) of the flight logs (.csv, .npz) "
        "and telemetry logs (.tlog) given, overlaid: the 3-D path with the waypoints, a time slider and "
        "play button moving the vehicle and its body axes, and linked plots of the position error, "
        "altitude, speed, attitude, inputs, rotor speed and FSM state.",
    )
    parser.add_argument(
        "logs", nargs="+", metavar="LOG", help="flight log (.csv, .npz) or telemetry log (.tlog)"
    )
    parser.add_argument(
        "--out",
        metavar="FLIGHT.html",
        help="the page (default: LOG with .html for one log, view.html beside the first of several)",
    )
    parser.add_argument("--open", action="store_true", help="open the page in the web browser")
    parser.set_defaults(func=run)


def default_page(logs: list[str]) -> Path:
    first = Path(logs[0])
    return first.with_suffix(PAGE_SUFFIX) if len(logs) == 1 else first.parent / f"view{PAGE_SUFFIX}"


def labels(logs: list[str]) -> list[str]:
    """Each log's name in the legend: its file name without suffix; where that repeats, its file
    name (``f.csv``, ``f.tlog``); where that repeats too, its path."""
    paths = [Path(log) for log in logs]
    chosen = []
    for path in paths:
        for name in (lambda p: p.stem, lambda p: p.name, str):
            if [name(other) for other in paths].count(name(path)) == 1:
                chosen.append(name(path))
                break
        else:
            chosen.append(str(path))  # the same file given twice
    return chosen


def run(args: argparse.Namespace) -> int:
    from smoothflight.view.page import mission_marks, write_page
    from smoothflight.view.sources import read_track

    out = Path(args.out) if args.out else default_page(args.logs)
    if out.suffix.lower() != PAGE_SUFFIX:
        raise UsageError(f"--out: {out}: the page must end in {PAGE_SUFFIX}")
    require_folder(out)
    tracks, notes = [], []
    for log, label in zip(args.logs, labels(args.logs), strict=True):
        track, note = read_track(log, label)
        tracks.append(track)
        if note:
            notes.append(note)
    write_page(out, tracks, mission_marks(tracks), notes)
    print(f"wrote {out} ({len(tracks)} log{'s' if len(tracks) != 1 else ''})")
    if args.open:
        webbrowser.open(out.resolve().as_uri())
    return 0
