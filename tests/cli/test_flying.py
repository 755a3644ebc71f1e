"""``fly`` until its end or Ctrl-C: SIGINT stops between ticks, the flight so far is written and the
exit status is 130; paced, a status line each second."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np

from smoothflight.cli.flying import fly_to_end, status_line
from smoothflight.compile_cache import COMPILE_S, COMPILING
from smoothflight.sim.log import read_log
from smoothflight.sim.loop import EndReason, SimSettings, Simulation, fly
from smoothflight.sim.metrics import flight_metrics
from tests.sim.flights import EXAMPLES, plan_of

HOVER = str(EXAMPLES / "hover.yaml")
SRC = Path(__file__).resolve().parents[2] / "src"


class InterruptedAt(Simulation):
    """A simulation that sends its own process SIGINT after the first tick it steps in Python at
    or after tick ``k``, as Ctrl-C would (the ticks between are flown in compiled runs)."""

    def __init__(self, k, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.at, self.sent_at = k, None

    def step(self):
        going = super().step()
        if self.sent_at is None and self.k >= self.at:
            self.sent_at = self.k
            os.kill(os.getpid(), signal.SIGINT)
        return going


def test_sigint_stops_between_ticks_and_the_flight_so_far_is_the_uninterrupted_ones_start():
    plan = plan_of("hover")
    simulation = InterruptedAt(300, plan, SimSettings(seed=3))
    flight, interrupted = fly_to_end(simulation, realtime=False)
    assert interrupted and flight.end is EndReason.INTERRUPTED and not flight.completed
    whole = fly(plan, SimSettings(seed=3))
    n = len(flight.log)
    assert simulation.sent_at is not None and n == simulation.sent_at < len(whole.log)
    assert flight.log.data.tobytes() == whole.log.data[:n].tobytes()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # the handler is restored


def test_the_status_line_names_the_time_the_state_and_the_error_of_the_rows_flown():
    simulation = Simulation(plan_of("hover"), SimSettings(seed=1))
    for _ in range(1500):
        simulation.step()
    line = status_line(simulation)
    expected = flight_metrics(simulation.finish().log).position_error_m
    assert line.startswith("t   30.00 s  ")
    assert simulation.mode.label in line
    assert f"position error so far {expected:.3f} m" in line


def test_before_the_flight_samples_the_status_has_no_error_yet():
    simulation = Simulation(plan_of("hover"))
    simulation.step()
    assert status_line(simulation).endswith("position error so far n/a (not yet flying)")


def test_paced_a_status_line_comes_every_second(monkeypatch):
    """The pacing's sleep replaced by nothing: the lines are counted per simulated second."""
    monkeypatch.setattr("smoothflight.sim.loop.time.sleep", lambda seconds: None)
    status = io.StringIO()
    flight, interrupted = fly_to_end(Simulation(plan_of("hover"), timed=True), True, status)
    lines = status.getvalue().splitlines()
    assert not interrupted and flight.pacing is not None
    assert len(lines) == int(flight.duration_s + 0.02)
    assert [float(line.split()[1]) for line in lines[:3]] == [1.0, 2.0, 3.0]


def test_ctrl_c_in_fly_writes_the_summary_and_log_of_what_was_flown_and_exits_130(tmp_path):
    log = tmp_path / "flown.csv"
    env = dict(os.environ, PYTHONPATH=str(SRC))
    command = [sys.executable, "-c", "import sys; from smoothflight.cli.main import main; sys.exit(main())",
               "fly", HOVER, "--realtime", "--log", str(log)]
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = process.stderr.readline()
    while first == COMPILING.format(COMPILE_S) + "\n":  # a cold cache's notice comes first
        first = process.stderr.readline()
    assert first.startswith("t    1.00 s")
    process.send_signal(signal.SIGINT)
    out, _ = process.communicate(timeout=120)
    assert process.returncode == 130
    assert "hover: interrupted: interrupted at t = " in out and "realtime: FSM + autopilot" in out
    flown = read_log(log)
    assert flown.meta["end_reason"] == "interrupted"
    assert 0.98 - 1e-9 <= flown["t"][-1] < 30.0  # at least the 50 ticks before the first status line
    assert np.isfinite(flown["x"]).all()
