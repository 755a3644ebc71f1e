"""``serve --speedup N`` keeps the simulated clock at N times the wall clock: a pymavlink station's
view (time_boot_ms against the time each message came in) and the vehicle's own status lines (one
per wall-clock second, with its simulated time) agree with N, and the exit line counts the missed
deadlines.

Tolerance: ±10 % of N. The vehicle needs a few percent of one core at these speedups; on a loaded
two-core machine a tick may start late (it is counted as missed), and the clock catches up, since
no simulated time is skipped. Receive times carry the station's own scheduling delay (tens of ms),
a few percent of a 4 s window at its ends; the slope is fitted over every message in between.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest

from smoothflight.example_missions import example
from tests.link.station import command, heartbeat, mavutil, port_of, serve_process, station

M = mavutil.mavlink
WALL_S = 4.0
TOLERANCE = 0.10
STATUS_TIME = re.compile(r"^t +([0-9.]+) s .* missed deadlines (\d+)$")
EXIT_LINE = re.compile(
    r"stopped \(time\) at t ([0-9.]+) s: (\d+) ticks, (\d+) missed deadlines \(worst ([0-9.]+) ms late\)"
)


@pytest.mark.parametrize("speedup", [1.0, 5.0])
def test_the_simulated_clock_runs_at_speedup_times_the_wall_clock(speedup):
    gcs = station()
    max_time = speedup * WALL_S
    args = [str(example("hover")), "--link", f"udpout:127.0.0.1:{port_of(gcs)}", "--speedup", f"{speedup:g}",
            "--max-time", f"{max_time:g}"]
    samples = []
    with serve_process(args, 60.0, quiet=False) as process:
        heartbeat(gcs)
        assert command(gcs, M.MAV_CMD_MISSION_START, 0, 0).result == M.MAV_RESULT_ACCEPTED  # arms, flies
        while process.poll() is None:
            msg = gcs.recv_match(type="ATTITUDE", blocking=True, timeout=0.5)
            if msg is not None:
                samples.append((time.monotonic(), msg.time_boot_ms * 1e-3))
        err = process.stderr.read()
    assert process.returncode == 0, err
    wall, boot = np.array(samples).T
    keep = boot > boot[0] + 0.25 * speedup  # past the commands' round trips
    slope = np.polyfit(wall[keep], boot[keep], 1)[0]
    assert slope == pytest.approx(speedup, rel=TOLERANCE), f"station: {slope:.3f} simulated s per wall s"
    # The status lines: one a wall-clock second, each with the simulated time.
    lines = [STATUS_TIME.match(line) for line in err.splitlines()]
    status = [(float(m[1]), int(m[2])) for m in lines if m]
    assert len(status) >= WALL_S - 1
    steps = np.diff([t for t, _ in status])
    assert steps.mean() == pytest.approx(speedup, rel=TOLERANCE), f"status lines: {steps}"
    # The exit line: the time asked for, every tick of it flown, the missed deadlines counted.
    end = EXIT_LINE.search(err)
    assert end is not None, err
    assert float(end[1]) == pytest.approx(max_time) and int(end[2]) == round(max_time / 0.02)
    missed, worst_ms = int(end[3]), float(end[4])
    assert missed >= max(n for _, n in status)
    assert (missed == 0) == (worst_ms == 0.0)
    print(f"speedup {speedup:g}: station {slope:.4f}, status lines {steps.mean():.4f} simulated s per wall "
          f"s; {missed} missed deadlines, worst {worst_ms:.2f} ms late")
