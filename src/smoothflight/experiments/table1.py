"""The paper's Table 1 (§5): the length of a path through 360 points of a circle of radius 10 m.

For the straight-segment path and the Catmull-Rom spline under each end condition — periodic
(the closed curve, every tangent from its two neighbours), repeated ([x1 x1 x2 …], §7) and
extrapolated (§8's x₋₁) — the length by one 8-point Gauss-Legendre rule per piece (Eq. 3, as the
paper), by adaptive quadrature (``scipy.integrate.quad``, the reference), and against 2πr. Each
row also measures what bounds its length: how far the curve gets outside the circle and whether
it turns one way only (convex). A closed convex curve inside a disc is no longer than the disc's
rim (Cauchy's formula: the perimeter is ∫₀^π of the width, and no width exceeds 2r), so none of
these lengths can exceed 2πr.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad

from smoothflight.trajectory.length import gl_lengths, speed_norm_quartic
from smoothflight.trajectory.plan import CATMULL_ROM_ALPHA, EndTangents
from smoothflight.trajectory.spline import cardinal_coefficients, hermite_coefficients, linear_coefficients

__all__ = [
    "PAPER_GAUSS_LEGENDRE_M",
    "PAPER_PARALLELOGRAM_M",
    "PAPER_REAL_M",
    "Table1Row",
    "circle_points",
    "matching_digits",
    "path_row",
    "periodic_coefficients",
    "table1_rows",
]

RADIUS_M = 10.0
POINTS = 360
PAPER_GAUSS_LEGENDRE_M = 62.8318530735243
PAPER_PARALLELOGRAM_M = 62.8318530622568
PAPER_REAL_M = 62.8318530717959
"""Table 1's three figures, as printed."""

QUAD_RTOL = 2e-14
"""scipy's quad accepts no tighter relative tolerance than 50 machine epsilons."""

SAMPLES_PER_PIECE = 64
"""Where each piece is sampled for its distance from the centre and its turning direction."""


@dataclass(frozen=True)
class Table1Row:
    """One path through the points: its two lengths and what bounds them."""

    path: str
    ends: str
    gauss_legendre_m: float
    """Σ over the pieces of one 8-point rule (Eq. 3, no panels)."""
    quad_m: float
    """Σ over the pieces of scipy's adaptive Gauss-Kronrod, to ``QUAD_RTOL`` relative."""
    outside_m: float
    """Largest |p(u)| − r over the samples: ≤ 0 when the curve stays in the disc."""
    convex: bool
    """p' × p'' ≥ 0 at every sample: the curve turns one way only (corners between pieces too)."""


def circle_points(count: int = POINTS, radius_m: float = RADIUS_M) -> np.ndarray:
    """(count + 1, 3) points r (cos θ_k, sin θ_k, 0), θ_k = 2πk / count for k = 0 … count − 1,
    closed back to the first (``examples/circle-360.yaml``'s points, float for float)."""
    angles = [k * 2.0 * math.pi / count for k in range(count)]
    points = [(radius_m * math.cos(a), radius_m * math.sin(a), 0.0) for a in angles]
    return np.array(points + points[:1])


def periodic_coefficients(points: np.ndarray, alpha: float = CATMULL_ROM_ALPHA) -> np.ndarray:
    """The closed cardinal spline through ``points`` (the last equal to the first): every tangent
    α (x_(i+1) − x_(i−1)) taken round the loop."""
    ring = points[:-1]
    tangents = alpha * (np.roll(ring, -1, axis=0) - np.roll(ring, 1, axis=0))
    return hermite_coefficients(points, np.concatenate([tangents, tangents[:1]]))


def _quad_length(quartic: np.ndarray) -> float:
    q4, q3, q2, q1, q0 = quartic.tolist()
    value, _ = quad(
        lambda u: math.sqrt(max((((q4 * u + q3) * u + q2) * u + q1) * u + q0, 0.0)),
        0.0, 1.0, epsabs=0.0, epsrel=QUAD_RTOL, limit=200,
    )
    return value


def _bounds(coefficients: np.ndarray, radius_m: float) -> tuple[float, bool]:
    u = np.linspace(0.0, 1.0, SAMPLES_PER_PIECE)
    powers = np.stack([u**3, u**2, u, np.ones_like(u)])
    slopes = np.stack([3.0 * u**2, 2.0 * u, np.ones_like(u), np.zeros_like(u)])
    bends = np.stack([6.0 * u, 2.0 * np.ones_like(u), np.zeros_like(u), np.zeros_like(u)])
    p = np.einsum("pk,npd->nkd", powers, coefficients)
    d1 = np.einsum("pk,npd->nkd", slopes, coefficients)
    d2 = np.einsum("pk,npd->nkd", bends, coefficients)
    outside = float(np.max(np.hypot(p[..., 0], p[..., 1])) - radius_m)
    cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
    # Between pieces: the turn from one piece's last tangent to the next one's first.
    exit_t, entry_t = d1[:-1, -1], d1[1:, 0]
    corners = exit_t[:, 0] * entry_t[:, 1] - exit_t[:, 1] * entry_t[:, 0]
    scale = float(np.max(np.abs(cross)))
    return outside, bool(np.all(cross >= -1e-12 * scale) and np.all(corners >= -1e-12 * scale))


def path_row(path: str, ends: str, coefficients: np.ndarray, radius_m: float = RADIUS_M) -> Table1Row:
    """The row of the path with these (n, 4, 3) piece coefficients."""
    quartics = speed_norm_quartic(coefficients)
    quad_m = math.fsum(_quad_length(quartics[:, i]) for i in range(quartics.shape[1]))
    outside, convex = _bounds(coefficients, radius_m)
    return Table1Row(path, ends, math.fsum(gl_lengths(coefficients).tolist()), quad_m, outside, convex)


def table1_rows(count: int = POINTS, radius_m: float = RADIUS_M) -> tuple[Table1Row, ...]:
    """Catmull-Rom under the three end conditions, then the straight-segment path."""
    points = circle_points(count, radius_m)
    return (
        path_row("Catmull-Rom", "periodic", periodic_coefficients(points), radius_m),
        path_row(
            "Catmull-Rom", "repeated",
            cardinal_coefficients(points, CATMULL_ROM_ALPHA, EndTangents.REPEAT), radius_m,
        ),
        path_row(
            "Catmull-Rom", "extrapolated",
            cardinal_coefficients(points, CATMULL_ROM_ALPHA, EndTangents.EXTRAPOLATE), radius_m,
        ),
        path_row("straight segments", "—", linear_coefficients(points), radius_m),
    )


def matching_digits(a: float, b: float) -> int:
    """How many significant decimal digits ``a`` and ``b`` agree to: the largest k ≤ 17 for which
    both round to the same k significant digits (0 when not even the first agrees)."""
    for digits in range(17, 0, -1):
        if f"{a:.{digits - 1}e}" == f"{b:.{digits - 1}e}":
            return digits
    return 0
