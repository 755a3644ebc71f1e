"""Hand-derived local offsets on the WGS-84 ellipsoid: the independent values the mission importers
(QGroundControl .plan, QGC WPL, pymap3d inside) are checked against."""

from __future__ import annotations

import math

A_M = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)
"""WGS-84 semi-major axis and flattening (NIMA TR8350.2)."""

HAND_M = 0.005
"""First-order offsets below are exact to about 1 mm over the fixtures' 100 m legs; 5 mm leaves margin."""


def north_m(lat0_deg: float, h_m: float, dlat_deg: float) -> float:
    """Meridian arc at height h ≈ (M + h)·Δφ, M = a(1−e²)/(1−e² sin²φ)^(3/2)."""
    s = math.sin(math.radians(lat0_deg))
    return (A_M * (1 - E2) / (1 - E2 * s * s) ** 1.5 + h_m) * math.radians(dlat_deg)


def east_m(lat0_deg: float, h_m: float, dlon_deg: float) -> float:
    """Parallel arc at height h ≈ (N + h)·cos φ·Δλ, N = a/√(1−e² sin²φ)."""
    phi = math.radians(lat0_deg)
    return (A_M / math.sqrt(1 - E2 * math.sin(phi) ** 2) + h_m) * math.cos(phi) * math.radians(dlon_deg)
