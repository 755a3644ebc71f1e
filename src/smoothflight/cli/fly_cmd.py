"""``smoothflight fly``: fly a mission on the X-Cell model in the paper's wind and report §7's metrics.

``--estimator ekf`` flies the FSM and the autopilot on the EKF's estimate from the simulated sensors;
the default ``none`` flies them on the true state, as the paper's tests.

Exit status: 0 when the mission ended as planned, 1 when the run stopped short (the safety
monitor or the time limit; the log and plot are still written), 2 on bad input, 130 after Ctrl-C
(the summary, log and plot of what was flown are written; ``cli.flying``).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from smoothflight.atomic import atomic_save, require_folder
from smoothflight.cli.fault_args import add_fault_arguments, faults_from_args
from smoothflight.cli.flying import fly_to_end
from smoothflight.cli.mission_args import add_mission_arguments, load_for_flight
from smoothflight.cli.plan_plot import plot_format
from smoothflight.cli.smoothing_args import (
    DEFAULTS,
    add_render_argument,
    add_smoothing_arguments,
    fsm_config_from_args,
    options_from_args,
)
from smoothflight.cli.values import bounded_float, whole_number
from smoothflight.cli.vehicle_args import add_vehicle_arguments, vehicle_from_args
from smoothflight.errors import MissionError, UnknownNameError, UsageError
from smoothflight.formats.geojson import write_geojson
from smoothflight.sensors import load_sensor_params
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.describe import estimator_text, fault_notes, outcome, touchdown_text, wind_text
from smoothflight.sim.estimator import EstimatorKind, EstimatorSettings
from smoothflight.sim.log import write_log
from smoothflight.sim.loop import Flight, SimSettings, Simulation
from smoothflight.sim.metrics import EFFORT_KEYS, ERROR_KEYS, estimate_metrics, flight_metrics
from smoothflight.sim.plot import write_flight_plot
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import PlanOptions
from smoothflight.trajectory.render import sample_plan

LOG_SUFFIXES = (".csv", ".npz")
ANGLE_KEYS = frozenset({"phi", "theta", "psi"})


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "fly", help="fly a mission on the helicopter model and report the §7 metrics",
        description="Fly MISSION from Off to End on the X-Cell model: FSM and autopilot every 0.02 s, "
        "RK4 plant sub-steps inside, the paper's randomly turning wind. Prints the states visited, "
        "Eq. 7's mean errors E and the control effort.",
    )
    add_mission_arguments(parser)
    add_smoothing_arguments(parser)
    add_render_argument(parser)
    # None means "not given", so --config can tell whether it is combined with --position/--speed.
    parser.set_defaults(position=None, speed=None)
    parser.add_argument(
        "--config", metavar="|".join(CONFIGURATIONS),
        help="a §7.1 configuration, instead of --position and --speed: nn, nr straight lines, sn, sr, ss "
        "Catmull-Rom; speed step (nn, sn), ramp (nr, sr) or Catmull-Rom (ss)",
    )
    parser.add_argument("--wind", default="1.0", metavar="M/S", help="turning wind speed (§7); default 1.0")
    parser.add_argument("--seed", default="0", metavar="N", help="wind seed, an integer >= 0; default 0")
    parser.add_argument(
        "--manual", action="append", default=[], metavar="T0:T1",
        help="the safety pilot has the sticks (m_a = 0) from T0 to T1 s, holding them as they were; "
        "repeatable",
    )
    parser.add_argument(
        "--estimator", default=EstimatorKind.NONE.value, metavar="|".join(k.value for k in EstimatorKind),
        help="what the FSM and autopilot fly on: none, the true state (the paper's tests; default), or ekf, "
        "the Kalman-filter estimate from simulated IMU, GPS, magnetometer, barometer and sonar",
    )
    parser.add_argument(
        "--sensors", metavar="FILE.yaml", help="sensor parameters for --estimator ekf (default: packaged)"
    )
    add_vehicle_arguments(parser)
    add_fault_arguments(parser)
    parser.add_argument("--log", metavar="FILE", help="write the flight log (.csv, or compressed .npz)")
    parser.add_argument(
        "--plot", metavar="FILE.png", help="plot path, altitude, speeds, attitude, inputs, states"
    )
    parser.add_argument(
        "--view", metavar="FILE.html",
        help="write the interactive page of the flight (as smoothflight view draws a log)",
    )
    parser.add_argument(
        "--geojson",
        metavar="FILE",
        help="write the waypoints, the smooth path and the flown path as GeoJSON (needs a home)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    parser.add_argument(
        "--realtime", action="store_true",
        help="pace the loop at wall-clock Ts; report the FSM + autopilot CPU share, missed deadlines (§7.4)",
    )
    parser.set_defaults(func=run)


def plan_options(args: argparse.Namespace) -> PlanOptions:
    """The smoothing flags, or the configuration ``--config`` names (not both)."""
    if args.config is None:
        args.position = args.position or DEFAULTS.position_name
        args.speed = args.speed or DEFAULTS.speed.value
        return options_from_args(args)
    if args.position is not None or args.speed is not None:
        raise UsageError("--config: sets the position and speed modes; give it without --position, --speed")
    try:
        chosen = configuration(args.config)
    except UnknownNameError as error:
        raise UsageError(f"--config: {error}") from None
    args.position = PlanOptions(position=chosen.position).position_name
    args.speed = chosen.speed.value
    return options_from_args(args)


def parse_wind(text: str) -> float:
    return bounded_float(text, "--wind:", 0.0, unit="m/s")


def parse_seed(text: str) -> int:
    return whole_number(text, "--seed", 0)


def parse_manual(texts: list[str]) -> tuple[tuple[float, float], ...]:
    """``T0:T1`` windows in seconds, increasing and not overlapping."""
    windows: list[tuple[float, float]] = []
    for text in texts:
        start, sep, stop = text.partition(":")
        try:
            t0, t1 = float(start), float(stop)
        except ValueError:
            sep = ""
        if not sep:
            raise UsageError(f"--manual: must read T0:T1 in seconds, got {text!r}")
        if not (math.isfinite(t0) and math.isfinite(t1) and 0.0 <= t0 < t1):
            raise UsageError(f"--manual: needs 0 <= T0 < T1, got {text}")
        if windows and t0 < windows[-1][1]:
            raise UsageError(f"--manual: {text} starts before the previous window ends")
        windows.append((t0, t1))
    return tuple(windows)


def parse_estimator(args: argparse.Namespace, sensors_need_ekf: bool = True) -> EstimatorSettings:
    """``--estimator`` and ``--sensors``: with ekf only unless not ``sensors_need_ekf`` (serve's
    sensors are simulated for its telemetry either way)."""
    kinds = [kind.value for kind in EstimatorKind]
    if args.estimator not in kinds:
        raise UsageError(
            f"--estimator: unknown estimator {args.estimator!r} (choose one of {', '.join(kinds)})"
        )
    kind = EstimatorKind(args.estimator)
    if args.sensors is not None and kind is EstimatorKind.NONE and sensors_need_ekf:
        raise UsageError("--sensors: only used with --estimator ekf")
    sensors = load_sensor_params(args.sensors) if args.sensors is not None else None
    return EstimatorSettings(kind, sensors)


def check_output_suffix(option: str, path: str | None, suffixes: tuple[str, ...]) -> None:
    """An output file ``path`` given with ``option`` must end in one of ``suffixes`` (UsageError)."""
    if path is not None and Path(path).suffix.lower() not in suffixes:
        raise UsageError(f"{option}: {path}: the file must end in {' or '.join(suffixes)}")


def run(args: argparse.Namespace) -> int:
    options = plan_options(args)
    check_output_suffix("--log", args.log, LOG_SUFFIXES)
    fmt = plot_format(args.plot) if args.plot else ""
    check_output_suffix("--view", args.view, (".html",))
    for output in (args.log, args.plot, args.geojson, args.view):
        if output:
            require_folder(output)
    settings = SimSettings(
        wind_mps=parse_wind(args.wind),
        seed=parse_seed(args.seed),
        manual=parse_manual(args.manual),
        fsm=fsm_config_from_args(args),
        estimator=parse_estimator(args),
        faults=faults_from_args(args),
    )
    vehicle = vehicle_from_args(args)
    mission = load_for_flight(args)
    if args.geojson and mission.home is None:
        raise MissionError(mission.source, "GeoJSON needs a geodetic home: the mission has none", "home")
    plan = flyable_plan(mission, options)
    simulation = Simulation(
        plan, settings, autopilot=vehicle.autopilot, params=vehicle.params, timed=args.realtime
    )
    flight, interrupted = fly_to_end(simulation, args.realtime)
    if args.geojson:
        flown = np.column_stack([flight.log["x"], flight.log["y"], flight.log["z"]])
        write_geojson(args.geojson, mission, sample_plan(plan).position_ned_m, flown)
    if args.log:
        write_log(flight.log, args.log)
    if args.plot:
        waypoints = np.array([w.position for w in mission.waypoints])
        atomic_save(args.plot, lambda handle: write_flight_plot(flight.log, handle, fmt, waypoints))
    if args.view:
        # plotly is imported only when a page is asked for: it would slow every other flight's start.
        from smoothflight.view.page import mission_marks, write_page
        from smoothflight.view.track import track_from_log

        track = track_from_log(flight.log, f"{mission.name} {flight.log.meta['configuration']}", mission)
        write_page(args.view, [track], mission_marks([track]))
    result = summary(flight)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(summary_text(result))
    if interrupted:
        return 130
    return 0 if flight.completed else 1


def _number(value: float) -> float | None:
    """JSON has no NaN: a figure with no samples is null."""
    return value if math.isfinite(value) else None


def summary(flight: Flight) -> dict:
    """What ``--json`` prints: the outcome and why, states, duration_s, completed, E, effort, the
    touchdown and the run's settings (wind, estimator, faults)."""
    metrics = flight_metrics(flight.log)
    meta = flight.log.meta
    ended = outcome(meta)
    touchdown = meta.get("touchdown")
    result = {
        "mission": meta["mission"],
        "outcome": ended.kind,
        "why": ended.why,
        "configuration": meta["configuration"],
        "variant": meta["variant"],
        "heading": meta["heading"],
        "takeoff": meta["takeoff"],
        "render": meta["render"],
        "seed": meta["seed"],
        "wind_model": meta["wind_model"],
        "wind_mps": meta["wind_mps"],
        "estimator": meta.get("estimator", "none"),
        "faults": [{"kind": n.kind, "start_s": n.start_s, "text": n.text} for n in fault_notes(meta)],
        "states": list(flight.states),
        "duration_s": flight.duration_s,
        "completed": flight.completed,
        "end_reason": flight.end.value,
        "end_detail": flight.detail,
        "touchdown": None if touchdown is None else {
            "sink_mps": touchdown["sink_mps"],
            "ground_speed_mps": touchdown["ground_speed_mps"],
            "hard": bool(flight.hard_touchdown),
        },
        "samples": metrics.samples,
        "E": {key: _number(metrics.E[key]) for key in ERROR_KEYS},
        "position_error_m": _number(metrics.position_error_m),
        "effort": {
            key: {"std": _number(metrics.effort[key][0]), "max": _number(metrics.effort[key][1])}
            for key in EFFORT_KEYS
        },
    }
    if flight.safe_landing:
        result["safe_landing"] = flight.log.meta["safe_landing"]
    estimated = estimate_metrics(flight.log)
    if estimated is not None:
        result["sensor_seed"] = meta["sensor_seed"]
        result["E_hat"] = {key: _number(estimated.E_hat[key]) for key in ERROR_KEYS}
        result["position_error_hat_m"] = _number(estimated.position_error_hat_m)
        result["estimation_error"] = {
            "position_rms_m": _number(estimated.position_rms_m),
            "velocity_rms_m_s": _number(estimated.velocity_rms_m_s),
            "attitude_rms_rad": _number(estimated.attitude_rms_rad),
            "nees_mean": _number(estimated.nees_mean),
        }
    if flight.pacing is not None:
        pacing = flight.pacing
        result["realtime"] = {
            "ticks": pacing.ticks,
            "control_cpu_share": pacing.control_cpu_share,
            "control_us_median": pacing.control_us_median,
            "control_us_max": pacing.control_us_max,
            "missed_deadlines": pacing.missed_deadlines,
            "worst_late_ms": pacing.worst_late_ms,
        }
    return result


