"""A progress bar on stderr with the runs flown per second and the time left, estimated from the
runs flown so far."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TextIO

BAR_WIDTH = 30
PLAIN_INTERVAL_S = 2.0
"""Without a terminal (a log file, a pipe), one line at most this often, plus the last."""


def format_duration(seconds: float) -> str:
    """'42 s', '3 min 05 s', '1 h 02 min'."""
    seconds = max(0.0, seconds)
    if seconds < 60.0:
        return f"{seconds:.0f} s"
    minutes, secs = divmod(round(seconds), 60)
    if minutes < 60:
        return f"{minutes} min {secs:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


class Progress:
    """Counts finished runs; ``cached`` of the ``total`` were found in the cache and take no time.

    The time left is (elapsed / runs flown) × runs still to fly: it already includes the
    parallelism, since it is measured on the wall clock.
    """

    def __init__(
        self, total: int, cached: int, stream: TextIO, clock: Callable[[], float] = time.monotonic,
        label: str = "campaign",
    ) -> None:
        self.label = label
        self.total = total
        self.cached = cached
        self.flown = 0
        self.stream = stream
        self.clock = clock
        self.start = clock()
        self.last_plain = -float("inf")
        self.live = bool(getattr(stream, "isatty", lambda: False)())

    @property
    def done(self) -> int:
        return self.cached + self.flown

    def time_left_s(self) -> float | None:
        """Estimated seconds until every run is done; None before the first run is flown."""
        if self.flown == 0:
            return None
        return (self.clock() - self.start) / self.flown * (self.total - self.done)

    def line(self) -> str:
        filled = round(BAR_WIDTH * self.done / self.total) if self.total else BAR_WIDTH
        left = self.time_left_s()
        estimate = "estimating time left" if left is None else f"~{format_duration(left)} left"
        if self.done == self.total:
            estimate = "done"
        cached = f", {self.cached} cached" if self.cached else ""
        elapsed = self.clock() - self.start
        rate = f"  {self.flown / elapsed:.1f} runs/s" if self.flown and elapsed > 0.0 else ""
        return (
            f"{self.label} [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] {self.done}/{self.total} runs"
            f"{cached}  {format_duration(elapsed)} elapsed{rate}  {estimate}"
        )

    def show(self) -> None:
        final = self.done == self.total
        if self.live:
            self.stream.write("\r" + self.line() + ("\n" if final else ""))
        elif final or self.clock() - self.last_plain >= PLAIN_INTERVAL_S:
            self.last_plain = self.clock()
            self.stream.write(self.line() + "\n")
        self.stream.flush()

    def advance(self) -> None:
        """One more run flown."""
        self.flown += 1
        self.show()
