"""The closed loop at two rates (§4, Fig. 2): FSM + autopilot every T_s, plant RK4 sub-steps inside.

One tick k (t_k = k T_s):

1. read the plant state x(t_k) (true state, as the paper's tests: no estimator; with
   ``SimSettings.estimator`` the FSM and the autopilot get the EKF's x̂ instead, sim/estimator.py);
2. the autopilot schedules its gains and chooses its hold mode (Python), then, in one compiled
   call (sim/tick.py), its cascade turns the FSM output in force, Δ_k, and x(t_k) into δ_k (or
   passes the scripted pilot's sticks when m_a = 0), log row k is written, x(t_k) is checked
   against the :class:`Envelope`, and the plant integrates δ_k and the wind over [t_k, t_k+1) in
   ``substeps`` RK4 steps, in place;
3. the End test and the envelope's verdict on x(t_k), then the health monitor (sim/health.py);
4. the FSM steps on the vehicle's report of x(t_k) and emits Δ_(k+1): λ of the state it enters,
   the reference for the next sample (§6.2: x_fsm = p_xi(u_new), one sample ahead).

Nothing after step 2 reads the plant's x(t_k+1): the report, the monitor and the envelope's
message use x(t_k) as read in step 1, so the order is the paper's (Fig. 2: the plant runs on
δ_k while the FSM computes the next reference). With actuator faults (or paced at wall-clock
time, so that the cascade is timed alone), step 2 is split: the cascade, the servos' positions
(sim/faults.py), then the row and the plant.

Reference frames: the mission, the plan and the FSM place the vehicle by its skids (alt 0 is
standing on the ground, §5's "startup ground position" z₁); the plant, like an estimator,
places it by its c.g., which rests ``cg_height_m`` above the ground (``plant.state.rest_z``).
The loop translates with that one constant: the FSM is told z_c.g. + cg_height, the autopilot
is given z_fsm − cg_height. So the takeoff reference starts where the c.g. rests, the landing
reference ends there, and the touchdown point End holds is the c.g. rest height: no reference
sits below the ground, and no integrator winds up against it.

The run ends when End is reached and its reference has stopped (``EndReason.END``), or earlier:
a non-finite state, the vehicle outside the :class:`Envelope`, or the time limit.

One tick is :meth:`Simulation.step`, so a caller can pace the ticks or stop between them;
:func:`fly` is the simulation's set-up, its ticks to the end, and :meth:`Simulation.finish`.
:meth:`Simulation.run` flies the ticks in which nothing but arithmetic happens many at a time in
one compiled call (sim/ordinary.py, the same arithmetic) and the others by ``step``.
"""

from __future__ import annotations

import functools
import math
import struct
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from smoothflight.angles import wrap_pi
from smoothflight.control.autopilot import AutopilotConfig, AutopilotState, begin_tick, end_tick
from smoothflight.control.gains import load_config
from smoothflight.control.manual import StickLog, Sticks, pilot_sticks
from smoothflight.errors import SmoothflightError
from smoothflight.fsm import Event, FsmConfig, FsmState, Mode, Outputs, VehicleReport, initial_state
from smoothflight.fsm import step as fsm_step
from smoothflight.fsm.rejoin import rejoin_time_bound_s
from smoothflight.fsm.variant import variant_of
from smoothflight.native import entry
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.errors import PlantError
from smoothflight.plant.integrate import ON_GROUND, TOUCHDOWN, check_step
from smoothflight.plant.trim import MAX_TRIM_SPEED_MPS
from smoothflight.plant.wind import TurningWind, wind_series
from smoothflight.sim import faults as flt
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.estimator import EstimatorSettings, start_estimator
from smoothflight.sim.health import HealthLimits, HealthState, health_step
from smoothflight.sim.log import STATE_START, WIND_START, FlightLog, empty_table
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY
from smoothflight.sim.ordinary import OrdinaryRun
from smoothflight.sim.tick import (
    ATTITUDE,
    DISTANCE,
    N_STICKS,
    NOT_FINITE,
    OUTSIDE_ENVELOPE,
    REF_HELD,
    REF_X,
    REF_Y,
    REF_Z,
    REFERENCE_SIZE,
    RUN_COPY_STICKS,
    RUN_MAX_DISTANCE_SQ,
    RUN_MAX_SPEED_SQ,
    RUN_MAX_TILT,
    RUN_OFFSET,
    RUN_SIZE,
    RUN_SUBSTEPS,
    RUN_TS,
    SPEED,
    control,
    control_and_advance,
    envelope_breach,
    record_and_advance,
)
from smoothflight.sim.touchdown import hard_touchdown, touchdown_speeds_mps
from smoothflight.trajectory.plan import Plan

