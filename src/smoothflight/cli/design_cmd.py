"""``smoothflight design``: the autopilot's gains by pole placement about a vehicle's hover trim
(``control.design``), written where ``--out`` says or printed."""

from __future__ import annotations

import argparse
from pathlib import Path

from smoothflight.errors import OutputError


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "design", help="design the autopilot gains for a vehicle parameter file",
        description="Trim the vehicle in hover, linearise it, and place every loop's poles where the design "
        "specs say (docs/control.md). Writes the gains file to --out, or prints it; fly, render and "
        "campaign read it with --gains (together with the same --params).",
    )
    parser.add_argument(
        "--params", metavar="VEHICLE.yaml", help="vehicle parameter file (default: packaged X-Cell)"
    )
    parser.add_argument("--out", metavar="GAINS.yaml", help="write the gains file here (default: print it)")
    parser.set_defaults(func=run)


def installed_package_dir() -> Path | None:
    """The folder of the installed package, or None when it runs from a source tree (``src/``
    beside a ``pyproject.toml``), where regenerating ``data/gains.yaml`` is a maintainer's step."""
    package = Path(__file__).resolve().parents[1]
    return None if (package.parents[1] / "pyproject.toml").is_file() else package


def refuse_inside_package(out: Path) -> None:
    """An installed package is never written into."""
    package = installed_package_dir()
    if package is not None and out.resolve().is_relative_to(package):
        raise OutputError(str(out), f"is inside the installed package {package}; write the gains elsewhere")


def run(args: argparse.Namespace) -> int:
    from smoothflight.atomic import atomic_write_text
    from smoothflight.control.design import design_document, gains_yaml

    if args.out is not None:
        refuse_inside_package(Path(args.out))
    text = gains_yaml(design_document(args.params))
    if args.out is None:
        print(text, end="")
    else:
        atomic_write_text(args.out, text)
        print(f"wrote {args.out}")
    return 0
