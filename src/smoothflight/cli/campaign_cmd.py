"""``smoothflight campaign``: the paper's §7 campaign — scenarios × configurations × wind seeds —
on local processes or a Dask cluster, written as metrics.csv, figures, report.md, report.html
(interactive, or with ``--static`` the PNGs only) and a view page per scenario."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from smoothflight.atomic import require_parent
from smoothflight.cli.smoothing_args import (
    add_ends_argument,
    add_variant_arguments,
    ends_from_args,
    variant_from_args,
)
from smoothflight.cli.vehicle_args import add_vehicle_arguments, vehicle_from_args
from smoothflight.errors import UsageError

if TYPE_CHECKING:
    from smoothflight.experiments.runner import Backend
    from smoothflight.experiments.scenarios import Suite
    from smoothflight.sim.vehicle import Vehicle


def register(sub: argparse._SubParsersAction) -> None:
    from smoothflight.experiments.scenarios import SUITES

    parser = sub.add_parser(
        "campaign",
        help="fly the paper's §7 campaign and write metrics.csv, figures and a report checking each claim",
        description="Fly every scenario of a suite (the example missions of §7.1-7.3) in each configuration "
        "nn, nr, sn, sr, ss and wind seed, in the paper's 1 m/s randomly turning wind. Finished runs are "
        "cached under DIR/cache, so an interrupted campaign resumes.",
    )
    parser.add_argument(
        "--suite",
        choices=tuple(SUITES),
        default="paper",
        help="paper: all 10 scenarios, 5 seeds; quick: line-3, square-10, circle-10, 1 seed",
    )
    parser.add_argument("--seeds", type=int, metavar="N", help="wind seeds 0..N-1 (default: the suite's)")
    parser.add_argument("--out", metavar="DIR", default="campaign", help="output folder (default: campaign)")
    parser.add_argument("--workers", type=int, metavar="N", help="local processes (default: all cores)")
    parser.add_argument(
        "--dask", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS (tcp://host:port)"
    )
    parser.add_argument(
        "--examples", metavar="DIR",
        help="folder of the scenario missions, <scenario>.yaml each (default: the packaged examples)",
    )
    add_ends_argument(parser)
    add_variant_arguments(parser)
    parser.add_argument(
        "--ablation", action="store_true",
        help="fly the suite under the default, each single change toward the paper (--heading paper, "
        "--takeoff in-spline, --render paper) and all three, and write DIR/ablation.md and .html: every "
        "claim's verdict under each, side by side (not with --variant, --heading, --takeoff, --render, "
        "--estimator)",
    )
    parser.add_argument(
        "--estimator",
        choices=("none", "ekf"),
        default="none",
        help="what the FSM and autopilot fly on: none, the true state (§7, default), or ekf, the "
        "Kalman-filter estimate from simulated sensors (give it its own --out: the cache is per run)",
    )
    add_vehicle_arguments(parser, "; a run cached for another vehicle is flown again")
    parser.add_argument(
        "--static", action="store_true",
        help="report.html with the PNG figures only (default: interactive plots, a view page per scenario)",
    )
    parser.set_defaults(func=run)


def require_dask() -> None:
    """``--dask`` needs the ``dask`` extra: ``distributed`` importable, or a one-line UsageError."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise UsageError(
            "--dask: needs dask.distributed, which is not installed; install the extra: "
            "pip install 'smoothflight[dask]'"
        ) from None


def run(args: argparse.Namespace) -> int:
    # Before the imports below, which may compile for half a minute on a first run.
    require_parent(Path(args.out))
    from smoothflight.experiments.campaign import CampaignOptions, run_campaign
    from smoothflight.experiments.runner import DaskCluster, LocalPool, default_workers
    from smoothflight.experiments.scenarios import default_examples_dir, suite_by_name

    if args.dask and args.workers is not None:
        raise UsageError("--workers: not used with --dask (the cluster decides its workers)")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be at least 1, got {args.workers}")
    if args.seeds is not None and args.seeds < 1:
        raise UsageError(f"--seeds: must be at least 1, got {args.seeds}")
    if args.dask:
        require_dask()
    suite = suite_by_name(args.suite)
    variant = variant_from_args(args)
    if args.ablation:
        given = [f"--{n}" for n in ("heading", "takeoff", "render") if getattr(args, n) is not None]
        given += ["--variant"] if args.variant != "smoothflight" else []
        given += ["--estimator"] if args.estimator != "none" else []
        if given:
            raise UsageError(
                f"--ablation: flies every variant on the true state; give it without {', '.join(given)}"
            )
    vehicle = vehicle_from_args(args)
    backend = DaskCluster(args.dask) if args.dask else LocalPool(args.workers or default_workers())
    examples = Path(args.examples) if args.examples else default_examples_dir()
    seeds = args.seeds if args.seeds is not None else suite.seeds
    if args.ablation:
        return run_ablation_command(args, suite, seeds, backend, examples, vehicle)
    options = CampaignOptions(
        suite,
        seeds,
        Path(args.out),
        backend,
        examples,
        ends_from_args(args),
        args.estimator,
        vehicle,
        variant,
        args.static,
    )
    outcome = run_campaign(options)
    counts: dict[str, int] = {}
    for result in outcome.claims:
        counts[result.verdict.value] = counts.get(result.verdict.value, 0) + 1
    verdicts = ", ".join(f"{n} {v}" for v, n in counts.items())
    print(f"{len(outcome.records)} runs in {outcome.wall_s:.1f} s; claims: {verdicts}")
    views = "" if args.static or not (Path(args.out) / "views").is_dir() else f", {Path(args.out) / 'views'}/"
    print(
        f"wrote {Path(args.out) / 'metrics.csv'}, {Path(args.out) / 'report.md'}, "
        f"{Path(args.out) / 'report.html'}{views} and {Path(args.out) / 'figures'}/"
    )
    return 0


def run_ablation_command(
    args: argparse.Namespace, suite: Suite, seeds: int, backend: Backend, examples: Path, vehicle: Vehicle
) -> int:
    """``--ablation``: every variant of ``experiments.ablation.ABLATION``, then the verdict counts."""
    from smoothflight.experiments.ablation import AblationOptions, run_ablation

    options = AblationOptions(suite, seeds, Path(args.out), backend, examples, ends_from_args(args), vehicle)
    outcome = run_ablation(options)
    for slug, results in outcome.claims.items():
        counts: dict[str, int] = {}
        for result in results:
            counts[result.verdict.value] = counts.get(result.verdict.value, 0) + 1
        print(f"{slug}: " + ", ".join(f"{n} {v}" for v, n in counts.items()))
    print(
        f"{outcome.flown} runs flown, {outcome.cached} from the cache, in {outcome.wall_s:.1f} s wall, "
        f"{outcome.cpu_s:.1f} s CPU"
    )
    out = Path(args.out)
    print(f"wrote {out / 'metrics.csv'}, {out / 'ablation.md'} and {out / 'ablation.html'}")
    return 0
