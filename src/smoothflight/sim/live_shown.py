"""What a live vehicle showed its clients at one tick of a compiled run, from the flight log.

A compiled run of ordinary ticks (``Simulation.fly_ordinary``) stops before any tick that would
change the FSM's state, the flight mode, the arming, the mission or the health monitor's verdict,
so over the run those stay what the vehicle shows after it; what moves is the plant's state and
the inputs δ, and the log holds them for every tick (row k: x(t_k) and δ_k, sim/log.py). A
:class:`Shown` is that tick's state and the δ in force then, read through the same functions as
``VehicleView`` reads the live state, the rest from the vehicle: a telemetry builder given one
makes the message it would have made at that tick (``LiveVehicle.shown_at``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

from smoothflight.control.manual import Sticks
from smoothflight.plant import state as st
from smoothflight.sim.live_events import FlightMode, LandedState
from smoothflight.sim.live_gps import GpsReading
from smoothflight.sim.live_offboard import Setpoints
from smoothflight.sim.live_view import attitude_of, on_skids, skid_position, velocity_of

if TYPE_CHECKING:
    from smoothflight.sim.live import LiveVehicle

__all__ = ["Shown"]


class Shown(NamedTuple):
    """The vehicle at boot time ``time_s``, after ``k`` ticks of its flight: plant state ``x`` (c.g.,
    ``plant.state`` order) and the sticks δ the tick before applied; the sensors' health and the GPS
    fix of that tick; modes and arming as ``vehicle`` shows them now.
    (An immutable tuple rather than a frozen dataclass: one is made per tick a stream is due at,
    some twenty per simulated second, and a tuple is made several times faster.)"""

    vehicle: LiveVehicle
    time_s: float
    k: int
    x: tuple[float, ...]
    controls: Sticks

    @property
    def position_ned_m(self) -> tuple[float, float, float]:
        return skid_position(self.x, self.vehicle.cg_height_m)

    @property
    def velocity_ned_mps(self) -> tuple[float, float, float]:
        return velocity_of(self.x)

    @property
    def attitude_rad(self) -> tuple[float, float, float]:
        return attitude_of(self.x)

    @property
    def rates_rad_s(self) -> tuple[float, float, float]:
        return self.x[st.P], self.x[st.Q], self.x[st.R]

    @property
    def rotor_speed_rad_s(self) -> float:
        return self.x[st.OMEGA]

    @property
    def fuel_kg(self) -> float:
        return self.x[st.FUEL]

    @property
    def fuel_capacity_kg(self) -> float:
        return self.vehicle.fuel_capacity_kg

    @property
    def estimate_ned_m(self) -> None:
        """A compiled run flies on the true state: there is no estimate."""
        return None

    @property
    def landed_state(self) -> LandedState:
        return self.vehicle.landed_state_with(
            lambda: on_skids(self.position_ned_m, self.velocity_ned_mps)
        )

    @property
    def armed(self) -> bool:
        return self.vehicle.armed

    @property
    def lost(self) -> str:
        return self.vehicle.lost

    @property
    def flight_mode(self) -> FlightMode:
        return self.vehicle.flight_mode

    @property
    def sensors_healthy(self) -> dict[str, bool]:
        return self.vehicle.sensors_healthy_at(self.k)

    @property
    def gps_reading(self) -> GpsReading:
        return self.vehicle.gps_reading_at(self.k)

    @property
    def setpoints(self) -> Setpoints:
        return self.vehicle.setpoints