END_MODE = int(Mode.END)
HOVER_MODE = int(Mode.HOVER)
_control, _control_and_advance, _record_and_advance = (
    entry(control), entry(control_and_advance), entry(record_and_advance)
)
"""The tick's compiled calls without numba's type dispatch (``smoothflight.native``): the loop
builds every array it passes (float64, C order)."""
_X, _Y, _Z, _PSI, _OMEGA = st.X, st.Y, st.Z, st.PSI, st.OMEGA
"""The state indices the tick reads for the vehicle's report, as module constants."""
_new = tuple.__new__
"""Builds a named tuple from a tuple without its keyword-parsing ``__new__`` (twice as fast)."""
_REFERENCE, _HELD = struct.Struct(f"={REF_HELD}d"), struct.Struct(f"={N_STICKS}d")
"""The tick's ``reference`` array (sim/tick.py): its per-tick entries, and the sticks held."""
_HELD_OFFSET = REF_HELD * 8
_STICKS = struct.Struct(f"={N_STICKS}d")
"""The servos' positions written into the control vector."""


class SimError(SmoothflightError):
    """Simulator settings that break a rule; the message names the setting and the rule."""


class EndReason(StrEnum):
    """Why a run stopped."""

    END = "end"
    """The FSM reached End and its reference stopped."""
    TIME_LIMIT = "time-limit"
    NOT_FINITE = "not-finite"
    ATTITUDE = "attitude"
    SPEED = "speed"
    DISTANCE = "distance"
    INTERRUPTED = "interrupted"
    """Stopped from outside before its end (``Simulation.finish``, Ctrl-C in ``fly``)."""


@dataclass(frozen=True)
class Envelope:
    """Where the vehicle must stay; leaving it ends the run (a run never diverges silently).

    Tilt: |φ| and |θ| ≤ 60°, twice the steepest attitude any example mission asks for and far
    beyond the linearised design. Speed: |(u, v, w)| ≤ 20 m/s, the model's validity envelope
    (``plant.trim.MAX_TRIM_SPEED_MPS``, S1 §15.1). Distance: the vehicle within 20 m of x_fsm,
    ten times the ≈ 2 m worst corner excursion of a non-smooth square under a PID cascade.
    """

    max_tilt_rad: float = math.radians(60.0)
    max_speed_mps: float = MAX_TRIM_SPEED_MPS
    max_distance_m: float = 20.0


@dataclass(frozen=True)
class SimSettings:
    """One run's settings besides the plan: wind, seed, rates, the scripted pilot, limits."""

    wind_mps: float = 1.0
    """Speed of the paper's randomly turning wind (§7: 1 m/s); 0 is still air."""
    seed: int = 0
    """Seed of the wind series (``plant.wind``); recorded in the log."""
    substeps: int = 4
    """RK4 sub-steps per tick: 4 × 0.005 s at T_s = 0.02 s."""
    manual: tuple[tuple[float, float], ...] = ()
    """Windows [t0, t1) (s) in which the safety pilot has the sticks (m_a = 0)."""
    pilot: StickLog | None = None
    """The pilot's sticks in the windows; None: the pilot holds the sticks applied at the takeover."""
    fsm: FsmConfig = field(default_factory=FsmConfig)
    envelope: Envelope = field(default_factory=Envelope)
    estimator: EstimatorSettings = field(default_factory=EstimatorSettings)
    """What the FSM and the autopilot fly on: the true state (default) or the EKF's x̂ (``sim.estimator``)."""
    faults: flt.Faults = field(default_factory=flt.Faults)
    """Faults injected in flight (``sim.faults``); none by default."""
    health: HealthLimits = field(default_factory=HealthLimits)
    """Where the onboard monitor commands the FSM's safe landing (``sim.health``)."""
    time_margin_ratio: float = 0.25
    time_margin_s: float = 30.0
    """The time limit adds this share of the predicted time, plus this, to every expected phase."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.wind_mps) and self.wind_mps >= 0.0):
            raise SimError(f"wind: must be a finite speed >= 0 m/s, got {self.wind_mps!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise SimError(f"seed: must be an integer >= 0, got {self.seed!r}")
        try:
            check_step(self.fsm.ts_s, self.substeps)
        except PlantError as error:
            raise SimError(f"substeps: {error.item}: {error.rule}") from None
        previous = 0.0
        for k, window in enumerate(self.manual, start=1):
            t0, t1 = window
            if not (math.isfinite(t0) and math.isfinite(t1) and previous <= t0 < t1):
                raise SimError(
                    f"manual window {k}: needs 0 <= T0 < T1, finite, after the previous window; got {t0}:{t1}"
                )
            previous = t1
        for name in ("time_margin_ratio", "time_margin_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise SimError(f"{name}: must be finite and >= 0, got {value!r}")


@dataclass(frozen=True)
class Pacing:
    """§7.4: a run paced at wall-clock T_s. CPU share = FSM + autopilot thread CPU time / wall time.

    The per-tick figures are the FSM + autopilot's own thread CPU time, the cost of the clock reads
    that time them taken off (:func:`clock_read_us`), as paced: every tick starts after a wait in
    which other processes ran, on cold caches, and costs several times what the same ticks cost
    back to back (``smoothflight bench``, docs/sim.md "What --realtime measures").
    """

    ticks: int
    control_cpu_share: float
    control_us_median: float
    control_us_max: float
    missed_deadlines: int
    worst_late_ms: float


@dataclass(frozen=True)
class Flight:
    """A finished run: the log, the FSM's event log and why it stopped."""

    log: FlightLog
    events: tuple[Event, ...]
    end: EndReason
    detail: str
    pacing: Pacing | None = None

    @property
    def completed(self) -> bool:
        """The mission ended as planned: End reached along the plan, not after a pilot's abort, and
        (if it touched down) on a soft touchdown."""
        ended = self.end is EndReason.END and bool(self.events) and not self.safe_landing
        return ended and self.events[-1].source is not Mode.PILOT_ASSIST and not self.hard_touchdown

    @property
    def hard_touchdown(self) -> str:
        """Why the last touchdown was no landing (``sim.touchdown``); "" for a soft one or none."""
        touchdown = self.log.meta.get("touchdown")
        if touchdown is None:
            return ""
        return hard_touchdown((touchdown["sink_mps"], touchdown["ground_speed_mps"]))

    @property
    def safe_landing(self) -> str:
        """Why the onboard monitor commanded a safe landing (hold, then land); "" if it did not."""
        return str(self.log.meta.get("safe_landing", {}).get("reason", ""))

    @property
    def states(self) -> tuple[str, ...]:
        """The FSM states visited, in order."""
        return (Mode.OFF.label, *(event.target.label for event in self.events))

    @property
    def duration_s(self) -> float:
        """From Off to the last logged tick."""
        return float(self.log["t"][-1])


