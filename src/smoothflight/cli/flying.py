"""``smoothflight fly``'s run of the closed loop: to its end, or until Ctrl-C.

Ctrl-C (SIGINT) stops the loop between two ticks: the flight so far is finished as
``EndReason.INTERRUPTED`` and ``fly`` writes its summary, log and plot, then exits 130. Paced at
wall-clock T_s (``--realtime``), one status line a second goes to stderr: the simulated time,
the FSM state and the position error so far (√(E_x² + E_y² + E_z²) over the flight samples, Eq. 7).
"""

from __future__ import annotations

import math
import signal
import sys
from typing import TextIO

from smoothflight.sim.loop import Flight, Pacer, Simulation
from smoothflight.sim.metrics import flight_metrics

STATUS_PERIOD_S = 1.0
"""Wall-clock (and, paced, simulated) time between two status lines."""


def status_line(simulation: Simulation) -> str:
    """t, the FSM state and the position error so far."""
    error = flight_metrics(simulation.log_so_far()).position_error_m
    figure = f"{error:.3f} m" if math.isfinite(error) else "n/a (not yet flying)"
    return f"t {simulation.time_s:7.2f} s  {simulation.mode.label:<12}  position error so far {figure}"


def fly_to_end(simulation: Simulation, realtime: bool, status: TextIO = sys.stderr) -> tuple[Flight, bool]:
    """Step ``simulation`` to its end, paced with status lines when ``realtime``, unless SIGINT
    comes first; returns the flight and whether it was interrupted."""
    interrupted = False

    def interrupt(signum: int, frame: object) -> None:
        nonlocal interrupted
        interrupted = True

    previous = signal.signal(signal.SIGINT, interrupt)
    try:
        if not realtime:
            simulation.run(lambda: interrupted)
            return simulation.finish(), interrupted
        pacer = Pacer(simulation)
        every = max(1, round(STATUS_PERIOD_S / simulation.ts))
        while not interrupted and pacer.step():
            if simulation.k % every == 0:
                print(status_line(simulation), file=status, flush=True)
        return simulation.finish(pacer.pacing()), interrupted
    finally:
        signal.signal(signal.SIGINT, previous)
