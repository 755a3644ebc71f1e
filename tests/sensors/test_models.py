"""Single-reading geometry: the sonar's slant range and its limits."""

from __future__ import annotations

import math

import pytest

from smoothflight.sensors.models import measure_sonar, sonar_true_range
from smoothflight.sensors.params import load_sensor_params
from smoothflight.sensors.trajectories import Helix

SONAR = load_sensor_params().sonar


def hovering(height_m, roll_rad=0.0, pitch_rad=0.0):
    return Helix(start_ned_m=(0.0, 0.0, -height_m), roll_rad=roll_rad, pitch_rad=pitch_rad).at(0.0)


def test_slant_range_through_tilt():
    slant, cos_tilt = sonar_true_range(hovering(2.0, 0.2, -0.1), ground_z_m=0.0)
    assert cos_tilt == pytest.approx(math.cos(0.2) * math.cos(0.1))
    assert slant == pytest.approx(2.0 / (math.cos(0.2) * math.cos(0.1)))


def test_ground_level_offsets_height():
    slant, _ = sonar_true_range(hovering(2.0), ground_z_m=0.5)
    assert slant == pytest.approx(2.5)


@pytest.mark.parametrize(
    ("height_m", "roll_rad", "in_range"),
    [
        (2.0, 0.0, True),
        (SONAR.range_max_m + 0.5, 0.0, False),
        (SONAR.range_min_m / 2, 0.0, False),
        (2.0, SONAR.max_tilt_rad + 0.05, False),
        (2.0, SONAR.max_tilt_rad - 0.05, True),
    ],
)
def test_sonar_limits(height_m, roll_rad, in_range):
    sample = measure_sonar(SONAR, hovering(height_m, roll_rad), 0.0, draw=0.0, tick=4)
    assert sample.in_range is in_range
    if in_range:
        assert sample.range_m == pytest.approx(height_m / math.cos(roll_rad))
    else:
        assert sample.range_m == SONAR.range_max_m
