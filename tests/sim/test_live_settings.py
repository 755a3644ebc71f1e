"""The live vehicle's settings: replaced between flights, kept by a flight in progress."""

from __future__ import annotations

from dataclasses import replace

import pytest

from smoothflight.fsm.config import FsmConfig
from smoothflight.sim.live import LiveVehicle, Refused


def test_settings_change_on_the_ground_and_not_while_armed():
    vehicle = LiveVehicle()
    vehicle.settings = replace(vehicle.settings, wind_mps=3.0)
    assert vehicle.settings.wind_mps == 3.0
    with pytest.raises(Refused, match=r"sample time is 0\.02 s, got 0\.01 s"):
        vehicle.settings = replace(vehicle.settings, fsm=FsmConfig(ts_s=0.01))
    vehicle.arm()
    with pytest.raises(Refused, match="disarm first"):
        vehicle.settings = replace(vehicle.settings, wind_mps=0.0)
    assert vehicle.settings.wind_mps == 3.0
