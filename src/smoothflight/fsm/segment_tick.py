"""λ of Takeoff, WP_follow and WP_land along one curve (§6.2, §6.4): the FSM's hot path, compiled.

Every tick on a segment the machine advances l and u, evaluates p_xi(u) and p_vi, and forms the
velocity and heading references from the step (``fsm.step._segment`` holds the transitions and
guards around it). That arithmetic is one compiled call here: in Python it costs about as much as
the rest of the FSM's tick, and the closed loop has 20 µs a tick in all at 1,000× real time.
The numbers are those of the plain-Python tick (no fastmath; libm's atan2, sin and cos), so a
render or a flight is the same, bit for bit.

:func:`velocity_heading` is also the reference a segment starts with (``fsm.step``): one
implementation for every tick.
"""

from __future__ import annotations

import math

from numba import njit

from smoothflight.fsm.curve import (
    LENGTH,
    VA,
    VB,
    VC,
    VD,
    XA,
    XB,
    XC,
    XD,
    YA,
    YB,
    YC,
    YD,
    ZA,
    ZB,
    ZC,
    ZD,
    advance_packed,
)
from smoothflight.fsm.heading import DEGENERATE_M, rate_limited
from smoothflight.mission import V_EPSILON

_DEGENERATE_SQ = DEGENERATE_M * DEGENERATE_M


@njit(
    "UniTuple(float64, 4)(float64, float64, float64, float64, float64, float64, float64, float64, boolean, "
    "float64)",
    cache=True,
)
def velocity_heading(dx, dy, dz, tx, ty, tz, v, psi, follow, yaw_step):
    """v_fsm along the step (the tangent where the step is degenerate) and the heading reference.

    §6.4: ψ_flw = atan2(Δy, Δx) of the step, v_flw = p_v (cos ψ_flw, sin ψ_flw, 0), extended to
    3-D as p_v times the unit step (the same where z is constant). Only WP_follow (``follow``)
    turns ψ (Takeoff and WP_land keep it, §6.2), never faster than ``yaw_step`` per tick.
    """
    size = math.sqrt(dx * dx + dy * dy + dz * dz)
    if size <= DEGENERATE_M:
        dx, dy, dz = tx, ty, tz
        size = math.sqrt(dx * dx + dy * dy + dz * dz)
    if size > 0.0:
        scale = v / size
        vx, vy, vz = dx * scale, dy * scale, dz * scale
    else:
        vx = vy = vz = 0.0
    if follow:
        if dx * dx + dy * dy > _DEGENERATE_SQ:
            psi = rate_limited(psi, math.atan2(dy, dx), yaw_step)
        elif tx * tx + ty * ty > _DEGENERATE_SQ:
            psi = rate_limited(psi, math.atan2(ty, tx), yaw_step)
    return vx, vy, vz, psi


@njit(
    "UniTuple(float64, 10)(float64[::1], float64, float64, float64, float64, float64, float64, float64, "
    "float64, boolean, boolean, float64)",
    cache=True,
)
def segment_tick(k, l0, u0, v0, x0, y0, z0, psi0, ts, exact, follow, yaw_step):
    """One tick on the packed curve ``k`` (``fsm.curve.Curve.packed``) from Γ's l₀, u₀, the last
    sample's speed v₀, position and heading: (l, u, v, x, y, z, v_x, v_y, v_z, ψ) of the new sample.

    ``exact`` (ARC_LENGTH): l advances by the exact distance of one T_s at p_v and u solves
    s(u) = l; the output speed is p_v at the new l; the end test is l ≥ l_i. Otherwise (PAPER):
    l ← l + T_s p_vi(u), u = l / l_i and the speed is p_vi(u) at the old u, as λ(WP_follow) writes
    it, and the end test is §6.4's l₀ + T_s v₀ ≥ l_i or l ≥ l_i. u is NaN when the end test holds
    (the waypoint is reached; l is then the tick's full advance, the other numbers meaningless).
    ``follow``: the state is WP_follow, which turns the heading.
    """
    length = k[LENGTH]
    va, vb, vc, vd = k[VA], k[VB], k[VC], k[VD]
    if exact:
        l1, u = advance_packed(k, l0, u0, ts)
        if u != u:
            return l1, u, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        sigma = l1 / length
        v = ((va * sigma + vb) * sigma + vc) * sigma + vd
    else:
        sigma = l0 / length
        v = ((va * sigma + vb) * sigma + vc) * sigma + vd
        v = v if v > V_EPSILON else V_EPSILON
        l1 = l0 + ts * v
        if l0 + ts * v0 >= length or l1 >= length:
            return l1, math.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        u = l1 / length
    if v < V_EPSILON:
        v = V_EPSILON
    x = ((k[XA] * u + k[XB]) * u + k[XC]) * u + k[XD]
    y = ((k[YA] * u + k[YB]) * u + k[YC]) * u + k[YD]
    z = ((k[ZA] * u + k[ZB]) * u + k[ZC]) * u + k[ZD]
    dx, dy, dz = x - x0, y - y0, z - z0
    size = math.sqrt(dx * dx + dy * dy + dz * dz)
    psi = psi0
    if size > DEGENERATE_M and (dx * dx + dy * dy > _DEGENERATE_SQ or not follow):
        # The common case, written out: the step has a direction, and a level one to head along.
        scale = v / size
        vx, vy, vz = dx * scale, dy * scale, dz * scale
        if follow:
            delta = math.atan2(dy, dx) - psi
            if delta > math.pi:
                delta -= 2.0 * math.pi
            elif delta < -math.pi:
                delta += 2.0 * math.pi
            psi += yaw_step if delta > yaw_step else -yaw_step if delta < -yaw_step else delta
            if psi > math.pi:
                psi -= 2.0 * math.pi
            elif psi < -math.pi:
                psi += 2.0 * math.pi
    else:
        tx = (3.0 * k[XA] * u + 2.0 * k[XB]) * u + k[XC]
        ty = (3.0 * k[YA] * u + 2.0 * k[YB]) * u + k[YC]
        tz = (3.0 * k[ZA] * u + 2.0 * k[ZB]) * u + k[ZC]
        vx, vy, vz, psi = velocity_heading(dx, dy, dz, tx, ty, tz, v, psi0, follow, yaw_step)
    return l1, u, v, x, y, z, vx, vy, vz, psi
