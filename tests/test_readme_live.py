"""The README's live-vehicle example runs as written and ends where it says: landed at home."""

from __future__ import annotations

import ast
import math
import os
import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_live_vehicle_block_returns_to_launch_and_reports_the_waypoints_reached(tmp_path):
    section = README.read_text(encoding="utf-8").split("\n## Python quick start\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"^```python\n(.*?)^```", section, re.S | re.M)
    code = next(block for block in blocks if "LiveVehicle" in block)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run(
        [sys.executable, "-c", "import smoothflight as sf\n" + code], cwd=tmp_path, capture_output=True,
        text=True, env=env, timeout=600,
    )
    assert result.returncode == 0, result.stderr
    position, reached = result.stdout.rsplit(")", 1)
    x, y, z = ast.literal_eval(position + ")")
    assert math.hypot(x, y) < 0.5 and z == 0.0
    assert ast.literal_eval(reached.strip()) == ["reached WP 1", "reached WP 2"]
