"""The fault table: every fault class and intensity flown on short missions and seeds.

Each run ends one of three ways (:func:`outcome`):

- **completed**: the mission ended as planned, the position error √(E_x² + E_y² + E_z²) (Eq. 7)
  within the case's bound and, for a landing, a soft touchdown (sink rate within
  ``MAX_SINK_MPS``, ground speed within ``MAX_GROUND_SPEED_MPS``);
- **safe**: the onboard monitor commanded the safe landing, and the vehicle held, descended and
  touched down softly, never leaving the simulator's envelope;
- **lost**: anything else — the envelope left (attitude, speed, distance), a non-finite state,
  the time limit, a hard touchdown, or a completed mission outside the bound.

Faults start at ``START_FRACTION`` of the plan's predicted time after the ground phase (the
vehicle is in the air on every mission used); a gust comes from a direction drawn from the seed
over the whole sphere. ``smoothflight faults`` prints one line per run and the
table in Markdown (docs/faults.md).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

import numpy as np

from smoothflight.control.gains import load_config
from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.plant.gusts import Gust, GustShape
from smoothflight.sim.configurations import configuration
from smoothflight.sim.faults import (
    Faults,
    PowerLoss,
    Saturation,
    StateBias,
    StateNoise,
    StuckActuator,
    Turbulence,
)
from smoothflight.sim.log import FlightLog
from smoothflight.sim.loop import EndReason, Flight, SimSettings, fly
from smoothflight.sim.metrics import flight_metrics
from smoothflight.sim.touchdown import touchdown_speeds_mps
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import Plan

POSITION_BOUND_M = 0.5
"""A completed flight's position error bound unless a case states its own (fault-free examples fly
0.02–0.2 m under sr)."""
START_FRACTION = 0.4
GROUND_PHASE_S = 4.0
"""Ground (2 s) and the rotor run-up (about 1.2 s), rounded up: the fault starts in the air."""
DIRECTION_STREAM = 200
"""Spawn key, under the run's seed, of the gust direction."""
MISSIONS = ("hover", "line-3", "square-10")
"""The packaged example missions (``smoothflight examples``) the table flies by default."""
CONFIGURATION = "sr"


class Outcome(StrEnum):
    COMPLETED = "completed"
    SAFE = "safe"
    LOST = "lost"


