"""The package is self-contained: its wheel, installed into a fresh virtual environment, runs the
commands and the README's Python quick start from an empty folder (no checkout, no examples/).

The new environment gets the dependencies without downloading: a ``.pth`` file names this
interpreter's site-packages. A path line of a ``.pth`` does not run that folder's own ``.pth``
files, so an editable install of the checkout there stays out; the test checks that
``smoothflight`` is imported from the wheel.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from smoothflight.experiments.scenarios import CONFIG_NAMES, SUITES
from tests.test_readme import README, quick_start_code

ROOT = Path(__file__).resolve().parents[1]


def run(argv: list, cwd: Path, env: dict, timeout: float = 900) -> str:
    result = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, f"{argv}: {result.stderr[-2000:]}"
    return result.stdout


def build_wheel(tmp_path: Path, env: dict) -> Path:
    """The wheel, built from a copy of the sources (the checkout gets no build/ or egg-info)."""
    tree = tmp_path / "tree"
    (tree / "src").mkdir(parents=True)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, tree / name)
    shutil.copytree(ROOT / "src" / "smoothflight", tree / "src" / "smoothflight",
                    ignore=shutil.ignore_patterns("__pycache__"))
    dist = tmp_path / "dist"
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(dist), str(tree)],
        tmp_path, env)
    (wheel,) = dist.glob("smoothflight-*.whl")
    return wheel


def fresh_venv(tmp_path: Path, wheel: Path, env: dict) -> tuple[Path, Path]:
    """(its bin folder, its site-packages) with the wheel installed and this interpreter's
    site-packages on its path."""
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--without-pip", str(venv)], tmp_path, env)
    python = venv / "bin" / "python"
    purelib = "import sysconfig; print(sysconfig.get_path('purelib'))"
    site = Path(run([str(python), "-c", purelib], tmp_path, env).strip())
    install = ["install", "--no-deps", "--no-index", "--quiet", str(wheel)]
    run([sys.executable, "-m", "pip", "--python", str(python), *install], tmp_path, env)
    host = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    (site / "host-site-packages.pth").write_text("".join(f"{path}\n" for path in sorted(host)))
    return venv / "bin", site


def test_the_wheel_in_a_fresh_venv_runs_the_commands_and_the_api_from_an_empty_folder(tmp_path):
    env = {key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "NUMBA_CACHE_DIR")}
    wheel = build_wheel(tmp_path, env)
    bin_dir, site = fresh_venv(tmp_path, wheel, env)
    empty = tmp_path / "empty"
    empty.mkdir()

    # The API first: it compiles the numba code once in the new install, the commands reuse it.
    code = "import smoothflight\nprint(smoothflight.__file__)\n" + quick_start_code(README.read_text())
    imported, completed, error_m, _ = run([str(bin_dir / "python"), "-c", code], empty, env).split()
    assert Path(imported) == site / "smoothflight" / "__init__.py"
    assert completed == "True" and 0.0 < float(error_m) < 0.5

    smoothflight = str(bin_dir / "smoothflight")
    listed = run([smoothflight, "examples"], empty, env).splitlines()
    assert listed[0].startswith("circle-10 ")
    assert listed[-1] == f"files in {site / 'smoothflight' / 'examples'}"
    for command in ("check", "faults", "design"):
        shown = run([smoothflight, command, "--help"], empty, env)
        assert shown.startswith(f"usage: smoothflight {command} ")
    assert "plan_10k_waypoints_ms" in run([smoothflight, "bench", "--only", "trajectory"], empty, env)
    inside = site / "smoothflight" / "data" / "gains.yaml"
    refused = subprocess.run([smoothflight, "design", "--out", str(inside)], cwd=empty, env=env,
                             capture_output=True, text=True, timeout=300)
    assert refused.returncode == 2 and f"{inside}: is inside the installed package" in refused.stderr

    run([smoothflight, "campaign", "--suite", "quick", "--out", "q"], empty, env)
    with (empty / "q" / "metrics.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    quick = SUITES["quick"]
    expected = {(scenario, config) for scenario in quick.scenarios for config in CONFIG_NAMES}
    assert {(r["scenario"], r["config"]) for r in rows} == expected
    assert all(float(r["value"]) == 1.0 for r in rows if r["quantity"] == "completed")
    assert (empty / "q" / "report.md").is_file()
