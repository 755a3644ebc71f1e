"""The entry point's handling of what is not a project error."""

from __future__ import annotations

import subprocess
import sys

from smoothflight.example_missions import example


def test_a_reader_that_closes_the_pipe_early_gets_no_traceback():
    # `smoothflight plan circle-360.yaml --json | head -1`: ≈ 260 kB, more than a pipe holds, so
    # the writer meets the closed pipe whatever the scheduling.
    command = [sys.executable, "-m", "smoothflight", "plan", str(example("circle-360")), "--json"]
    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE) as process:
        assert process.stdout is not None and process.stderr is not None
        process.stdout.readline()
        process.stdout.close()
        err = process.stderr.read().decode()
        assert process.wait(timeout=60) == 1
    assert "Traceback" not in err and "BrokenPipeError" not in err
