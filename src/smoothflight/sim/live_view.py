"""What a live vehicle shows its clients: its clock, state, modes and current waypoint.

:class:`VehicleView` holds the vehicle's state and derives, without changing it, everything a
ground station reads (sim/live.py's ``LiveVehicle`` adds the clock's ticks and the commands):
positions of the skids in the mission's local NED frame, SI units, the flight mode from the FSM
state and the command in force (docs/live.md, "Modes"), and its sensors as the flight's faults
leave them (sim/sensor_health.py, sim/live_gps.py).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from enum import StrEnum

import numpy as np

from smoothflight.control.manual import Sticks
from smoothflight.fsm import Mode
from smoothflight.mission import Mission
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sensors import load_sensor_params
from smoothflight.sim.estimator import sensor_seed
from smoothflight.sim.live_events import FlightMode, LandedState
from smoothflight.sim.live_gps import GpsReading, LiveGps
from smoothflight.sim.live_reference import Reference
from smoothflight.sim.loop import SimSettings, Simulation
from smoothflight.sim.metrics import ned_velocity_at
from smoothflight.sim.sensor_health import SENSORS, SensorFaults, sensor_faults
from smoothflight.trajectory.plan import Plan

__all__ = [
    "GROUND_MODES",
    "ON_SKIDS_M",
    "ON_SKIDS_MPS",
    "Task",
    "VehicleView",
    "attitude_of",
    "on_skids",
    "skid_position",
    "velocity_of",
]

ON_SKIDS_M, ON_SKIDS_MPS = 0.05, 0.3
"""The landing detector's skid height and speed (ground contact holds them far lower)."""
GROUND_MODES = frozenset({Mode.OFF, Mode.GROUND, Mode.RUNUP})

StateLike = Sequence[float] | np.ndarray
"""A plant state in ``plant.state`` order: the live array or a log row's values."""


def skid_position(x: StateLike, cg_height_m: float) -> tuple[float, float, float]:
    """The skids' NED position (m) of the plant state ``x`` (its c.g.'s position)."""
    return (float(x[st.X]), float(x[st.Y]), float(x[st.Z] + cg_height_m))


def velocity_of(x: StateLike) -> tuple[float, float, float]:
    """The NED velocity (m/s) of the plant state ``x`` (body velocities turned by φ, θ, ψ)."""
    return ned_velocity_at(
        float(x[st.U]), float(x[st.V]), float(x[st.W]), float(x[st.PHI]), float(x[st.THETA]), float(x[st.PSI])
    )


def attitude_of(x: StateLike) -> tuple[float, float, float]:
    """φ, θ, ψ of the plant state ``x`` (ψ wrapped to [−π, π))."""
    return (float(x[st.PHI]), float(x[st.THETA]), float(math.remainder(x[st.PSI], 2.0 * math.pi)))


def on_skids(
    position_ned_m: tuple[float, float, float], velocity_ned_mps: tuple[float, float, float]
) -> bool:
    """The skids within ``ON_SKIDS_M`` of the ground, slower than ``ON_SKIDS_MPS``."""
    return -position_ned_m[2] < ON_SKIDS_M and math.hypot(*velocity_ned_mps) < ON_SKIDS_MPS


class Task(StrEnum):
    """Whose plan the FSM flies."""

    MISSION = "mission"
    TAKEOFF = "takeoff"
    RTL = "rtl"
    NONE = "none"
    """The vehicle's own plan is done (a takeoff that reached its height)."""