def time_limit_s(plan: Plan, settings: SimSettings) -> float:
    """Every phase the run may take, the predicted one with a margin: a run past it never ends."""
    fsm = settings.fsm
    predicted = plan.total_time_s
    ground = fsm.ground_time_s + fsm.runup_timeout_s
    limits = plan.mission.settings
    descent = limits.descent_height_m / limits.descent_speed_mps
    braking = plan.mission.settings.max_speed_mps / fsm.brake_decel_mps2
    # The pilot may take the vehicle as far as the envelope's speed allows before the mission
    # resumes; the rejoin back from there is a phase of its own (fsm/rejoin.py).
    reach = settings.envelope.max_speed_mps
    manual = sum(
        t1 - t0 + fsm.rejoin_hold_s + braking
        + rejoin_time_bound_s(plan, (t1 - t0 + braking) * reach, fsm.rejoin_accel_mps2)
        for t0, t1 in settings.manual
    )
    margin = settings.time_margin_ratio * predicted + settings.time_margin_s
    if settings.faults.active:
        # A safe landing may start anywhere: brake, hold, descend from the highest waypoint.
        top_m = max(-w.position[2] for w in plan.mission.waypoints)
        margin += braking + fsm.safe_hold_s + top_m / limits.descent_speed_mps
    return predicted + ground + descent + braking + manual + margin


def configuration_name(plan: Plan) -> str:
    """The §7.1 configuration whose position and speed modes the plan has, else "custom"."""
    options = plan.options
    for name, config in CONFIGURATIONS.items():
        if config.position is options.position and config.speed is options.speed:
            return name
    return "custom"


def manual_switch(settings: SimSettings, ticks: int, ts: float) -> np.ndarray:
    """m_a at each tick: 0 inside a manual window [t0, t1), else 1."""
    t = np.arange(ticks) * ts
    m_a = np.ones(ticks, dtype=np.int64)
    for t0, t1 in settings.manual:
        m_a[(t >= t0 - 1e-9) & (t < t1 - 1e-9)] = 0
    return m_a


@functools.cache
def _packaged_models() -> tuple[AutopilotConfig, prm.XCellParams]:
    """The packaged autopilot configuration and X-Cell parameters (frozen values), read once per
    process: parsing the two YAML files costs ≈ 50 ms, a twentieth of a 560 s flight's run time."""
    return load_config(), prm.load_params()


def _meta(plan: Plan, settings: SimSettings, offset: float, limit: float) -> dict:
    options = plan.options
    return {
        "mission": plan.mission.name,
        "source": str(plan.mission.source),
        "configuration": configuration_name(plan),
        "position": options.position_name,
        "alpha": options.alpha,
        "ends": options.ends.value,
        "speed": options.speed.value,
        "render": settings.fsm.render.value,
        "heading": settings.fsm.heading.value,
        "takeoff": options.takeoff.value,
        "variant": variant_of(options, settings.fsm).name,
        "wind_model": "turning",
        "wind_mps": settings.wind_mps,
        "seed": settings.seed,
        "ts_s": settings.fsm.ts_s,
        "substeps": settings.substeps,
        "manual": [list(window) for window in settings.manual],
        REFERENCE_OFFSET_KEY: offset,
        "predicted_time_s": plan.total_time_s,
        "time_limit_s": limit,
    }


_BREACHES = {ATTITUDE: EndReason.ATTITUDE, SPEED: EndReason.SPEED, DISTANCE: EndReason.DISTANCE}


