"""What the live vehicle showed at each tick of a compiled run (``LiveVehicle.shown_at``), read
from the log rows afterwards, against what the same vehicle shows flown tick by tick."""

from __future__ import annotations

import pytest

from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.sim.live import LiveVehicle
from smoothflight.sim.loop import SimSettings

SHOWN = (
    "time_s", "position_ned_m", "velocity_ned_mps", "attitude_rad", "rates_rad_s", "rotor_speed_rad_s",
    "fuel_kg", "fuel_capacity_kg", "controls", "estimate_ned_m", "landed_state", "armed", "lost",
    "flight_mode", "sensors_healthy",
)


def _vehicle() -> LiveVehicle:
    vehicle = LiveVehicle(SimSettings(seed=0, wind_mps=1.0), load_mission(example("hover")))
    vehicle.start_mission()
    return vehicle


def _view(shown) -> tuple:
    return tuple(getattr(shown, name) for name in SHOWN)


def test_each_tick_of_a_compiled_run_shows_what_the_tick_by_tick_vehicle_showed():
    stepped = _vehicle()
    seen = {}
    for _ in range(2500):
        stepped.step()
        seen[stepped.tick] = _view(stepped)
    batched = _vehicle()
    compared = runs = 0
    while batched.tick < 2500:
        start = batched.tick
        flown = batched.advance(min(50, 2500 - start))
        runs += flown > 1
        ticks = list(range(start + 1, start + flown + 1))
        for tick, shown in zip(ticks, batched.shown_at(ticks), strict=True):
            assert _view(shown) == seen[tick], f"tick {tick}"
            compared += 1
    assert compared == 2500 and runs > 20


def test_ticks_outside_the_flight_in_progress_are_refused():
    vehicle = _vehicle()
    for _ in range(10):
        vehicle.step()
    with pytest.raises(ValueError, match="not all ticks"):
        vehicle.shown_at([vehicle.tick + 1])
    with pytest.raises(ValueError, match="not all ticks"):
        vehicle.shown_at([0])
