"""``smoothflight check``: the flight matrix, every mission × configuration × seed checked by
``sim.check.flight_problems`` (reached End through every expected state, finite, no input stuck at
a limit, never under the ground)."""

from __future__ import annotations

import argparse

from smoothflight.cli.values import positive_int


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "check", help="fly every example mission under every configuration and check each flight",
        description="Fly each mission under nn, nr, sn, sr and ss for seeds 0..N-1 on local processes and "
        "check every flight: it reached End through Takeoff, Hover (and WP_follow, WP_land, Descent where "
        "the mission has them), every value finite, no stick at its limit for more than 1 s, the skids "
        "never under the ground. Prints one line per flight and the totals; exit 1 if any flight failed.",
    )
    parser.add_argument(
        "missions", nargs="*", metavar="MISSION", help="mission files (default: every example)"
    )
    parser.add_argument("--seeds", default="5", metavar="N", help="wind seeds 0..N-1 per flight (default 5)")
    parser.add_argument("--workers", default="2", metavar="N", help="local processes (default 2)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from smoothflight.example_missions import example, example_names
    from smoothflight.formats import load_mission
    from smoothflight.sim.check import run_matrix

    seeds = positive_int(args.seeds, "--seeds")
    workers = positive_int(args.workers, "--workers")
    missions = args.missions or [str(example(name)) for name in example_names()]
    for path in missions:
        load_mission(path)  # a bad file is refused in one line before any flight starts
    return run_matrix(missions, seeds, workers)
