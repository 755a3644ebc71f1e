"""Rendering a plan at given distances along it, vectorised (for plots, GeoJSON, bench, tests).

Two maps from the distance s along segment i to its parameter u:
- ARC_LENGTH: the u with s(u) = s, by Newton on the Gauss-Legendre length (Guenter & Parent
  [10]), what :func:`segment.u_at_distance` does per tick for the FSM; a point moving at p_v
  then moves at exactly p_v along the curve;
- PAPER: §6.2's u = l / l_i, exact only where |p'(u)| is constant.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.length import NODES, panel_nodes, quartic_sqrt, speed_norm_quartic
from smoothflight.trajectory.plan import Plan
from smoothflight.trajectory.segment import GL8_NODES, GL8_WEIGHTS, Segment, SegmentKind, u_at_distance

TABLE_INTERVALS = 16
"""Intervals of u per segment in the s(u) table that brackets Newton's root."""

NEWTON_TOLERANCE = 1e-12
"""Newton stops when |s(u) − s| ≤ this × l_i (as :func:`segment.u_at_distance`)."""

NEWTON_ITERATIONS = 50

RENDER_BLOCK = 16_384
"""Samples rendered at once. Each temporary (128 kB) then stays in the core's cache, and the few
MB a block needs are reused from the heap by the next block and the next call, where 100,000
samples at once made the allocator hand them back to the OS and fault them in again (5,000
page faults per call)."""


class RenderMode(StrEnum):
    """How a distance along a segment becomes its parameter u."""

    ARC_LENGTH = "arc-length"
    PAPER = "paper"


@dataclass(frozen=True)
class PlanArrays:
    """A plan's segments as arrays, prepared once per plan: positions (3, 4, n) (per NED axis,
    the a, b, c, d rows), speeds (4, n), l_i, where each starts along the plan, the (5, n)
    quartics |p'(u)|² and the s(u) table.

    The segment index comes last so that a render gathers every coefficient as one contiguous
    row of its samples, and each Horner pass runs over plain 1-D arrays."""

    positions: np.ndarray
    speeds: np.ndarray
    lengths: np.ndarray
    starts: np.ndarray
    quartics: np.ndarray
    table_distance: np.ndarray
    """s(u) at u = k / TABLE_INTERVALS per segment, (n, TABLE_INTERVALS + 1)."""
    table_inverse: np.ndarray
    """(6, n · TABLE_INTERVALS): per table interval, 1 / its width in s and the coefficients
    (c1 … c5) of the quintic τ ↦ fraction of the interval in u (:func:`_inverse_quintics`)."""
    scalar: np.ndarray
    """Segments the table cannot resolve — ``breaks`` (|p'| vanishes inside) or more panels than
    TABLE_INTERVALS — whose samples go to the FSM's scalar :func:`u_at_distance`."""
    segments: tuple[Segment, ...]


@dataclass(frozen=True)
class PathSamples:
    """Points along a plan: distance from its start, segment, u, NED position, scheduled p_v."""

    distance_m: np.ndarray
    segment: np.ndarray
    u: np.ndarray
    position_ned_m: np.ndarray
    speed_mps: np.ndarray


def plan_arrays(plan: Plan) -> PlanArrays:
    """Stack the coefficients of every segment of ``plan``."""
    segments = plan.segments
    # Flat rows convert much faster than nested tuples.
    table = np.array([s.x + s.y + s.z + s.v + (s.length,) for s in segments], dtype=float)
    positions = np.ascontiguousarray(table[:, :12].T).reshape(3, 4, -1)
    cubics = positions.transpose(2, 1, 0)
    speeds = np.ascontiguousarray(table[:, 12:16].T)
    lengths = table[:, 16]
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    quartics = speed_norm_quartic(cubics)
    distance, inverse = _table(quartics)
    scalar = np.array([bool(s.breaks) or s.panels > TABLE_INTERVALS for s in segments])
    return PlanArrays(positions, speeds, lengths, starts, quartics, distance, inverse, scalar, segments)


