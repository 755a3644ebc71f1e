"""One element p_xi of the set P (§5): cubic polynomials in x, y, z and a speed schedule.

Position: p(u) = a u³ + b u² + c u + d per NED axis, u ∈ [0, 1] the spline parameter.
Speed: p_v(σ) = a σ³ + b σ² + c σ + d with σ = s / l_i the *normalised distance* along the
segment. In the paper's rendering (§6.2) u = l / l_i, so u and σ coincide; the exact arc-length
rendering maps a distance s to the u with s(u) = s, and p_v stays a function of distance.

Callers: the plan's sampling (``trajectory.render``: :func:`u_at_distance`), the FSM's set-up
and rejoin (``fsm.heading``: :func:`point`, :func:`horner_derivative`; ``fsm.rejoin``:
:func:`tangent`, :func:`scheduled_speed`) and the gain scheduler's Hermite blend
(``control.schedule``: :func:`horner`). The FSM's per-tick advance does not call them: it runs
compiled code of its own (``fsm.curve``, ``fsm.segment_tick``). They take and return plain
floats and allocate nothing.
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import NamedTuple

import numpy as np

from smoothflight.mission import V_EPSILON

Cubic = tuple[float, float, float, float]
"""Coefficients (a, b, c, d) of a u³ + b u² + c u + d."""

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)
GL8_NODES: tuple[float, ...] = tuple(float(n) for n in _GL_NODES)
GL8_WEIGHTS: tuple[float, ...] = tuple(float(w) for w in _GL_WEIGHTS)
"""8-point Gauss-Legendre nodes u_k and weights w_k on [-1, 1] (Eq. 3), from numpy."""


class SegmentKind(StrEnum):
    """What a segment is flown as: the FSM picks its state from this."""

    TAKEOFF = "takeoff"
    FLIGHT = "flight"
    LAND = "land"


class Segment(NamedTuple):
    """p_xi = ⟨p_xi, p_yi, p_zi, p_vi⟩ from waypoint ``start`` to ``start + 1`` (0-based).

    An immutable named tuple rather than a frozen dataclass: a plan of 10,000 waypoints builds
    10,000 of these, and a frozen dataclass's ``__init__`` took half of the planning time."""

    kind: SegmentKind
    x: Cubic
    y: Cubic
    z: Cubic
    v: Cubic
    length: float
    """l_i (m): Eq. 3 over all three axes."""
    time: float
    """t_i (s): Eq. 4 with p_v ≥ v_ε; for LAND, as flown: Eq. 4 down to the descent height,
    then Descent (``trajectory.landing``)."""
    start: int
    """Index (0-based) of the waypoint the segment starts at."""
    panels: int = 1
    """Equal sub-intervals of u on which Eq. 3's 8-point rule is applied: chosen by the plan
    builder so that l_i is exact to 1e-12 relative (1 for every gently curved segment)."""
    breaks: tuple[float, ...] = ()
    """Interior u where |p'| vanishes, as where Catmull-Rom through unevenly spaced collinear
    points stops and turns back: |p'| has a kink there, so the rule is applied on each piece
    between breaks (``panels`` equal parts per piece)."""


def horner(c: Cubic, u: float) -> float:
    """a u³ + b u² + c u + d."""
    return ((c[0] * u + c[1]) * u + c[2]) * u + c[3]


def horner_derivative(c: Cubic, u: float) -> float:
    """3a u² + 2b u + c."""
    return (3.0 * c[0] * u + 2.0 * c[1]) * u + c[2]


def point(segment: Segment, u: float) -> tuple[float, float, float]:
    """NED position p_xi(u)."""
    return (horner(segment.x, u), horner(segment.y, u), horner(segment.z, u))


def tangent(segment: Segment, u: float) -> tuple[float, float, float]:
    """dp_xi/du."""
    return (
        horner_derivative(segment.x, u),
        horner_derivative(segment.y, u),
        horner_derivative(segment.z, u),
    )


def speed_norm(segment: Segment, u: float) -> float:
    """|dp_xi/du|, the integrand of Eq. 3 (3-D extension of the paper's 2-D form)."""
    dx = horner_derivative(segment.x, u)
    dy = horner_derivative(segment.y, u)
    dz = horner_derivative(segment.z, u)
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def scheduled_speed(segment: Segment, sigma: float) -> float:
    """p_vi at normalised distance σ, never below v_ε (§5: "always p_vi(u) ≥ v_ε")."""
    value = horner(segment.v, sigma)
    return value if value > V_EPSILON else V_EPSILON


def _panel_rule(segment: Segment, u0: float, u1: float) -> float:
    """8-point Gauss-Legendre on each of ``segment.panels`` equal parts of [u0, u1]."""
    panels = segment.panels
    half = 0.5 * (u1 - u0) / panels
    total = 0.0
    for panel in range(panels):
        mid = u0 + (2 * panel + 1) * half
        for node, weight in zip(GL8_NODES, GL8_WEIGHTS, strict=True):
            total += weight * speed_norm(segment, mid + half * node)
    return half * total


def arc_length(segment: Segment, u0: float, u1: float) -> float:
    """∫_{u0}^{u1} |p'(u)| du by 8-point Gauss-Legendre (Eq. 3), split at ``segment.breaks``
    and applied on ``segment.panels`` equal parts of each piece."""
    total = 0.0
    left = u0
    for cut in segment.breaks:
        if u0 < cut < u1:
            total += _panel_rule(segment, left, cut)
            left = cut
    return total + _panel_rule(segment, left, u1)


def u_at_distance(segment: Segment, s: float, guess: float | None = None) -> float:
    """The u with s(u) = s on [0, 1]: Newton on the Gauss-Legendre length (Guenter & Parent [10]),
    kept inside a shrinking bracket so that it cannot leave [0, 1] or stall where |p'| is small."""
    length = segment.length
    if s <= 0.0:
        return 0.0
    if s >= length:
        return 1.0
    low, high = 0.0, 1.0
    u = s / length if guess is None else min(max(guess, 0.0), 1.0)
    for _ in range(50):
        error = arc_length(segment, 0.0, u) - s
        if abs(error) <= 1e-12 * length:
            return u
        if error > 0.0:
            high = u
        else:
            low = u
        slope = speed_norm(segment, u)
        step = u - error / slope if slope > 0.0 else -1.0
        u = step if low < step < high else 0.5 * (low + high)
    return u