def _envelope_breach(
    x: np.ndarray, reference: np.ndarray, run: np.ndarray, envelope: Envelope
) -> tuple[EndReason, str]:
    """Which limit of ``envelope`` (``sim.tick.envelope_breach``) the vehicle has left, by how much."""
    reason = _BREACHES[envelope_breach(x, reference, run)]
    if reason is EndReason.ATTITUDE:
        tilt = math.degrees(envelope.max_tilt_rad)
        return reason, (
            f"attitude outside the envelope: roll {math.degrees(x[st.PHI]):.1f} deg, pitch "
            f"{math.degrees(x[st.THETA]):.1f} deg (limit {tilt:.0f} deg)"
        )
    if reason is EndReason.SPEED:
        speed = math.sqrt(x[st.U] ** 2 + x[st.V] ** 2 + x[st.W] ** 2)
        return reason, f"speed {speed:.1f} m/s outside the envelope ({envelope.max_speed_mps:g} m/s)"
    distance = math.sqrt(
        (x[st.X] - reference[REF_X]) ** 2 + (x[st.Y] - reference[REF_Y]) ** 2
        + (x[st.Z] + run[RUN_OFFSET] - reference[REF_Z]) ** 2
    )
    return reason, f"{distance:.1f} m from the reference (limit {envelope.max_distance_m:g} m)"


