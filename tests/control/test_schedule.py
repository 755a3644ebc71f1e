"""Gain scheduling with Hermite (α = 0) transitions, §5."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.control.pid import ControlError, PidGains, PidLimits, PidState, pid_step
from smoothflight.control.schedule import (
    MODE_NAMES,
    SPEED_QUANTUM_MPS,
    GainTable,
    SchedulerState,
    hermite_blend,
    schedule_step,
    transition_tick,
)

H = 0.02
INF = math.inf


def table(transition_s=1.0):
    sets = {
        "hover": (PidGains(1.0, INF, 0.1, 10.0), PidGains(0.5, 2.0, 0.0, 10.0)),
        "fast": (PidGains(3.0, INF, 0.3, 5.0), PidGains(1.5, 0.5, 0.0, 10.0)),
    }
    modes = ("hover",) * 5 + ("fast",) + ("hover",) * 4
    return GainTable(("a", "b"), sets, modes, transition_s)


@given(st.floats(0, 1))
def test_blend_is_the_alpha0_cardinal_segment(tau):
    # The cardinal segment of Eq. 2 from 0 to 1 with α = 0: p(0) = 0, p(1) = 1, p'(0) = p'(1) = 0
    # → p(u) = 3u² − 2u³ (solving a + b = 1, 3a + 2b = 0).
    assert hermite_blend(tau) == pytest.approx(3 * tau**2 - 2 * tau**3, abs=1e-15)


def test_blend_endpoints_flat_tangents_and_clipping():
    assert (hermite_blend(0.0), hermite_blend(1.0), hermite_blend(0.5)) == (0.0, 1.0, 0.5)
    eps = 1e-6
    assert hermite_blend(eps) / eps < 1e-5
    assert (1.0 - hermite_blend(1.0 - eps)) / eps < 1e-5
    assert (hermite_blend(-3.0), hermite_blend(7.0)) == (0.0, 1.0)


def test_every_parameter_follows_the_closed_form_over_the_transition_time():
    t = table(transition_s=0.5)
    state = SchedulerState(t, 4)
    assert schedule_step(t, state, 4, H) == t.sets["hover"]
    switch = schedule_step(t, state, 5, H)
    assert switch == t.sets["hover"]
    n = round(0.5 / H)
    for k in range(1, n + 1):
        gains = schedule_step(t, state, 5, H)
        tau = k * H / 0.5
        h = 3 * tau**2 - 2 * tau**3
        for g, g0, g1 in zip(gains, t.sets["hover"], t.sets["fast"], strict=True):
            for field in ("kp", "td_s", "kd"):
                a, b = getattr(g0, field), getattr(g1, field)
                assert getattr(g, field) == pytest.approx(a + (b - a) * h, abs=1e-12)
        assert gains[0].ti_s == INF
        assert gains[1].ti_s == pytest.approx(2.0 + (0.5 - 2.0) * h, abs=1e-12)
    assert gains == t.sets["fast"]
    assert schedule_step(t, state, 5, H) == t.sets["fast"]


def test_zero_transition_time_switches_on_the_next_tick():
    t = table(transition_s=0.0)
    state = SchedulerState(t, 4)
    schedule_step(t, state, 5, H)
    assert schedule_step(t, state, 5, H) == t.sets["fast"]


def test_a_mode_change_mid_transition_starts_from_the_parameters_reached():
    t = table(transition_s=1.0)
    state = SchedulerState(t, 4)
    schedule_step(t, state, 5, H)
    for _ in range(20):
        reached = schedule_step(t, state, 5, H)
    assert schedule_step(t, state, 4, H) == reached
    kp0 = reached[0].kp
    for k in range(1, 51):
        back = schedule_step(t, state, 4, H)
        tau = k * H
        assert back[0].kp == pytest.approx(kp0 + (1.0 - kp0) * (3 * tau**2 - 2 * tau**3), abs=1e-12)
    assert back == t.sets["hover"]


def test_pid_output_has_no_step_during_a_gain_set_change():
    # Constant error, constant measurement: with the Kp compensation the output moves only by the
    # integral increments Σ Kp_k h / Ti_k e (closed form from the blended parameters), although Kp
    # triples along the way.
    t = table(transition_s=0.4)
    state = SchedulerState(t, 4)
    pid = PidState(i=0.1)
    limits = PidLimits(-10.0, 10.0, 0.5)
    e = 0.3
    expected = 0.1 + 0.5 * e
    for k in range(60):
        gains = schedule_step(t, state, 4 if k < 10 else 5, H)[1]
        assert pid_step(pid, gains, limits, H, e, 0.0) == pytest.approx(expected, abs=1e-12)
        expected += gains.kp * H / gains.ti_s * e


def test_pid_with_derivative_has_no_step_during_a_gain_set_change():
    # A moving measurement and a scheduled Kp 1 → 3, Td 0.1 → 0.3, Kd 10 → 5 over 0.5 s. Without the
    # compensation, P = Kp e would step by up to max|ΔKp| e per tick, max|ΔKp| = 2 · 1.5 h / 0.5
    # (h'(τ) peaks at 1.5); with it, each tick moves by the tracking terms only, under half that.
    t = table(transition_s=0.5)
    state = SchedulerState(t, 4)
    pid = PidState()
    limits = PidLimits(-10.0, 10.0, 0.5)
    out, errors = [], []
    for k in range(100):
        y = 0.5 * math.sin(0.5 * k * H)
        gains = schedule_step(t, state, 4 if k < 30 else 5, H)[0]
        out.append(pid_step(pid, gains, limits, H, 1.0, y))
        errors.append(1.0 - y)
    steps = [abs(b - a) for a, b in itertools.pairwise(out)]
    uncompensated = 2.0 * 1.5 * H / 0.5 * min(errors[30:60])
    assert max(steps[30:60]) < 0.5 * uncompensated


def test_table_refuses_unknown_sets_missing_loops_and_mixed_integral_action():
    sets = {"hover": (PidGains(1.0, INF, 0.0, 10.0),)}
    with pytest.raises(ControlError, match="unknown gain set 'x'"):
        GainTable(("a",), sets, ("hover",) * 9 + ("x",), 1.0)
    with pytest.raises(ControlError, match="for each of the 10 modes"):
        GainTable(("a",), sets, ("hover",) * 9, 1.0)
    with pytest.raises(ControlError, match="2 loops"):
        GainTable(("a", "b"), sets, ("hover",) * 10, 1.0)
    mixed = {"hover": sets["hover"], "fast": (PidGains(1.0, 2.0, 0.0, 10.0),)}
    with pytest.raises(ControlError, match=r"fast\.a: Ti must be inf"):
        GainTable(("a",), mixed, ("hover",) * 10, 1.0)
    with pytest.raises(ControlError, match="transition time"):
        GainTable(("a",), sets, ("hover",) * 10, -1.0)


def test_mode_names_follow_the_architecture():
    assert MODE_NAMES.index("Hover") == 4 and MODE_NAMES.index("Pilot_assist") == 8
    assert MODE_NAMES[0] == "Off" and MODE_NAMES[9] == "End"


def speed_table(transition_s=1.0):
    sets = {
        "hover": (PidGains(1.0, INF, 0.1, 10.0), PidGains(0.5, 2.0, 0.0, 10.0)),
        "slow": (PidGains(2.0, INF, 0.2, 10.0), PidGains(1.0, 1.0, 0.0, 10.0)),
        "fast": (PidGains(4.0, INF, 0.1, 10.0), PidGains(0.5, 3.0, 0.0, 10.0)),
    }
    modes = ("hover",) * 5 + ("forward",) + ("hover",) * 4
    return GainTable(("a", "b"), sets, modes, transition_s, {"forward": ((0.0, "slow"), (10.0, "fast"))})


@given(st.floats(-5.0, 30.0))
def test_a_speed_scheduled_set_is_the_linear_interpolation_held_beyond_its_ends(speed):
    t = speed_table()
    fraction = min(max(speed / 10.0, 0.0), 1.0)
    a, b = t.gains_at("forward", speed)
    assert a.kp == pytest.approx(2.0 + 2.0 * fraction) and a.td_s == pytest.approx(0.2 - 0.1 * fraction)
    assert a.ti_s == INF
    assert b.kp == pytest.approx(1.0 - 0.5 * fraction) and b.ti_s == pytest.approx(1.0 + 2.0 * fraction)


def test_in_the_scheduled_mode_the_gains_follow_the_speed_in_quantum_steps():
    t = speed_table(transition_s=0.0)
    state = SchedulerState(t, 5, speed_mps=4.0)
    assert schedule_step(t, state, 5, H, 4.0)[0].kp == pytest.approx(2.8)
    # Below the quantum nothing moves; at it the gains are those of the new speed, at once.
    assert schedule_step(t, state, 5, H, 4.0 + 0.9 * SPEED_QUANTUM_MPS)[0].kp == pytest.approx(2.8)
    assert schedule_step(t, state, 5, H, 6.0)[0].kp == pytest.approx(3.2)
    assert schedule_step(t, state, 5, H, 20.0)[0].kp == pytest.approx(4.0)


def test_a_transition_into_the_scheduled_set_arrives_at_the_gains_of_the_speed_flown():
    t = speed_table(transition_s=1.0)
    state = SchedulerState(t, 4)
    schedule_step(t, state, 5, H, 5.0)
    for _ in range(24):
        schedule_step(t, state, 5, H, 5.0)
    halfway = schedule_step(t, state, 5, H, 5.0)[0].kp
    assert halfway == pytest.approx(1.0 + (3.0 - 1.0) * hermite_blend(0.5))
    for _ in range(40):
        gains = schedule_step(t, state, 5, H, 8.0)
    assert gains[0].kp == pytest.approx(3.6) and gains[1].ti_s == pytest.approx(2.6)


def test_speed_schedules_refuse_unknown_sets_and_speeds_that_do_not_rise():
    sets = {"hover": (PidGains(1.0, INF, 0.0, 10.0),)}
    modes = ("hover",) * 5 + ("forward",) + ("hover",) * 4
    with pytest.raises(ControlError, match="unknown gain set 'x'"):
        GainTable(("a",), sets, modes, 1.0, {"forward": ((0.0, "x"),)})
    with pytest.raises(ControlError, match="must rise"):
        GainTable(("a",), sets, modes, 1.0, {"forward": ((5.0, "hover"), (5.0, "hover"))})
    with pytest.raises(ControlError, match="unknown gain set 'forward'"):
        GainTable(("a",), sets, modes, 1.0)


def test_the_compiled_transition_tick_is_schedule_steps_blend_bit_for_bit():
    """Every tick of a transition between two sets: ``transition_tick`` writes the gains
    ``schedule_step`` returns, and says settled on the tick they reach the new set."""
    t = table()
    state = SchedulerState(t, 4)
    schedule_step(t, state, 4, H)
    schedule_step(t, state, 5, H)  # the switch: τ = 0
    start, target = np.array(state.start), np.array(state.target)
    changing = np.zeros(len(t.loops))
    changing[list(state.changing)] = 1.0
    assert changing.any()
    gains = np.zeros((len(t.loops) + 3, 4))
    ticks = 0
    while True:
        expected = schedule_step(t, state, 5, H)
        ticks += 1
        settled = transition_tick(start, target, changing, gains, ticks, H, t.transition_s)
        assert gains[:len(t.loops)].tobytes() == np.array(expected).tobytes()
        assert settled == (state.current is state.target)
        if settled:
            break
    assert ticks == pytest.approx(t.transition_s / H, abs=1)
