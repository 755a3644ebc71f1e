"""FsmConfig refuses parameters outside their range with a message naming the field."""

from __future__ import annotations

import math

import pytest

from smoothflight.errors import SmoothflightError
from smoothflight.fsm import FsmConfig, FsmConfigError
from smoothflight.trajectory.render import RenderMode


@pytest.mark.parametrize(
    ("field", "value"),
    [("ts_s", 0.0), ("ts_s", math.nan), ("rotor_tolerance", -0.1), ("brake_decel_mps2", math.inf),
     ("ground_time_s", -1.0), ("rejoin_hold_s", math.nan)],
)
def test_bad_parameters_are_refused_by_name(field, value):
    with pytest.raises(FsmConfigError, match=field) as caught:
        FsmConfig(**{field: value})
    assert isinstance(caught.value, SmoothflightError)


def test_zero_is_allowed_for_durations_and_heights():
    config = FsmConfig(ground_time_s=0.0, descent_lead_m=0.0, rejoin_hold_s=0.0)
    assert config.ground_time_s == 0.0


def test_render_mode_accepts_its_string_value():
    assert FsmConfig(render="paper").render is RenderMode.PAPER
