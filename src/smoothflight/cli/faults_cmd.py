"""``smoothflight faults``: the fault table (``sim.fault_table``), every fault class and intensity
flown on short missions and seeds, each run judged completed, safe or lost (docs/faults.md)."""

from __future__ import annotations

import argparse

from smoothflight.cli.values import positive_int
from smoothflight.errors import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "faults", help="fly the fault table: every fault class and intensity on short missions",
        description="Fly every fault case (gusts, biases, noise, stuck actuators, power loss, ...) on each "
        "mission for seeds 0..N-1 under sr, judge each run completed, ended safely or lost, and print one "
        "line per run and the table in Markdown. Exit 1 if any run was lost.",
    )
    parser.add_argument(
        "missions", nargs="*", metavar="MISSION",
        help="mission files (default: the hover, line-3 and square-10 examples)",
    )
    parser.add_argument(
        "--seeds", default="2", metavar="N", help="seeds 0..N-1 per mission and case (default 2)"
    )
    parser.add_argument("--workers", default="2", metavar="N", help="local processes (default 2)")
    parser.add_argument("--cases", metavar="I,J,...", help="case numbers to fly (default: all; see --list)")
    parser.add_argument("--list", action="store_true", help="list the cases and exit")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table to FILE")
    parser.set_defaults(func=run)


def case_numbers(text: str | None, count: int) -> list[int]:
    """``--cases``: comma-separated case numbers, each in [0, count)."""
    if text is None:
        return list(range(count))
    numbers = []
    for word in text.split(","):
        try:
            number = int(word)
        except ValueError:
            raise UsageError(f"--cases: {word!r} is not a case number (see --list)") from None
        if not 0 <= number < count:
            raise UsageError(f"--cases: no case {number}; the cases are 0..{count - 1} (see --list)")
        numbers.append(number)
    return numbers


def regenerate_command(args: argparse.Namespace) -> str:
    """The command line that flies the same table, as the table's last line shows it."""
    words = ["smoothflight faults", *args.missions, "--seeds", str(args.seeds)]
    if args.cases is not None:
        words += ["--cases", args.cases]
    return " ".join(words)


def run(args: argparse.Namespace) -> int:
    from smoothflight.atomic import atomic_write_text, require_folder
    from smoothflight.formats import load_mission
    from smoothflight.sim.fault_table import CASES, default_missions, run_table

    if args.list:
        for index, case in enumerate(CASES):
            print(f"{index:2d}  {case.fault}: {case.intensity}")
        return 0
    if args.markdown:
        require_folder(args.markdown)
    cases = case_numbers(args.cases, len(CASES))
    seeds = positive_int(args.seeds, "--seeds")
    workers = positive_int(args.workers, "--workers")
    missions = args.missions or default_missions()
    for path in missions:
        load_mission(path)  # a bad file is refused in one line before any flight starts
    table, lost = run_table(missions, cases, seeds, workers, regenerate_command(args))
    print(table)
    if args.markdown:
        atomic_write_text(args.markdown, table)
    return 1 if lost else 0
