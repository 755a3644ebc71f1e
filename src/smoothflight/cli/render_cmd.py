"""``smoothflight render``: fly a plan through the FSM with no plant, one row per T_s (§6)."""

from __future__ import annotations

import argparse
import io
from typing import IO

import numpy as np

from smoothflight.atomic import atomic_save, atomic_write_text, require_folder
from smoothflight.cli.mission_args import add_mission_arguments, load_for_flight
from smoothflight.cli.smoothing_args import (
    add_render_argument,
    add_smoothing_arguments,
    fsm_config_from_args,
    options_from_args,
)
from smoothflight.cli.values import bounded_float
from smoothflight.cli.vehicle_args import add_vehicle_arguments, vehicle_from_args
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.fsm.render import COLUMNS, Rendering, flight_time_s, render_plan, segment_times, visits
from smoothflight.trajectory.feasibility import flyable_plan

TS_RANGE_S = (1e-4, 1.0)
"""``--ts`` accepts sample times in this range (s): the paper flies 0.02 s."""

STATE_COLOURS = {
    Mode.OFF: "#7f7f7f",
    Mode.GROUND: "#8c564b",
    Mode.RUNUP: "#e377c2",
    Mode.TAKEOFF: "#1f77b4",
    Mode.HOVER: "#d62728",
    Mode.WP_FOLLOW: "#2ca02c",
    Mode.WP_LAND: "#9467bd",
    Mode.DESCENT: "#ff7f0e",
    Mode.PILOT_ASSIST: "#17becf",
    Mode.END: "#000000",
}


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "render", help="render a mission through the FSM (no plant): references every T_s",
        description="Render MISSION through the transition-management FSM of §6 with every vehicle "
        "report taken as met, print the states visited and write the references.",
    )
    add_mission_arguments(parser)
    add_smoothing_arguments(parser)
    add_render_argument(parser)
    parser.add_argument("--ts", default="0.02", metavar="SECONDS", help="sample time T_s; default 0.02")
    parser.add_argument("--csv", metavar="FILE", help="write one row per tick: " + ", ".join(COLUMNS))
    parser.add_argument("--plot", metavar="FILE.png", help="plot the references against time and the path")
    add_vehicle_arguments(parser, "; render runs no plant or autopilot: it checks the file, uses neither")
    parser.set_defaults(func=run)


def parse_ts(text: str) -> float:
    """``--ts`` in seconds; anything else is a one-line usage error."""
    return bounded_float(text, "--ts:", *TS_RANGE_S, unit="s")


def run(args: argparse.Namespace) -> int:
    options = options_from_args(args)
    config = fsm_config_from_args(args, FsmConfig(ts_s=parse_ts(args.ts)))
    vehicle = vehicle_from_args(args)
    for output in (args.csv, args.plot):
        if output:
            require_folder(output)
    mission = load_for_flight(args)
    plan = flyable_plan(mission, options)
    rendering = render_plan(plan, config)
    if args.csv:
        atomic_write_text(args.csv, csv_text(rendering))
    if args.plot:
        atomic_save(args.plot, lambda handle: write_plot(rendering, handle))
    print(summary(rendering))
    if not vehicle.packaged:
        print("--params/--gains: read and valid; the render runs no plant or autopilot, so it uses neither")
    return 0


def csv_text(rendering: Rendering) -> str:
    """The rows, full float precision (repr), state by its paper name."""
    out = io.StringIO()
    out.write(",".join(COLUMNS) + "\n")
    for k in range(rendering.t.size):
        mode = Mode(int(rendering.mode[k]))
        x, y, z = rendering.position[k].tolist()
        vx, vy, vz = rendering.velocity[k].tolist()
        values = (
            repr(float(rendering.t[k])), mode.label, str(int(mode)), repr(x), repr(y), repr(z + 0.0),
            repr(vx), repr(vy), repr(vz), repr(float(rendering.psi[k])), str(int(rendering.i[k])),
            repr(float(rendering.u[k])), repr(float(rendering.l[k])),
        )
        out.write(",".join(values) + "\n")
    return out.getvalue()