class Simulation:
    """One run of the closed loop, one tick per :meth:`step` (module docstring); :meth:`finish`
    makes the :class:`Flight`.

    Built from what :func:`fly` takes. Between ticks a caller may read :attr:`time_s`, :attr:`state`
    (x at that time), :attr:`mode` and :attr:`reference` (Δ the next tick flies on), pace the
    ticks, or stop before the run has ended (:meth:`finish` then ends it as ``INTERRUPTED``).
    ``timed`` measures the FSM + autopilot's thread CPU time of every tick (:attr:`control_us`);
    the cascade then runs in a compiled call of its own, apart from the plant.
    """

    __slots__ = (
        "_ap",
        "_arrays",
        "_config",
        "_contact",
        "_controls",
        "_controls_buffer",
        "_end",
        "_estimator",
        "_flags",
        "_fsm",
        "_health_state",
        "_held",
        "_limit",
        "_n",
        "_offset",
        "_ordinary",
        "_out",
        "_pilot",
        "_plan",
        "_reference",
        "_reference_buffer",
        "_reset",
        "_run",
        "_safe_landing",
        "_safe_landing_t",
        "_servo_state",
        "_servos",
        "_settings",
        "_sticks_man",
        "_table",
        "_wind",
        "control_us",
        "detail",
        "external",
        "k",
        "launch",
        "open_ended",
        "sticks",
        "ts",
        "x",
    )

    def __init__(
        self,
        plan: Plan,
        settings: SimSettings | None = None,
        autopilot: AutopilotConfig | None = None,
        params: prm.XCellParams | None = None,
        timed: bool = False,
    ) -> None:
        settings = settings or SimSettings()
        packaged_config, packaged_params = _packaged_models()
        config = autopilot or packaged_config
        p = prm.to_array(params or packaged_params)
        ts = settings.fsm.ts_s
        if config.h_s != ts:
            raise SimError(f"sample time: autopilot {config.h_s} s, FSM {ts} s; they must be the same")
        offset = -st.rest_z(p)
        limit = time_limit_s(plan, settings)
        rows = math.floor(limit / ts + 1e-9) + 1
        wind = wind_series(TurningWind(speed_mps=settings.wind_mps), limit, ts, settings.seed).ned_mps
        # Fault points (sim/faults.py, docs/faults.md): each is None without its fault, and the tick
        # then runs exactly as without faults.
        faults = settings.faults
        gusts = flt.disturbance(faults, rows, ts, settings.seed)
        if gusts is not None:
            wind = wind + gusts
        self._wind = np.ascontiguousarray(wind, dtype=np.float64)  # the compiled tick's argument types
        self._servos, self._servo_state = flt.actuators(faults, ts), flt.ActuatorState()
        sensor_errors = flt.sensing(faults, rows, settings.seed, ts)
        p_lost = flt.plant_params(faults, p)
        k_lost = flt.tick_of(faults.power_loss.start_s, ts) if faults.power_loss is not None else rows
        self._health_state = HealthState(settings.health, ts)
        self._safe_landing, self._safe_landing_t = "", math.nan
        self._table = empty_table(rows)
        m_a_at = manual_switch(settings, rows, ts).tolist()
        self._pilot = settings.pilot
        self._settings, self._plan, self._config = settings, plan, config
        self._limit, self.ts, self._offset = limit, ts, offset

        self._fsm = initial_state(plan, settings.fsm)
        out = self._out = self._fsm.outputs
        self.x = st.ground_state(p, out.x, out.y, psi_rad=out.psi)
        self._estimator = start_estimator(
            settings.estimator, settings.seed, p, ts, settings.fsm.ground_time_s, rows, offset, faults.outages
        )
        self._ap = AutopilotState(config, out.m0)
        self._controls = np.zeros(st.N_CONTROLS)
        self._controls_buffer = memoryview(self._controls).cast("B")  # type: ignore[arg-type]  # numpy's stubs make ndarray a Buffer from Python 3.12 on
        self._reference = np.zeros(REFERENCE_SIZE)
        self._reference_buffer = memoryview(self._reference).cast("B")  # type: ignore[arg-type]  # numpy's stubs make ndarray a Buffer from Python 3.12 on
        envelope = settings.envelope
        self._run = np.zeros(RUN_SIZE)
        self._run[[RUN_OFFSET, RUN_MAX_TILT, RUN_MAX_SPEED_SQ, RUN_MAX_DISTANCE_SQ, RUN_TS]] = (
            offset, envelope.max_tilt_rad, envelope.max_speed_mps**2, envelope.max_distance_m**2, ts
        )
        self._run[[RUN_SUBSTEPS, RUN_COPY_STICKS]] = (settings.substeps, self._servos is None)
        ap = self._ap
        self._held: Sticks | None = None
        fused = self._servos is None and not timed
        # What every tick reads and never replaces, in one attribute (one load, not twenty); the
        # arrays are updated in place.
        self._arrays = (
            ap.pids, ap.gains, ap.limits, ap.constants, ap.out, self._table, self._reference,
            self._reference_buffer, self._run, self._controls, self._wind, config, self._health_state,
            self._estimator, sensor_errors, m_a_at, p, p_lost, k_lost, fused, offset,
            float(p[prm.OMEGA_NOM]), settings.health, rows, self.x, ap, ts,
        )
        self._contact = 1
        self._sticks_man: Sticks | None = None
        self._end: EndReason | None = None
        self.detail = ""
        self.control_us: list[float] | None = [] if timed else None
        self._flags = 0
        self._reset = False
        self._n = 0
        self.k = 0
        # The ordinary ticks flown in one compiled call (sim/ordinary.py) where no Python runs inside
        # a tick: no estimator, no sensor or actuator fault, not timed.
        self._ordinary = (
            OrdinaryRun(
                self._fsm.machine, config, settings.health, self._health_state, m_a_at, offset,
                float(p[prm.OMEGA_NOM]), min(rows - 1, k_lost),
                (self._table, self._reference, self._run, self.x, self._controls, self._wind, p),
            )
            if fused and self._estimator is None and sensor_errors is None else None
        )
        # Hooks for a caller that commands the vehicle between ticks (sim/live.py); their defaults
        # leave the tick as it is.
        self.launch = True
        """The runup gate: Runup takes off only while it is open."""
        self.external: Outputs | None = None
        """A reference supplied from outside for the next tick: the autopilot flies it (m_a = 1)
        while the FSM, told m_a = 0, follows the vehicle in Pilot_assist (rejoin as after it)."""
        self.sticks: Sticks | None = None
        """The pilot's sticks δ_man from outside: m_a = 0 while they are set."""
        self.open_ended = False
        """End reached in the air does not end the run (the caller holds the vehicle there)."""

    @property
    def time_s(self) -> float:
        """t_k of the next tick: the time of :attr:`state`."""
        return self.k * self.ts

    @property
    def state(self) -> np.ndarray:
        """The plant's true state at :attr:`time_s` (a copy)."""
        return self.x.copy()

    @property
    def reference(self) -> Outputs:
        """Δ the next tick flies on (``fsm.FsmOutputs``: x_fsm … ψ_fsm, m₀)."""
        return self._out

    @property
    def mode(self) -> Mode:
        """The FSM's state."""
        return Mode(self._out.m0)

    @property
    def ended(self) -> bool:
        return self._end is not None

    @property
    def end(self) -> EndReason | None:
        """Why the run stopped; None while it goes on."""
        return self._end

    def log_so_far(self) -> FlightLog:
        """The log rows of the ticks flown (a view: no time or wind columns yet), with the
        metadata the metrics need."""
        return FlightLog(self._table[:self.k], {REFERENCE_OFFSET_KEY: self._offset})

    # What a caller that commands the vehicle between ticks uses (sim/live.py), beside the hooks
    # ``launch``, ``external``, ``sticks`` and ``open_ended``.

    @property
    def fsm(self) -> FsmState:
        """The FSM's state after the last tick."""
        return self._fsm

    def replace_fsm(self, state: FsmState) -> None:
        """Go on from ``state`` (its k the next tick's, its events the log so far): a new plan, or
        a δ_ext of the caller's, takes effect at the next tick; Δ is ``state``'s outputs."""
        self._fsm, self._out = state, state.outputs
        self._ordinary = None  # the compiled run was built for the machine it replaces

    @property
    def applied(self) -> Sticks:
        """The sticks δ the last tick applied."""
        return self._ap.applied()

    @property
    def safe_landing(self) -> str:
        """Why a safe landing (hold, then land) is commanded; "" when none is."""
        return self._safe_landing

    def command_landing(self, reason: str) -> None:
        """Command the FSM's safe landing (hold, then land where the vehicle is) with ``reason``,
        as the health monitor does; "" withdraws a commanded one and the monitor watches again."""
        self._safe_landing = reason
        self._safe_landing_t = self.k * self.ts if reason else math.nan

    @property
    def estimate(self) -> np.ndarray | None:
        """x̂ of the last tick flown (``plant.state`` order); None without an estimator or before
        the filter has started."""
        if self._estimator is None or self.k == 0:
            return None
        row = self._estimator.table[self.k - 1, :st.N_STATE]
        return None if math.isnan(row[st.X]) else row.copy()

    def state_at(self, k: int) -> np.ndarray:
        """x(t_k) of a tick already flown (0 <= k < :attr:`k`), as its log row holds it (a copy)."""
        if not 0 <= k < self.k:
            raise SimError(f"state_at: tick {k} has not been flown (ticks 0 to {self.k - 1} have)")
        return self._table[k, STATE_START:STATE_START + st.N_STATE].copy()

    def place(self, x_m: float, y_m: float, psi_rad: float, fuel_kg: float) -> None:
        """Before the first tick: the vehicle rests at (x, y) with heading ψ and ``fuel_kg`` on
        board, and the FSM starts from there (its takeoff climbs from there, fsm/rejoin.py)."""
        if self.k != 0:
            raise SimError("place: the vehicle is placed before its first tick")
        # The state is still the rest state the set-up made: only where it rests changes.
        self.x[st.X], self.x[st.Y], self.x[st.PSI], self.x[st.FUEL] = x_m, y_m, psi_rad, fuel_kg
        fsm = self._fsm
        moved = (x_m, y_m) != (fsm.x, fsm.y)
        self.replace_fsm(fsm._replace(x=x_m, y=y_m, psi=wrap_pi(psi_rad), rejoin=fsm.rejoin or moved))

    @property
    def rows(self) -> int:
        """Ticks the log table has room for; the run stops at the last one (the time limit)."""
        return len(self._table)

    def grow(self, rows: int) -> None:
        """Room for ``rows`` ticks in all: the log table, the wind and the fault series lengthened.
        Each series is drawn afresh from the same seed for the longer time, so its first rows are
        the ones flown so far, bit for bit; the time limit moves to the new last tick."""
        arrays = list(self._arrays)
        old = len(self._table)
        if rows <= old:
            return
        settings, ts = self._settings, self.ts
        limit = (rows - 1) * ts
        wind = wind_series(TurningWind(speed_mps=settings.wind_mps), limit, ts, settings.seed).ned_mps[:rows]
        gusts = flt.disturbance(settings.faults, rows, ts, settings.seed)
        if gusts is not None:
            wind = wind + gusts
        self._wind = np.ascontiguousarray(wind, dtype=np.float64)
        table = np.concatenate([self._table, empty_table(rows - old)])
        self._table = table
        if self._estimator is not None:
            estimate = self._estimator.table
            more = np.full((rows - old, estimate.shape[1]), np.nan)
            self._estimator.table = np.concatenate([estimate, more])
        arrays[5], arrays[10], arrays[23] = table, self._wind, rows
        arrays[14] = flt.sensing(settings.faults, rows, settings.seed, ts)
        arrays[15] = manual_switch(settings, rows, ts).tolist()
        if settings.faults.power_loss is None:
            arrays[18] = rows  # the tick from which the plant runs without power: never
        self._arrays = tuple(arrays)
        self._limit = limit
        self._ordinary = None  # the compiled run holds the arrays this replaced

    def _stop(self, end: EndReason, detail: str, n: int) -> None:
        self._end, self.detail, self._n = end, detail, n

    def step(self) -> bool:
        """Fly tick k (module docstring, steps 1–4); False once the run has ended."""
        if self._end is not None:
            return False
        (pids, gains, limits, constants, ap_out, table, reference, reference_buffer, run, controls, wind,
         config, health_state, estimator, sensor_errors, m_a_at, p, p_lost, k_lost, fused, offset, omega_nom,
         health, rows, x, ap, ts) = self._arrays
        k, out, flags = self.k, self._out, self._flags
        external = self.external
        if external is not None:
            out = external
        xs = x.tolist()
        if flags & NOT_FINITE:
            bad = [st.STATE_NAMES[j] for j, value in enumerate(xs) if not math.isfinite(value)]
            self._stop(EndReason.NOT_FINITE, f"state not finite at t = {k * ts:.2f} s ({', '.join(bad)})", k)
            return False
        _, _, _, _, _, vz_fsm, psi_fsm, m0 = out
        # Estimator hook (sim/estimator.py): the FSM and the autopilot see xc, the plant, the safety
        # monitor and the log keep the true xs. Without an estimator xc is xs.
        xc, height_agl = xs, math.nan
        if estimator is not None:
            xc, height_agl = estimator.see(k, x, xs, controls, wind[k - 1 if k else 0], m0)
        if sensor_errors is not None:
            xc = flt.sense(sensor_errors, xc, k)  # fault point: sensor noise and bias
        m_a = m_a_at[k]
        if m_a == 1:
            self._sticks_man = None
        elif self._pilot is not None:
            self._sticks_man = pilot_sticks(self._pilot, k * ts)
        elif self._sticks_man is None:
            self._sticks_man = ap.applied()  # the pilot takes over holding the sticks where they were
        if self.sticks is not None:
            m_a, self._sticks_man = 0, self.sticks
        timing = self.control_us
        if timing is not None:
            c0 = time.thread_time_ns()
        contact = self._contact
        held = begin_tick(
            config, ap, psi_fsm, vz_fsm, m0, m_a, self._sticks_man, health_state.stuck, self._reset,
            contact == 1,
        )
        _REFERENCE.pack_into(reference_buffer, 0, *out, ap.psi_fsm, ap.v_d_fsm, k, m_a, contact, ap.hold)
        if held is not self._held:  # the same Sticks while the hold mode and its sticks stay
            _HELD.pack_into(reference_buffer, _HELD_OFFSET, *held)
            self._held = held
        seen = x if xc is xs else np.asarray(xc, dtype=np.float64)
        plant_params = p if k < k_lost else p_lost
        commanded = delivered = None
        # The cascade, row k, the envelope check and the plant's tick (sim/tick.py): x(t_k+1) is
        # not read before the next tick, the rest of this one works on xs and xc.
        if fused:
            flags = _control_and_advance(
                pids, gains, limits, constants, seen, table, reference, run, ap_out, x, controls, wind,
                plant_params,
            )
            end_tick(ap, psi_fsm, vz_fsm)
        else:
            _control(pids, gains, limits, constants, seen, reference, run, ap_out)
            end_tick(ap, psi_fsm, vz_fsm)
            if timing is not None:
                c1 = time.thread_time_ns()
            if self._servos is not None:  # fault point: the servos' positions go to the plant
                commanded = ap.applied()
                delivered = flt.actuate(self._servos, self._servo_state, commanded, k)
                _STICKS.pack_into(self._controls_buffer, 0, *delivered)
            flags = _record_and_advance(table, reference, run, ap_out, x, controls, wind, plant_params)
        self._flags = flags
        self.k = k + 1
        if m0 == END_MODE and out.vx == 0.0 and out.vy == 0.0 and vz_fsm == 0.0 and (
            not self.open_ended or contact == 1
        ):
            self._stop(EndReason.END, f"End reached at t = {k * ts:.2f} s", k + 1)
            return False
        if flags & OUTSIDE_ENVELOPE:
            reason, text = _envelope_breach(np.array(xs), reference, run, self._settings.envelope)
            self._stop(reason, f"{text} at t = {k * ts:.2f} s", k + 1)
            return False
        safe_landing = self._safe_landing
        if not safe_landing:
            safe_landing = self._safe_landing = health_step(
                health, health_state, xc, out, offset, omega_nom, commanded, delivered
            )
            if safe_landing:
                self._safe_landing_t = k * ts
        report = _new(VehicleReport, (
            m_a if external is None else 0, xc[_X], xc[_Y], xc[_Z] + offset, ap.v_n, ap.v_e, ap.v_d, xc[_PSI],
            xc[_OMEGA] / omega_nom, contact == 1, height_agl, safe_landing,
            health_state.cannot_hold, self.launch,
        ))
        if timing is not None:
            c2 = time.thread_time_ns()
        fsm = self._fsm
        aborted = fsm.aborted
        fsm, out = self._fsm, self._out = fsm_step(fsm, report)
        # A safe landing's Hover starts where the vehicle is: the autopilot tracks for a tick.
        self._reset = fsm.aborted and not aborted and out.m0 == HOVER_MODE
        if timing is not None:
            timing.append((c1 - c0 + time.thread_time_ns() - c2) / 1000.0)
        # Skids that met the ground in this tick report it, though the rotor may have lifted the
        # vehicle the plant set down by up to a millimetre before the tick's end.
        self._contact = 1 if flags & (ON_GROUND | TOUCHDOWN) else 0
        if k + 1 == rows:
            limit = f"End not reached within the time limit of {self._limit:.1f} s"
            self._stop(EndReason.TIME_LIMIT, limit, k + 1)
            return False
        return True

    def run(self, stop: Callable[[], bool] | None = None) -> None:
        """Step until the run ends: the ordinary ticks in compiled runs (sim/ordinary.py), each tick
        that needs Python by :meth:`step`. ``stop``, asked between two of them, ends the loop early
        when it returns True (a compiled run flies at most until the next transition)."""
        step, ordinary = self.step, self.fly_ordinary
        while stop is None or not stop():
            if self._ordinary is not None:
                ordinary()
            if not step():
                return

    def fly_ordinary(self, until_k: int | None = None) -> int:
        """The ticks from k up to the next one that needs Python (or up to ``until_k``), in one
        compiled call; the simulation's state then as :meth:`step` would have left it. The ticks
        flown: none when there is no compiled run or a caller's hook acts in the next tick."""
        run, ap, health_state = self._ordinary, self._ap, self._health_state
        if run is None or self._end is not None:
            return 0
        if self._safe_landing or self._reset or health_state.stuck is not None or ap.psi_fsm is None:
            return 0
        if not self.launch or self.external is not None or self.sticks is not None:
            return 0  # a caller's hooks act in :meth:`step` (End in the air, ``open_ended``, is not ordinary)
        if self.k >= run.stop_k:
            self._ordinary = None  # a fault's start or the time limit is reached: Python to the end
            return 0
        held = self._config.ground
        if held is not self._held:
            _HELD.pack_into(self._reference_buffer, _HELD_OFFSET, *held)
            self._held = held
        flown = run.fly(self.k, self._flags, self._contact, self._fsm, ap, health_state, until_k)
        if flown:
            self.k, self._flags, self._contact, self._fsm, self._out = run.result(self._fsm, ap, health_state)
            self._sticks_man = None
        return flown

    def finish(self, pacing: Pacing | None = None) -> Flight:
        """The :class:`Flight` of the ticks flown, with ``pacing``'s figures when it was paced; a run
        stopped before its end ends ``INTERRUPTED``."""
        if self._end is None:
            last = max(self.k - 1, 0) * self.ts  # the last tick flown, the log's last row
            self._stop(EndReason.INTERRUPTED, f"interrupted at t = {last:.2f} s", self.k)
        end, detail, n, ts = self._end, self.detail, self._n, self.ts
        assert end is not None  # _stop set it
        settings, fsm = self._settings, self._fsm
        table = self._table[:n]
        table[:, 0] = np.arange(n) * ts
        table[:, WIND_START:] = self._wind[:n]
        meta = _meta(self._plan, settings, self._offset, self._limit)
        meta.update(end_reason=end.value, end_detail=detail, events=[str(e).strip() for e in fsm.events])
        if settings.faults.active:
            meta["faults"] = settings.faults.describe()
        if self._safe_landing:
            meta["safe_landing"] = {"t_s": self._safe_landing_t, "reason": self._safe_landing}
        estimate = None
        if self._estimator is not None:
            meta.update(self._estimator.meta())
            estimate = self._estimator.table[:n]
        speeds = touchdown_speeds_mps(FlightLog(table, meta))
        if speeds is not None:
            meta["touchdown"] = {"sink_mps": speeds[0], "ground_speed_mps": speeds[1]}
            reason = hard_touchdown(speeds)
            if reason and end is EndReason.END:
                detail = f"{detail}, after a {reason}"
        flight = Flight(FlightLog(table, meta, estimate), fsm.events, end, detail, pacing)
        flight.log.meta.update(completed=flight.completed, states=list(flight.states))
        return flight