def _figure(value: float | None, scale: float = 1.0, digits: int = 3) -> str:
    return "n/a" if value is None else f"{value * scale:.{digits}f}"


def summary_text(result: dict) -> str:
    """The human summary of :func:`summary`'s figures (angles in degrees), led by the outcome and
    why: a safe landing's trip reason comes before any mean error, which may be small."""
    errors = "  ".join(
        f"{key} {_figure(value, math.degrees(1.0) if key in ANGLE_KEYS else 1.0)}"
        for key, value in result["E"].items()
    )
    effort = "  ".join(
        f"{key} σ {_figure(v['std'])} max {_figure(v['max'])}" for key, v in result["effort"].items()
    )
    lines = [
        f"{result['mission']}: {result['outcome']}: {result['why']}",
        f"configuration {result['configuration']}, {wind_text(result)}; {estimator_text(result)}; faults: "
        + ("; ".join(fault["text"] for fault in result["faults"]) or "none"),
        f"{touchdown_text(result)}; {result['duration_s']:.2f} s flown",
        "states: " + " -> ".join(result["states"]),
        f"E over {result['samples']} samples (m, deg, m/s): {errors}",
        f"position error √(E_x² + E_y² + E_z²): {_figure(result['position_error_m'])} m",
        f"effort: {effort}",
    ]
    if "estimation_error" in result:
        err = result["estimation_error"]
        lines.append(
            f"on the EKF estimate: position error of x̂ against the reference "
            f"{_figure(result['position_error_hat_m'])} m; estimation error RMS position "
            f"{_figure(err['position_rms_m'])} m, velocity {_figure(err['velocity_rms_m_s'])} m/s, "
            f"attitude {_figure(err['attitude_rms_rad'], math.degrees(1.0), 2)} deg; "
            f"mean NEES {_figure(err['nees_mean'], digits=1)} (15 states)"
        )
    if "realtime" in result:
        rt = result["realtime"]
        lines.append(
            f"realtime: FSM + autopilot {100.0 * rt['control_cpu_share']:.3f} % CPU, median "
            f"{rt['control_us_median']:.1f} µs per tick (max {rt['control_us_max']:.1f}); "
            f"{rt['missed_deadlines']} missed deadlines of {rt['ticks']} ticks "
            f"(worst {rt['worst_late_ms']:.2f} ms late)"
        )
    return "\n".join(lines)

