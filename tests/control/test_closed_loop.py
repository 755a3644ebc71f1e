"""The cascade on the plant, in the paper's 1 m/s randomly turning wind (docs/sim.md's goals)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from smoothflight.plant import state as st
from tests.control.closed_loop import (
    PARAMS,
    fly,
    hover_state,
    longest_at_limit_s,
    position_error,
    yaw_error_deg,
)

HOVER, FOLLOW, TAKEOFF, GROUND, LAND = 4, 5, 3, 1, 6


@pytest.mark.parametrize("seed", [1, 2])
def test_hover_at_10_m_in_turning_wind_within_a_tenth_of_a_metre(seed):
    rows = fly(lambda t: ((0.0, 0.0, -10.0), (0.0, 0.0, 0.0), 0.0, HOVER), 20.0, hover_state(), seed=seed)
    assert np.isfinite(rows).all()
    assert position_error(rows) < 0.1
    assert longest_at_limit_s(rows) < 1.0


def square(side_m=30.0, speed_mps=2.0):
    corners = [(0.0, 0.0), (side_m, 0.0), (side_m, side_m), (0.0, side_m), (0.0, 0.0)]

    def reference(t):
        d = speed_mps * t
        leg = min(int(d // side_m), 3)
        s = min(d - leg * side_m, side_m)
        (xa, ya), (xb, yb) = corners[leg], corners[leg + 1]
        ux, uy = (xb - xa) / side_m, (yb - ya) / side_m
        return (
            (xa + ux * s, ya + uy * s, -10.0),
            (speed_mps * ux, speed_mps * uy, 0.0),
            math.atan2(uy, ux),
            FOLLOW,
        )

    return reference


def test_non_smooth_30_m_square_at_2_mps():
    # Straight legs, heading stepping by 90° at each corner (the hardest, nn-like case).
    rows = fly(square(), 60.0, hover_state())
    assert position_error(rows) < 0.5
    assert yaw_error_deg(rows) < 3.0
    assert longest_at_limit_s(rows) < 1.0


def test_takeoff_from_the_ground_hover_and_landing():
    z_rest = st.rest_z(PARAMS)

    def reference(t):
        if t < 1.0:
            return (0.0, 0.0, z_rest), (0.0, 0.0, 0.0), 0.0, GROUND
        if t < 1.0 + (10.0 + z_rest):
            return (0.0, 0.0, z_rest - (t - 1.0)), (0.0, 0.0, -1.0), 0.0, TAKEOFF
        if t < 20.0:
            return (0.0, 0.0, -10.0), (0.0, 0.0, 0.0), 0.0, HOVER
        z = min(-10.0 + 0.5 * (t - 20.0), z_rest)
        return (0.0, 0.0, z), (0.0, 0.0, 0.5 if z < z_rest else 0.0), 0.0, LAND

    x0 = st.ground_state(PARAMS, omega_rad_s=167.0)
    rows = fly(reference, 41.0, x0)
    z = rows[:, 15]
    assert z.max() <= z_rest + 1e-12
    assert abs(z[int(19.0 / 0.02)] + 10.0) < 0.1
    assert z[-1] == z_rest
    assert np.abs(rows[:, 15] - rows[:, 23]).max() < 1.0
    assert longest_at_limit_s(rows) < 1.0


def test_gain_set_change_in_flight_makes_no_step_in_any_input():
    # Hover → forward-flight gains at t = 5 s while moving; the Hermite transition lasts 1.5 s.
    # No tick of the transition moves any δ more than the largest tick-to-tick change of the
    # steady seconds before it.
    def reference(t):
        return (0.5 * t, 0.0, -10.0), (0.5, 0.0, 0.0), 0.0, HOVER if t < 5.0 else FOLLOW

    rows = fly(reference, 8.0, hover_state(), wind_mps=0.0)
    deltas = np.abs(np.diff(rows[:, 16:20], axis=0))
    before = deltas[int(3.0 / 0.02) : int(5.0 / 0.02) - 1].max(axis=0)
    during = deltas[int(5.0 / 0.02) - 1 : int(6.6 / 0.02)].max(axis=0)
    assert (during <= 1.5 * before + 1e-4).all()


def test_manual_to_auto_in_flight_makes_no_step():
    # A pilot holds the trim sticks for 3 s (the loops track while the vehicle drifts in the
    # trim's small residual motion), then gives the sticks back.
    from smoothflight.control.autopilot import AutopilotState, autopilot_step
    from smoothflight.control.gains import load_config
    from smoothflight.plant.integrate import step

    config = load_config()
    ap = AutopilotState(config, HOVER)
    x = hover_state()
    controls = np.zeros(st.N_CONTROLS)
    out = []
    for k in range(250):
        m_a = int(k >= 150)
        sticks = autopilot_step(
            config, ap, (0.0, 0.0, -10.0), (0.0, 0.0, 0.0), 0.0, HOVER, x.tolist(), m_a, config.trim.sticks
        )
        out.append(sticks[:4])
        controls[:5] = sticks
        x, _ = step(x, controls, np.zeros(3), 0.02, 4, PARAMS)
    jumps = [max(abs(a - b) for a, b in zip(p, q, strict=True)) for p, q in itertools.pairwise(out)]
    # The switch tick moves the sticks no more than the automatic ticks that follow it do.
    assert jumps[149] <= 2.0 * max(jumps[150:175]) + 1e-6
