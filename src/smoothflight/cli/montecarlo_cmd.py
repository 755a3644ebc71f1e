"""``smoothflight montecarlo``: one mission flown N times per configuration, each run with its own
wind and turbulence seed and drawn vehicle or sensor parameters, summarised as runs.csv,
summary.md and summary.html with the command that replays each of the worst runs.

Exit status: 0 when the study is written, 2 on bad input, 130 after Ctrl-C (the finished runs are
in runs.csv; the same command resumes).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from smoothflight.atomic import require_parent
from smoothflight.cli.campaign_cmd import require_dask
from smoothflight.cli.fault_args import parse_gust, parse_turbulence
from smoothflight.cli.mission_args import add_mission_arguments, load_for_flight
from smoothflight.cli.values import bounded_float, positive_int, whole_number
from smoothflight.cli.vehicle_args import add_vehicle_arguments
from smoothflight.errors import SmoothflightError, UsageError
from smoothflight.sim.configurations import CONFIGURATIONS, configuration
from smoothflight.sim.faults import TURBULENCE_LEVELS, Faults

DEFAULT_CONFIG = "sr"


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "montecarlo",
        help="fly a mission many times with drawn winds and parameters and summarise the spread",
        description="Fly MISSION --runs times per configuration, run i with seed SEED0 + i (the turning "
        "wind, turbulence and gusts) and its own draws of the --vary parameters. Writes runs.csv (one row "
        "per run), summary.md and summary.html (completion rate with its confidence interval, percentiles, "
        "CDF and histogram plots, the worst runs with the fly command that replays each). Rerun the same "
        "command to resume an interrupted study.",
    )
    add_mission_arguments(parser)
    parser.add_argument("--runs", required=True, metavar="N", help="runs per configuration, an integer >= 1")
    parser.add_argument(
        "--config", action="append", default=[], metavar="|".join(CONFIGURATIONS),
        help=f"a §7.1 configuration; repeatable, every one flies the same seeds (default {DEFAULT_CONFIG})",
    )
    parser.add_argument("--wind", default="1.0", metavar="M/S", help="turning wind speed (§7); default 1.0")
    parser.add_argument(
        "--turbulence", metavar="|".join(TURBULENCE_LEVELS) + "|w20=M/S[,...]",
        help="Dryden turbulence on top of the wind, as fly's option (give --wind 0 for turbulence alone)",
    )
    parser.add_argument(
        "--gust", action="append", default=[], metavar="speed=M/S,t=S[,...]",
        help="a discrete gust, as fly's option; repeatable",
    )
    parser.add_argument(
        "--vary", action="append", default=[], metavar="PARAM=DIST",
        help="draw PARAM per run: DIST is normal(MEAN,SD), uniform(LO,HI) or lognormal(MU,SIGMA); a "
        "vehicle parameter (mass, inertia_xx, or a field of the vehicle file) flies as value·(1 + draw), "
        "a sensor one (gps.noise, imu.bias, SECTION.FIELD) as value·draw; repeatable",
    )
    parser.add_argument("--seed0", default="0", metavar="S", help="seed of run 0, an integer >= 0; default 0")
    parser.add_argument("--workers", metavar="N", help="local processes (default: all cores)")
    parser.add_argument(
        "--dask", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS (tcp://host:port)"
    )
    parser.add_argument(
        "--out", default="montecarlo", metavar="DIR", help="output folder (default: montecarlo)"
    )
    parser.add_argument(
        "--keep-logs", default="0", metavar="K",
        help="fly the K worst runs again and write their logs to DIR/logs",
    )
    parser.add_argument(
        "--worst", default="5", metavar="K", help="worst runs listed with their replay (default 5)"
    )
    parser.add_argument(
        "--estimator", default="none", metavar="none|ekf",
        help="what the FSM and autopilot fly on: none, the true state (default), or ekf, the estimate",
    )
    parser.add_argument("--sensors", metavar="FILE.yaml", help="sensor parameters for --estimator ekf")
    add_vehicle_arguments(parser)
    parser.set_defaults(func=run)


def _vary(texts: list[str]):
    from smoothflight.experiments.draws import check_items, parse_vary

    try:
        items = tuple(parse_vary(text) for text in texts)
        check_items(items)
    except SmoothflightError as error:
        raise UsageError(f"--vary: {error}") from None
    return items


def _configs(names: list[str]) -> tuple[str, ...]:
    chosen = tuple(names) or (DEFAULT_CONFIG,)
    for name in chosen:
        try:
            configuration(name)
        except SmoothflightError as error:
            raise UsageError(f"--config: {error}") from None
    if len(set(chosen)) != len(chosen):
        raise UsageError("--config: each configuration once")
    return chosen


def run(args: argparse.Namespace) -> int:
    # Before the imports below, which may compile for half a minute on a first run.
    require_parent(Path(args.out))
    from smoothflight.experiments.montecarlo import MonteCarloOptions, run_montecarlo
    from smoothflight.experiments.runner import DaskCluster, LocalPool, default_workers
    from smoothflight.experiments.summary import completion_interval

    runs = whole_number(args.runs, "--runs", 1)
    seed0 = whole_number(args.seed0, "--seed0", 0)
    keep = whole_number(args.keep_logs, "--keep-logs", 0)
    worst = whole_number(args.worst, "--worst", 0)
    wind = bounded_float(args.wind, "--wind:", 0.0, unit="m/s")
    configs = _configs(args.config)
    if args.estimator not in ("none", "ekf"):
        raise UsageError(f"--estimator: unknown estimator {args.estimator!r} (choose one of none, ekf)")
    if args.sensors is not None and args.estimator != "ekf":
        raise UsageError("--sensors: only used with --estimator ekf")
    items = _vary(args.vary)
    sensor_items = [item.text for item in items if item.sensor]
    if sensor_items and args.estimator != "ekf":
        raise UsageError(f"--vary: {sensor_items[0]}: a sensor parameter needs --estimator ekf")
    if args.dask and args.workers is not None:
        raise UsageError("--workers: not used with --dask (the cluster decides its workers)")
    workers = positive_int(args.workers, "--workers") if args.workers is not None else default_workers()
    if args.dask:
        require_dask()
    faults = Faults(
        gusts=tuple(parse_gust(text) for text in args.gust),
        turbulence=parse_turbulence(args.turbulence) if args.turbulence is not None else None,
    )
    flags: list[str] = []
    if args.turbulence is not None:
        flags += ["--turbulence", args.turbulence]
    for text in args.gust:
        flags += ["--gust", text]
    mission = load_for_flight(args)
    options = MonteCarloOptions(
        mission, args.mission, runs, Path(args.out),
        DaskCluster(args.dask) if args.dask else LocalPool(workers),
        configs, wind, faults, tuple(flags), items, seed0, args.estimator,
        args.params, args.gains, args.sensors, keep, worst,
    )
    runs_path = Path(args.out) / "runs.csv"
    try:
        outcome = run_montecarlo(options, sys.stderr)
    except KeyboardInterrupt:
        print(
            f"smoothflight montecarlo: interrupted; the finished runs are in {runs_path}, "
            "the same command resumes", file=sys.stderr,
        )
        return 130
    print(
        f"{len(outcome.results)} runs ({outcome.flown} flown, {outcome.resumed} from {runs_path}) "
        f"in {outcome.wall_s:.1f} s"
    )
    for config in configs:
        group = [r for r in outcome.results if r.config == config]
        done = sum(r.completed for r in group)
        low, high = completion_interval(done, len(group))
        print(
            f"{config}: {done}/{len(group)} completed ({100.0 * done / len(group):.1f} %, 95 % interval "
            f"{100.0 * low:.1f}-{100.0 * high:.1f} %)"
        )
    if outcome.worst:
        result = outcome.worst[0]
        replay = outcome.replay[(result.run, result.config)]
        print(
            f"worst: run {result.run} ({result.config}, seed {result.seed}): {result.outcome}, "
            f"max deviation {result.figures['max_deviation_m']:.3f} m; replay:\n  {replay}"
        )
    out = Path(args.out)
    print(f"wrote {runs_path}, {out / 'summary.md'}, {out / 'summary.html'} and {out / 'figures'}/")
    return 0
