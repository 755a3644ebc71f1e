"""Entry point of ``smoothflight``: every project error becomes one line on stderr and exit 2."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from smoothflight import __version__
from smoothflight.errors import SmoothflightError

COMMANDS = {
    "plan": "smooth a mission and print its segments, lengths and times (§5)",
    "render": "render a plan through the FSM every Ts, with no plant (§6)",
    "trim": "trim the X-Cell model in hover and level flight",
    "fly": "fly a mission on the X-Cell model in closed loop",
    "campaign": "reproduce §7: scenarios × configurations × wind seeds",
    "montecarlo": "fly one mission many times with drawn winds and parameters",
    "convert": "convert a mission between YAML, JSON, CSV, .plan and WPL",
    "bench": "measure planning, FSM, plant and closed-loop speed",
    "check": "fly every example mission under every configuration and check each flight",
    "faults": "fly the fault table: every fault class and intensity on short missions",
    "design": "design the autopilot gains for a vehicle parameter file",
    "examples": "list the example missions, or copy them out to edit",
    "serve": "run the helicopter as a live MAVLink vehicle for ground stations and scripts",
    "table1": "the paper's Table 1: the 360-point circle's length by Gauss-Legendre, quad and 2πr",
    "view": "draw flight and telemetry logs as one interactive page",
    "offboard": "fly a mission on a PX4 or ArduPilot autopilot as its companion computer",
}
"""Sub-commands in the order ``--help`` shows them; each is ``smoothflight.cli.<name>_cmd``."""


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser with every sub-command, or with only ``command`` fully built.

    Command modules import numpy, scipy, numba and matplotlib; building only the one a user asked
    for keeps ``smoothflight --help`` and a refused file fast.
    """
    import importlib

    parser = argparse.ArgumentParser(
        prog="smoothflight",
        description="Smooth a helicopter flight plan, render it, and fly it on an X-Cell model.",
    )
    parser.add_argument("--version", action="version", version=f"smoothflight {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, summary in COMMANDS.items():
        if command is not None and name != command:
            sub.add_parser(name, help=summary)
            continue
        importlib.import_module(f"smoothflight.cli.{name}_cmd").register(sub)
    return parser


def _requested_command(argv: Sequence[str]) -> str:
    """The sub-command a command line asks for: its first word that is not an option."""
    first = next((word for word in argv if not word.startswith("-")), "")
    return first if first in COMMANDS else ""


def main(argv: Sequence[str] | None = None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_requested_command(words))
    args = parser.parse_args(words)
    try:
        return int(args.func(args) or 0)
    except SmoothflightError as error:
        print(f"smoothflight {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"smoothflight {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of stdout went away (`| head`): stop quietly, as Unix tools do. stdout is
        # pointed at /dev/null so that Python's flush at exit does not fail on the pipe again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