def summary(rendering: Rendering) -> str:
    """States visited in order with the time in each, the totals and the plan's prediction."""
    plan, config = rendering.plan, rendering.config
    mission = plan.mission
    lines = [
        f"mission {mission.name} ({mission.source}): {len(mission.waypoints)} waypoints, {plan.n} segments, "
        f"render {config.render.value}, heading {config.heading.value}, "
        f"takeoff {plan.options.takeoff.value}, T_s {config.ts_s:g} s",
        f"{'state':<13}{'start (s)':>11}{'time (s)':>11}",
    ]
    for visit in visits(rendering):
        lines.append(f"{visit.mode.label:<13}{visit.start_s:>11.2f}{visit.duration_s:>11.2f}")
    x, y, z = (value + 0.0 for value in rendering.position[-1].tolist())
    last = tuple(value + 0.0 for value in mission.waypoints[-1].position)
    lines.append(
        f"total time {rendering.duration_s:.2f} s (Off to End at rest), "
        f"flight {flight_time_s(rendering):.2f} s (Takeoff to End); "
        f"plan's predicted time {plan.total_time_s:.2f} s (Eq. 4 + hovers, the landing as flown)"
    )
    differences = segment_times(rendering) - np.array([segment.time for segment in plan.segments])
    worst = int(np.argmax(np.abs(differences)))
    lines.append(
        f"segments rendered − planned: largest {differences[worst]:+.3f} s (segment {worst + 1}), "
        f"sum {differences.sum():+.3f} s over {plan.n} segments"
    )
    lines.append(
        f"final position ({x:.3f}, {y:.3f}, {z:.3f}) m NED, "
        f"last waypoint ({last[0]:g}, {last[1]:g}, {last[2]:g})"
    )
    return "\n".join(lines)


def write_plot(rendering: Rendering, handle: IO) -> None:
    """x, y, altitude and speed references against time coloured by state, and the path from
    above (east right, north up) like Fig. 13."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D

    t = rendering.t
    speed = np.linalg.norm(rendering.velocity, axis=1)
    series = (
        ("x north (m)", rendering.position[:, 0]),
        ("y east (m)", rendering.position[:, 1]),
        ("altitude (m)", -rendering.position[:, 2]),
        ("speed |v| (m/s)", speed),
    )
    figure = plt.figure(figsize=(13, 8), layout="constrained")
    grid = figure.add_gridspec(4, 2, width_ratios=(1.4, 1.0))
    present = [mode for mode in Mode if np.any(rendering.mode == mode)]
    axes: list[Axes] = []
    for row, (label, values) in enumerate(series):
        ax = figure.add_subplot(grid[row, 0], sharex=axes[0] if axes else None)
        ax.plot(t, values, color="0.85", linewidth=0.8, zorder=1)
        for mode in present:
            chosen = rendering.mode == mode
            ax.scatter(t[chosen], values[chosen], s=1.5, color=STATE_COLOURS[mode], zorder=2)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        axes.append(ax)
    axes[-1].set_xlabel("time (s)")
    name, ts = rendering.plan.mission.name, rendering.config.ts_s
    axes[0].set_title(f"{name}: FSM references every T_s = {ts:g} s")
    top = figure.add_subplot(grid[:, 1])
    east, north = rendering.position[:, 1], rendering.position[:, 0]
    top.plot(east, north, color="0.85", linewidth=0.8, zorder=1)
    for mode in present:
        chosen = rendering.mode == mode
        top.scatter(east[chosen], north[chosen], s=2, color=STATE_COLOURS[mode], zorder=2)
    waypoints = np.array([w.position for w in rendering.plan.mission.waypoints])
    top.scatter(waypoints[:, 1], waypoints[:, 0], marker="x", s=40, color="0.2", zorder=3)
    handles = [
        Line2D([], [], marker="o", linestyle="", color=STATE_COLOURS[mode], label=mode.label)
        for mode in present
    ]
    handles.append(Line2D([], [], marker="x", linestyle="", color="0.2", label="waypoints"))
    top.set_xlabel("y east (m)")
    top.set_ylabel("x north (m)")
    top.set_title("path from above")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(alpha=0.3)
    top.legend(handles=handles, loc="best", fontsize=8)
    figure.savefig(handle, format="png", dpi=110)
    plt.close(figure)
