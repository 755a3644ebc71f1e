"""From a mission to the plan the FSM flies (§5): P, L, T_h and the predicted time.

Segment 0 is the vertical takeoff from the ground start to the waypoint straight above it
(§6.2) or, with ``TakeoffMode.IN_SPLINE`` and a spline, the spline's first piece from the ground
start (the paper's Fig. 5: the ground point is the spline's first control point); when the
mission lands, the last segment is the vertical landing, timed as it is flown (WP_land, then
Descent: ``trajectory.landing``). Every other segment
is flight: the cardinal spline (Eq. 2) or the polygon (§7.1) through the airborne waypoints only,
so the vertical legs never bend the horizontal curve (unless the takeoff is in the spline).
"""

from __future__ import annotations

import itertools
import operator
import struct

import numpy as np

from smoothflight.errors import MissionError
from smoothflight.mission import Mission, Waypoint
from smoothflight.trajectory.landing import landing_time
from smoothflight.trajectory.length import segment_lengths
from smoothflight.trajectory.plan import Plan, PlanOptions, PositionMode, TakeoffMode
from smoothflight.trajectory.segment import Segment, SegmentKind
from smoothflight.trajectory.speed import flight_schedules, vertical_schedule
from smoothflight.trajectory.spline import cardinal_coefficients, linear_coefficients
from smoothflight.trajectory.timing import minimum_speeds, traversal_times

DEFAULT_OPTIONS = PlanOptions()
"""Catmull-Rom positions, extrapolated ends, ramp speeds."""

_WAYPOINT_FIELDS = operator.attrgetter("x", "y", "alt", "v")

SPEED_LIMIT_RTOL = 1e-9
"""Relative slack of the max_speed check: a schedule ending exactly at the limit may evaluate a
rounding error above it."""


def _vertical_coefficients(bottom: Waypoint, top: Waypoint, climbing: bool) -> np.ndarray:
    """(1, 4, 3) straight line in z between two waypoints at the same x, y (§6.2)."""
    start, end = (bottom, top) if climbing else (top, bottom)
    coefficients = np.zeros((1, 4, 3))
    coefficients[0, 3] = start.position
    coefficients[0, 2, 2] = end.z - start.z
    return coefficients


def _flight_arrays(flight: tuple[Waypoint, ...], options: PlanOptions) -> tuple[np.ndarray, np.ndarray]:
    """Position coefficients (n, 4, 3) and waypoint speeds (n + 1,) of the flight segments."""
    table = np.fromiter(
        itertools.chain.from_iterable(map(_WAYPOINT_FIELDS, flight)), float, 4 * len(flight)
    ).reshape(-1, 4)
    points = table[:, :3]
    np.negative(points[:, 2], out=points[:, 2])  # NED z = -alt
    if options.position is PositionMode.LINEAR:
        coefficients = linear_coefficients(points)
    else:
        coefficients = cardinal_coefficients(points, options.alpha, options.ends)
    return coefficients, table[:, 3]


def _segments(
    kinds: list[SegmentKind], positions: np.ndarray, schedules: np.ndarray, lengths: np.ndarray,
    times: np.ndarray, panels: np.ndarray, breaks: list[tuple[float, ...]],
) -> tuple[Segment, ...]:
    """Freeze the arrays into Segments with no Python code per segment (10,000 of them in a long
    plan): everything below iterates in C."""
    count = len(kinds)
    # Each row holds a segment's x, y, z and v cubics, (a, b, c, d) each; iter_unpack reads the
    # rows' bytes as one (a, b, c, d) tuple of floats after another, and ``cubics`` passed four
    # times to zip hands each segment its x, y, z and v tuples in turn.
    rows = np.concatenate([positions.transpose(0, 2, 1).reshape(count, 12), schedules], axis=1)
    cubics = struct.iter_unpack("4d", rows)  # type: ignore[arg-type]  # numpy's stubs make ndarray a Buffer from Python 3.12 on
    fields = zip(
        kinds, cubics, cubics, cubics, cubics, lengths.tolist(), times.tolist(), range(count),
        panels.tolist(), breaks, strict=True,
    )
    # tuple.__new__(Segment, fields) is what Segment._make does, without its Python frame.
    return tuple(map(tuple.__new__, itertools.repeat(Segment), fields))


