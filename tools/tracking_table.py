"""The README's tracking table: position error √(E_x² + E_y² + E_z²) and mean yaw error E_ψ per
mission and configuration, in the paper's 1 m/s turning wind.

    python tools/tracking_table.py [--seed 0] [--workers 2] [MISSION ...]

Prints a Markdown table (one row per mission, one column per configuration nn, nr, sn, sr, ss).
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from smoothflight.formats import load_mission
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import flight_metrics
from smoothflight.trajectory.build import build_plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
DEFAULT_MISSIONS = ("hover", "line-5", "square-30", "circle-10", "complex")


def _cell(job: tuple[str, str, int]) -> tuple[str, str, str]:
    path, name, seed = job
    plan = build_plan(load_mission(path), configuration(name).options())
    flight = fly(plan, SimSettings(seed=seed))
    metrics = flight_metrics(flight.log)
    mark = "" if flight.completed else " (not completed)"
    return path, name, f"{metrics.position_error_m:.3f} m, {math.degrees(metrics.E['psi']):.2f}°{mark}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    defaults = [str(EXAMPLES / f"{mission}.yaml") for mission in DEFAULT_MISSIONS]
    parser.add_argument("missions", nargs="*", default=defaults)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [(path, name, args.seed) for path in args.missions for name in CONFIGURATIONS]
    with ProcessPoolExecutor(args.workers) as pool:
        cells = {(path, name): text for path, name, text in pool.map(_cell, jobs)}
    print("| mission | " + " | ".join(CONFIGURATIONS) + " |")
    print("|---|" + "---|" * len(CONFIGURATIONS))
    for path in args.missions:
        row = " | ".join(cells[(path, name)] for name in CONFIGURATIONS)
        print(f"| {Path(path).stem} | {row} |")


if __name__ == "__main__":
    main()
