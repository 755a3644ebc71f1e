"""Which simulated sensors a flight's faults make unavailable or wrong, tick by tick.

This is the simulator's truth about its sensors, what ``serve`` reports in SYS_STATUS's health bits
(docs/link.md), not what an onboard monitor could detect. The vehicle has a GPS, a gyro, an
accelerometer, a magnetometer and a barometer, with or without the EKF on board: without it the
FSM and the autopilot fly on the true state, but the sensors are still simulated for the link, and
the same faults make the same sensors unhealthy. A sensor is faulty while:

- a ``SensorOutage`` of it is in its window (unavailable);
- a ``StateBias`` is on a state it measures, from the bias's start (wrong): x, y, u, v, w the GPS
  (position and velocity), z the barometer (the height is flown on it, as PX4's default height
  source), φ and θ the accelerometer (gravity levels the attitude), ψ the magnetometer, p, q, r
  the gyro. Ω is the rotor's speed sensor, which SYS_STATUS has no bit for.

White noise on the state (``StateNoise``) is no sensor fault: every sensor has noise, the suite's
own (data/sensors.yaml) included, and a noisier one still measures. Wind, actuator faults and a
power loss leave the sensors alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from smoothflight.sim.faults import Faults, tick_of

__all__ = ["BIASED_SENSOR", "SENSORS", "SENSOR_LABELS", "SensorFaults", "sensor_faults"]

SENSORS = ("gps", "gyro", "accel", "mag", "baro")
"""The vehicle's sensors, by the names SYS_STATUS's bits are mapped from (link/streams.py)."""
SENSOR_LABELS = {"gps": "GPS", "gyro": "gyro", "accel": "accelerometer", "mag": "magnetometer",
                 "baro": "barometer"}
"""How a sensor is named in the vehicle's messages."""

BIASED_SENSOR = {
    "x": "gps", "y": "gps", "u": "gps", "v": "gps", "w": "gps", "z": "baro",
    "phi": "accel", "theta": "accel", "psi": "mag", "p": "gyro", "q": "gyro", "r": "gyro",
}
"""The sensor a bias on each state makes wrong (module docstring); Ω has none."""


@dataclass(frozen=True)
class SensorFaults:
    """A flight's sensor faults as windows of ticks: (sensor, first tick, end tick or inf, why)."""

    windows: tuple[tuple[str, int, float, str], ...] = ()

    def faulty(self, k: int) -> dict[str, str]:
        """The sensors faulty at tick k → the first fault's reason ("outage", "bias on x")."""
        found: dict[str, str] = {}
        for sensor, first, end, why in self.windows:
            if first <= k < end and sensor not in found:
                found[sensor] = why
        return found

    def next_change(self, k: int) -> float:
        """The first tick after k at which a window begins or ends (inf when none does)."""
        edges = (edge for _, first, end, _ in self.windows for edge in (first, end) if edge > k)
        return min(edges, default=math.inf)

    def out(self, sensor: str, k: int) -> bool:
        """``sensor`` delivers nothing at tick k (an outage)."""
        windows = self.windows
        return any(s == sensor and first <= k < end and why == "outage" for s, first, end, why in windows)


def sensor_faults(faults: Faults, ts: float) -> SensorFaults:
    """The sensor windows of ``faults`` for a flight sampled every ``ts``."""
    windows: list[tuple[str, int, float, str]] = [
        (o.sensor, *o.ticks(ts), "outage") for o in faults.outages
    ]
    bias = faults.bias
    if bias is not None:
        first = tick_of(bias.start_s, ts)
        for name, value in bias.offsets:
            sensor = BIASED_SENSOR.get(name)
            if sensor is not None and value != 0.0:
                windows.append((sensor, first, math.inf, f"bias on {name}"))
    return SensorFaults(tuple(windows))
