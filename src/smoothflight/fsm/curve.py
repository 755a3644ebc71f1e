"""A segment prepared for rendering every tick, and the exact arc-length advance along it.

The plan's ``Segment`` holds tuples; the tick needs plain float fields and |p'(u)|² as one
quartic, so each segment is unpacked once into a :class:`Curve`. The advance integrates only
from the previous u (a few Gauss-Legendre nodes over one tick's step), which keeps the cost per
tick constant and the position within 1e-12 m of the distance l along the curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.segment import Segment, SegmentKind

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(5)
STEP_RULE: tuple[tuple[float, float], ...] = tuple(
    (float(0.5 * (1.0 + n)), float(0.5 * w)) for n, w in zip(_NODES, _WEIGHTS, strict=True)
)
"""5-point Gauss-Legendre on [0, 1] (nodes, weights): exact to degree 9 over one tick's step."""

STEP_PANELS_PER_PANEL = 4
"""A sharply bent segment needs P panels for Eq. 3's 8-point rule to reach 1e-12 (``Segment.panels``);
the 5-point rule of a step then keeps its sub-intervals 4× narrower than those panels. Ordinary
segments (P = 1) step far less than ¼ in u per tick, so they integrate each step in one piece."""

ARC_TOLERANCE = 1e-12
"""The advance stops when the step's length is within this × (step + 1 m) of the distance."""

NEWTON_SETTLED = 1e-6
"""A Newton correction below this fraction of the step ends the advance (quadratic convergence)."""

ARC_ITERATIONS = 60
"""Safeguard of the bracketed Newton (bisection halves the bracket each time it is used)."""


@dataclass(frozen=True, slots=True)
class Curve:
    """p_xi and p_vi of one segment as floats (for the Python of segment entries), and everything
    the compiled advance needs packed in one array."""

    segment: Segment
    kind: SegmentKind
    length: float
    xa: float
    xb: float
    xc: float
    xd: float
    ya: float
    yb: float
    yc: float
    yd: float
    za: float
    zb: float
    zc: float
    zd: float
    va: float
    vb: float
    vc: float
    vd: float
    packed: np.ndarray = field(compare=False, repr=False)
    """One argument per compiled call:

    - ``Q4`` … ``Q0``: Q(u) = |p'(u)|² = q4 u⁴ + … + q0;
    - ``STEP_PANEL``: the widest u-interval one STEP_RULE may span, a quarter of the segment's
      Eq. 3 panel;
    - ``VA`` … ``VD``: p_vi; ``LENGTH``: l_i;
    - ``RAMP_RATE``: dp_v/ds (1/s) when p_v is linear in σ (step and ramp schedules), else NaN;
    - ``XA`` … ``ZD``: p_xi;
    - from ``EDGES`` on: 0, the segment's ``breaks`` (pieces of Eq. 3 around a vanishing |p'|), 1;
      just (0, 1) for an ordinary segment.
    """


(Q4, Q3, Q2, Q1, Q0, STEP_PANEL, VA, VB, VC, VD, LENGTH, RAMP_RATE, XA, XB, XC, XD, YA, YB, YC, YD, ZA, ZB,
 ZC, ZD, EDGES) = range(25)
"""Where each number sits in ``Curve.packed``."""


def make_curve(segment: Segment) -> Curve:
    """Unpack ``segment`` and form the quartic |p'|² from (3a, 2b, c) per axis."""
    q = [0.0] * 5
    for a, b, c, _ in (segment.x, segment.y, segment.z):
        da, db, dc = 3.0 * a, 2.0 * b, c
        q[0] += da * da
        q[1] += 2.0 * da * db
        q[2] += db * db + 2.0 * da * dc
        q[3] += 2.0 * db * dc
        q[4] += dc * dc
    step_panel = 1.0 / (STEP_PANELS_PER_PANEL * segment.panels)
    edges = (0.0, *segment.breaks, 1.0)
    v = segment.v
    ramp_rate = v[2] / segment.length if v[0] == 0.0 and v[1] == 0.0 else math.nan
    packed = np.array(
        (*q, step_panel, *v, segment.length, ramp_rate, *segment.x, *segment.y, *segment.z, *edges),
        dtype=np.float64,
    )
    return Curve(segment, segment.kind, segment.length, *segment.x, *segment.y, *segment.z, *v, packed)


def speed(c: Curve, sigma: float) -> float:
    """p_vi(σ) ≥ v_ε (§5), σ = l / l_i."""
    value = ((c.va * sigma + c.vb) * sigma + c.vc) * sigma + c.vd
    return value if value > V_EPSILON else V_EPSILON


