"""``smoothflight plan MISSION``: smooth a mission (§5) and report every segment's length and
time, the totals (hovers included), optionally as JSON and as a figure."""

from __future__ import annotations

import argparse

from smoothflight.atomic import require_folder
from smoothflight.cli.mission_args import add_mission_arguments, load_for_flight
from smoothflight.cli.smoothing_args import add_smoothing_arguments, options_from_args
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan
from smoothflight.trajectory.serialise import plan_to_json


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "plan",
        help="smooth a mission and print each segment's length and traversal time",
        description="Smooth MISSION (§5): cardinal spline or straight lines, a speed schedule, "
        "Gauss-Legendre lengths (Eq. 3) and traversal times (Eq. 4, hovers included).",
    )
    add_mission_arguments(parser)
    add_smoothing_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the path from above and the speed schedule")
    parser.add_argument(
        "--geojson", metavar="FILE", help="write the waypoints and the smooth path as GeoJSON (needs a home)"
    )
    parser.set_defaults(func=run)


def format_table(plan: Plan) -> str:
    """One row per segment (length, time, start and end speed, hover) and the totals."""
    options = plan.options
    lines = [
        f"{plan.mission.name} ({plan.mission.source}): position {options.position_name}, "
        f"ends {options.ends.value}, "
        f"speed {options.speed.value}, takeoff {options.takeoff.value}",
        f"{'seg':>4} {'kind':<8} {'from':>5} {'to':>5} {'length_m':>11} {'time_s':>10} "
        f"{'v_start':>8} {'v_end':>8} {'hover_s':>8}",
    ]
    waypoints = plan.mission.waypoints
    for index, segment in enumerate(plan.segments, start=1):
        start, end = waypoints[segment.start], waypoints[segment.start + 1]
        lines.append(
            f"{index:>4} {segment.kind.value:<8} {segment.start + 1:>5} {segment.start + 2:>5} "
            f"{segment.length:>11.3f} {segment.time:>10.3f} {start.v:>8.2f} {end.v:>8.2f} "
            f"{plan.hover_times[segment.start + 1]:>8.1f}"
        )
    settings = plan.mission.settings
    lines += [
        f"total: {plan.n} segments, length {plan.total_length_m:.3f} m, "
        f"flight {plan.total_time_s - plan.total_hover_s:.3f} s + hover {plan.total_hover_s:.1f} s "
        f"= {plan.total_time_s:.3f} s",
        f"endurance {settings.endurance_s:g} s, reserve {settings.reserve_s:g} s: "
        f"{settings.endurance_s - settings.reserve_s - plan.total_time_s:.1f} s to spare",
    ]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    options = options_from_args(args)
    if args.plot:
        from smoothflight.cli.plan_plot import plot_format

        plot_format(args.plot)
    for output in (args.plot, args.geojson):
        if output:
            require_folder(output)
    plan = flyable_plan(load_for_flight(args), options)
    if args.geojson:
        from smoothflight.formats.geojson import write_geojson
        from smoothflight.trajectory.render import sample_plan

        write_geojson(args.geojson, plan.mission, sample_plan(plan).position_ned_m)
    if args.plot:
        from smoothflight.cli.plan_plot import save_plan_plot

        save_plan_plot(plan, args.plot)
    print(plan_to_json(plan) if args.json else format_table(plan))
    return 0