def gust_direction(seed: int) -> tuple[float, float]:
    """(azimuth, elevation) in rad, uniform over the sphere, from the seed's own stream."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(DIRECTION_STREAM,))))
    azimuth, height = rng.uniform(0.0, 2.0 * math.pi), rng.uniform(-1.0, 1.0)
    return float(azimuth), float(math.asin(height))


def _gust(shape: GustShape, speed: float, hold_s: float) -> Callable[[float, int], Faults]:
    def build(start_s: float, seed: int) -> Faults:
        azimuth, elevation = gust_direction(seed)
        return Faults(gusts=(Gust(start_s, speed, azimuth, elevation, shape, 1.0, hold_s),))
    return build


@dataclass(frozen=True)
class FaultCase:
    """One row of the table: a fault class, its intensity, and the faults of a run starting at t."""

    fault: str
    intensity: str
    build: Callable[[float, int], Faults]
    bound_m: float = POSITION_BOUND_M
    """The position error a completed run must stay within."""


def _bias(start_s: float, *offsets: tuple[str, float]) -> Faults:
    return Faults(bias=StateBias(offsets, start_s))


@functools.cache
def _trim_stick(channel: str) -> float:
    return float(getattr(load_config().trim.sticks, channel))


def _stuck_off_trim(channel: str, offset: float) -> Callable[[float, int], Faults]:
    """The servo stuck at ``offset`` from its hover trim (the autopilot's, data/gains.yaml)."""
    def build(start_s: float, seed: int) -> Faults:
        return Faults(stuck=(StuckActuator(channel, start_s, _trim_stick(channel) + offset),))
    return build


def _noise(scale: float) -> Faults:
    """σ 5 cm, 5 cm/s, 0.5°, 1°/s (a good GPS/INS solution) times ``scale``."""
    noise = StateNoise(0.05 * scale, 0.05 * scale, math.radians(0.5 * scale), math.radians(scale))
    return Faults(noise=noise)


CASES = (
    FaultCase("gust, step", "2.5 m/s, held", _gust(GustShape.STEP, 2.5, math.inf), 1.0),
    FaultCase("gust, step", "5 m/s, held", _gust(GustShape.STEP, 5.0, math.inf), 1.0),
    FaultCase("gust, 1 − cos", "5 m/s, 1 s rise, 3 s hold", _gust(GustShape.ONE_MINUS_COS, 5.0, 3.0), 1.0),
    FaultCase(
        "Dryden turbulence", "light, W20 7.7 m/s", lambda t, s: Faults(turbulence=Turbulence(7.7)), 1.0
    ),
    FaultCase(
        "Dryden turbulence", "moderate, W20 15.4 m/s", lambda t, s: Faults(turbulence=Turbulence(15.4)), 3.0
    ),
    FaultCase("saturation", "δ within ±0.8", lambda t, s: Faults(saturation=Saturation(0.8, start_s=t))),
    FaultCase("saturation", "δ within ±0.6", lambda t, s: Faults(saturation=Saturation(0.6, start_s=t))),
    FaultCase("stuck actuator", "δ_col held", lambda t, s: Faults(stuck=(StuckActuator("col", t),))),
    FaultCase("stuck actuator", "δ_lon held", lambda t, s: Faults(stuck=(StuckActuator("lon", t),))),
    FaultCase("stuck actuator", "δ_lat held", lambda t, s: Faults(stuck=(StuckActuator("lat", t),))),
    FaultCase("stuck actuator", "δ_lon at trim + 0.2", _stuck_off_trim("lon", 0.2)),
    FaultCase("stuck actuator", "δ_lon at trim − 0.2", _stuck_off_trim("lon", -0.2)),
    FaultCase("stuck actuator", "δ_lat at trim + 0.2", _stuck_off_trim("lat", 0.2)),
    FaultCase("stuck actuator", "δ_lat at trim − 0.2", _stuck_off_trim("lat", -0.2)),
    FaultCase("stuck actuator", "δ_ped held", lambda t, s: Faults(stuck=(StuckActuator("ped", t),))),
    FaultCase("power loss", "to 80 %", lambda t, s: Faults(power_loss=PowerLoss(t, 0.8))),
    FaultCase("power loss", "to 60 %", lambda t, s: Faults(power_loss=PowerLoss(t, 0.6))),
    FaultCase("power loss", "to 40 %", lambda t, s: Faults(power_loss=PowerLoss(t, 0.4))),
    FaultCase("state noise", "σ 5 cm, 5 cm/s, 0.5°, 1°/s", lambda t, s: _noise(1.0)),
    FaultCase("state noise", "σ 15 cm, 15 cm/s, 1.5°, 3°/s", lambda t, s: _noise(3.0)),
    FaultCase("state bias", "z 0.5 m, ψ 5°", lambda t, s: _bias(t, ("z", 0.5), ("psi", 0.0873)), 1.0),
    FaultCase("state bias", "x, y 1 m", lambda t, s: _bias(t, ("x", 1.0), ("y", 1.0)), 2.0),
)


def fault_start_s(plan: Plan) -> float:
    """When a case's fault starts: in the air, ``START_FRACTION`` into the plan."""
    return GROUND_PHASE_S + START_FRACTION * plan.total_time_s


def outcome(flight: Flight, bound_m: float = POSITION_BOUND_M) -> tuple[Outcome, str]:
    """How the run ended (module docstring) and a one-line reason."""
    sink, ground = touchdown_speeds_mps(flight.log) or (0.0, 0.0)
    touchdown = f"touchdown {sink:.2f} m/s down, {ground:.2f} m/s across"
    hard = bool(flight.hard_touchdown)
    if flight.completed:
        error = flight_metrics(flight.log).position_error_m
        if not error <= bound_m:
            return Outcome.LOST, f"completed, but position error {error:.2f} m > {bound_m:g} m"
        return Outcome.COMPLETED, f"position error {error:.3f} m"
    if flight.safe_landing and flight.end is EndReason.END:
        if hard:
            return Outcome.LOST, f"safe landing ({flight.safe_landing}), but hard {touchdown}"
        return Outcome.SAFE, f"safe landing: {flight.safe_landing}; {touchdown}"
    return Outcome.LOST, flight.detail


def log_digest(log: FlightLog) -> str:
    """SHA-256 of the table's bytes and the metadata: equal digests, bit-identical logs."""
    digest = hashlib.sha256(np.ascontiguousarray(log.data).tobytes())
    digest.update(json.dumps(log.meta, sort_keys=True).encode())
    return digest.hexdigest()


def fly_case(job: tuple[str, int, int]) -> dict:
    """One run of the table: (mission path, index into ``CASES``, seed) → its outcome and digest."""
    path, index, seed = job
    mission = load_mission(path)
    plan = build_plan(mission, configuration(CONFIGURATION).options())
    case = CASES[index]
    flight = fly(plan, SimSettings(seed=seed, faults=case.build(fault_start_s(plan), seed)))
    result, reason = outcome(flight, case.bound_m)
    return {
        "mission": Path(path).stem, "case": index, "seed": seed, "outcome": result.value, "reason": reason,
        "duration_s": flight.duration_s, "digest": log_digest(flight.log),
    }


def markdown(results: list[dict], command: str) -> str:
    """The table: fault, intensity, runs flown, completed, ended safely, lost."""
    lines = [
        "| fault | intensity | bound | runs | completed | ended safely | lost |",
        "|---|---|---|---|---|---|---|",
    ]
    for index, case in enumerate(CASES):
        rows = [r for r in results if r["case"] == index]
        if not rows:
            continue
        count = {o: sum(r["outcome"] == o.value for r in rows) for o in Outcome}
        lines.append(
            f"| {case.fault} | {case.intensity} | {case.bound_m:g} m | {len(rows)} | "
            f"{count[Outcome.COMPLETED]} | {count[Outcome.SAFE]} | {count[Outcome.LOST]} |"
        )
    total = {o: sum(r["outcome"] == o.value for r in results) for o in Outcome}
    lines.append(
        f"| **all** | | | {len(results)} | {total[Outcome.COMPLETED]} | {total[Outcome.SAFE]} | "
        f"{total[Outcome.LOST]} |"
    )
    lines.append("")
    lines.append(f"Regenerate: `{command}`")
    return "\n".join(lines) + "\n"


def default_missions() -> list[str]:
    """The paths of the packaged example missions the table flies by default."""
    return [str(example(name)) for name in MISSIONS]


def run_table(
    missions: list[str], cases: list[int], seeds: int, workers: int, command: str
) -> tuple[str, bool]:
    """Fly every (case, mission, seed) on ``workers`` local processes, printing one line per run;
    returns the Markdown table (ending in ``command``, the line that regenerates it) and whether
    any run was lost."""
    jobs = [(m, c, s) for c in cases for m in missions for s in range(seeds)]
    start = time.perf_counter()
    results = []
    with ProcessPoolExecutor(workers) as pool:
        for result in pool.map(fly_case, jobs):
            results.append(result)
            case = CASES[result["case"]]
            print(f"{case.fault}, {case.intensity} | {result['mission']} seed {result['seed']} | "
                  f"{result['duration_s']:.1f} s | {result['outcome']}: {result['reason']} | "
                  f"{result['digest'][:12]}", flush=True)
    wall = time.perf_counter() - start
    print(f"\n{len(jobs)} runs in {wall:.0f} s wall ({workers} workers)\n")
    return markdown(results, command), any(r["outcome"] == Outcome.LOST.value for r in results)
