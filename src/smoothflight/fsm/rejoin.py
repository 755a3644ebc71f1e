"""The segment that takes the vehicle back to the mission after Pilot_assist (§6.5).

It starts where the vehicle was stopped and ends at the waypoint the interrupted segment was
flying to, arriving along the plan's own end tangent, so the next segment follows with no kink.
The position is a cubic Hermite; the speed leaves the hover at v_ε, rises to the plan's peak
speed (no more than the rejoin acceleration allows over the segment) and arrives at the plan's
speed for that waypoint. A waypoint too close to reach its planned speed gently is skipped for the
one after it.
"""

from __future__ import annotations

import math

import numpy as np

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.length import segment_lengths
from smoothflight.trajectory.plan import Plan
from smoothflight.trajectory.segment import Cubic, Segment, SegmentKind, scheduled_speed, tangent
from smoothflight.trajectory.timing import traversal_times

ARRIVED_M = 1e-9
"""A vehicle stopped closer than this to its target waypoint is on it: the chord has no direction.
Any farther, even by a fraction of a tick's travel, it flies a (short) rejoin segment, so the
reference never jumps onto the waypoint."""

MIN_ALIGNMENT = math.cos(math.radians(75.0))
"""cos 75°: the least alignment of the plan's arrival tangent with the chord from the vehicle to a
waypoint passed at speed. With tangents of the chord's length, the cubic's velocity along the
chord is at least cos θ times the chord everywhere, so it never turns back; 75° leaves a margin."""

PEAK_ACCEL_FACTOR = 1.54
"""max over σ of v dv/ds · l / v_p² for the schedules of :func:`peak_speed_schedule`: 16 max σ(1 − σ)
(1 − 2σ) = 1.5396 when it ends in a hover, 2 max σ(2 − σ)(1 − σ) = 0.770 when it ends at the peak."""

PEAK_SAMPLES = 65
"""Points of σ ∈ [0, 1] at which the interrupted segment's speed schedule is searched for its peak."""


def hermite(p0: float, p1: float, m0: float, m1: float) -> Cubic:
    """Coefficients of the cubic with values p0, p1 and slopes m0, m1 at u = 0, 1."""
    return (2.0 * p0 - 2.0 * p1 + m0 + m1, -3.0 * p0 + 3.0 * p1 - 2.0 * m0 - m1, m0, p0)


def peak_speed_schedule(v_end_mps: float, v_peak_mps: float) -> Cubic:
    """v(σ) = v_ε + b σ + a σ²: v(0) = v_ε, v(1) = v_end, maximum exactly v_peak on [0, 1].

    With w = v − v_ε, r = w(1) / w_peak, the concave parabola through w(0) = 0 that peaks at
    w_peak has b = 2 w_peak (1 + √(1 − r)), a = w(1) − b; its vertex b / (2(b − w(1))) ≤ 1.
    """
    w_peak = v_peak_mps - V_EPSILON
    w_end = min(max(v_end_mps - V_EPSILON, 0.0), w_peak)
    if w_peak <= 0.0:
        return (0.0, 0.0, 0.0, V_EPSILON)
    ratio = w_end / w_peak
    b = 2.0 * w_peak * (1.0 + math.sqrt(1.0 - ratio))
    return (0.0, w_end - b, b, V_EPSILON)


def rejoin_time_bound_s(plan: Plan, chord_m: float, accel_mps2: float) -> float:
    """An upper bound on the Eq. 4 time of any rejoin segment whose chord is at most ``chord_m``.

    The path is taken at twice the chord (a Hermite with tangents of the chord's length is shorter
    than that), ending in a hover, at the slowest peak any segment of ``plan`` would give it (the
    largest of its end speeds, no more than ``reachable_speed`` allows): every choice makes the
    time longer than a rejoin :func:`rejoin_segment` can build.
    """
    length = 2.0 * chord_m
    if length <= 0.0:
        return 0.0
    v_plan = min(_peak(segment) for segment in plan.segments)
    v_peak = max(min(v_plan, reachable_speed(length, accel_mps2)), V_EPSILON)
    times = traversal_times(np.array([length]), np.array([peak_speed_schedule(0.0, v_peak)], dtype=float))
    return float(times[0])


