"""``smoothflight plan --plot``: the path from above, and against distance the speed schedule (as
the paper's Fig. 12–13 and Fig. 16) and the altitude (so a climb shows), written atomically."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from smoothflight.atomic import atomic_save
from smoothflight.errors import UsageError
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.plan import Plan, PositionMode
from smoothflight.trajectory.render import plan_arrays, sample_plan, scheduled_speeds

PLOT_FORMATS = ("png", "svg", "pdf")
SCHEDULE_SAMPLES_PER_SEGMENT = 200
PATH_SPACING_M = 0.25
FIGURE_SIZE_IN = (12.0, 7.0)
FIGURE_DPI = 120
MAX_LABELLED_WAYPOINTS = 40


def _title(plan: Plan) -> str:
    options = plan.options
    if options.position is PositionMode.LINEAR:
        position = "straight lines"
    else:
        position = f"{options.position_name}, ends {options.ends.value}"
    return (
        f"{plan.mission.name}: {position}, speed {options.speed.value} — "
        f"{plan.total_length_m:.1f} m, {plan.total_time_s:.1f} s predicted"
    )


def _top_view(axes, plan: Plan) -> None:
    path = sample_plan(plan, spacing_m=PATH_SPACING_M).position_ned_m
    axes.plot(path[:, 1], path[:, 0], color="tab:blue", linewidth=1.4, label="path")
    points = np.array([w.position for w in plan.mission.waypoints])
    hover = np.array([w.v <= V_EPSILON for w in plan.mission.waypoints])
    axes.plot(points[:, 1], points[:, 0], ":", color="0.6", linewidth=0.8, label="waypoint polygon")
    # Dense missions (the 360-point circle) would bury the path under full-size markers.
    size = 4 if len(points) <= MAX_LABELLED_WAYPOINTS else 1.5
    flying = points[~hover]
    axes.plot(flying[:, 1], flying[:, 0], "o", color="tab:orange", markersize=size, label="waypoint")
    axes.plot(points[hover, 1], points[hover, 0], "*", color="tab:red", markersize=10, label="hover (*)")
    if len(points) <= MAX_LABELLED_WAYPOINTS:
        # Waypoints stacked above one another (takeoff, landing, closed loops) share one label.
        labels: dict[tuple[float, float], list[str]] = {}
        for number, (x, y, _) in enumerate(points, start=1):
            labels.setdefault((x, y), []).append(str(number))
        for (x, y), numbers in labels.items():
            axes.annotate(",".join(numbers), (y, x), textcoords="offset points", xytext=(4, 4), fontsize=7)
    axes.set_xlabel("east y (m)")
    axes.set_ylabel("north x (m)")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, linewidth=0.3)
    axes.legend(fontsize=7, loc="best")
    axes.set_title("path from above", fontsize=9)


def _schedule(axes, plan: Plan) -> None:
    arrays = plan_arrays(plan)
    # Both ends of every segment are drawn, so a step schedule's jump shows as a vertical line.
    sigma = np.tile(np.linspace(0.0, 1.0, SCHEDULE_SAMPLES_PER_SEGMENT), arrays.lengths.size)
    segment = np.repeat(np.arange(arrays.lengths.size), SCHEDULE_SAMPLES_PER_SEGMENT)
    distance = arrays.starts[segment] + sigma * arrays.lengths[segment]
    speed = scheduled_speeds(arrays, segment, sigma)
    axes.plot(distance, speed, color="tab:blue", linewidth=1.4, label=f"p_v ({plan.options.speed.value})")
    knots = np.concatenate([arrays.starts, [arrays.lengths.sum()]])
    speeds = [w.v for w in plan.mission.waypoints]
    size = 4 if len(speeds) <= MAX_LABELLED_WAYPOINTS else 1.5
    axes.plot(knots, speeds, "o", color="tab:orange", markersize=size, label="waypoint speed v_i")
    axes.set_ylabel("scheduled speed p_v (m/s)")
    axes.grid(True, linewidth=0.3)
    axes.legend(fontsize=7, loc="best")
    axes.set_title(f"speed schedule ({plan.options.speed.value})", fontsize=9)


def _altitude(axes, plan: Plan) -> None:
    samples = sample_plan(plan, spacing_m=PATH_SPACING_M)
    altitude = -samples.position_ned_m[:, 2]
    axes.plot(samples.distance_m, altitude, color="tab:green", linewidth=1.4, label="path")
    arrays = plan_arrays(plan)
    knots = np.concatenate([arrays.starts, [arrays.lengths.sum()]])
    altitudes = [-w.position[2] for w in plan.mission.waypoints]
    size = 4 if len(altitudes) <= MAX_LABELLED_WAYPOINTS else 1.5
    axes.plot(knots, altitudes, "o", color="tab:orange", markersize=size, label="waypoint altitude")
    axes.set_xlabel("distance along the plan s (m), takeoff and landing included")
    axes.set_ylabel("altitude (m)")
    axes.grid(True, linewidth=0.3)
    axes.legend(fontsize=7, loc="best")
    axes.set_title("altitude along the path", fontsize=9)


def plan_figure(plan: Plan) -> Figure:
    """The plan's figure: the top view left; the speed schedule and the altitude against s right."""
    figure = Figure(figsize=FIGURE_SIZE_IN, dpi=FIGURE_DPI, layout="constrained")
    grid = figure.add_gridspec(2, 2, width_ratios=(1.0, 1.4))
    _top_view(figure.add_subplot(grid[:, 0]), plan)
    speed = figure.add_subplot(grid[0, 1])
    altitude = figure.add_subplot(grid[1, 1], sharex=speed)
    _schedule(speed, plan)
    speed.tick_params(labelbottom=False)
    _altitude(altitude, plan)
    figure.suptitle(_title(plan), fontsize=10)
    return figure


def plot_format(path: str | Path) -> str:
    """The figure format named by the file's suffix; refuses one matplotlib is not asked for."""
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in PLOT_FORMATS:
        raise UsageError(f"--plot: {path}: the file must end in .png, .svg or .pdf")
    return suffix


def save_plan_plot(plan: Plan, path: str | Path) -> None:
    """Draw the plan's figure and write it atomically to ``path``."""
    fmt = plot_format(path)
    figure = plan_figure(plan)
    atomic_save(path, lambda handle: figure.savefig(handle, format=fmt))
