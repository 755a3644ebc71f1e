"""The live vehicle: the closed loop of ``sim.loop`` run without end, commanded between ticks.

A :class:`LiveVehicle` has a boot clock that runs from its creation, one T_s per :meth:`step`.
Disarmed it rests on the ground (nothing is integrated). :meth:`LiveVehicle.arm` starts a flight:
a ``Simulation`` of the current plan, from Off, whose Runup waits at rotor speed behind the
launch gate until a mission start or a takeoff opens it. Arming and starting before the first
tick flies exactly ``sim.loop.fly``'s flight (its log bit for bit); the flight's log time counts
from the arm.

Commands act between ticks through the loop's hooks (``Simulation``): a new FSM state (a new
plan, a redirect to a waypoint), an external reference (hold, POSCTL: sim/live_reference.py),
the pilot's sticks (MANUAL), a commanded safe landing (land: hold, then descend where it is).
A new plan is flown from where the vehicle is: the FSM is put in Hover at the reference in
force, braking from its velocity, with its rejoin flag set, so after ``rejoin_hold_s`` it rejoins
the new plan towards the chosen waypoint along fsm/rejoin.py's segment, as after Pilot_assist.
The vehicle's own plans (takeoff, return) are in sim/live_plans.py. The design is docs/live.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum, StrEnum

import numpy as np

from smoothflight.control.autopilot import AutopilotConfig
from smoothflight.control.manual import STICK_LIMIT, Sticks
from smoothflight.envelope import max_velocity_jump_mps
from smoothflight.errors import SmoothflightError
from smoothflight.fsm import Event, FsmState, Mode
from smoothflight.fsm.curve import speed
from smoothflight.fsm.heading import initial_heading
from smoothflight.fsm.state import make_machine
from smoothflight.mission import Mission, Settings
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sim.live_plans import return_plan, speed_plan, takeoff_plan
from smoothflight.sim.live_reference import Reference, brake_step, outputs, posctl_step
from smoothflight.sim.loop import EndReason, Flight, SimSettings, Simulation
from smoothflight.sim.metrics import ned_velocity
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan, PlanOptions

__all__ = ["STICK_TIMEOUT_S", "FlightMode", "LandedState", "LiveEvent", "LiveVehicle", "Refused"]

STICK_TIMEOUT_S = 1.0
"""MANUAL or POSCTL without stick input for this long (simulated) holds position."""
MANUAL_AUTHORITY = 0.1
"""δ change at full stick in MANUAL, each axis, around the sticks applied at the takeover (the
X-Cell's trim δ_lon is ≈ 0; a tenth of the travel tilts it by several degrees)."""
MAX_TAKEOFF_ALT_M = 100.0
"""Highest takeoff or return altitude a command may ask for (m)."""
_GROUND_MODES = frozenset({Mode.OFF, Mode.GROUND, Mode.RUNUP})


class FlightMode(StrEnum):
    """What a ground station shows (PX4's names); the link maps it to PX4's custom_mode."""

    READY = "AUTO.READY"
    TAKEOFF = "AUTO.TAKEOFF"
    MISSION = "AUTO.MISSION"
    LOITER = "AUTO.LOITER"
    LAND = "AUTO.LAND"
    RTL = "AUTO.RTL"
    MANUAL = "MANUAL"
    POSCTL = "POSCTL"


class LandedState(IntEnum):
    """MAV_LANDED_STATE."""

    UNDEFINED = 0
    ON_GROUND = 1
    IN_AIR = 2
    TAKEOFF = 3
    LANDING = 4


class Refused(SmoothflightError):
    """A command known but not allowed now; ``str(error)`` is the one-line reason."""


@dataclass(frozen=True)
class LiveEvent:
    """Something a ground station is told: an FSM transition, a waypoint reached, a landing."""

    t_s: float
    """Boot time (simulated) of the event."""
    kind: str
    """"transition" | "reached" | "completed" | "landed" | "disarmed" | "lost" | "notice"."""
    text: str
    waypoint: int = -1
    """For "reached": the mission waypoint's index (0 = the ground start)."""


class _Task(StrEnum):
    """Whose plan the FSM flies."""

    MISSION = "mission"
    TAKEOFF = "takeoff"
    RTL = "rtl"


class LiveVehicle:
    """The simulated vehicle ``smoothflight serve`` runs (module docstring; docs/live.md)."""

    def __init__(
        self,
        settings: SimSettings | None = None,
        mission: Mission | None = None,
        options: PlanOptions | None = None,
        autopilot: AutopilotConfig | None = None,
        params: prm.XCellParams | None = None,
        takeoff_alt_m: float = 2.5,
    ) -> None:
        self._settings = settings or SimSettings()
        self._options = options or PlanOptions()
        self._autopilot, self._params = autopilot, params
        self._p = prm.to_array(params or prm.load_params())
        self.ts = self._settings.fsm.ts_s
        self._tick = 0
        self._arm_tick = 0
        self._sim: Simulation | None = None
        self._flights: list[Flight] = []
        self._events: list[LiveEvent] = []
        self._seen = 0
        self._flown = False
        self._rest = st.ground_state(self._p)
        self._task = _Task.MISSION
        self._mission: Mission | None = None
        self._plan: Plan | None = None
        self._current = 0
        self._hold: Reference | None = None
        self._pilot_mode: FlightMode | None = None
        self._stick_values = (0.0, 0.0, 0.5, 0.0)
        self._stick_tick = 0
        self._trim: Sticks | None = None
        self._landing = ""
        self.lost = ""
        self.takeoff_alt_m = takeoff_alt_m
        self.return_alt_m = 10.0
        """RTL climbs to this height (m) first when it is lower (PX4's RTL_RETURN_ALT)."""
        self.cruise_speed_mps = 5.0
        """The return leg's speed (m/s)."""
        if mission is not None:
            self.set_mission(mission)

    # ------------------------------------------------------------------ what clients see

    @property
    def time_s(self) -> float:
        """Simulated time since boot (s)."""
        return self._tick * self.ts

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
    def options(self) -> PlanOptions:
        return self._options

    @options.setter
    def options(self, options: PlanOptions) -> None:
        """New smoothing: the mission is planned again; refused while it is being flown."""
        if self._flying(_Task.MISSION):
            raise Refused("smoothing: cannot change while the mission is being flown")
        plan = flyable_plan(self._mission, options) if self._mission is not None else None
        self._options, self._plan = options, plan

    @property
    def settings(self) -> SimSettings:
        """The settings every flight starts with (wind, seed, FSM parameters...)."""
        return self._settings

    @settings.setter
    def settings(self, settings: SimSettings) -> None:
        """New settings for the next flight; refused while armed (a flight keeps its wind series
        and its machine's parameters to the end)."""
        if self._sim is not None:
            raise Refused("settings: disarm first (a flight keeps the settings it started with)")
        if settings.fsm.ts_s != self.ts:
            raise Refused(f"settings: the sample time is {self.ts:g} s, got {settings.fsm.ts_s:g} s")
        self._settings = settings

    @property
    def takeoff_alt_m(self) -> float:
        """MIS_TAKEOFF_ALT: the takeoff command's default height (m)."""
        return self._takeoff_alt_m

    @takeoff_alt_m.setter
    def takeoff_alt_m(self, alt_m: float) -> None:
        self._takeoff_alt_m = _altitude(alt_m, "takeoff altitude")

    @property
    def fsm_mode(self) -> Mode:
        return self._sim.fsm.mode if self._sim is not None else Mode.OFF

    @property
    def _state(self) -> np.ndarray:
        return self._sim.x if self._sim is not None else self._rest

    @property
    def position_ned_m(self) -> tuple[float, float, float]:
        """The skids' NED position (m) in the mission's local frame; altitude is −z."""
        x = self._state
        return (float(x[st.X]), float(x[st.Y]), float(x[st.Z] + self._p[prm.CG_HEIGHT]))

    @property
    def velocity_ned_mps(self) -> tuple[float, float, float]:
        x = self._state
        n, e, d = ned_velocity(*(np.array([x[j]]) for j in (st.U, st.V, st.W, st.PHI, st.THETA, st.PSI)))
        return (float(n[0]), float(e[0]), float(d[0]))

    @property
    def attitude_rad(self) -> tuple[float, float, float]:
        """φ, θ, ψ (ψ wrapped to [−π, π))."""
        x = self._state
        return (float(x[st.PHI]), float(x[st.THETA]), float(math.remainder(x[st.PSI], 2.0 * math.pi)))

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

    @property
    def sensors_healthy(self) -> dict[str, bool]:
        """The simulated sensors are always present and healthy (faults act on the state, not on
        these flags)."""
        return {name: True for name in ("gps", "gyro", "accel", "mag", "baro")}

    @property
    def current_waypoint(self) -> int:
        """The mission waypoint flown to (index, 0 = the ground start)."""
        sim = self._sim
        if sim is None or self._task is not _Task.MISSION or sim.fsm.machine.plan is not self._plan:
            return self._current
        fsm = sim.fsm
        if fsm.mode in _GROUND_MODES:
            return 1
        if fsm.mode is Mode.END:
            return fsm.machine.n
        if fsm.mode is Mode.HOVER and not fsm.rejoin:
            return fsm.i + 1 if fsm.ticks * self.ts >= fsm.machine.hover_times[fsm.i] else fsm.i
        return min(fsm.i + 1, fsm.machine.n)

    @property
    def landed_state(self) -> LandedState:
        sim = self._sim
        if sim is None:
            return LandedState.UNDEFINED if self.lost else LandedState.ON_GROUND
        mode = sim.fsm.mode
        if mode in _GROUND_MODES or (mode is Mode.END and self._on_ground()):
            return LandedState.ON_GROUND
        if mode is Mode.TAKEOFF and self._task is not _Task.RTL and self._hold is None:
            return LandedState.TAKEOFF
        if mode in (Mode.WP_LAND, Mode.DESCENT):
            return LandedState.LANDING
        return LandedState.IN_AIR

    @property
    def flight_mode(self) -> FlightMode:
        sim = self._sim
        if sim is None:
            return FlightMode.READY
        if self._pilot_mode is not None:
            return self._pilot_mode
        if self._hold is not None:
            return FlightMode.LOITER
        mode = sim.fsm.mode
        if mode in _GROUND_MODES or mode is Mode.END:
            return FlightMode.READY if self._on_ground() else FlightMode.LOITER
        if self._task is _Task.RTL:
            return FlightMode.RTL
        if sim.safe_landing or mode in (Mode.WP_LAND, Mode.DESCENT):
            return FlightMode.LAND
        if self._task is _Task.TAKEOFF or mode is Mode.TAKEOFF:
            return FlightMode.TAKEOFF
        return FlightMode.MISSION

    def events(self) -> list[LiveEvent]:
        """The events since the last call (drained)."""
        events, self._events = self._events, []
        return events

    def flights(self) -> list[Flight]:
        """The flights flown so far; one in progress is finished as ``INTERRUPTED`` and the vehicle
        stops with it (call this when the vehicle is shut down)."""
        if self._sim is not None:
            self._flights.append(self._sim.finish())
            self._sim = None
            self.lost = self.lost or "shut down with a flight in progress"
        return list(self._flights)

    # ------------------------------------------------------------------ the clock

    def step(self) -> None:
        """One T_s: the flight's tick when armed, else rest (the boot clock only)."""
        self._tick += 1
        sim = self._sim
        if sim is None:
            return
        if sim.k + 2 >= sim.rows:
            sim.grow(2 * sim.rows)
        self._before_tick(sim)
        sim.step()
        self._after_tick(sim)

    def _before_tick(self, sim: Simulation) -> None:
        pilot = self._pilot_mode
        if pilot is not None and (self._tick - self._stick_tick) * self.ts > STICK_TIMEOUT_S + 1e-9:
            self._notice(f"no stick input for {STICK_TIMEOUT_S:g} s: holding")
            self._start_hold()
            pilot = None
        forward, right, throttle, yaw = self._stick_values
        if pilot is FlightMode.POSCTL and self._hold is not None:
            self._hold = posctl_step(self._hold, forward, right, 2.0 * throttle - 1.0, yaw, self.ts)
            sim.external = outputs(self._hold, Mode.WP_FOLLOW)
        elif pilot is FlightMode.MANUAL and self._trim is not None:
            trim, k = self._trim, MANUAL_AUTHORITY
            sim.sticks = Sticks(
                _clip(trim.col + k * (2.0 * throttle - 1.0)), _clip(trim.lon - k * forward),
                _clip(trim.lat + k * right), _clip(trim.ped + k * yaw), trim.t,
            )
        elif self._hold is not None:
            self._hold = brake_step(self._hold, self.ts, self._settings.fsm.brake_decel_mps2)
            sim.external = outputs(self._hold, Mode.HOVER)

    def _after_tick(self, sim: Simulation) -> None:
        self._drain_fsm(sim)
        if sim.safe_landing and sim.safe_landing != self._landing and self._hold is not None:
            self._release()  # the health monitor's safe landing overrides a hold
        fsm = sim.fsm
        if not sim.ended and self._hold is None and self._pilot_mode is None:
            topped = self._task is _Task.TAKEOFF and fsm.mode is Mode.HOVER
            if topped or (fsm.mode is Mode.END and not self._on_ground()):
                self._start_hold()
        if sim.ended:
            self._end_flight(sim)

    def _drain_fsm(self, sim: Simulation) -> None:
        fsm = sim.fsm
        new = fsm.events[self._seen:]
        self._seen = len(fsm.events)
        t0 = self._arm_tick * self.ts
        for event in new:
            text = f"{event.source.label} → {event.target.label}"
            if event.target is Mode.HOVER:
                text += f" at {-fsm.z:.1f} m"
            self._emit("transition", text, t0 + event.t_s)
            if self._task is not _Task.MISSION or fsm.machine.plan is not self._plan or sim.safe_landing:
                continue
            waypoint = _reached(event, fsm.machine.plan.mission)
            if waypoint >= 0:
                self._emit("reached", f"reached WP {waypoint}", t0 + event.t_s, waypoint)
            if event.target is Mode.END and (waypoint >= 0 or event.source is Mode.HOVER):
                self._emit("completed", "mission completed", t0 + event.t_s)

    def _end_flight(self, sim: Simulation) -> None:
        flight = sim.finish()
        self._flights.append(flight)
        self._sim = None
        self._reset_commands()
        if flight.end is EndReason.END:
            x = sim.x
            fuel = float(x[st.FUEL])
            self._rest = st.ground_state(self._p, float(x[st.X]), float(x[st.Y]), psi_rad=float(x[st.PSI]))
            self._rest[st.FUEL] = fuel
            self._flown = True
            self._emit("landed", "landed")
            self._emit("disarmed", "disarmed after landing")
        else:
            self.lost = flight.detail
            self._rest = sim.x.copy()
            self._emit("lost", f"flight lost: {flight.end.value}")

    # ------------------------------------------------------------------ commands

    def set_mission(self, mission: Mission) -> None:
        """The vehicle's mission, planned as ``fly`` plans it (a refused mission raises the
        planner's error and the previous one stays). In flight only while holding: it is then
        flown from the hover point on the next mission start."""
        if self._flying(_Task.MISSION):
            raise Refused("a mission is being flown: hold (AUTO.LOITER) before uploading another")
        plan = flyable_plan(mission, self._options)
        self._mission, self._plan, self._current = mission, plan, 0
        if self._sim is None and not self._flown:
            first = mission.waypoints[0]
            self._rest = st.ground_state(self._p, first.x, first.y, psi_rad=initial_heading(plan))
        elif self._on_launch_pad() and self._task is _Task.MISSION:
            self._replace_machine(plan)

    def clear_mission(self) -> None:
        if self._flying(_Task.MISSION):
            raise Refused("a mission is being flown: hold or land before clearing it")
        self._mission = self._plan = None
        self._current = 0

    def set_current(self, waypoint: int) -> None:
        """Fly to mission waypoint ``waypoint`` next (in the air: from where the vehicle is)."""
        mission = self._need_mission()
        n = len(mission.waypoints) - 1
        if not 0 <= waypoint <= n:
            raise Refused(f"waypoint {waypoint}: the mission has waypoints 0 to {n}")
        sim = self._sim
        if sim is None or self._on_ground():
            if waypoint > 1:
                raise Refused("on the ground a mission starts with its takeoff (waypoints 0 and 1)")
            self._current = waypoint
            return
        if waypoint == 0:
            raise Refused("waypoint 0 is the ground start: in the air, choose 1 or later")
        self._current = waypoint
        if self._flying(_Task.MISSION):
            self._redirect(sim, self._need_plan(), waypoint - 1, f"towards WP {waypoint}")

    def arm(self) -> None:
        """Arm: the flight starts (Off → Ground → Runup) and waits at rotor speed for a start."""
        if self.lost:
            raise Refused(f"the flight was lost: {self.lost}")
        if self._sim is not None:
            return
        if self._rest[st.FUEL] <= 0.0:
            raise Refused("no fuel on board")
        x, y = float(self._rest[st.X]), float(self._rest[st.Y])
        if self._plan is not None:
            plan, task = self._plan, _Task.MISSION
        else:
            plan = takeoff_plan(x, y, self.takeoff_alt_m, self._mission_settings(), self._options)
            task = _Task.TAKEOFF
        sim = Simulation(plan, self._settings, self._autopilot, self._params)
        sim.launch, sim.open_ended = False, True
        if self._flown:
            sim.place(x, y, float(self._rest[st.PSI]), float(self._rest[st.FUEL]))
        self._sim, self._task, self._seen, self._arm_tick = sim, task, 0, self._tick
        self._reset_commands()
        self._notice("armed")

    def disarm(self, force: bool = False) -> None:
        """Disarm on the ground; in the air only with ``force`` (the flight is then lost)."""
        sim = self._sim
        if sim is None:
            return
        on_ground = self._on_ground()
        if not on_ground and not force:
            raise Refused("in the air: disarming needs force")
        flight = sim.finish()
        self._flights.append(flight)
        self._sim = None
        self._reset_commands()
        x = sim.x
        if on_ground:
            self._rest = st.ground_state(self._p, float(x[st.X]), float(x[st.Y]), psi_rad=float(x[st.PSI]))
            self._rest[st.FUEL] = x[st.FUEL]
            self._flown = True
            self._emit("disarmed", "disarmed")
        else:
            self._rest = x.copy()
            self.lost = "disarmed in the air (forced)"
            self._emit("disarmed", "disarmed in the air (forced)")
            self._emit("lost", "flight lost: disarmed in the air")

    def start_mission(self) -> None:
        """Fly the mission: on the ground from its takeoff (arming first if needed); in the air
        from where the vehicle is, towards the current waypoint (resume after a hold)."""
        plan = self._need_plan()
        if self._sim is None:
            self.arm()
        sim = self._need_sim()
        if self._on_launch_pad():
            if sim.fsm.machine.plan is not plan:
                self._replace_machine(plan)
            self._task, sim.launch = _Task.MISSION, True
            return
        if self._on_ground():
            raise Refused("landed: disarm and arm again to fly the mission")
        if self._flying(_Task.MISSION) and not self._landing:
            return
        fsm = sim.fsm
        if self._task is _Task.MISSION and fsm.machine.plan is plan and fsm.mode is not Mode.END:
            i = fsm.i if fsm.mode is Mode.PILOT_ASSIST else min(fsm.i, plan.n - 1)
        else:
            i = max(self._current, 2) - 1  # in the air the takeoff is not flown again
        self._task = _Task.MISSION
        self._redirect(sim, plan, min(i, plan.n - 1), "mission")

    def takeoff(self, alt_m: float | None = None) -> None:
        """Climb straight up from here to ``alt_m`` (default ``takeoff_alt_m``), then hold."""
        alt = _altitude(self.takeoff_alt_m if alt_m is None else alt_m, "takeoff altitude")
        if self._sim is not None and not self._on_launch_pad():
            raise Refused("takeoff: already flying" if not self._on_ground() else "landed: disarm first")
        if self._sim is None:
            self.arm()
        sim = self._need_sim()
        x, y = sim.fsm.x, sim.fsm.y
        self._replace_machine(takeoff_plan(x, y, alt, self._mission_settings(), self._options))
        self._task, sim.launch = _Task.TAKEOFF, True

    def land(self) -> None:
        """Hold, then descend where the vehicle is (the FSM's safe landing)."""
        sim = self._in_air("land")
        if sim.fsm.mode in (Mode.WP_LAND, Mode.DESCENT) and self._hold is None and self._pilot_mode is None:
            return
        self._release()
        fsm = sim.fsm
        if fsm.mode is not Mode.HOVER or fsm.aborted or fsm.rejoin:
            self._replace(sim, fsm._replace(mode=Mode.HOVER, ticks=1, rejoin=False, aborted=False), "land")
        self._landing = "land commanded"
        sim.command_landing(self._landing)

    def return_to_launch(self) -> None:
        """Up to ``return_alt_m`` if lower, to above home at ``cruise_speed_mps``, land there."""
        sim = self._in_air("return to launch")
        reference = sim.external or sim.reference
        plan = return_plan(
            (reference.x, reference.y, reference.z), self.return_alt_m, self.cruise_speed_mps,
            self._mission_settings(), self._options,
        )
        self._task = _Task.RTL
        self._redirect(sim, plan, 0, "return to launch")

    def hold(self) -> None:
        """AUTO.LOITER: brake at the FSM's braking rate and hover where the reference stops."""
        self._in_air("hold")
        self._start_hold()

    def set_speed(self, v_mps: float) -> None:
        """DO_CHANGE_SPEED: the legs not yet flown at ``v_mps``; refused with the planner's reason
        or when the jump of the speed reference is beyond what the autopilot follows."""
        mission = self._need_mission()
        if not (math.isfinite(v_mps) and v_mps > 0.0):
            raise Refused(f"speed: must be a finite speed > 0 m/s, got {v_mps!r}")
        sim = self._sim
        flying = self._flying(_Task.MISSION) and sim is not None and sim.fsm.machine.plan is self._plan
        first = self.current_waypoint if flying else 0
        try:
            plan = speed_plan(mission, first, v_mps, self._options)
        except SmoothflightError as error:
            raise Refused(f"speed {v_mps:g} m/s: {error}") from None
        if flying and sim is not None:
            self._swap_speeds(sim, plan, v_mps)
        elif self._on_launch_pad() and self._task is _Task.MISSION:
            self._replace_machine(plan)
        self._plan = plan

    def pilot(self, mode: FlightMode) -> None:
        """MANUAL (sticks drive δ around the sticks applied now) or POSCTL (sticks command speed,
        climb rate and yaw rate to the autopilot); in the air."""
        if mode not in (FlightMode.MANUAL, FlightMode.POSCTL):
            raise Refused(f"{mode}: not a pilot mode (MANUAL or POSCTL)")
        sim = self._in_air(str(mode))
        if sim.safe_landing and sim.safe_landing != self._landing:
            raise Refused(f"the health monitor is landing the vehicle: {sim.safe_landing}")
        start = self._hold
        self._release()
        self._stick_tick = self._tick
        self._pilot_mode = mode
        if mode is FlightMode.POSCTL:
            self._hold = start or _reference(sim)
        else:
            self._trim = sim.applied

    def sticks(self, x: float, y: float, z: float, r: float) -> None:
        """MANUAL_CONTROL scaled: pitch x, roll y, yaw r in [−1, 1], throttle z in [0, 1]."""
        axes = (("x", x, -STICK_LIMIT), ("y", y, -STICK_LIMIT), ("z", z, 0.0), ("r", r, -STICK_LIMIT))
        for name, value, low in axes:
            if not (isinstance(value, int | float) and math.isfinite(value) and low <= value <= STICK_LIMIT):
                raise Refused(f"sticks: {name} must lie in [{low:g}, 1], got {value!r}")
        self._stick_values = (float(x), float(y), float(z), float(r))
        self._stick_tick = self._tick

    # ------------------------------------------------------------------ helpers

    def _emit(self, kind: str, text: str, t_s: float | None = None, waypoint: int = -1) -> None:
        self._events.append(LiveEvent(self.time_s if t_s is None else t_s, kind, text, waypoint))

    def _notice(self, text: str) -> None:
        self._emit("notice", text)

    def _reset_commands(self) -> None:
        self._hold, self._pilot_mode, self._trim, self._landing = None, None, None, ""

    def _need_mission(self) -> Mission:
        if self._mission is None:
            raise Refused("no mission: upload one first")
        return self._mission

    def _need_plan(self) -> Plan:
        self._need_mission()
        assert self._plan is not None  # planned with the mission
        return self._plan

    def _need_sim(self) -> Simulation:
        if self.lost:
            raise Refused(f"the flight was lost: {self.lost}")
        if self._sim is None:
            raise Refused("disarmed")
        return self._sim

    def _in_air(self, command: str) -> Simulation:
        sim = self._need_sim()
        if self._on_ground():
            raise Refused(f"{command}: on the ground")
        return sim

    def _on_ground(self) -> bool:
        """Disarmed, or armed and not yet flying, or landed."""
        sim = self._sim
        if sim is None:
            return True
        mode = sim.fsm.mode
        if mode in _GROUND_MODES:
            return True
        return sim.fsm.mode is Mode.END and sim.state[st.Z] >= st.rest_z(self._p) - 0.05

    def _on_launch_pad(self) -> bool:
        """Armed, the launch gate closed or just opened: the takeoff has not begun."""
        return self._sim is not None and self._sim.fsm.mode in _GROUND_MODES

    def _flying(self, task: _Task) -> bool:
        """In the air with ``task``'s plan, not held by a command or a pilot."""
        return (
            self._sim is not None and not self._on_ground() and self._task is task
            and self._hold is None and self._pilot_mode is None
        )

    def _mission_settings(self) -> Settings:
        return self._mission.settings if self._mission is not None else Settings()

    def _release(self) -> None:
        """Back to the FSM's own reference: no hold, no pilot; a commanded landing withdrawn."""
        sim = self._sim
        if sim is not None:
            sim.external = sim.sticks = None
            if self._landing and sim.safe_landing == self._landing:
                sim.command_landing("")
        self._reset_commands()

    def _start_hold(self) -> None:
        sim = self._need_sim()
        posctl = self._pilot_mode is FlightMode.POSCTL and self._hold is not None
        reference = self._hold if posctl and self._hold is not None else _reference(sim)
        self._release()
        self._hold = reference
        self._notice(f"holding at {-reference.z:.1f} m")

    def _replace(self, sim: Simulation, state: FsmState, reason: str) -> None:
        """The FSM goes on from ``state`` (a δ_ext of the vehicle's), the transition logged."""
        old = sim.fsm
        event = Event(old.k * self.ts, old.mode, state.mode, reason)
        sim.replace_fsm(state._replace(k=old.k, events=(*old.events, event)))

    def _replace_machine(self, plan: Plan) -> None:
        """On the launch pad: the FSM's plan replaced before the takeoff."""
        sim = self._need_sim()
        fsm = sim.fsm
        machine = make_machine(plan, self._settings.fsm)
        sim.replace_fsm(fsm._replace(machine=machine, curve=machine.curves[0]))

    def _redirect(self, sim: Simulation, plan: Plan, i: int, reason: str) -> None:
        """Hover at the reference in force, braking, then rejoin ``plan`` towards waypoint i + 1."""
        reference = _reference(sim)
        self._release()
        fsm = sim.fsm
        machine = fsm.machine if fsm.machine.plan is plan else make_machine(plan, self._settings.fsm)
        state = fsm._replace(
            machine=machine, mode=Mode.HOVER, i=i, l=0.0, ticks=1, u=0.0, v=0.0, x=reference.x, y=reference.y,
            z=reference.z, vx=reference.vx, vy=reference.vy, vz=reference.vz, psi=reference.psi,
            curve=machine.curves[i], rejoin=True, aborted=False, carry=0.0,
        )
        self._replace(sim, state, reason)

    def _swap_speeds(self, sim: Simulation, plan: Plan, v_mps: float) -> None:
        """In flight: the same path at the new speeds from this tick on, if the speed reference's
        jump is one the autopilot follows."""
        fsm = sim.fsm
        old = fsm.machine
        for a, b in zip(old.plan.segments, plan.segments, strict=True):
            if (a.x, a.y, a.z) != (b.x, b.y, b.z):
                raise Refused(f"speed {v_mps:g} m/s: the new speeds change the path's shape")
        machine = make_machine(plan, self._settings.fsm)
        curve = fsm.curve
        if fsm.mode in (Mode.TAKEOFF, Mode.WP_FOLLOW, Mode.WP_LAND) and curve is old.curves[fsm.i]:
            curve = machine.curves[fsm.i]
            jump = abs(speed(curve, fsm.u) - fsm.v)
            limit = max_velocity_jump_mps()
            if jump > limit:
                raise Refused(
                    f"speed {v_mps:g} m/s: a {jump:.1f} m/s jump of the speed reference, more than the"
                    f" {limit:.1f} m/s the autopilot follows"
                )
        elif fsm.mode is Mode.HOVER and not fsm.rejoin:
            curve = machine.curves[min(fsm.i, machine.n - 1)]
        sim.replace_fsm(fsm._replace(machine=machine, curve=curve))


def _reference(sim: Simulation) -> Reference:
    """The reference the autopilot flies now: the external one, else the FSM's Δ."""
    out = sim.external or sim.reference
    return Reference(out.x, out.y, out.z, out.vx, out.vy, out.vz, out.psi)


def _reached(event: Event, mission: Mission) -> int:
    """The waypoint an FSM event says was reached or passed, else −1."""
    for prefix in ("reached ", "passed "):
        if event.reason.startswith(prefix):
            label = event.reason[len(prefix):].removesuffix(", the last waypoint")
            for k in range(len(mission.waypoints)):
                if mission.label(k) == label:
                    return k
    if event.target is Mode.END and event.reason.startswith("touchdown") and mission.lands:
        return len(mission.waypoints) - 1
    return -1


def _clip(value: float) -> float:
    return min(max(value, -STICK_LIMIT), STICK_LIMIT)


def _altitude(alt_m: float, name: str) -> float:
    if not (isinstance(alt_m, int | float) and math.isfinite(alt_m) and 0.0 < alt_m <= MAX_TAKEOFF_ALT_M):
        raise Refused(f"{name}: must be a height in (0, {MAX_TAKEOFF_ALT_M:g}] m, got {alt_m!r}")
    return float(alt_m)
