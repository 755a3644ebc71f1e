"""The progress bar's counts and its time-left estimate, on a fake clock."""

from __future__ import annotations

import io

from smoothflight.experiments.progress import Progress, format_duration


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_time_left_is_the_flown_rate_times_the_runs_left():
    clock, stream = Clock(), io.StringIO()
    progress = Progress(total=10, cached=2, stream=stream, clock=clock)
    assert progress.time_left_s() is None
    clock.now += 4.0
    progress.advance()
    clock.now += 4.0
    progress.advance()
    # 2 flown in 8 s, 6 to fly: 24 s; the 2 cached ones took no time.
    assert progress.time_left_s() == 24.0
    assert progress.done == 4


def test_plain_stream_lines_are_throttled_and_the_last_says_done():
    clock, stream = Clock(), io.StringIO()
    progress = Progress(total=3, cached=0, stream=stream, clock=clock)
    progress.show()
    clock.now += 0.5
    progress.advance()  # within 2 s of the last line: not written
    clock.now += 3.0
    progress.advance()
    progress.advance()
    lines = stream.getvalue().splitlines()
    assert len(lines) == 3
    assert "0/3 runs" in lines[0] and "estimating time left" in lines[0]
    assert "2/3 runs" in lines[1] and "~2 s left" in lines[1]  # 3.5 s for 2 runs, 1 to go: 1.75 s
    assert "3/3 runs" in lines[2] and lines[2].endswith("done")
    assert "[" + "#" * 30 + "]" in lines[2]


def test_terminal_rewrites_one_line():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Tty()
    progress = Progress(total=2, cached=1, stream=stream, clock=Clock())
    progress.show()
    progress.advance()
    text = stream.getvalue()
    assert text.count("\r") == 2 and text.endswith("done\n") and "1 cached" in text


def test_durations():
    assert format_duration(42.4) == "42 s"
    assert format_duration(185) == "3 min 05 s"
    assert format_duration(3720) == "1 h 02 min"


def test_rate_is_runs_flown_per_wall_second_and_the_label_leads():
    clock, stream = Clock(), io.StringIO()
    progress = Progress(total=10, cached=4, stream=stream, clock=clock, label="montecarlo")
    clock.now += 2.0
    progress.advance()
    clock.now += 2.0
    progress.advance()
    line = progress.line()
    # 2 runs flown in 4 s (the 4 cached ones are not counted as flown).
    assert line.startswith("montecarlo [") and "0.5 runs/s" in line
