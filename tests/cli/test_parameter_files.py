"""Bad parameter files given on the command line (``trim --params``, ``fly --sensors``): one line
naming the file, the item and the rule, exit code 2, no traceback, no output file."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HOVER = str(Path(__file__).resolve().parents[2] / "examples" / "hover.yaml")

BAD = {
    "latin1.yaml": (
        b"mass_full_kg:\n  value: 8.2\n  source: Gavrilets \xe9\n", "not UTF-8 text (byte 47: 0xe9)"
    ),
    "duplicate.yaml": (
        b"imu:\n  rate_hz: 100\nimu:\n  rate_hz: 50\n", "line 3: not valid YAML: duplicate key 'imu'"
    ),
    "nul.yaml": (b"imu:\x00\n", "contains NUL bytes: not a text parameter file"),
}


@pytest.mark.parametrize("name", sorted(BAD))
@pytest.mark.parametrize("command", ["trim", "fly"])
def test_a_bad_parameter_file_is_one_line_and_exit_code_2(tmp_path, name, command):
    content, rule = BAD[name]
    path = tmp_path / name
    path.write_bytes(content)
    log = tmp_path / "flight.csv"
    argv = (
        ["trim", "--params", str(path)]
        if command == "trim"
        else ["fly", HOVER, "--estimator", "ekf", "--sensors", str(path), "--log", str(log)]
    )
    result = subprocess.run(
        [sys.executable, "-m", "smoothflight.cli.main", *argv], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr
    assert str(path) in lines[0] and rule in lines[0]
    assert not log.exists()