def position(c: Curve, u: float) -> tuple[float, float, float]:
    """p_xi(u) in NED."""
    return (
        ((c.xa * u + c.xb) * u + c.xc) * u + c.xd,
        ((c.ya * u + c.yb) * u + c.yc) * u + c.yd,
        ((c.za * u + c.zb) * u + c.zc) * u + c.zd,
    )


def tangent(c: Curve, u: float) -> tuple[float, float, float]:
    """dp_xi/du."""
    return (
        (3.0 * c.xa * u + 2.0 * c.xb) * u + c.xc,
        (3.0 * c.ya * u + 2.0 * c.yb) * u + c.yc,
        (3.0 * c.za * u + 2.0 * c.zb) * u + c.zc,
    )


@njit(cache=True)
def _length(k, u0, u1):
    """∫_{u0}^{u1} |p'| by STEP_RULE for the packed curve ``k``, cut at the segment's edges (where
    |p'| may vanish and kink) and on equal pieces no wider than its step panel nor a quarter of
    the Eq. 3 piece they lie in."""
    q4, q3, q2, q1, q0, step_panel = k[Q4], k[Q3], k[Q2], k[Q1], k[Q0], k[STEP_PANEL]
    edges = k[EDGES:]
    e = 0
    while e + 1 < len(edges) and edges[e + 1] <= u0:
        e += 1
    total = 0.0
    left = u0
    while left < u1:
        piece_end = edges[e + 1] if e + 1 < len(edges) else 1.0
        right = min(u1, piece_end)
        width = min(step_panel, (piece_end - edges[e]) / STEP_PANELS_PER_PANEL)
        pieces = max(1, math.ceil((right - left) / width))
        h = (right - left) / pieces
        part = 0.0
        for piece in range(pieces):
            start = left + piece * h
            for node, weight in STEP_RULE:
                t = start + h * node
                q = (((q4 * t + q3) * t + q2) * t + q1) * t + q0
                if q > 0.0:
                    part += weight * math.sqrt(q)
        total += h * part
        left = right
        e += 1
    return total


@njit(cache=True)
def _advance_u(k, u0, ds):
    """:func:`advance_u` on the packed curve ``k``."""
    if ds <= 0.0:
        return u0
    q4, q3, q2, q1, q0 = k[Q4], k[Q3], k[Q2], k[Q1], k[Q0]
    q = (((q4 * u0 + q3) * u0 + q2) * u0 + q1) * u0 + q0
    f0 = math.sqrt(q) if q > 0.0 else 0.0
    low, high = u0, 1.0
    u = high
    if f0 > 0.0:
        um = u0 + 0.5 * ds / f0
        q = (((q4 * um + q3) * um + q2) * um + q1) * um + q0
        u = u0 + ds / math.sqrt(q) if q > 0.0 else u0 + ds / f0
    if not low < u < high:
        u = 0.5 * (low + high)
    settled = NEWTON_SETTLED * ds
    tolerance = ARC_TOLERANCE * (ds + 1.0)
    for _ in range(ARC_ITERATIONS):
        error = _length(k, u0, u) - ds
        if -tolerance <= error <= tolerance:
            return u
        if error > 0.0:
            high = u
        else:
            low = u
        q = (((q4 * u + q3) * u + q2) * u + q1) * u + q0
        if q > 0.0:
            candidate = u - error / math.sqrt(q)
            if low < candidate < high:
                if -settled <= error <= settled:
                    return candidate
                u = candidate
                continue
        u = 0.5 * (low + high)
    return u


@njit(cache=True)
def _distance(k, l, ts):  # noqa: E741 - Γ's l
    """:func:`advance_distance` on the packed curve ``k``."""
    va, vb, vc, vd = k[VA], k[VB], k[VC], k[VD]
    inv = 1.0 / k[LENGTH]
    s = l * inv
    k1 = ((va * s + vb) * s + vc) * s + vd
    rate = k[RAMP_RATE]
    if rate == rate and k1 >= V_EPSILON:
        x = rate * ts
        return l + k1 * ts * (math.expm1(x) / x) if x != 0.0 else l + k1 * ts
    k1 = k1 if k1 > V_EPSILON else V_EPSILON
    s = (l + 0.5 * ts * k1) * inv
    k2 = ((va * s + vb) * s + vc) * s + vd
    k2 = k2 if k2 > V_EPSILON else V_EPSILON
    s = (l + 0.5 * ts * k2) * inv
    k3 = ((va * s + vb) * s + vc) * s + vd
    k3 = k3 if k3 > V_EPSILON else V_EPSILON
    s = (l + ts * k3) * inv
    k4 = ((va * s + vb) * s + vc) * s + vd
    k4 = k4 if k4 > V_EPSILON else V_EPSILON
    return l + ts * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


