"""What the viewer's figures share: how series are decimated for drawing, the sample in force at a
slider step, the tracks' colours and the figures' height.

The drawn series are decimated to at most ``MAX_DRAWN`` samples per track (every k-th sample and
the last), as float32; a marker at a slider step is the track's own last sample at or before the
step's time, given to the page to ``DISPLAY_DECIMALS`` (mm).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "DISPLAY_DECIMALS",
    "FIGURE_HEIGHT_PX",
    "MAX_DRAWN",
    "TRACK_COLOURS",
    "drawn_rows",
    "f32",
    "step_rows",
]

MAX_DRAWN = 3000
"""Samples drawn per series and track: a 500 s flight at 50 Hz is drawn every 0.18 s."""

DISPLAY_DECIMALS = 3
"""Marker positions are given to the page in mm (and shown so on hover)."""

FIGURE_HEIGHT_PX = 860

TRACK_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")


def drawn_rows(n: int, limit: int = MAX_DRAWN) -> np.ndarray:
    """Indices of the samples drawn of a series of ``n``: every k-th (k = ⌈n / limit⌉) and the last."""
    if n <= limit:
        return np.arange(n)
    rows = np.arange(0, n, math.ceil(n / limit))
    return rows if rows[-1] == n - 1 else np.append(rows, n - 1)


def step_rows(t_s: np.ndarray, step_times_s: np.ndarray) -> np.ndarray:
    """For each step time, the track's last sample at or before it (its first before it starts)."""
    return np.clip(np.searchsorted(t_s, step_times_s, side="right") - 1, 0, len(t_s) - 1)


def f32(values: np.ndarray) -> np.ndarray:
    """Drawn values as float32 (a µm at a km, 30 µs at 500 s): half the page of float64."""
    return np.asarray(values, dtype=np.float32)
