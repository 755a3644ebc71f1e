"""The yaw error at the corners of the non-smooth squares (claim C8, docs/campaign.md), under the
rate-limited heading and the paper's: mean E_ψ, the peak error, the largest step of ψ_fsm in one
tick, the time spent more than 10° off, the largest |δ_ped| and the longest run at its limit.

    python tools/yaw_corners.py [--seed 0] [--workers 2]

Prints a Markdown table, one row per square, configuration (nn, nr) and heading.
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from smoothflight.angles import wrap_pi_array
from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig
from smoothflight.fsm.config import HeadingMode
from smoothflight.sim.check import AT_LIMIT, longest_run_s
from smoothflight.sim.configurations import configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import flight_samples
from smoothflight.trajectory.build import build_plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SQUARES = ("square-10", "square-30", "square-50")
OFF_DEG = 10.0


def _row(job: tuple[str, str, str, int]) -> str:
    name, config, heading, seed = job
    plan = build_plan(load_mission(EXAMPLES / f"{name}.yaml"), configuration(config).options())
    log = fly(plan, SimSettings(seed=seed, fsm=FsmConfig(heading=HeadingMode(heading)))).log
    ts = float(log.meta["ts_s"])
    rows = flight_samples(log)
    error = np.degrees(np.abs(wrap_pi_array(log["psi"] - log["psi_fsm"])))[rows]
    step = np.degrees(np.abs(wrap_pi_array(np.diff(log["psi_fsm"])))).max()
    pedal = np.abs(log["d_ped"])
    return (
        f"| {name} | {config} | {heading} | {error.mean():.2f} | {error.max():.1f} | {step:.1f} | "
        f"{(error > OFF_DEG).sum() * ts:.2f} of {rows.sum() * ts:.0f} | {pedal.max():.2f} | "
        f"{longest_run_s(pedal >= AT_LIMIT, ts):.2f} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [(s, c, h.value, args.seed) for s in SQUARES for c in ("nn", "nr") for h in HeadingMode]
    print(
        "| square | config | heading | E_ψ (°) | peak (°) | largest ψ_fsm step (°/tick) | "
        f"time > {OFF_DEG:g}° (s) | max \\|δ_ped\\| | longest at limit (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(args.workers) as pool:
        for line in pool.map(_row, jobs):
            print(line, flush=True)
    print(f"\nseed {args.seed}; {math.degrees(FsmConfig().yaw_rate_limit_rad_s):g}°/s rate limit")


if __name__ == "__main__":
    main()