@njit("UniTuple(float64, 2)(float64[::1], float64, float64, float64)", cache=True)
def advance_packed(k, l0, u0, ts):
    """One tick of the exact arc-length render (§6.2, §6.4) on the packed curve ``k``: l₁ by
    :func:`advance_distance` and u₁ by :func:`advance_u` of the step l₁ − l₀.

    u₁ is NaN when the segment ends in this tick, l₁ ≥ l_i (§6.4's end test u ≥ 1 − T_s v / l_i
    made exact: the distance the tick covers reaches the end): there is no u on this curve to go to.
    """
    l1 = _distance(k, l0, ts)
    if l1 >= k[LENGTH]:
        return l1, math.nan
    return l1, _advance_u(k, u0, l1 - l0)


@njit("float64(float64[::1], float64, float64)", cache=True)
def time_to_end(k, l0, ts):
    """τ ∈ [0, T_s] at which the tick's advance from l₀ reaches l_i (the tick ends the segment):
    the closed form of a linear p_v, else Newton on the Runge-Kutta step's length (dl/dτ = p_v)."""
    length = k[LENGTH]
    va, vb, vc, vd = k[VA], k[VB], k[VC], k[VD]
    inv = 1.0 / length
    s = l0 * inv
    k1 = ((va * s + vb) * s + vc) * s + vd
    rate = k[RAMP_RATE]
    remaining = length - l0
    if remaining <= 0.0:
        return 0.0
    if rate == rate and k1 >= V_EPSILON:
        # l(τ) = l₀ + k₁ (e^{rate τ} − 1) / rate, solved for l(τ) = l_i.
        tau = math.log1p(rate * remaining / k1) / rate if rate != 0.0 else remaining / k1
    else:
        end_speed = va + vb + vc + vd
        end_speed = end_speed if end_speed > V_EPSILON else V_EPSILON
        tau = ts * remaining / (_distance(k, l0, ts) - l0)
        for _ in range(4):
            tau -= (_distance(k, l0, tau) - length) / end_speed
    return min(max(tau, 0.0), ts)


@njit("UniTuple(float64, 2)(float64[::1], float64)", cache=True)
def enter_packed(k, carry):
    """(l, u) a segment entered ``carry`` seconds before the tick has reached at the tick: the
    advance of :func:`advance_packed` over that part of a tick, from l = 0. Capped just short of
    l_i when the segment is shorter than that (the next tick then ends it)."""
    l1 = _distance(k, 0.0, carry)
    length = k[LENGTH]
    if l1 >= length:
        l1 = length * (1.0 - 1e-12)
    return l1, _advance_u(k, 0.0, l1)


def advance_u(c: Curve, u0: float, ds: float) -> float:
    """The u > u0 with ∫_{u0}^{u} |p'| = ds: bracketed Newton from a midpoint predictor.

    Only the step is integrated, so the cost does not grow along the segment. Newton stops once
    a correction is below NEWTON_SETTLED × ds: the corrected u then errs by about the square of
    that, far below ARC_TOLERANCE, so the position stays at distance l along the curve (arc-length
    rendering, done incrementally). Bisection takes over where |p'| vanishes. The
    Newton loop is compiled (numba): in Python it would be 40 % of the FSM's tick.
    """
    return _advance_u(c.packed, u0, ds)


def advance_distance(c: Curve, l: float, ts: float) -> float:  # noqa: E741 - Γ's l
    """l(t + T_s) for dl/dt = p_v(l / l_i) ≥ v_ε: exact for a linear p_v, else one classical
    Runge-Kutta step.

    A linear p_v = v(l) grows as dv/dt = k v with k = dp_v/ds, so l gains v(l) T_s (e^{kT_s} − 1)
    / (k T_s) (expm1 keeps it exact as k → 0). §6.2's l + T_s p_v(u) is this equation's Euler
    step; the exact step makes the rendered duration of a segment its Eq. 4 time t_i (Euler lags
    by about ln(v₁/v_ε)·T_s/2 on a ramp from a hover, docs/fsm.md).
    """
    return _distance(c.packed, l, ts)

