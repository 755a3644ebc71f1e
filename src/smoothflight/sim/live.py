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
from collections.abc import Sequence

import numpy as np

from smoothflight.control.autopilot import AutopilotConfig
from smoothflight.control.manual import STICK_LIMIT, Sticks
from smoothflight.envelope import MAX_SPEED_MPS
from smoothflight.errors import SmoothflightError
from smoothflight.fsm import Mode
from smoothflight.fsm.heading import initial_heading
from smoothflight.mission import Mission, Settings
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sim.estimator import EstimatorKind, check_outages
from smoothflight.sim.live_events import (
    FlightMode,
    LandedState,
    LiveEvent,
    Refused,
    reached_waypoint,
    transition_text,
)
from smoothflight.sim.live_fsm import hover_here, logged, on_plan, redirected, speeds_swapped
from smoothflight.sim.live_offboard import OFFBOARD_LOSS_S, SETPOINT_FRESH_S, Setpoints, setpoint_mode
from smoothflight.sim.live_plans import return_plan, speed_plan, takeoff_plan
from smoothflight.sim.live_reference import Reference, brake_step, outputs, posctl_step
from smoothflight.sim.live_shown import Shown
from smoothflight.sim.live_view import ON_SKIDS_M, Task, VehicleView
from smoothflight.sim.log import INPUT_START, STATE_START, WIND_START
from smoothflight.sim.loop import EndReason, Flight, SimSettings, Simulation
from smoothflight.sim.sensor_health import SENSOR_LABELS
from smoothflight.trajectory.feasibility import flyable_plan
from smoothflight.trajectory.plan import Plan, PlanOptions

__all__ = ["STICK_TIMEOUT_S", "FlightMode", "LandedState", "LiveEvent", "LiveVehicle", "Refused"]

STICK_TIMEOUT_S = 1.0
"""MANUAL or POSCTL without stick input for this long (simulated) holds position."""
MANUAL_AUTHORITY = 0.1
"""δ change at full stick in MANUAL, each axis, around the sticks applied at the takeover (the
X-Cell's trim δ_lon is ≈ 0; a tenth of the travel tilts it by several degrees)."""
LANDED_S = 2.0
"""Skids on the ground this long under a pilot or a hold is a landing: the vehicle disarms (PX4's
COM_DISARM_LAND). The FSM's own landings end in End and disarm at once."""
MAX_TAKEOFF_ALT_M = 100.0
"""Highest takeoff or return altitude a command may ask for (m)."""
LIFT_M = 0.05
"""OFFBOARD on the launch pad lifts off once a setpoint is this far above the ground (m)."""


