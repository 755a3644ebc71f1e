"""``smoothflight check``: the flight matrix, every mission × configuration × variant × seed checked by
``sim.check.flight_problems`` (reached End through every expected state, finite, no input stuck at
a limit, never under the ground)."""

from __future__ import annotations

import argparse

from smoothflight.cli.values import positive_int
from smoothflight.errors import UsageError
from smoothflight.fsm.variant import ABLATION_VARIANTS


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
    parser.add_argument(
        "--variants", default="all", metavar="NAME,...",
        help=f"variants to fly, of {', '.join(ABLATION_VARIANTS)} (default all): the default, each "
        "single design choice of the paper (heading, takeoff, render), and all three (paper)",
    )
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
    return run_matrix(missions, seeds, workers, parse_variants(args.variants))


def parse_variants(text: str) -> tuple[str, ...]:
    """``all`` or a comma-separated list of ``ABLATION_VARIANTS`` names."""
    if text == "all":
        return tuple(ABLATION_VARIANTS)
    names = tuple(text.split(","))
    unknown = [name for name in names if name not in ABLATION_VARIANTS]
    if unknown:
        raise UsageError(
            f"--variants: unknown variant {unknown[0]!r} "
            f"(choose all or some of {', '.join(ABLATION_VARIANTS)})"
        )
    return names