@functools.cache
def clock_read_us() -> float:
    """What one ``time.thread_time_ns`` read costs (µs, median of back-to-back reads): a system call
    on Linux, ≈ 1 µs, where the FSM + autopilot cost a few µs."""
    read = time.thread_time_ns
    deltas = []
    for _ in range(2001):
        start = read()
        deltas.append(read() - start)
    return sorted(deltas)[len(deltas) // 2] / 1000.0


class Pacer:
    """Paces a :class:`Simulation` at wall-clock T_s (§7.4): after each tick, sleeps to the next
    deadline, or counts the deadline missed."""

    def __init__(self, simulation: Simulation) -> None:
        self.simulation = simulation
        self.late_s: list[float] = []
        self.wall0 = time.perf_counter()

    def step(self) -> bool:
        """One tick of the simulation, then the wait for its deadline; False once the run has ended."""
        simulation = self.simulation
        if not simulation.step():
            return False
        late = time.perf_counter() - (self.wall0 + simulation.k * simulation.ts)
        if late > 0.0:
            self.late_s.append(late)
        else:
            time.sleep(-late)
        return True

    def pacing(self) -> Pacing:
        """The run's figures so far."""
        overhead = 2.0 * clock_read_us()  # each tick's two timed sections hold one clock read each
        samples = [max(sample - overhead, 0.0) for sample in self.simulation.control_us or []]
        wall = time.perf_counter() - self.wall0
        ordered = sorted(samples) or [0.0]
        return Pacing(
            ticks=len(samples),
            control_cpu_share=sum(samples) * 1e-6 / wall if wall > 0.0 else 0.0,
            control_us_median=ordered[len(ordered) // 2],
            control_us_max=ordered[-1],
            missed_deadlines=len(self.late_s),
            worst_late_ms=1000.0 * max(self.late_s, default=0.0),
        )


def fly(
    plan: Plan,
    settings: SimSettings | None = None,
    autopilot: AutopilotConfig | None = None,
    params: prm.XCellParams | None = None,
    realtime: bool = False,
) -> Flight:
    """Fly ``plan`` from Off until End (or a stop of the safety monitor or the time limit).

    The same plan, settings and parameters give a bit-identical log. ``realtime`` paces every
    tick at wall-clock T_s and measures the FSM + autopilot's CPU share (§7.4).
    """
    simulation = Simulation(plan, settings, autopilot, params, timed=realtime)
    if not realtime:
        simulation.run()
        return simulation.finish()
    pacer = Pacer(simulation)
    while pacer.step():
        pass
    return simulation.finish(pacer.pacing())
