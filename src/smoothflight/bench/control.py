"""Cost of one control tick (§7.4): the FSM step and the autopilot step together, per tick.

Both are replayed on the vehicle states of a recorded closed-loop flight of
``examples/complex.yaml`` (sr, 1 m/s turning wind, seed 0): every mode change of the mission
(takeoff, hovers, waypoint following, landing) and every Hermite gain transition is in the
sample. The FSM gets the report the simulator built from each state, so it takes the same
path as in the flight; the plant and the logging are not in the timing.
"""

from __future__ import annotations

import math
import statistics
import time

from smoothflight.control.autopilot import AutopilotState, autopilot_step
from smoothflight.control.gains import load_config
from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.fsm import VehicleReport, initial_state, step
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sim.configurations import configuration
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, ned_velocity
from smoothflight.trajectory.build import build_plan

MISSION = example("complex")
WARMUP_TICKS = 500


def measure() -> dict[str, float]:
    """control_tick_us_median, control_tick_us_p99 (µs per FSM + autopilot tick)."""
    plan = build_plan(load_mission(MISSION), configuration("sr").options())
    log = fly(plan, SimSettings(seed=0)).log
    config = load_config()
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    omega_nom = float(prm.to_array(prm.load_params())[prm.OMEGA_NOM])
    states = log.states.tolist()
    v_n, v_e, v_d = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    reports = [
        VehicleReport(
            1, x[st.X], x[st.Y], x[st.Z] + offset, n, e, d, x[st.PSI], x[st.OMEGA] / omega_nom, contact == 1,
            math.nan,
        )
        for x, n, e, d, contact in zip(
            states, v_n.tolist(), v_e.tolist(), v_d.tolist(), log["contact"].tolist(), strict=True
        )
    ]
    fsm = initial_state(plan)
    out = fsm.outputs
    ap = AutopilotState(config, out.m0)
    samples = []
    clock = time.perf_counter_ns
    for k, (x, report) in enumerate(zip(states, reports, strict=True)):
        t0 = clock()
        z_ref = out.z - offset
        autopilot_step(config, ap, (out.x, out.y, z_ref), (out.vx, out.vy, out.vz), out.psi, out.m0, x)
        fsm, out = step(fsm, report)
        t1 = clock()
        if k >= WARMUP_TICKS:
            samples.append((t1 - t0) / 1000.0)
    samples.sort()
    return {
        "control_tick_us_median": statistics.median(samples),
        "control_tick_us_p99": samples[int(0.99 * (len(samples) - 1))],
    }
