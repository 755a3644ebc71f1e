"""What every flight must show, as pure checks of a log, and the full matrix runner.

``flight_problems(log)`` lists what is wrong with a flight (empty when nothing is):

- it reached End as planned, through Takeoff, Hover, and, when the mission has them, WP_follow
  and the landing (WP_land, Descent);
- every logged value is finite;
- no input stuck at a limit (|δ| ≥ 1) for more than ``STUCK_LIMIT_S``: δ_col, δ_lon, δ_lat,
  δ_ped over the whole run, δ_t from Takeoff on (the engine run-up before it opens the throttle
  fully on purpose, about 1.2 s from a standing rotor);
- never below the ground: the c.g. never lower than its rest height (the skids never under
  z = 0), and no ground contact while the FSM flies (Hover, WP_follow).

:func:`run_matrix` (``smoothflight check``) flies every example mission under every configuration
and variant (``fsm.variant.ABLATION_VARIANTS``: the default, each single choice of the paper, all
three) for several seeds on local processes and prints one line per flight and the totals.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.fsm.variant import ABLATION_VARIANTS
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.log import FlightLog
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, flight_metrics
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.segment import SegmentKind

STUCK_LIMIT_S = 1.0
AT_LIMIT = 1.0 - 1e-9
"""|δ| at or above this counts as at the limit."""
GROUND_TOLERANCE_M = 1e-9
AIRBORNE_MODES = (int(Mode.HOVER), int(Mode.WP_FOLLOW))


def longest_run_s(flags: np.ndarray, ts: float) -> float:
    """Duration of the longest run of consecutive True values."""
    if not flags.any():
        return 0.0
    padded = np.concatenate([[0], flags.astype(np.int8), [0]])
    edges = np.flatnonzero(np.diff(padded))
    return float((edges[1::2] - edges[::2]).max() * ts)


def flight_problems(log: FlightLog, lands: bool, flies: bool) -> list[str]:
    """What is wrong with the flight in ``log`` (``lands``/``flies``: the mission lands / has flight
    segments, so WP_land/Descent and WP_follow must appear)."""
    problems = []
    meta = log.meta
    if not meta.get("completed"):
        problems.append(f"not completed: {meta.get('end_detail')}")
    visited = set(meta.get("states", ()))
    needed = ["Takeoff", "Hover", "End"]
    needed += (["WP_follow"] if flies else []) + (["WP_land", "Descent"] if lands else [])
    missing = [state for state in needed if state not in visited]
    if missing:
        problems.append(f"never visited {', '.join(missing)}")
    if not np.isfinite(log.data).all():
        problems.append("non-finite values in the log")
    ts = float(meta["ts_s"])
    after_runup = log["m0"] >= int(Mode.TAKEOFF)
    for name in ("d_col", "d_lon", "d_lat", "d_ped", "d_t"):
        at_limit = np.abs(log[name]) >= AT_LIMIT
        if name == "d_t":
            at_limit &= after_runup
        run = longest_run_s(at_limit, ts)
        if run > STUCK_LIMIT_S:
            problems.append(f"{name} at its limit for {run:.2f} s")
    rest_z = -float(meta[REFERENCE_OFFSET_KEY])
    lowest = float(log["z"].max())
    if lowest > rest_z + GROUND_TOLERANCE_M:
        problems.append(f"c.g. at z = {lowest:.3f} m, below its rest height {rest_z:.3f} m")
    touching = (log["contact"] == 1) & np.isin(log["m0"], AIRBORNE_MODES)
    if touching.any():
        problems.append(f"ground contact while airborne at t = {log['t'][touching][0]:.2f} s")
    return problems


def _fly_one(job: tuple[str, str, int, str]) -> tuple[str, str, int, str, list[str], float, float]:
    path, name, seed, variant_name = job
    variant = ABLATION_VARIANTS[variant_name]
    mission = load_mission(path)
    plan = build_plan(mission, variant.plan_options(configuration(name).options()))
    flight = fly(plan, SimSettings(seed=seed, fsm=variant.fsm_config(FsmConfig())))
    flies = any(segment.kind is SegmentKind.FLIGHT for segment in plan.segments)
    problems = flight_problems(flight.log, mission.lands, flies)
    error = flight_metrics(flight.log).position_error_m
    return path, name, seed, variant_name, problems, flight.duration_s, error


def run_matrix(
    missions: list[str], seeds: int, workers: int, variants: tuple[str, ...] = tuple(ABLATION_VARIANTS)
) -> int:
    """Fly every mission of ``missions`` under every configuration and variant of ``variants``
    (names of ``ABLATION_VARIANTS``) for seeds 0 … ``seeds`` − 1 on ``workers`` local processes,
    printing one line per flight and the totals; 1 if any failed."""
    jobs = [(m, c, s, v) for v in variants for m in missions for c in CONFIGURATIONS for s in range(seeds)]
    start = time.perf_counter()
    failed = 0
    simulated = 0.0
    with ProcessPoolExecutor(workers) as pool:
        for path, name, seed, variant, problems, duration, error in pool.map(_fly_one, jobs):
            simulated += duration
            failed += bool(problems)
            verdict = "ok" if not problems else "FAIL " + "; ".join(problems)
            print(f"{Path(path).stem:12s} {name} {variant:12s} seed {seed} {duration:7.1f} s  "
                  f"pos {error:.3f} m  {verdict}", flush=True)
    wall = time.perf_counter() - start
    print(f"{len(jobs)} flights, {failed} failed, {simulated:.0f} simulated s in {wall:.0f} s wall "
          f"({workers} workers)")
    return 1 if failed else 0