def _peak(segment: Segment) -> float:
    """The highest speed of ``segment``'s schedule at PEAK_SAMPLES points: a rejoin's plan peak."""
    return max(scheduled_speed(segment, k / (PEAK_SAMPLES - 1)) for k in range(PEAK_SAMPLES))


def _unit(vector: tuple[float, ...]) -> tuple[float, float, float] | None:
    size = math.sqrt(vector[0] ** 2 + vector[1] ** 2 + vector[2] ** 2)
    if size <= 1e-12:
        return None
    return (vector[0] / size, vector[1] / size, vector[2] / size)


def reachable_speed(length_m: float, accel_mps2: float) -> float:
    """The highest peak a rejoin schedule of ``length_m`` may have so that the reference's
    acceleration v dv/ds stays within ``accel_mps2``: v dv/ds peaks at PEAK_ACCEL_FACTOR v_p² / l
    over every shape of :func:`peak_speed_schedule`."""
    return V_EPSILON + math.sqrt(accel_mps2 * length_m / PEAK_ACCEL_FACTOR)


def _hermite_path(start: tuple[float, float, float], end: tuple[float, float, float], arrival, climb: bool):
    """Cubics from ``start`` to ``end`` arriving along the unit ``arrival``, their l, panels and
    breaks (Eq. 3 as the plan builder applies it)."""
    distance = math.dist(start, end)
    m0 = (0.0, 0.0, -distance) if climb else tuple(e - s for s, e in zip(start, end, strict=True))
    m1 = tuple(distance * component for component in arrival)
    x, y, z = (hermite(start[k], end[k], m0[k], m1[k]) for k in range(3))
    lengths, panels, breaks = segment_lengths(np.array([x, y, z], dtype=float).T[None, :, :])
    return x, y, z, float(lengths[0]), int(panels[0]), breaks[0]


def rejoin_segment(
    plan: Plan, i: int, start: tuple[float, float, float], accel_mps2: float, climb: bool = False
) -> Segment | None:
    """A segment from ``start`` that replaces the rest of ``plan.segments[i]`` (and maybe more).

    It aims at the end waypoint of segment i, arriving along the plan's tangent there so that the
    next segment follows with no kink, and at the plan's speed. A waypoint passed at speed is
    skipped for the next one when it lies behind the vehicle along that tangent (the cubic would
    loop back: MIN_ALIGNMENT) or is too close to reach its speed within ``accel_mps2``. A
    zero-speed waypoint, where the vehicle stops anyway, is approached along the chord, and ends
    the search, as does the last one. An interrupted landing rejoins the hover waypoint above the
    landing point (the end of segment i − 1), so the landing is flown again from its top.
    ``climb``: the vehicle is on the ground, so the segment leaves straight up (a takeoff).
    The result's ``start`` field names the plan segment it ends with; None when ``start`` is
    already on the target waypoint.
    """
    j = i - 1 if plan.segments[i].kind is SegmentKind.LAND else i
    while True:
        end = plan.mission.waypoints[j + 1].position
        chord = _unit(tuple(e - s for s, e in zip(start, end, strict=True)))
        if chord is None or math.dist(start, end) <= ARRIVED_M:
            return None
        segment = plan.segments[j]
        stop = plan.mission.waypoints[j + 1].v <= V_EPSILON
        last = j + 1 == plan.n
        arrival = chord if stop else (_unit(tangent(segment, 1.0)) or chord)
        aligned = sum(a * b for a, b in zip(arrival, chord, strict=True)) >= MIN_ALIGNMENT
        if not (stop or last or aligned):
            j += 1
            continue
        x, y, z, length, panels, breaks = _hermite_path(start, end, arrival if aligned else chord, climb)
        v_end = scheduled_speed(segment, 1.0)
        if stop or last or v_end <= reachable_speed(length, accel_mps2):
            break
        j += 1
    v_peak = min(_peak(segment), reachable_speed(length, accel_mps2))
    v = peak_speed_schedule(min(v_end, v_peak), max(v_peak, V_EPSILON))
    times = traversal_times(np.array([length]), np.array([v], dtype=float))
    return Segment(segment.kind, x, y, z, v, length, float(times[0]), j, panels, breaks)