def _table(quartics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """s(u) at u = k / TABLE_INTERVALS, k = 0 … TABLE_INTERVALS, each interval integrated by
    Eq. 3's 8-point rule, and :attr:`PlanArrays.table_inverse`."""
    nodes, weights = panel_nodes(TABLE_INTERVALS)
    norms = quartic_sqrt(quartics[:, None, :], nodes[:, None]) * weights[:, None]
    pieces = norms.reshape(TABLE_INTERVALS, NODES.size, -1).sum(axis=1)
    distance = np.concatenate([np.zeros((1, pieces.shape[1])), np.cumsum(pieces, axis=0)])
    knots = np.linspace(0.0, 1.0, TABLE_INTERVALS + 1)[:, None]
    q = quartics[:, None, :]
    norm = quartic_sqrt(q, knots)
    dq = ((4.0 * q[0] * knots + 3.0 * q[1]) * knots + 2.0 * q[2]) * knots + q[3]
    return np.ascontiguousarray(distance.T), _inverse_quintics(distance, norm, dq)


def _inverse_quintics(distance: np.ndarray, norm: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """:attr:`PlanArrays.table_inverse` from the (TABLE_INTERVALS + 1, n) s(u) table and
    ``norm`` = |p'| = √Q and ``dq`` = Q' at its knots.

    Within an interval of width W in s, τ = (s − s_k) / W, the fraction f of the interval in u is
    the quintic Hermite of the inverse map with its exact end slopes and curvatures: with
    N = TABLE_INTERVALS, f' = N W / √Q (du/ds = Q^(-1/2)) and f'' = −(N/2) W² Q' / Q²
    (d²u/ds² = −Q' / (2 Q²)). A sixth-order start, from which one Newton step nearly always
    reaches NEWTON_TOLERANCE; linear (f = τ) where |p'| nearly vanishes at a knot."""
    width = np.diff(distance, axis=0)
    safe_width = np.where(width > 0.0, width, 1.0)
    unit = safe_width * TABLE_INTERVALS
    steep = (norm[:-1] < 1e-3 * unit) | (norm[1:] < 1e-3 * unit)
    with np.errstate(divide="ignore", invalid="ignore"):
        m0, m1 = (np.where(steep, 1.0, unit / n) for n in (norm[:-1], norm[1:]))
        n0, n1 = (
            np.where(steep, 0.0, -0.5 * unit * safe_width * d / (n * n * n * n))
            for n, d in ((norm[:-1], dq[:-1]), (norm[1:], dq[1:]))
        )
    # f = c1 τ + … + c5 τ⁵ with c1 = f'(0), c2 = f''(0) / 2; c3 … c5 meet f, f', f'' at τ = 1.
    c2 = 0.5 * n0
    rest = 1.0 - m0 - c2
    slope_rest = m1 - m0 - n0
    curvature_rest = n1 - n0
    return np.stack(
        [
            1.0 / safe_width,
            m0,
            c2,
            10.0 * rest - 4.0 * slope_rest + 0.5 * curvature_rest,
            -15.0 * rest + 7.0 * slope_rest - curvature_rest,
            6.0 * rest - 3.0 * slope_rest + 0.5 * curvature_rest,
        ]
    ).transpose(0, 2, 1).reshape(6, -1)


def _interval(distance: np.ndarray, segment: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index k of the table interval holding s (the last knot at or below it, at most
    TABLE_INTERVALS − 1) and s(u_k): a binary search of every sample's row of the
    (n, TABLE_INTERVALS + 1) table ``distance`` in lockstep."""
    flat = distance.ravel()
    base = segment * (TABLE_INTERVALS + 1)
    k = np.zeros_like(segment)
    step = TABLE_INTERVALS // 2
    while step:
        k += step * (np.take(flat, base + k + step) <= s)
        step //= 2
    return k, np.take(flat, base + k)


def _inverse_fraction(inverse: np.ndarray, s: np.ndarray, s0: np.ndarray) -> np.ndarray:
    """Fraction in u ∈ [0, 1] of a table interval at distance s (the interval's gathered
    :attr:`PlanArrays.table_inverse` columns, starting at s0)."""
    scale, *coefficients = inverse
    tau = (s - s0) * scale
    np.clip(tau, 0.0, 1.0, out=tau)
    fraction = coefficients[-1] * tau
    for coefficient in reversed(coefficients[:-1]):
        fraction += coefficient
        fraction *= tau
    return np.clip(fraction, 0.0, 1.0, out=fraction)


def _length_between(quartics: np.ndarray, u0: np.ndarray, u1: np.ndarray) -> np.ndarray:
    """∫_{u0}^{u1} |p'| by one 8-point rule (Eq. 3): exact to rounding within one table interval.

    One node at a time: each pass runs over 1-D rows of the block, with no (m, 8) temporaries."""
    half = 0.5 * (u1 - u0)
    mid = 0.5 * (u1 + u0)
    total = np.zeros_like(half)
    for node, weight in zip(GL8_NODES, GL8_WEIGHTS, strict=True):
        norm = quartic_sqrt(quartics, mid + half * node)
        norm *= weight
        total += norm
    return half * total


def _next_error(quartics: np.ndarray, u: np.ndarray, norm: np.ndarray, error: np.ndarray) -> np.ndarray:
    """Newton's predicted error after a step from ``error``: f''/(2 f'²) e², f' = √Q = ``norm``,
    f'' = Q'/(2√Q)."""
    q = quartics
    dq = ((4.0 * q[0] * u + 3.0 * q[1]) * u + 2.0 * q[2]) * u + q[3]
    return np.abs(dq) * (error * error) / (4.0 * norm * norm * norm)


def _newton_step(
    quartics: np.ndarray, origin: np.ndarray, s_origin: np.ndarray, s: np.ndarray,
    tolerance: np.ndarray, u: np.ndarray, low: np.ndarray, high: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One bracketed Newton step on s(u) = s_origin + ∫_origin^u |p'| (Guenter & Parent [10]):
    the new u, bracket, and which samples are done (met, or predicted for this step)."""
    error = s_origin + _length_between(quartics, origin, u) - s
    converged = np.abs(error) <= tolerance
    low = np.where(error < 0.0, u, low)
    high = np.where(error > 0.0, u, high)
    norm = quartic_sqrt(quartics, u)
    with np.errstate(divide="ignore", invalid="ignore"):
        step = u - error / norm
        predicted = _next_error(quartics, u, norm, error) <= 0.01 * tolerance
    inside = (step > low) & (step < high)
    new = np.where(converged, u, np.where(inside, step, 0.5 * (low + high)))
    return new, low, high, converged | (inside & predicted)


def u_at_distances(arrays: PlanArrays, segment: np.ndarray, s: np.ndarray) -> np.ndarray:
    """u with s(u) = s for every (segment, s) pair, ``s`` the distance within the segment
    (clipped to [0, l_i]): Newton on the Gauss-Legendre length (Guenter & Parent [10]).

    A table of s(u) on TABLE_INTERVALS intervals brackets each root and gives a sixth-order
    starting point (:func:`_inverse_quintics`); Newton integrates only from the bracket's left
    end, bisects whenever a step would leave the bracket (|p'| near 0), and stops once
    |s(u) − s| ≤ NEWTON_TOLERANCE l_i is met or predicted (with a 100× margin) for the step just
    taken."""
    lengths = np.take(arrays.lengths, segment)
    s = np.clip(s, 0.0, lengths)
    k, s_origin = _interval(arrays.table_distance, segment, s)
    inverse = np.take(arrays.table_inverse, segment * TABLE_INTERVALS + k, axis=1)
    origin = k / TABLE_INTERVALS
    low, high = origin, origin + 1.0 / TABLE_INTERVALS
    u = origin + _inverse_fraction(inverse, s, s_origin) / TABLE_INTERVALS
    quartics = np.take(arrays.quartics, segment, axis=1)
    tolerance = NEWTON_TOLERANCE * lengths
    # The first step runs on whole arrays (most samples finish there); later ones on the rest.
    u, low, high, done = _newton_step(quartics, origin, s_origin, s, tolerance, u, low, high)
    active = np.flatnonzero(~done & (s > 0.0) & (s < lengths))
    for _ in range(NEWTON_ITERATIONS - 1):
        if active.size == 0:
            break
        u[active], low[active], high[active], done = _newton_step(
            quartics[:, active], origin[active], s_origin[active], s[active], tolerance[active],
            u[active], low[active], high[active],
        )
        active = active[~done]
    u[s <= 0.0] = 0.0
    u[s >= lengths] = 1.0
    for index in np.flatnonzero(np.take(arrays.scalar, segment)):
        u[index] = u_at_distance(arrays.segments[segment[index]], float(s[index]))
    return u


def locate(arrays: PlanArrays, distance: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The segment, and the distance within it, of each distance along the whole plan."""
    last = arrays.lengths.size - 1
    segment = np.clip(np.searchsorted(arrays.starts, distance, side="right") - 1, 0, last)
    return segment, np.minimum(distance - np.take(arrays.starts, segment), np.take(arrays.lengths, segment))


def evaluate(arrays: PlanArrays, segment: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(m, 3) NED positions p_xi(u)."""
    position = np.empty((u.size, 3))
    for axis, (a, b, c, d) in enumerate(np.take(arrays.positions, segment, axis=2)):
        value = a * u
        value += b
        value *= u
        value += c
        value *= u
        value += d
        position[:, axis] = value
    return position


def scheduled_speeds(arrays: PlanArrays, segment: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """p_vi(σ), never below v_ε (§5)."""
    a, b, c, d = np.take(arrays.speeds, segment, axis=1)
    value = ((a * sigma + b) * sigma + c) * sigma + d
    return np.maximum(value, V_EPSILON)


def sample_distances(
    plan: Plan,
    distance_m: np.ndarray,
    mode: RenderMode = RenderMode.ARC_LENGTH,
    arrays: PlanArrays | None = None,
) -> PathSamples:
    """Render ``plan`` at the given distances from its start (m), clipped to the plan, in blocks
    of RENDER_BLOCK samples."""
    arrays = arrays if arrays is not None else plan_arrays(plan)
    total = float(arrays.lengths.sum())
    distance = np.clip(np.asarray(distance_m, dtype=float), 0.0, total)
    segment = np.empty(distance.size, dtype=np.intp)
    u, speed = np.empty(distance.size), np.empty(distance.size)
    position = np.empty((distance.size, 3))
    for start in range(0, distance.size, RENDER_BLOCK):
        block = slice(start, start + RENDER_BLOCK)
        segment[block], u[block], position[block], speed[block] = _render_block(
            arrays, distance[block], total, mode
        )
    return PathSamples(distance, segment, u, position, speed)


def _render_block(
    arrays: PlanArrays, distance: np.ndarray, total: float, mode: RenderMode
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Segment, u, NED position and scheduled p_v at each distance (already clipped to [0, total])."""
    segment, s = locate(arrays, distance)
    # The plan's end is the last segment's end (u = 1), whatever the rounding of the starts' sums.
    s[distance == total] = arrays.lengths[-1]
    sigma = s / np.take(arrays.lengths, segment)
    u = u_at_distances(arrays, segment, s) if mode is RenderMode.ARC_LENGTH else sigma
    return segment, u, evaluate(arrays, segment, u), scheduled_speeds(arrays, segment, sigma)


def sample_plan(
    plan: Plan, spacing_m: float = 1.0, mode: RenderMode = RenderMode.ARC_LENGTH
) -> PathSamples:
    """NED points every ``spacing_m`` along ``plan`` and at every segment end, so the polyline
    passes through each waypoint (plots, GeoJSON)."""
    if not spacing_m > 0.0:
        raise ValueError(f"spacing_m must be positive, got {spacing_m}")
    arrays = plan_arrays(plan)
    total = float(arrays.lengths.sum())
    uniform = np.linspace(0.0, total, int(np.ceil(total / spacing_m)) + 1)
    distance = np.unique(np.concatenate([uniform, arrays.starts, [total]]))
    return sample_distances(plan, distance, mode, arrays)


@dataclass(frozen=True)
class PaperDeparture:
    """How far §6.2's u = l / l_i departs from arc-length rendering along a plan.

    A point whose u advances as l / l_i while l advances at p_v moves along the curve at
    p_v |p'(u)| / l_i, so ``max_speed_error`` is max | |p'(u)| / l_i − 1 |; ``max_offset_m`` is
    the largest distance between the two renderings at the same l. Both are taken over the
    flight segments (the vertical legs are straight lines, where the two coincide)."""

    max_speed_error: float
    rms_speed_error: float
    max_offset_m: float


def paper_departure(plan: Plan, spacing_m: float = 0.05) -> PaperDeparture:
    """Measure :class:`PaperDeparture` on points every ``spacing_m`` along ``plan``."""
    arrays = plan_arrays(plan)
    paper = sample_plan(plan, spacing_m, RenderMode.PAPER)
    exact = sample_distances(plan, paper.distance_m, RenderMode.ARC_LENGTH, arrays)
    flight = np.array([s.kind is SegmentKind.FLIGHT for s in plan.segments])[paper.segment]
    if not flight.any():
        return PaperDeparture(0.0, 0.0, 0.0)
    segment, u = paper.segment[flight], paper.u[flight]
    error = quartic_sqrt(arrays.quartics[:, segment], u) / arrays.lengths[segment] - 1.0
    offset = np.linalg.norm(paper.position_ned_m[flight] - exact.position_ned_m[flight], axis=1)
    return PaperDeparture(float(np.abs(error).max()), float(np.sqrt(np.mean(error**2))), float(offset.max()))
