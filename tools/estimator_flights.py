"""Every example mission flown on the true state and on the EKF estimate, side by side.

For each mission × configuration × seed: the flight on the true state (``--estimator none``) and
the flight on the estimate (``--estimator ekf``) in the paper's 1 m/s turning wind; prints whether
each completed and passed ``sim.check.flight_problems``, the position error √(E_x² + E_y² + E_z²)
of both (the true vehicle against x_fsm), that of x̂ against x_fsm, the RMS estimation errors, the
mean NEES and the cost per tick of both loops, then a Markdown table for docs/estimation.md.

Usage (from a checkout): ``python tools/estimator_flights.py [--configs sr ...] [--seeds N] [--workers N]
[MISSION.yaml ...]`` (default: examples/*.yaml, all five configurations, seed 0, 2 workers).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from smoothflight.formats import load_mission
from smoothflight.sim.check import flight_problems
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.estimator import EstimatorSettings
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import estimate_metrics, flight_metrics
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.segment import SegmentKind


def fly_pair(job: tuple[str, str, int]) -> dict:
    """One mission, configuration and seed flown on x and on x̂."""
    path, config, seed = job
    mission = load_mission(path)
    plan = build_plan(mission, configuration(config).options())
    flies = any(segment.kind is SegmentKind.FLIGHT for segment in plan.segments)
    result = {"mission": Path(path).stem, "config": config, "seed": seed}
    for kind in ("none", "ekf"):
        start = time.perf_counter()
        flight = fly(plan, SimSettings(seed=seed, estimator=EstimatorSettings(kind)))
        wall = time.perf_counter() - start
        problems = flight_problems(flight.log, mission.lands, flies)
        result[kind] = {
            "completed": flight.completed,
            "problems": problems,
            "position_error_m": flight_metrics(flight.log).position_error_m,
            "simulated_s": flight.duration_s,
            "us_per_tick": 1e6 * wall / len(flight.log),
        }
        estimated = estimate_metrics(flight.log)
        if estimated is not None:
            result[kind].update(
                position_error_hat_m=estimated.position_error_hat_m,
                position_rms_m=estimated.position_rms_m,
                velocity_rms_m_s=estimated.velocity_rms_m_s,
                attitude_rms_deg=math.degrees(estimated.attitude_rms_rad),
                nees_mean=estimated.nees_mean,
            )
    return result


def main(argv: list[str] | None = None) -> int:
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=raw)
    parser.add_argument("missions", nargs="*", help="mission files (default: examples/*.yaml)")
    parser.add_argument("--configs", nargs="+", default=list(CONFIGURATIONS), choices=list(CONFIGURATIONS))
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    missions = args.missions or sorted(str(p) for p in Path("examples").glob("*.yaml"))
    jobs = [(m, c, s) for m in missions for c in args.configs for s in range(args.seeds)]
    start = time.perf_counter()
    results = []
    with ProcessPoolExecutor(args.workers) as pool:
        for result in pool.map(fly_pair, jobs):
            results.append(result)
            true, ekf = result["none"], result["ekf"]
            verdict = "ok" if not ekf["problems"] else "FAIL " + "; ".join(ekf["problems"])
            print(
                f"{result['mission']:11s} {result['config']} seed {result['seed']}"
                f"  true {true['position_error_m']:.3f} m"
                f"  on x̂ {ekf['position_error_m']:.3f} m (x̂ {ekf['position_error_hat_m']:.3f} m)"
                f"  est. RMS {ekf['position_rms_m']:.3f} m {ekf['velocity_rms_m_s']:.3f} m/s"
                f" {ekf['attitude_rms_deg']:.2f} deg  NEES {ekf['nees_mean']:.1f}"
                f"  {ekf['simulated_s']:.0f} s  {true['us_per_tick']:.0f}/{ekf['us_per_tick']:.0f} µs/tick"
                f"  {verdict}",
                flush=True,
            )
    wall = time.perf_counter() - start
    failed = sum(bool(r["ekf"]["problems"]) or bool(r["none"]["problems"]) for r in results)
    print(f"\n{len(jobs)} pairs, {failed} with problems, {wall:.0f} s wall ({args.workers} workers)\n")
    print("| mission | config | E position, true state | E position, on x̂ | estimation error RMS "
          "(position, velocity, attitude) | mean NEES |")
    print("|---|---|---|---|---|---|")
    for r in results:
        true, ekf = r["none"], r["ekf"]
        done = "" if ekf["completed"] else " (not completed)"
        print(
            f"| {r['mission']} | {r['config']} | {true['position_error_m']:.3f} m "
            f"| {ekf['position_error_m']:.3f} m"
            f"{done} | {ekf['position_rms_m']:.3f} m, {ekf['velocity_rms_m_s']:.3f} m/s, "
            f"{ekf['attitude_rms_deg']:.2f}° | {ekf['nees_mean']:.1f} |"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
