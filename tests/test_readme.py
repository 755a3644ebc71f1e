"""The README's Python quick start runs as written: its first ```python block under
``## Python quick start`` is executed in a fresh interpreter from an empty folder."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def quick_start_code(text: str) -> str:
    """The first ```python block after the ``## Python quick start`` heading (before the next ``## ``)."""
    section = text.split("\n## Python quick start\n", 1)[1].split("\n## ", 1)[0]
    match = re.search(r"^```python\n(.*?)^```", section, re.S | re.M)
    assert match, "no ```python block under ## Python quick start"
    return match.group(1)


def test_the_quick_start_block_is_found_where_the_heading_says():
    text = "x\n## Python quick start\ntext\n```python\nA = 1\n```\n```python\nB\n```\n## Next\n"
    code = quick_start_code(text)
    assert code == "A = 1\n"


def test_the_readme_python_quick_start_runs_and_prints_a_completed_flight(tmp_path):
    code = quick_start_code(README.read_text(encoding="utf-8"))
    src = str(Path(__file__).resolve().parents[1] / "src")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env, timeout=600
    )
    assert result.returncode == 0, result.stderr
    words = result.stdout.split()
    # print(flight.completed, position error (m), E_psi (rad)): a completed flight, errors small and finite.
    assert words[0] == "True"
    assert 0.0 < float(words[1]) < 0.5 and 0.0 <= float(words[2]) < 0.1
    assert list(tmp_path.iterdir()) == []
