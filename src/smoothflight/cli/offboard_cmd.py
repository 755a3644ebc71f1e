"""``smoothflight offboard``: fly a mission on an external autopilot as its companion computer.

The mission is read, validated and planned before any connection (a refused mission: exit 2, no
socket opened); then ``link.companion`` waits for the autopilot, streams the FSM's trajectory as
setpoints and watches the flight (docs/offboard.md).

Exit status: 0 when the mission was flown and the vehicle landed and disarmed (or, for a mission
ending in the air, holds there), 1 when a monitor or the autopilot stopped it (link lost, deviation,
a refused command), 2 on bad input or an autopilot that never reported what the flight needs,
130 after Ctrl-C. The logs are written at exit in every case but 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from smoothflight.atomic import atomic_open, require_folder
from smoothflight.cli.fly_cmd import LOG_SUFFIXES, check_output_suffix, plan_options, summary
from smoothflight.cli.mission_args import add_mission_arguments, load_for_flight
from smoothflight.cli.smoothing_args import (
    add_render_argument,
    add_smoothing_arguments,
    render_mode_from_args,
)
from smoothflight.cli.values import bounded_float
from smoothflight.errors import UsageError
from smoothflight.fsm import FsmConfig
from smoothflight.fsm.render import render_plan
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.log import write_log
from smoothflight.trajectory.feasibility import flyable_plan

FLAVOURS = ("px4", "ardupilot")
RATE_RANGE_HZ = (2.5, 50.0)
"""PX4 needs setpoints faster than 2 Hz; the FSM renders one reference per T_s = 0.02 s (50 Hz)."""


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "offboard", help="fly a mission on a PX4 or ArduPilot autopilot as its companion computer",
        description="Plan MISSION, connect to the autopilot at --link, and stream the FSM's smooth "
        "trajectory as SET_POSITION_TARGET_LOCAL_NED setpoints (PX4 OFFBOARD, ArduPilot GUIDED) from "
        "the takeoff to the last metre of the landing, which the autopilot's own NAV_LAND flies. Prints "
        "fly's summary, computed from the autopilot's reported state against the streamed reference.",
    )
    add_mission_arguments(parser)
    parser.add_argument(
        "--link", required=True, metavar="URL",
        help="pymavlink connection: udpin:0.0.0.0:14540 (PX4's offboard port), udpout:HOST:PORT, "
        "tcp:HOST:PORT, or a serial device",
    )
    parser.add_argument(
        "--flavour", metavar="|".join(FLAVOURS),
        help="the autopilot family; default: the one its HEARTBEAT names",
    )
    parser.add_argument(
        "--rate", default="50", metavar="HZ", help="setpoint rate in autopilot time; default 50"
    )
    parser.add_argument(
        "--takeoff-alt", default="1.0", metavar="M",
        help="ArduPilot: the NAV_TAKEOFF height before the streamed takeoff takes over; default 1.0",
    )
    add_smoothing_arguments(parser)
    add_render_argument(parser)
    parser.set_defaults(position=None, speed=None)
    parser.add_argument(
        "--config", metavar="|".join(CONFIGURATIONS),
        help="a §7.1 configuration, instead of --position and --speed (as fly)",
    )
    parser.add_argument(
        "--max-deviation", default="5.0", metavar="M",
        help="further than this from the reference for over 2 s: hold, then land (exit 1); default 5.0",
    )
    parser.add_argument(
        "--home-tolerance", default="5.0", metavar="M",
        help="largest distance between the mission's own home and the autopilot's; default 5.0",
    )
    parser.add_argument(
        "--wait", default="10", metavar="S",
        help="seconds to wait for the autopilot's heartbeat, position and home; default 10",
    )
    parser.add_argument("--tlog", metavar="FILE", help="write the MAVLink telemetry log (.tlog)")
    parser.add_argument("--log", metavar="FILE", help="write the flight log (.csv, or compressed .npz)")
    parser.add_argument("--json", action="store_true", help="print fly's JSON summary instead of the text")
    parser.set_defaults(func=run)


def _settings(args: argparse.Namespace):
    from smoothflight.link.companion import CompanionSettings
    from smoothflight.link.companion_flavour import Flavour

    if args.flavour is not None and args.flavour not in FLAVOURS:
        raise UsageError(f"--flavour: unknown value {args.flavour!r} (choose one of {', '.join(FLAVOURS)})")
    return CompanionSettings(
        flavour=None if args.flavour is None else Flavour(args.flavour),
        rate_hz=bounded_float(args.rate, "--rate:", *RATE_RANGE_HZ, unit="Hz"),
        takeoff_alt_m=bounded_float(args.takeoff_alt, "--takeoff-alt:", 0.5, 20.0, unit="m"),
        max_deviation_m=bounded_float(args.max_deviation, "--max-deviation:", 0.1, 1000.0, unit="m"),
        home_tolerance_m=bounded_float(args.home_tolerance, "--home-tolerance:", 0.0, 1e7, unit="m"),
        wait_s=bounded_float(args.wait, "--wait:", 0.1, 3600.0, unit="s"),
        fsm=FsmConfig(render=render_mode_from_args(args)),
    )


def _say(line: str) -> None:
    print(f"smoothflight offboard: {line}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    options = plan_options(args)
    settings = _settings(args)
    check_output_suffix("--log", args.log, LOG_SUFFIXES)
    for output in (args.log, args.tlog):
        if output:
            require_folder(output)
    mission = load_for_flight(args)
    plan = flyable_plan(mission, options)
    # Rendered once before connecting: a plan the FSM cannot fly to End is refused here, and the
    # FSM's compiled code is loaded before the first setpoint is due.
    render_plan(plan, settings.fsm)

    from smoothflight.link.companion import Companion, open_link

    connection = open_link(args.link)
    companion = Companion(plan, connection, settings, notify=_say)
    try:
        frame = companion.connect()
        _say(f"{companion.modes.flavour.value} autopilot, system {companion.view.system}, home "
             f"{frame.home.lat_deg:.7f}, {frame.home.lon_deg:.7f}, {frame.home.alt_amsl_m:.1f} m")
        interrupted = False
        try:
            flight = companion.fly()
        except KeyboardInterrupt:
            interrupted = True
            flight = companion.interrupt()
        if args.tlog:
            with atomic_open(args.tlog, "wb", encoding=None) as handle:
                handle.write(b"".join(companion.tlog))
        if args.log:
            write_log(flight.log, args.log)
    finally:
        connection.close()
    result = summary(flight)
    print(json.dumps(result, indent=2) if args.json else summary_text(result))
    return 130 if interrupted else companion.exit_code


def _figure(value: float | None, digits: int = 3) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def summary_text(result: dict) -> str:
    """The outcome, the states, and the position errors E of the autopilot against the reference."""
    errors = "  ".join(f"{key} {_figure(result['E'][key])}" for key in ("x", "y", "z", "vx", "vy", "vz"))
    return "\n".join([
        f"{result['mission']}: {result['outcome']}: {result['why']}",
        f"configuration {result['configuration']}; {result['duration_s']:.2f} s flown",
        "states: " + " -> ".join(result["states"]),
        f"E over {result['samples']} samples (m, m/s): {errors}",
        f"position error √(E_x² + E_y² + E_z²): {_figure(result['position_error_m'])} m",
    ])
