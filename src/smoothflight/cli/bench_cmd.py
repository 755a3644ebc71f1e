"""``smoothflight bench``: the performance figures of docs/performance.md, as text, JSON or that page."""

from __future__ import annotations

import argparse
import json

from smoothflight.bench import LAYERS, ON_REQUEST, run_all
from smoothflight.bench.page import markdown


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("bench", help="measure planning, FSM, plant and closed-loop speed")
    output = parser.add_mutually_exclusive_group()
    output.add_argument("--json", action="store_true", help="print one JSON object")
    output.add_argument(
        "--markdown", action="store_true",
        help=f"measure every layer ({', '.join(ON_REQUEST)} included) and print docs/performance.md",
    )
    parser.add_argument(
        "--only", action="append", choices=LAYERS, default=[],
        help=f"measure only this layer (repeatable; {', '.join(ON_REQUEST)} only when named)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    figures = run_all(tuple(args.only), everything=args.markdown)
    if args.markdown:
        print(markdown(figures), end="")
        return 0
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    width = max(len(key) for key in figures)
    for key, value in figures.items():
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"{key:<{width}}  {shown}")
    return 0