class LiveVehicle(VehicleView):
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
        super().__init__(settings or SimSettings(), params)
        _check_settings(self._settings)
        self._options = options or PlanOptions()
        self._autopilot = autopilot
        self._flights: list[Flight] = []
        self._events: list[LiveEvent] = []
        self._seen = 0
        self._flown = False
        self._resume_at: int | None = None
        """A waypoint set while holding: the next mission start flies there."""
        self._stick_values = (0.0, 0.0, 0.5, 0.0)
        self._stick_tick = 0
        self._trim: Sticks | None = None
        self._landing = ""
        self._skid_ticks = 0
        self.setpoints = Setpoints()
        self.offboard_loss_s: float | None = OFFBOARD_LOSS_S
        """PX4: no setpoint for this long (the link calls :meth:`setpoints_lost`) leaves OFFBOARD
        for AUTO.LOITER. None (ArduPilot's GUIDED): the mode stays, holding the last position (its
        velocity dropped after 3 s)."""
        self.offboard_needs_stream = True
        """PX4: OFFBOARD is entered only with a setpoint in the last second."""
        self.setpoints_in_air_only = False
        """ArduPilot: setpoints are flown only in the air, after its own NAV_TAKEOFF; others are dropped."""
        self._offboard_airborne = False
        self._faulty: dict[str, str] = {}
        self.takeoff_alt_m = takeoff_alt_m
        self.return_alt_m = 10.0
        self.cruise_speed_mps = 5.0
        if mission is not None:
            self.set_mission(mission)

    # ------------------------------------------------------------------ what clients see

    @property
    def options(self) -> PlanOptions:
        return self._options

    @options.setter
    def options(self, options: PlanOptions) -> None:
        """New smoothing: the mission is planned again; refused while it is being flown."""
        if self._flying(Task.MISSION):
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
        try:
            _check_settings(settings)
        except SmoothflightError as error:
            raise Refused(f"settings: {error}") from None
        self._settings = settings

    @property
    def takeoff_alt_m(self) -> float:
        """MIS_TAKEOFF_ALT: the takeoff command's default height (m)."""
        return self._takeoff_alt_m

    @takeoff_alt_m.setter
    def takeoff_alt_m(self, alt_m: float) -> None:
        self._takeoff_alt_m = _altitude(alt_m, "takeoff altitude")

    @property
    def return_alt_m(self) -> float:
        """RTL climbs to this height (m) first when it is lower (PX4's RTL_RETURN_ALT)."""
        return self._return_alt_m

    @return_alt_m.setter
    def return_alt_m(self, alt_m: float) -> None:
        self._return_alt_m = _altitude(alt_m, "return altitude")

    @property
    def cruise_speed_mps(self) -> float:
        """The return leg's speed (m/s), within the envelope's ``MAX_SPEED_MPS``."""
        return self._cruise_speed_mps

    @cruise_speed_mps.setter
    def cruise_speed_mps(self, v_mps: float) -> None:
        if not (isinstance(v_mps, int | float) and math.isfinite(v_mps) and 0.0 < v_mps <= MAX_SPEED_MPS):
            raise Refused(f"cruise speed: must be a speed in (0, {MAX_SPEED_MPS:g}] m/s, got {v_mps!r}")
        self._cruise_speed_mps = float(v_mps)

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
            if self._faulty:
                self._watch_sensors()  # the flight that had the faults is over
            return
        if sim.k + 2 >= sim.rows:
            sim.grow(2 * sim.rows)
        self._before_tick(sim)
        sim.step()
        self._after_tick(sim)
        self._watch_sensors()

    def advance(self, ticks: int) -> int:
        """Up to ``ticks`` T_s at once, at least one: with no hold or pilot acting inside a tick,
        the ordinary ticks (no FSM transition, nothing for Python to do) in one compiled run
        (``Simulation.fly_ordinary``, the same arithmetic as :meth:`step`), else one :meth:`step`.
        The ticks flown."""
        sim = self._sim
        if ticks > 1 and sim is not None and self._hold is None and self._pilot_mode is None:
            # Stop short of the table's end, where step() grows it, and after the tick at which
            # a sensor fault begins or ends, so that its event goes out with the right time.
            change = self._sensors()[0].next_change(sim.k - 1)  # the health shown is tick k − 1's
            flown = sim.fly_ordinary(int(min(sim.k + ticks, sim.rows - 2, change + 1)))
            if flown:
                self._tick += flown
                self._watch_sensors()
                return flown
        self.step()
        return 1

    def shown_at(self, ticks: Sequence[int]) -> list[Shown]:
        """What the vehicle showed at each of the boot ``ticks``, ticks of the flight since the start
        of the compiled run :meth:`advance` flew last (sim/live_shown.py): x(t) and the δ applied
        before it from the flight log's rows, the rest as now."""
        sim = self._need_sim()
        ks = [tick - self._arm_tick for tick in ticks]
        if ks and not (min(ks) > 0 and max(ks) <= sim.k):
            raise ValueError(f"ticks {list(ticks)}: not all ticks of the flight in progress")
        # Row k is x(t_k) and δ_k; x after the last tick flown is not logged yet.
        flown = [k for k in ks if k < sim.k]
        data = sim.log_so_far().data
        states = data[flown, STATE_START:INPUT_START].tolist()
        controls = data[[k - 1 for k in flown], INPUT_START:WIND_START].tolist()
        for _ in range(len(ks) - len(flown)):
            states.append(sim.x.tolist())
            controls.append(list(self.controls))
        ts = self.ts
        return [
            Shown(self, tick * ts, k, tuple(x), Sticks(*d))
            for tick, k, x, d in zip(ticks, ks, states, controls, strict=True)
        ]

    def _watch_sensors(self) -> None:
        """A sensor that turns faulty or recovers is told ("unhealthy", "healthy" events)."""
        if not self._faulty and not self._sensors()[0].windows:
            return  # every tick of a flight without sensor faults comes here
        faulty = self.sensor_faults_now
        if faulty == self._faulty:
            return
        for name, why in faulty.items():
            if name not in self._faulty:
                self._emit("unhealthy", f"{SENSOR_LABELS[name]} unhealthy: {why}")
        for name in self._faulty:
            if name not in faulty:
                self._emit("healthy", f"{SENSOR_LABELS[name]} healthy again")
        self._faulty = faulty

    def _before_tick(self, sim: Simulation) -> None:
        if self._offboard:
            self._fly_setpoints(sim)
            return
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
        # A takeoff's plan ends in a hover at its top: held there until another command. End in the
        # air (a mission whose last waypoint has speed) holds its stopped reference by itself.
        if self._task is Task.TAKEOFF and fsm.mode is Mode.HOVER and self._hold is None:
            self._start_hold()
            self._task = Task.NONE
        if sim.ended:
            self._end_flight(sim)
            return
        commanded = self._hold is not None or self._pilot_mode is not None
        commanded = commanded or (self._offboard and self._offboard_airborne)
        self._skid_ticks = self._skid_ticks + 1 if commanded and self._on_skids() else 0
        if self._skid_ticks * self.ts >= LANDED_S - 1e-9:
            self._emit("landed", "landed")
            self._disarm_landed(sim, "disarmed after landing")

    def _drain_fsm(self, sim: Simulation) -> None:
        fsm = sim.fsm
        new = fsm.events[self._seen:]
        self._seen = len(fsm.events)
        t0 = self._arm_tick * self.ts
        for event in new:
            self._emit("transition", transition_text(event, -fsm.z), t0 + event.t_s)
            if self._task is not Task.MISSION or fsm.machine.plan is not self._plan or sim.safe_landing:
                continue
            waypoint = reached_waypoint(event, fsm.machine.plan.mission)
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
            self._rest_at(sim.x)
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
        if self._flying(Task.MISSION):
            raise Refused("a mission is being flown: hold (AUTO.LOITER) before uploading another")
        plan = flyable_plan(mission, self._options)
        self._mission, self._plan, self._current, self._resume_at = mission, plan, 0, None
        if self._sim is None and not self._flown:
            first = mission.waypoints[0]
            self._rest = st.ground_state(self._p, first.x, first.y, psi_rad=initial_heading(plan))
        elif self._on_launch_pad() and self._task is Task.MISSION:
            self._on_plan(plan)

    def clear_mission(self) -> None:
        if self._flying(Task.MISSION):
            raise Refused("a mission is being flown: hold or land before clearing it")
        self._mission = self._plan = self._resume_at = None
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
        if self._flying(Task.MISSION):
            self._redirect(sim, self._need_plan(), waypoint - 1, f"towards WP {waypoint}")
        else:
            self._resume_at = waypoint

    def setpoint(self, reference: Reference) -> None:
        """A streamed setpoint (SET_POSITION_TARGET_LOCAL_NED, the mission's frame), flown while
        OFFBOARD is on; ArduPilot drops one that comes before its own takeoff is done."""
        if self.setpoints_in_air_only and not self._guided_in_air():
            return
        self.setpoints.take(self.time_s, reference)

    def offboard(self) -> None:
        """OFFBOARD (ArduPilot: GUIDED): fly the streamed setpoints (sim/live_offboard.py); PX4
        enters it only with a setpoint in the last second."""
        if self.lost:
            raise Refused(f"the flight was lost: {self.lost}")
        if self.offboard_needs_stream and self.setpoints.age_s(self.time_s) > SETPOINT_FRESH_S:
            raise Refused(f"OFFBOARD: no setpoint in the last {SETPOINT_FRESH_S:g} s")
        if self._offboard:
            return
        if self._sim is not None:
            self._release()
        self._offboard = True
        self._offboard_airborne = not self._on_ground()

    def setpoints_lost(self) -> None:
        """PX4's COM_OF_LOSS_T: the stream stopped (the link decides, ``offboard_loss_s``), so
        OFFBOARD is left for AUTO.LOITER where the vehicle is (on the ground: ready)."""
        if not self._offboard:
            return
        self._offboard = False
        if self._sim is not None:
            self._sim.external = None
            if not self._on_ground():
                self._start_hold()
        self._notice(f"OFFBOARD: no setpoint for {self.offboard_loss_s:g} s: AUTO.LOITER (COM_OF_LOSS_T)")

    def _guided_in_air(self) -> bool:
        """In GUIDED, in the air, its own takeoff done: where ArduPilot flies setpoints."""
        flying = self._sim is not None and not self._on_ground()
        return self._offboard and flying and self._task is not Task.TAKEOFF

    def _fly_setpoints(self, sim: Simulation) -> None:
        """One tick of OFFBOARD: the newest setpoint is the autopilot's reference. On the launch pad
        it lifts off once the rotor is at speed and a setpoint is above the ground; ArduPilot's own
        takeoff is flown first."""
        t = self.time_s
        reference = self.setpoints.reference(t)
        if reference is None or (self._task is Task.TAKEOFF and sim.launch):
            return  # ArduPilot's NAV_TAKEOFF is flown first
        if self._on_launch_pad():
            fsm = sim.fsm
            ready = fsm.mode is Mode.RUNUP and abs(
                self.rotor_speed_rad_s / self.rotor_speed_nominal_rad_s - 1.0
            ) <= fsm.machine.config.rotor_tolerance
            if self.setpoints_in_air_only or not ready or reference.z > -LIFT_M:
                sim.external = None
                return
            self._task = Task.NONE  # the setpoints fly it, not the vehicle's own plan
        self._hold = None
        if -self.position_ned_m[2] > 2.0 * ON_SKIDS_M:
            self._offboard_airborne = True
        sim.external = outputs(reference, setpoint_mode(reference, not self._offboard_airborne))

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
            plan, task = self._plan, Task.MISSION
        else:
            plan = self._takeoff_plan(x, y, self.takeoff_alt_m)
            task = Task.TAKEOFF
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
        if on_ground:
            self._disarm_landed(sim, "disarmed")
        else:
            self._flights.append(sim.finish())
            self._sim = None
            self._reset_commands()
            self._rest = sim.x.copy()
            self.lost = "disarmed in the air (forced)"
            self._emit("disarmed", "disarmed in the air (forced)")
            self._emit("lost", "flight lost: disarmed in the air")

    def start_mission(self) -> None:
        """Fly the mission: on the ground from its takeoff (arming first if needed); in the air
        from where the vehicle is, towards the current waypoint (resume after a hold)."""
        plan = self._need_plan()
        self._offboard = False
        if self._sim is None:
            self.arm()
        sim = self._need_sim()
        if self._on_launch_pad():
            if sim.fsm.machine.plan is not plan:
                self._on_plan(plan)
            self._task, sim.launch = Task.MISSION, True
            return
        if self._on_ground():
            raise Refused("landed: disarm and arm again to fly the mission")
        if self._flying(Task.MISSION) and not self._landing:
            return
        fsm = sim.fsm
        if self._resume_at is not None:
            i = self._resume_at - 1
        elif self._task is Task.MISSION and fsm.machine.plan is plan and fsm.mode is not Mode.END:
            i = fsm.i  # the leg interrupted (Pilot_assist keeps Γ's i), or the waypoint held
        else:
            i = 1  # in the air the takeoff is not flown again: towards waypoint 2
        self._resume_at = None
        self._task = Task.MISSION
        self._redirect(sim, plan, min(i, plan.n - 1), "mission")

    def takeoff(self, alt_m: float | None = None) -> None:
        """Climb straight up from here to ``alt_m`` (default ``takeoff_alt_m``), then hold."""
        alt = _altitude(self.takeoff_alt_m if alt_m is None else alt_m, "takeoff altitude")
        if self._sim is not None and not self._on_launch_pad():
            raise Refused("takeoff: already flying" if not self._on_ground() else "landed: disarm first")
        # ArduPilot takes off in GUIDED and stays there; PX4's takeoff is a mode of its own.
        self._offboard = self._offboard and self.setpoints_in_air_only
        if self._sim is None:
            self.arm()
        sim = self._need_sim()
        x, y = sim.fsm.x, sim.fsm.y
        self._on_plan(self._takeoff_plan(x, y, alt))
        self._task, sim.launch = Task.TAKEOFF, True

    def land(self) -> None:
        """Hold, then descend where the vehicle is (the FSM's safe landing)."""
        sim = self._in_air("land")
        self._offboard = False
        if sim.fsm.mode in (Mode.WP_LAND, Mode.DESCENT) and self._hold is None and self._pilot_mode is None:
            return
        self._release()
        fsm = sim.fsm
        if fsm.mode is not Mode.HOVER or fsm.aborted or fsm.rejoin:
            sim.replace_fsm(logged(fsm, hover_here(fsm), "land"))
        if self._task in (Task.RTL, Task.TAKEOFF):
            self._task = Task.NONE  # a takeoff's top would otherwise turn the landing's hover into a hold
        self._landing = "land commanded"
        sim.command_landing(self._landing)

    def return_to_launch(self) -> None:
        """Up to ``return_alt_m`` if lower, to above home at ``cruise_speed_mps``, land there."""
        sim = self._in_air("return to launch")
        self._offboard = False
        reference = sim.external or sim.reference
        try:
            plan = return_plan(
                (reference.x, reference.y, reference.z), self.return_alt_m, self.cruise_speed_mps,
                self._mission_settings(), self._options,
            )
        except SmoothflightError as error:
            raise Refused(f"return to launch: {error}") from None
        self._task = Task.RTL
        self._redirect(sim, plan, 0, "return to launch")

    def hold(self) -> None:
        """AUTO.LOITER: brake at the FSM's braking rate and hover where the reference stops."""
        self._in_air("hold")
        self._offboard = False
        self._start_hold()

    def set_speed(self, v_mps: float) -> None:
        """DO_CHANGE_SPEED: the legs not yet flown at ``v_mps``; refused with the planner's reason
        or when the jump of the speed reference is beyond what the autopilot follows."""
        mission = self._need_mission()
        if not (math.isfinite(v_mps) and v_mps > 0.0):
            raise Refused(f"speed: must be a finite speed > 0 m/s, got {v_mps!r}")
        sim = self._sim
        flying = self._flying(Task.MISSION) and sim is not None and sim.fsm.machine.plan is self._plan
        first = self.current_waypoint if flying else 0
        try:
            plan = speed_plan(mission, first, v_mps, self._options)
        except SmoothflightError as error:
            raise Refused(f"speed {v_mps:g} m/s: {error}") from None
        if flying and sim is not None:
            sim.replace_fsm(speeds_swapped(sim.fsm, plan, self._settings.fsm, v_mps))
        elif self._on_launch_pad() and self._task is Task.MISSION:
            self._on_plan(plan)
        self._plan = plan

    def pilot(self, mode: FlightMode) -> None:
        """MANUAL (sticks drive δ around the sticks applied now) or POSCTL (sticks command speed,
        climb rate and yaw rate to the autopilot); in the air."""
        if mode not in (FlightMode.MANUAL, FlightMode.POSCTL):
            raise Refused(f"{mode}: not a pilot mode (MANUAL or POSCTL)")
        sim = self._in_air(str(mode))
        if sim.safe_landing and sim.safe_landing != self._landing:
            raise Refused(f"the health monitor is landing the vehicle: {sim.safe_landing}")
        self._offboard = False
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

    def _rest_at(self, x: np.ndarray) -> None:
        """The vehicle rests where ``x`` stands, with its heading and fuel."""
        self._rest = st.ground_state(self._p, float(x[st.X]), float(x[st.Y]), psi_rad=float(x[st.PSI]))
        self._rest[st.FUEL] = x[st.FUEL]
        self._flown = True

    def _disarm_landed(self, sim: Simulation, text: str) -> None:
        flight = sim.finish()
        self._flights.append(flight)
        if flight.hard_touchdown:
            self._notice(flight.hard_touchdown)
        self._sim = None
        self._reset_commands()
        self._rest_at(sim.x)
        self._emit("disarmed", text)

    def _emit(self, kind: str, text: str, t_s: float | None = None, waypoint: int = -1) -> None:
        self._events.append(LiveEvent(self.time_s if t_s is None else t_s, kind, text, waypoint))

    def _notice(self, text: str) -> None:
        self._emit("notice", text)

    def _reset_commands(self) -> None:
        self._hold, self._pilot_mode, self._trim, self._landing = None, None, None, ""
        self._skid_ticks = 0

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

    def _takeoff_plan(self, x: float, y: float, alt_m: float) -> Plan:
        try:
            return takeoff_plan(x, y, alt_m, self._mission_settings(), self._options)
        except SmoothflightError as error:
            raise Refused(f"takeoff: {error}") from None

    def _on_plan(self, plan: Plan) -> None:
        """On the launch pad: the FSM's plan replaced before the takeoff."""
        sim = self._need_sim()
        sim.replace_fsm(on_plan(sim.fsm, plan, self._settings.fsm))

    def _redirect(self, sim: Simulation, plan: Plan, i: int, reason: str) -> None:
        """From the reference in force: Hover, braking, then rejoin ``plan`` towards waypoint i + 1."""
        reference = _reference(sim)
        self._release()
        sim.replace_fsm(logged(sim.fsm, redirected(sim.fsm, plan, self._settings.fsm, reference, i), reason))

    def _start_hold(self) -> None:
        sim = self._need_sim()
        posctl = self._pilot_mode is FlightMode.POSCTL and self._hold is not None
        reference = self._hold if posctl and self._hold is not None else _reference(sim)
        self._release()
        self._hold = reference
        self._notice(f"holding at {-reference.z:.1f} m")


def _reference(sim: Simulation) -> Reference:
    """The reference the autopilot flies now: the external one, else the FSM's Δ."""
    out = sim.external or sim.reference
    return Reference(out.x, out.y, out.z, out.vx, out.vy, out.vz, out.psi)


def _clip(value: float) -> float:
    return min(max(value, -STICK_LIMIT), STICK_LIMIT)


def _altitude(alt_m: float, name: str) -> float:
    if not (isinstance(alt_m, int | float) and math.isfinite(alt_m) and 0.0 < alt_m <= MAX_TAKEOFF_ALT_M):
        raise Refused(f"{name}: must be a height in (0, {MAX_TAKEOFF_ALT_M:g}] m, got {alt_m!r}")
    return float(alt_m)


def _check_settings(settings: SimSettings) -> None:
    """What a flight would refuse at its arm, refused at once (SimEstimatorError)."""
    if settings.estimator.kind is EstimatorKind.EKF:
        check_outages(settings.faults.outages, settings.fsm.ground_time_s, settings.fsm.ts_s)