def build_plan(mission: Mission, options: PlanOptions = DEFAULT_OPTIONS) -> Plan:
    """Smooth ``mission`` into a :class:`Plan`; refuses it when the predicted time, hovers
    included, exceeds the endurance less the reserve (§5)."""
    points = mission.waypoints
    settings = mission.settings
    last_airborne = len(points) - 2 if mission.lands else len(points) - 1
    flight = points[1 : last_airborne + 1]

    kinds = [SegmentKind.TAKEOFF]
    schedules = [np.array([vertical_schedule(settings.takeoff_speed_mps)])]
    flight_count = len(flight) - 1
    in_spline = options.takeoff is TakeoffMode.IN_SPLINE and options.position is PositionMode.CARDINAL
    if flight_count > 0 and in_spline:
        spline_positions, spline_speeds = _flight_arrays(points[: last_airborne + 1], options)
        positions = [spline_positions]
        speeds = spline_speeds[1:]
    else:
        positions = [_vertical_coefficients(points[0], points[1], climbing=True)]
        if flight_count > 0:
            flight_positions, speeds = _flight_arrays(flight, options)
            positions.append(flight_positions)
    kinds.extend([SegmentKind.FLIGHT] * max(flight_count, 0))
    if mission.lands:
        kinds.append(SegmentKind.LAND)
        positions.append(_vertical_coefficients(points[-1], points[-2], climbing=False))

    all_positions = np.concatenate(positions)
    lengths, panels, breaks = segment_lengths(all_positions)
    if flight_count > 0:
        flight_lengths = lengths[1 : 1 + flight_count]
        schedules.append(flight_schedules(speeds, flight_lengths, options.speed, options.ends))
    if mission.lands:
        schedules.append(np.array([vertical_schedule(settings.landing_speed_mps)]))
    all_schedules = np.concatenate(schedules)
    check_speed_limit(mission, all_schedules)
    times = traversal_times(lengths, all_schedules)
    if mission.lands:
        times[-1] = landing_time(float(lengths[-1]), all_schedules[-1], settings)

    plan = Plan(
        mission=mission,
        options=options,
        segments=_segments(kinds, all_positions, all_schedules, lengths, times, panels, breaks),
        hover_times=mission.hover_times,
    )
    check_endurance(plan)
    return plan


def check_speed_limit(mission: Mission, schedules: np.ndarray) -> None:
    """§5's max_speed holds along every segment, not only at the waypoints: a Catmull-Rom speed
    schedule overshoots between them (§8, Fig. 19)."""
    limit = mission.settings.max_speed_mps
    peaks = -minimum_speeds(-schedules)
    over = np.flatnonzero(peaks > limit * (1.0 + SPEED_LIMIT_RTOL))
    if over.size:
        index = int(over[0])
        raise MissionError(
            mission.source,
            f"the speed schedule peaks at {peaks[index]:.3f} m/s on the way here, above max_speed"
            f" {limit:g} m/s (choose another --speed schedule or lower the speeds)",
            mission.label(index + 1),
        )


def check_endurance(plan: Plan) -> None:
    """§5: the predicted time must leave the reserve within the endurance; the message names the
    waypoint where it runs out."""
    mission = plan.mission
    settings = mission.settings
    available = settings.endurance_s - settings.reserve_s
    predicted = plan.total_time_s
    if predicted > available:
        elapsed = plan.hover_times[0]
        end = 0
        while end < plan.n and elapsed <= available:
            elapsed += plan.segments[end].time + plan.hover_times[end + 1]
            end += 1
        raise MissionError(
            mission.source,
            f"predicted time {predicted:.1f} s (hovers included) exceeds the endurance "
            f"{settings.endurance_s:g} s less the reserve {settings.reserve_s:g} s = {available:g} s",
            mission.label(end),
        )
