"""The landing segment timed as it is flown: WP_land to the descent height, then Descent (§6.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from smoothflight.mission import V_EPSILON, Settings
from smoothflight.trajectory.landing import descent_time, handover_sigma, landing_time
from smoothflight.trajectory.speed import vertical_schedule


def _flown_descent(distance: float, v0: float, settings: Settings) -> float:
    """Independent: integrate dz/dt = v, dv/dt = ±ramp until v = descent_speed, to z = distance."""
    target, ramp = settings.descent_speed_mps, settings.descent_ramp_mps2

    def rates(_t, y):
        gap = target - y[1]
        return [y[1], 0.0 if abs(gap) < 1e-12 else math.copysign(ramp, gap)]

    def ground(_t, y):
        return y[0] - distance

    ground.terminal = True
    ramp_end = abs(target - v0) / ramp
    first = solve_ivp(rates, (0.0, ramp_end), [0.0, v0], events=ground, rtol=1e-12, atol=1e-14)
    if first.t_events[0].size:
        return float(first.t_events[0][0])
    return ramp_end + (distance - first.y[0, -1]) / target


@settings(max_examples=50, deadline=None)
@given(
    distance=st.floats(0.01, 3.0), v0=st.floats(V_EPSILON, 2.0), speed=st.floats(0.1, 1.0),
    ramp=st.floats(0.1, 2.0),
)
def test_descent_time_is_the_ramp_then_the_held_rate(distance, v0, speed, ramp):
    settings = Settings(descent_speed_mps=speed, descent_ramp_mps2=ramp)
    assert descent_time(distance, v0, settings) == pytest.approx(
        _flown_descent(distance, v0, settings), rel=1e-6, abs=1e-9
    )


def test_the_landing_is_eq4_to_the_handover_then_descent():
    """10 m at landing_speed 0.5: the parabola to σ = 0.9 (quad of 1/p_v), then Descent's 1 m."""
    settings = Settings()
    schedule = np.array(vertical_schedule(settings.landing_speed_mps))
    a, b, c, d = schedule

    def pv(sigma):
        return max(((a * sigma + b) * sigma + c) * sigma + d, V_EPSILON)

    assert handover_sigma(10.0, settings) == pytest.approx(0.9)
    wp_land = 10.0 * quad(lambda sigma: 1.0 / pv(sigma), 0.0, 0.9, epsabs=1e-12, limit=200)[0]
    expected = wp_land + _flown_descent(1.0, pv(0.9), settings)
    assert landing_time(10.0, schedule, settings) == pytest.approx(expected, rel=1e-7)
    # Below the descent height the whole landing is Descent from v_ε.
    assert landing_time(0.6, schedule, settings) == pytest.approx(_flown_descent(0.6, V_EPSILON, settings))
