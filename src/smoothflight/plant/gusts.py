"""Discrete gusts (NED, m/s), sampled once per control tick, to add to a wind series.

Two shapes, both from a start time t₀, rising to the peak speed V_m, holding it, and (when the
hold is finite) falling back the way they rose:

- ``STEP``: V_m at once.
- ``ONE_MINUS_COS``: MIL-F-8785C §3.7.4's discrete gust, v = V_m/2 (1 − cos(π x/d_m)) over the
  gust length d_m, V_m beyond it. The vehicle here hovers or flies slowly, so the shape is given in
  time: x/d_m = τ/t_m with the rise time t_m = d_m/V (``rise_s``), τ = t − t₀.

A gust comes *from* an azimuth (clockwise from north, as a weather report gives it) and an
elevation (positive from above): one from the north blows south, one from above blows down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from smoothflight.plant.errors import PlantError

MAX_GUST_SPEED_MPS = 5.0
"""The strongest discrete gust accepted (the fault table flies gusts up to 5 m/s)."""


class GustShape(StrEnum):
    STEP = "step"
    ONE_MINUS_COS = "cos"
    """MIL-F-8785C's 1 − cos shape."""


@dataclass(frozen=True)
class Gust:
    """One discrete gust: from ``from_azimuth_rad`` (and ``from_elevation_rad``), peak ``speed_mps``."""

    start_s: float
    speed_mps: float
    from_azimuth_rad: float = 0.0
    from_elevation_rad: float = 0.0
    shape: GustShape = GustShape.ONE_MINUS_COS
    rise_s: float = 1.0
    """t_m = d_m/V of the 1 − cos shape (the step ignores it)."""
    hold_s: float = math.inf
    """How long V_m is held before the gust falls back (inf: it stays)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "shape", GustShape(self.shape))
        checks = (
            ("start_s", math.isfinite(self.start_s) and self.start_s >= 0.0, "must be finite and >= 0 s"),
            ("speed_mps", math.isfinite(self.speed_mps) and 0.0 <= self.speed_mps <= MAX_GUST_SPEED_MPS,
             f"must lie in [0, {MAX_GUST_SPEED_MPS:g}] m/s"),
            ("from_azimuth_rad", math.isfinite(self.from_azimuth_rad), "must be finite"),
            ("from_elevation_rad", math.isfinite(self.from_elevation_rad)
             and abs(self.from_elevation_rad) <= 0.5 * math.pi, "must lie in [-90, 90] deg"),
            ("rise_s", math.isfinite(self.rise_s) and self.rise_s > 0.0, "must be finite and > 0 s"),
            ("hold_s", not math.isnan(self.hold_s) and self.hold_s >= 0.0, "must be >= 0 s (inf: held)"),
        )
        for item, ok, rule in checks:
            if not ok:
                raise PlantError("gust", rule, item)

    @property
    def blows_ned(self) -> tuple[float, float, float]:
        """Unit NED vector the gust blows along (opposite to where it comes from)."""
        az, el = self.from_azimuth_rad, self.from_elevation_rad
        return (-math.cos(el) * math.cos(az), -math.cos(el) * math.sin(az), math.sin(el))


def gust_profile(gust: Gust, t_s: np.ndarray) -> np.ndarray:
    """The gust's speed at times ``t_s`` (m/s, along ``blows_ned``)."""
    tau = np.asarray(t_s, dtype=np.float64) - gust.start_s
    if gust.shape is GustShape.STEP:
        rising = np.where(tau >= 0.0, 1.0, 0.0)
        falling = np.where(tau >= gust.hold_s, 0.0, 1.0)
    else:
        t_m = gust.rise_s
        rising = 0.5 * (1.0 - np.cos(math.pi * np.clip(tau / t_m, 0.0, 1.0)))
        # Mirrored fall: the shape of the rise run backwards from t₀ + t_m + hold.
        after = np.clip((tau - t_m - gust.hold_s) / t_m, 0.0, 1.0) if math.isfinite(gust.hold_s) else 0.0
        falling = 0.5 * (1.0 + np.cos(math.pi * after))
    return gust.speed_mps * rising * falling


def gust_series(gusts: tuple[Gust, ...], n: int, dt_s: float) -> np.ndarray:
    """The sum of ``gusts`` at t_k = k dt (k < n), an (n, 3) NED array held over each tick."""
    t = np.arange(n) * dt_s
    total = np.zeros((n, 3))
    for gust in gusts:
        total += np.outer(gust_profile(gust, t), gust.blows_ned)
    return total
