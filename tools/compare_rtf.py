"""``closed_loop_rtf_cpu`` (``smoothflight bench``'s closed-loop figure) of two source trees, side by side.

    python tools/compare_rtf.py BASE_TREE [NEW_TREE] [--runs 4]

Each run is a fresh process measuring ``smoothflight.bench.sim``; the trees alternate (base, new,
base, new, …) so that the machine's load falls on both alike. Prints every run and the medians.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

MEASURE = "from smoothflight.bench.sim import measure; print(measure()['closed_loop_rtf_cpu'])"


def rtf_cpu(tree: Path) -> float:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    command = [sys.executable, "-c", MEASURE]
    done = subprocess.run(command, env=env, check=True, capture_output=True, text=True)
    return float(done.stdout.split()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=Path)
    parser.add_argument("new", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    parser.add_argument("--runs", type=int, default=4)
    args = parser.parse_args()
    trees = {"base": args.base.resolve(), "new": args.new.resolve()}
    for tree in trees.values():
        rtf_cpu(tree)  # numba's cache built before the timed runs
    figures: dict[str, list[float]] = {name: [] for name in trees}
    for run in range(args.runs):
        for name, tree in trees.items():
            figures[name].append(rtf_cpu(tree))
            print(f"run {run + 1} {name}: {figures[name][-1]:.0f}x", flush=True)
    base, new = (statistics.median(figures[name]) for name in trees)
    print(f"median closed_loop_rtf_cpu: base {base:.0f}x, new {new:.0f}x, new/base {new / base:.3f}")


if __name__ == "__main__":
    main()
