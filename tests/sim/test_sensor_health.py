"""Which sensors a flight's faults make faulty, tick by tick, derived by hand from the faults."""

from __future__ import annotations

import math

from smoothflight.sim.faults import Faults, SensorOutage, StateBias, StateNoise
from smoothflight.sim.sensor_health import sensor_faults

TS = 0.02


def test_an_outage_is_faulty_from_its_first_tick_to_before_its_end():
    faults = sensor_faults(Faults(outages=(SensorOutage("gps", 1.0, 0.5),)), TS)
    # 1.0 s is tick 50, 1.5 s tick 75.
    assert faults.faulty(49) == {} and faults.faulty(75) == {}
    assert faults.faulty(50) == {"gps": "outage"} and faults.faulty(74) == {"gps": "outage"}
    assert faults.out("gps", 60) and not faults.out("mag", 60) and not faults.out("gps", 75)


def test_an_outage_without_a_duration_lasts_to_the_end():
    faults = sensor_faults(Faults(outages=(SensorOutage("baro", 3.0),)), TS)
    assert faults.faulty(149) == {} and faults.faulty(10**7) == {"baro": "outage"}


def test_a_bias_makes_the_sensor_of_its_state_wrong_from_its_start():
    bias = StateBias((("z", 0.5), ("psi", math.radians(5.0)), ("x", 0.0), ("Omega", 3.0)), start_s=2.0)
    faults = sensor_faults(Faults(bias=bias), TS)
    assert faults.faulty(99) == {}
    assert faults.faulty(100) == {"baro": "bias on z", "mag": "bias on psi"}  # x by 0 is no bias
    assert not faults.out("baro", 100)  # wrong, not silent
    for name, sensor in (("u", "gps"), ("theta", "accel"), ("q", "gyro")):
        faulty = sensor_faults(Faults(bias=StateBias(((name, 0.1),))), TS).faulty(0)
        assert faulty == {sensor: f"bias on {name}"}


def test_noise_is_no_sensor_fault():
    assert sensor_faults(Faults(noise=StateNoise(1.0, 1.0, 0.1, 0.1)), TS).faulty(0) == {}