class VehicleView:
    """The live vehicle's state and what clients read of it."""

    def __init__(self, settings: SimSettings, params: prm.XCellParams | None) -> None:
        self._settings = settings
        self._params = params
        self._p = prm.to_array(params or prm.load_params())
        self._cg_height_m = float(self._p[prm.CG_HEIGHT])
        self.ts = settings.fsm.ts_s
        self._tick = 0
        self._arm_tick = 0
        self._sim: Simulation | None = None
        self._rest = st.ground_state(self._p)
        """The plant's state at rest while disarmed."""
        self._task = Task.MISSION
        self._mission: Mission | None = None
        self._plan: Plan | None = None
        self._current = 0
        self._hold: Reference | None = None
        """The external reference of a hold or of POSCTL, None while the FSM's own is flown."""
        self._offboard = False
        """OFFBOARD (GUIDED) is on: streamed setpoints are flown (sim/live_offboard.py)."""
        self._pilot_mode: FlightMode | None = None
        self.lost = ""
        """"" or why the flight was lost (the vehicle stopped, commands that fly refused)."""
        self._sensing: tuple[SimSettings, SensorFaults, LiveGps] | None = None

    @property
    def time_s(self) -> float:
        """Simulated time since boot (s)."""
        return self._tick * self.ts

    @property
    def tick(self) -> int:
        """T_s ticks since boot."""
        return self._tick

    @property
    def armed(self) -> bool:
        return self._sim is not None

    @property
    def mission(self) -> Mission | None:
        return self._mission

    @property
    def plan(self) -> Plan | None:
        """The current mission's plan (with any speed change)."""
        return self._plan

    @property
    def fsm_mode(self) -> Mode:
        return self._sim.fsm.mode if self._sim is not None else Mode.OFF

    @property
    def _state(self) -> np.ndarray:
        return self._sim.x if self._sim is not None else self._rest

    @property
    def position_ned_m(self) -> tuple[float, float, float]:
        """The skids' NED position (m) in the mission's local frame; altitude is −z."""
        return skid_position(self._state, self.cg_height_m)

    @property
    def cg_height_m(self) -> float:
        """The c.g.'s height above the skids (m)."""
        return self._cg_height_m

    @property
    def velocity_ned_mps(self) -> tuple[float, float, float]:
        return velocity_of(self._state)

    @property
    def attitude_rad(self) -> tuple[float, float, float]:
        """φ, θ, ψ (ψ wrapped to [−π, π))."""
        return attitude_of(self._state)

    @property
    def rates_rad_s(self) -> tuple[float, float, float]:
        x = self._state
        return (float(x[st.P]), float(x[st.Q]), float(x[st.R]))

    @property
    def rotor_speed_rad_s(self) -> float:
        return float(self._state[st.OMEGA])

    @property
    def fuel_kg(self) -> float:
        return float(self._state[st.FUEL])

    @property
    def fuel_capacity_kg(self) -> float:
        """A full tank (kg): each flight starts with the fuel the last one left."""
        return float(self._p[prm.FUEL_CAPACITY])

    @property
    def rotor_speed_nominal_rad_s(self) -> float:
        return float(self._p[prm.OMEGA_NOM])

    @property
    def controls(self) -> Sticks:
        """δ_col, δ_lon, δ_lat, δ_ped, δ_t of the last tick (zero at rest)."""
        if self._sim is None or self._sim.k == 0:
            return Sticks(0.0, 0.0, 0.0, 0.0, 0.0)
        return self._sim.applied

    @property
    def estimate_ned_m(self) -> tuple[float, float, float] | None:
        """The EKF's skid position x̂ (m), None without the estimator or before it starts."""
        estimate = self._sim.estimate if self._sim is not None else None
        if estimate is None:
            return None
        return (float(estimate[st.X]), float(estimate[st.Y]), float(estimate[st.Z] + self._p[prm.CG_HEIGHT]))

    def _sensors(self) -> tuple[SensorFaults, LiveGps]:
        """The sensor faults and the GPS receiver of the settings in force (a flight's while armed)."""
        sensing = self._sensing
        if sensing is None or sensing[0] is not self._settings:
            settings = self._settings
            faults = sensor_faults(settings.faults, self.ts)
            sensors = settings.estimator.sensors or load_sensor_params()
            gravity, cg_height = float(self._p[prm.GRAVITY]), float(self._p[prm.CG_HEIGHT])
            receiver = LiveGps(
                sensors, sensor_seed(settings.seed), gravity, cg_height, settings.faults, faults, self.ts
            )
            sensing = self._sensing = (settings, faults, receiver)
        return sensing[1], sensing[2]

    def sensor_faults_at(self, k: int) -> dict[str, str]:
        """The sensors a fault makes unavailable or wrong once the flight has flown ``k`` ticks (at
        its tick k − 1) → why (sim/sensor_health.py); none while disarmed (faults belong to a flight)."""
        if self._sim is None or k == 0:
            return {}
        return self._sensors()[0].faulty(k - 1)

    @property
    def sensor_faults_now(self) -> dict[str, str]:
        """:meth:`sensor_faults_at` the ticks flown so far."""
        sim = self._sim
        return {} if sim is None else self.sensor_faults_at(sim.k)

    def sensors_healthy_at(self, k: int) -> dict[str, bool]:
        """Each simulated sensor once the flight has flown ``k`` ticks: False while a fault makes
        it unavailable or wrong."""
        faulty = self.sensor_faults_at(k)
        return {name: name not in faulty for name in SENSORS}

    @property
    def sensors_healthy(self) -> dict[str, bool]:
        """:meth:`sensors_healthy_at` the ticks flown so far (all healthy while disarmed)."""
        sim = self._sim
        return self.sensors_healthy_at(0 if sim is None else sim.k)

    def gps_reading_at(self, k: int) -> GpsReading:
        """The GPS fix delivered once the flight has flown ``k`` ticks (sim/live_gps.py)."""
        receiver = self._sensors()[1]
        sim = self._sim
        if sim is not None:
            tick = receiver.measured_tick(k - 1)
            if tick >= 0:
                return receiver.reading(tick, sim.state_at(tick), (self._arm_tick + tick) * self.ts, True)
        now = self._tick if sim is None else self._arm_tick
        tick = max(receiver.measured_tick(now), 0)
        return receiver.reading(tick, self._rest, tick * self.ts, False)

    @property
    def gps_reading(self) -> GpsReading:
        """:meth:`gps_reading_at` the ticks flown so far."""
        sim = self._sim
        return self.gps_reading_at(0 if sim is None else sim.k)

    @property
    def current_waypoint(self) -> int:
        """The mission waypoint flown to (index, 0 = the ground start)."""
        sim = self._sim
        if sim is None or self._task is not Task.MISSION or sim.fsm.machine.plan is not self._plan:
            return self._current
        fsm = sim.fsm
        if fsm.mode in GROUND_MODES:
            return 1
        if fsm.mode is Mode.END:
            return fsm.machine.n
        if fsm.mode is Mode.HOVER and not fsm.rejoin:
            return fsm.i  # hovering at it
        return min(fsm.i + 1, fsm.machine.n)

    @property
    def landed_state(self) -> LandedState:
        return self.landed_state_with(self._on_skids)

    def landed_state_with(self, skids_down: Callable[[], bool]) -> LandedState:
        """The landed state, with ``skids_down`` saying whether the skids are on the ground (asked
        only in the air, in a state that does not say it)."""
        sim = self._sim
        if sim is None:
            return LandedState.UNDEFINED if self.lost else LandedState.ON_GROUND
        mode = sim.fsm.mode
        if mode in GROUND_MODES or (mode is Mode.END and self._on_ground()):
            return LandedState.ON_GROUND
        if mode is Mode.TAKEOFF and self._task is not Task.RTL and self._hold is None:
            return LandedState.TAKEOFF
        if mode in (Mode.WP_LAND, Mode.DESCENT):
            return LandedState.LANDING
        return LandedState.ON_GROUND if skids_down() else LandedState.IN_AIR

    @property
    def flight_mode(self) -> FlightMode:
        sim = self._sim
        if self._offboard:
            return FlightMode.OFFBOARD
        if sim is None:
            return FlightMode.READY
        if self._pilot_mode is not None:
            return self._pilot_mode
        if self._hold is not None:
            return FlightMode.LOITER
        mode = sim.fsm.mode
        if mode in GROUND_MODES or mode is Mode.END:
            return FlightMode.READY if self._on_ground() else FlightMode.LOITER
        if self._task is Task.RTL:
            return FlightMode.RTL
        if sim.safe_landing or mode in (Mode.WP_LAND, Mode.DESCENT):
            return FlightMode.LAND
        if self._task is Task.TAKEOFF or mode is Mode.TAKEOFF:
            return FlightMode.TAKEOFF
        return FlightMode.MISSION

    def _on_skids(self) -> bool:
        return on_skids(self.position_ned_m, self.velocity_ned_mps)

    def _on_ground(self) -> bool:
        """Disarmed, or armed and not yet flying, or landed."""
        sim = self._sim
        if sim is None:
            return True
        mode = sim.fsm.mode
        if mode in GROUND_MODES:
            return True
        return sim.fsm.mode is Mode.END and sim.state[st.Z] >= st.rest_z(self._p) - 0.05

    def _on_launch_pad(self) -> bool:
        """Armed, the launch gate closed or just opened: the takeoff has not begun."""
        return self._sim is not None and self._sim.fsm.mode in GROUND_MODES

    def _flying(self, task: Task) -> bool:
        """In the air with ``task``'s plan, not held by a command or a pilot."""
        return (
            self._sim is not None and not self._on_ground() and self._task is task
            and self._hold is None and self._pilot_mode is None and self._sim.fsm.mode is not Mode.END
        )

