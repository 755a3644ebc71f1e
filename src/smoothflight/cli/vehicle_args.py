"""``--params VEHICLE.yaml`` and ``--gains GAINS.yaml``: fly a vehicle other than the packaged X-Cell
(params → ``smoothflight trim`` → ``smoothflight design`` → fly)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from smoothflight.sim.vehicle import Vehicle


def add_vehicle_arguments(parser: argparse.ArgumentParser, note: str = "") -> None:
    """``--params`` and ``--gains``; ``note`` ends both help texts."""
    parser.add_argument(
        "--params", metavar="VEHICLE.yaml",
        help="vehicle parameter file with every entry of the packaged X-Cell's (default: the X-Cell)" + note,
    )
    parser.add_argument(
        "--gains", metavar="GAINS.yaml",
        help="autopilot gains file, as `smoothflight design --params VEHICLE.yaml --out GAINS.yaml` writes "
        "it (default: the packaged X-Cell's)" + note,
    )


def vehicle_from_args(args: argparse.Namespace) -> Vehicle:
    """The vehicle of ``--params`` and ``--gains``; a bad file is refused in one line."""
    from smoothflight.sim.vehicle import load_vehicle

    return load_vehicle(args.params, args.gains)
