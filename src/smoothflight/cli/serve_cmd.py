"""``smoothflight serve``: the simulated X-Cell as a live MAVLink 2 vehicle (PX4 flavour).

Ground stations (QGroundControl on 14550) and scripts (MAVSDK on 14540, pymavlink) connect with
their defaults: arm it, upload and fly missions, take off, land, take the sticks, watch it fly.

Exit status: 0 when the server stopped as asked (``--once``: the vehicle landed and disarmed;
``--max-time``), 1 when ``--once`` ended without a landing (the flight was lost, or the time ran
out first), 2 on bad input, 130 after Ctrl-C and 143 after SIGTERM (the logs are written first).
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import threading
from pathlib import Path
from typing import TYPE_CHECKING

from smoothflight.atomic import atomic_open, require_folder
from smoothflight.cli.fault_args import add_fault_arguments, faults_from_args
from smoothflight.cli.fly_cmd import (
    LOG_SUFFIXES,
    check_output_suffix,
    parse_estimator,
    parse_seed,
    parse_wind,
    plan_options,
)
from smoothflight.cli.smoothing_args import (
    add_render_argument,
    add_smoothing_arguments,
    fsm_config_from_args,
)
from smoothflight.cli.values import bounded_float, whole_number
from smoothflight.cli.vehicle_args import add_vehicle_arguments, vehicle_from_args
from smoothflight.errors import UsageError
from smoothflight.mission import Home, Mission
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.estimator import EstimatorKind
from smoothflight.sim.log import write_log
from smoothflight.sim.loop import SimSettings

if TYPE_CHECKING:
    from smoothflight.link.server import VehicleServer

MAX_SYSTEM_ID = 255
STOPPED_BY_SIGNAL: dict[int, tuple[str, int]] = {
    signal.SIGINT: ("interrupted", 130), signal.SIGTERM: ("terminated", 143),
}


def register(sub: argparse._SubParsersAction) -> None:
    from smoothflight.link.links import DEFAULT_LINKS

    parser = sub.add_parser(
        "serve", help="run the helicopter as a live MAVLink vehicle for ground stations and scripts",
        description="Run the X-Cell with the FSM and autopilot on board as a MAVLink 2 vehicle (PX4 "
        "flavour, component 1): QGroundControl, MAVSDK and pymavlink connect with their defaults, "
        "upload missions, arm, fly, take the sticks. The vehicle rests on the ground until commanded.",
    )
    parser.add_argument(
        "mission", metavar="MISSION", nargs="?",
        help="mission loaded as the vehicle's current one, as if uploaded (any format fly reads)",
    )
    parser.add_argument(
        "--strict", action="store_true",
        help="refuse a .plan/WPL item smoothflight does not fly, instead of warning about it",
    )
    parser.add_argument(
        "--link", action="append", metavar="URL",
        help="udpout:HOST:PORT (send there, answer who replies), udpin:HOST:PORT (listen, answer every "
        "sender) or tcpin:HOST:PORT; repeatable; default " + " and ".join(DEFAULT_LINKS),
    )
    parser.add_argument(
        "--speedup", default="1", metavar="N|max",
        help="simulated seconds per wall-clock second (default 1, real time), or max: as fast as it runs",
    )
    parser.add_argument(
        "--home", metavar="LAT,LON,ALT",
        help="geodetic home (degrees, m AMSL); default the mission's, else PX4's simulator home "
        "47.397742,8.545594,488",
    )
    parser.add_argument("--sysid", default="1", metavar="N", help="MAVLink system id, 1 to 255; default 1")
    parser.add_argument(
        "--flavour", default="px4", metavar="px4|ardupilot",
        help="speak as PX4 (default) or as ArduPilot Copter (HEARTBEAT autopilot, mode numbers, GUIDED)",
    )
    parser.add_argument(
        "--signing-key", metavar="FILE",
        help="MAVLink 2 signing: FILE holds the 32-byte secret as 64 hex digits; unsigned or wrongly "
        "signed messages are dropped and counted, what the vehicle sends is signed",
    )
    add_smoothing_arguments(parser)
    add_render_argument(parser)
    parser.set_defaults(position=None, speed=None)
    parser.add_argument(
        "--config", metavar="|".join(CONFIGURATIONS),
        help="a §7.1 configuration, instead of --position and --speed",
    )
    parser.add_argument("--wind", default="1.0", metavar="M/S", help="turning wind speed (§7); default 1.0")
    parser.add_argument("--seed", default="0", metavar="N", help="wind seed, an integer >= 0; default 0")
    parser.add_argument(
        "--estimator", default=EstimatorKind.NONE.value, metavar="|".join(k.value for k in EstimatorKind),
        help="what the FSM and autopilot fly on: none (the true state; default) or ekf",
    )
    parser.add_argument(
        "--sensors", metavar="FILE.yaml",
        help="sensor parameters: the EKF's and, with or without it, the GPS receiver's of GPS_RAW_INT",
    )
    add_vehicle_arguments(parser)
    add_fault_arguments(parser)
    parser.add_argument(
        "--tlog", metavar="FILE", help="write every message sent and received as a MAVLink .tlog at exit"
    )
    parser.add_argument(
        "--log", metavar="FILE",
        help="write the flight log (.csv or .npz) at exit; a second flight goes to FILE-2, and so on",
    )
    parser.add_argument(
        "--once", action="store_true", help="exit after the vehicle has flown, landed and disarmed"
    )
    parser.add_argument("--max-time", metavar="S", help="stop after S simulated seconds")
    parser.add_argument("--quiet", action="store_true", help="no status line")
    parser.set_defaults(func=run)


def parse_speedup(text: str) -> float | None:
    """``--speedup``: a factor > 0, or None for ``max``."""
    if text == "max":
        return None
    value = bounded_float(text, "--speedup:", 0.0, unit="or max")
    if value <= 0.0:
        raise UsageError(f"--speedup: must be > 0 or max, got {text}")
    return value


def parse_home(text: str) -> Home:
    """``--home LAT,LON,ALT`` (degrees, m AMSL)."""
    parts = text.split(",")
    if len(parts) != 3:
        raise UsageError(f"--home: must read LAT,LON,ALT, got {text!r}")
    lat = bounded_float(parts[0], "--home: LAT", -90.0, 90.0, "degrees")
    lon = bounded_float(parts[1], "--home: LON", -180.0, 180.0, "degrees")
    alt = bounded_float(parts[2], "--home: ALT", -math.inf, unit="m AMSL")
    if not math.isfinite(alt):
        raise UsageError(f"--home: ALT must be finite, got {parts[2]}")
    return Home(lat, lon, alt)


def choose_home(given: str | None, mission: Mission | None) -> Home:
    """``--home``, else the mission's, else PX4's simulator home; a mission placed elsewhere is refused."""
    from smoothflight.link.streams import PX4_SITL_HOME

    own = None if mission is None else mission.home
    if given is None:
        return own or PX4_SITL_HOME
    home = parse_home(given)
    if own is not None and own != home:
        raise UsageError(
            f"--home: the mission has its own home ({own.lat_deg},{own.lon_deg},{own.alt_amsl_m}); "
            "give --home only for a mission without one"
        )
    return home


def log_paths(path: str, flights: int) -> list[Path]:
    """FILE for the first flight, FILE-2, FILE-3 ... (before the suffix) for the next ones."""
    target = Path(path)
    return [target] + [target.with_name(f"{target.stem}-{k}{target.suffix}") for k in range(2, flights + 1)]


def run(args: argparse.Namespace) -> int:
    from smoothflight.cli.mission_args import load_for_flight
    from smoothflight.control.gains import load_config
    from smoothflight.link.links import DEFAULT_LINKS, is_loopback, open_link, parse_link
    from smoothflight.link.server import VehicleServer
    from smoothflight.link.signing import load_signing_key
    from smoothflight.sim.live import LiveVehicle

    if args.flavour not in ("px4", "ardupilot"):
        raise UsageError(f"--flavour: unknown value {args.flavour!r} (choose one of px4, ardupilot)")
    flavour = args.flavour
    urls = [parse_link(text) for text in (args.link or DEFAULT_LINKS)]
    speedup = parse_speedup(args.speedup)
    system_id = whole_number(args.sysid, "--sysid", 1)
    if system_id > MAX_SYSTEM_ID:
        raise UsageError(f"--sysid: must be within 1 to {MAX_SYSTEM_ID}, got {system_id}")
    max_time = math.inf
    if args.max_time is not None:
        max_time = bounded_float(args.max_time, "--max-time:", 0.0, unit="s")
    check_output_suffix("--log", args.log, LOG_SUFFIXES)
    for output in (args.log, args.tlog):
        if output:
            require_folder(output)
    key = None if args.signing_key is None else load_signing_key(args.signing_key)
    options = plan_options(args)
    settings = SimSettings(
        wind_mps=parse_wind(args.wind),
        seed=parse_seed(args.seed),
        fsm=fsm_config_from_args(args),
        estimator=parse_estimator(args, sensors_need_ekf=False),
        faults=faults_from_args(args),
    )
    vehicle_model = vehicle_from_args(args)
    mission = load_for_flight(args) if args.mission is not None else None
    home = choose_home(args.home, mission)
    vehicle = LiveVehicle(
        settings, mission, options, autopilot=vehicle_model.autopilot, params=vehicle_model.params
    )
    links = []
    try:
        for url in urls:
            if not is_loopback(url):
                print(
                    f"smoothflight serve: warning: --link {url.text} is not a loopback address: anyone who "
                    "can reach it can command the vehicle" + ("" if key else " (no --signing-key)"),
                    file=sys.stderr,
                )
            links.append(open_link(url, system_id, key))
        autopilot = vehicle_model.autopilot or load_config()
        server = VehicleServer(
            vehicle, links, home, system_id, speedup, autopilot.table.speed_schedules,
            notices=sys.stderr, status=None if args.quiet else sys.stderr, tlog=args.tlog is not None,
            ardupilot=flavour == "ardupilot",
        )
        return _serve(server, args, max_time)
    finally:
        for link in links:
            link.close()


def _serve(server: VehicleServer, args: argparse.Namespace, max_time: float) -> int:
    signalled: list[int] = []

    def on_signal(signum: int, frame: object) -> None:
        signalled.append(signum)

    main_thread = threading.current_thread() is threading.main_thread()
    previous = {}
    if main_thread:
        for signum in STOPPED_BY_SIGNAL:
            previous[signum] = signal.signal(signum, on_signal)
    try:
        reason = server.run(
            once=args.once, max_time_s=max_time,
            stop=lambda: STOPPED_BY_SIGNAL[signalled[0]][0] if signalled else "",
        )
    except BaseException:
        _write_outputs(server, args)  # what was flown up to the failure, then the failure itself
        raise
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    _write_outputs(server, args)
    print(_report(server, reason), file=sys.stderr)
    if signalled:
        return STOPPED_BY_SIGNAL[signalled[0]][1]
    if args.once and reason != "landed":
        return 1
    return 0


def _write_outputs(server: VehicleServer, args: argparse.Namespace) -> None:
    if args.tlog:
        with atomic_open(args.tlog, "wb", encoding=None) as handle:
            handle.write(server.tlog())
    if args.log:
        flights = server.vehicle.flights()
        for flight, path in zip(flights, log_paths(args.log, len(flights)), strict=True):
            write_log(flight.log, path)


def _report(server: VehicleServer, reason: str) -> str:
    c = server.counts
    return (
        f"smoothflight serve: stopped ({reason}) at t {server.vehicle.time_s:.2f} s: {c.ticks} ticks, "
        f"{c.missed_deadlines} missed deadlines (worst {c.worst_late_ms:.2f} ms late), {c.sent} messages "
        f"sent, {c.received} received, {c.garbage} garbage, {server.dropped_signatures()} dropped for "
        f"their signature, {c.other_system} for another system"
    )
