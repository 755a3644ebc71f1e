"""The per-tick arc-length advance and the exact distance step."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from smoothflight.fsm.curve import (
    Q0,
    Q4,
    advance_distance,
    advance_packed,
    advance_u,
    enter_packed,
    make_curve,
    position,
    time_to_end,
)
from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.length import adaptive_lengths
from smoothflight.trajectory.segment import Segment, SegmentKind, point, speed_norm

TS = 0.02


def segment(x, y, z=(0.0, 0.0, 0.0, -10.0), v=(0.0, 0.0, 0.0, 2.0), length=1.0):
    return Segment(SegmentKind.FLIGHT, x, y, z, v, length, 1.0, 1)


def test_curve_quartic_is_the_squared_speed_norm():
    s = segment((1.0, -2.0, 3.0, 0.5), (-0.5, 1.5, 2.0, 1.0), (0.3, 0.0, -1.0, -10.0))
    c = make_curve(s)
    for u in np.linspace(0.0, 1.0, 11):
        q = np.polyval(c.packed[Q4 : Q0 + 1], u)
        assert q == pytest.approx(speed_norm(s, u) ** 2, rel=1e-13)
        assert position(c, u) == pytest.approx(point(s, u), abs=1e-14)


def test_stepping_a_sharply_bent_curve_keeps_the_arc_length_exact():
    """x = (u − ½)³ + 0.05 u, y = 2 (u − ½)²: bent almost to a cusp, |p'| falls to 0.05 at u = ½.
    The plan builder gives such a segment several Eq. 3 panels; with steps split to match, the
    stepped u stays at distance l along the curve to 1e-10 relative, each step's arc is its ds to
    1e-9."""
    bent = segment((1.0, -1.5, 0.8, 0.0), (0.0, 2.0, -2.0, 0.5))
    lengths, panels = adaptive_lengths(np.array([bent.x, bent.y, bent.z]).T[None, :, :])
    s = bent._replace(length=float(lengths[0]), panels=int(panels[0]))
    c = make_curve(s)
    assert s.panels > 1
    assert min(speed_norm(s, u) for u in np.linspace(0, 1, 1001)) == pytest.approx(0.05, rel=1e-9)
    total, _ = quad(lambda u: speed_norm(s, u), 0.0, 1.0, points=[0.5], epsabs=1e-13, epsrel=1e-13, limit=200)
    ds = 0.004
    u, distance = 0.0, 0.0
    while distance + ds < total:
        nxt = advance_u(c, u, ds)
        arc, _ = quad(lambda t: speed_norm(s, t), u, nxt, epsabs=1e-15, epsrel=1e-14)
        assert arc == pytest.approx(ds, rel=1e-9)
        u, distance = nxt, distance + ds
    reference, _ = quad(
        lambda t: speed_norm(s, t), 0.0, u, points=[0.5], epsabs=1e-13, epsrel=1e-13, limit=200
    )
    assert reference == pytest.approx(distance, rel=1e-10)


def test_advance_from_a_stationary_point_solves_u_squared():
    """p = (u², 0, z): s(u) = u², so one step of ds from u = 0 lands on √ds."""
    c = make_curve(segment((0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)))
    assert advance_u(c, 0.0, 0.01) == pytest.approx(0.1, rel=1e-10)


@pytest.mark.parametrize("v", [V_EPSILON, 0.5, 4.0])
def test_distance_step_at_constant_speed_is_ts_v(v):
    c = make_curve(segment((0.0, 0.0, 10.0, 0.0), (0.0, 0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0, v), length=10.0))
    assert advance_distance(c, 3.0, TS) == pytest.approx(3.0 + TS * v, rel=1e-15)


def test_distance_step_on_a_ramp_is_the_exponential_solution():
    """dl/dt = v₀ + a l: l(T) = (l₀ + v₀/a) e^{aT} − v₀/a (the closed form the step uses)."""
    v0, v1, length = 0.2, 3.0, 5.0
    a = (v1 - v0) / length
    c = make_curve(
        segment((0.0, 0.0, length, 0.0), (0.0, 0.0, 0.0, 0.0), v=(0.0, 0.0, v1 - v0, v0), length=length)
    )
    l0 = 1.3
    exact = (l0 + v0 / a) * math.exp(a * TS) - v0 / a
    assert advance_distance(c, l0, TS) == pytest.approx(exact, rel=1e-14)


def test_distance_step_on_a_cubic_schedule_matches_the_ode_to_rk4_accuracy():
    """A parabolic p_v (the takeoff's): one RK4 step against scipy's solve_ivp at 1e-13."""
    from scipy.integrate import solve_ivp

    length = 10.0
    v = (0.0, -3.96, 3.96, V_EPSILON)
    c = make_curve(segment((0.0, 0.0, length, 0.0), (0.0, 0.0, 0.0, 0.0), v=v, length=length))
    l0 = 2.5
    rhs = lambda t, y: [np.polyval(v, y[0] / length)]  # noqa: E731
    reference = solve_ivp(rhs, (0.0, TS), [l0], rtol=1e-13, atol=1e-15, method="DOP853").y[0, -1]
    assert advance_distance(c, l0, TS) == pytest.approx(reference, rel=1e-12)


def test_the_tick_advance_is_the_distance_step_then_the_arc_length_solve():
    """``advance_packed`` returns l₁ = advance_distance and u₁ = advance_u(l₁ − l₀), the same numbers."""
    c = make_curve(segment((1.0, -2.0, 3.0, 0.5), (-0.5, 1.5, 2.0, 1.0), v=(0.0, 0.0, 1.0, 0.5), length=4.0))
    for l0, u0 in ((0.0, 0.0), (1.2, 0.3), (2.9, 0.71)):
        l1, u1 = advance_packed(c.packed, l0, u0, TS)
        assert l1 == advance_distance(c, l0, TS)
        assert u1 == advance_u(c, u0, l1 - l0)


@pytest.mark.parametrize(("l0", "ends"), [(9.95, False), (9.96, True), (9.97, True)])
def test_the_tick_advance_reports_the_segments_end_as_nan(l0, ends):
    """The end test at a constant 2 m/s on a 10 m line: the tick's step (0.04 m) reaches l_i."""
    c = make_curve(segment((0.0, 0.0, 10.0, 0.0), (0.0, 0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0, 2.0), length=10.0))
    l1, u1 = advance_packed(c.packed, l0, l0 / 10.0, TS)
    assert l1 == pytest.approx(l0 + TS * 2.0, rel=1e-15)
    assert math.isnan(u1) is ends
    if not ends:
        assert u1 == pytest.approx(l1 / 10.0, rel=1e-12)


@pytest.mark.parametrize(
    ("v", "exact"),
    [
        # constant 2 m/s: τ = (l_i − l₀) / 2
        ((0.0, 0.0, 0.0, 2.0), lambda l0: (10.0 - l0) / 2.0),
        # ramp 1 → 3 m/s over 10 m, p_v = 1 + 0.2 s: s(τ) solves ds/dτ = p_v, τ = ln(p_v(l_i)/p_v(l₀)) / 0.2
        ((0.0, 0.0, 2.0, 1.0), lambda l0: math.log(3.0 / (1.0 + 0.2 * l0)) / 0.2),
        # cubic 1 + σ³ (σ = s/10): τ = ∫ ds / p_v, by quad
        ((1.0, 0.0, 0.0, 1.0), lambda l0: quad(lambda s: 1.0 / (1.0 + (s / 10.0) ** 3), l0, 10.0)[0]),
    ],
)
@pytest.mark.parametrize("l0", [9.965, 9.975, 9.999])
def test_the_time_to_the_end_within_a_tick_is_the_closed_form(v, exact, l0):
    """``time_to_end``: when in the tick from l₀ the segment's end is reached, against ∫ ds / p_v."""
    c = make_curve(segment((0.0, 0.0, 10.0, 0.0), (0.0, 0.0, 0.0, 0.0), v=v, length=10.0))
    tau = time_to_end(c.packed, l0, TS)
    assert 0.0 <= tau <= TS
    assert tau == pytest.approx(exact(l0), rel=1e-9, abs=1e-13)


def test_a_segment_entered_with_a_carry_starts_where_that_time_takes_it():
    """``enter_packed``: after ``carry`` s from l = 0 on a ramp 0.5 → 2.5 m/s over 4 m of a bent
    curve, l is the closed form 0.5 (e^{0.5 c} − 1) / 0.5 and s(u) = l."""
    c = make_curve(segment((1.0, -2.0, 3.0, 0.5), (-0.5, 1.5, 2.0, 1.0), v=(0.0, 0.0, 2.0, 0.5), length=4.0))
    q = c.packed[Q4 : Q0 + 1]
    for carry in (0.0, 0.003, 0.0199):
        distance, u = enter_packed(c.packed, carry)
        assert distance == pytest.approx(0.5 * math.expm1(0.5 * carry) / 0.5, rel=1e-12, abs=0.0)
        arc = quad(lambda t: math.sqrt(float(np.polyval(q, t))), 0.0, u)[0]
        assert arc == pytest.approx(distance, rel=1e-9, abs=1e-15)
