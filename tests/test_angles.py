"""The angle wrap: [−π, π), the same angle, the same bits for floats, arrays and compiled code."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as hs

from smoothflight.angles import wrap_pi, wrap_pi_array
from smoothflight.control.autopilot import wrap_pi as compiled_wrap_pi
from smoothflight.fsm.heading import wrap as fsm_wrap

ANGLES = hs.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(ANGLES)
def test_the_wrapped_angle_is_in_range_and_points_the_same_way(angle):
    wrapped = wrap_pi(angle)
    assert -math.pi <= wrapped < math.pi
    turns = (angle - wrapped) / (2.0 * math.pi)
    assert abs(turns - round(turns)) <= 1e-9 * max(1.0, abs(turns))


def test_the_ends_of_the_range():
    assert wrap_pi(math.pi) == -math.pi
    assert wrap_pi(-math.pi) == -math.pi
    assert wrap_pi(0.0) == 0.0
    assert wrap_pi(3.0 * math.pi / 2.0) == -math.pi / 2.0


@given(hs.floats(min_value=-math.pi, max_value=math.pi, exclude_max=True))
def test_an_angle_inside_the_range_comes_back_unchanged(angle):
    assert wrap_pi(angle) == angle


@given(hs.lists(ANGLES, min_size=1, max_size=20))
def test_arrays_and_the_compiled_copies_give_the_floats_bits(angles):
    expected = [wrap_pi(angle) for angle in angles]
    assert wrap_pi_array(np.array(angles)).tolist() == expected
    assert [compiled_wrap_pi(angle) for angle in angles] == expected
    assert [fsm_wrap(angle) for angle in angles] == expected
