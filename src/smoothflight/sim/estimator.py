"""The estimator in the loop (Fig. 2): the sensors see the true plant, the EKF turns
their readings into x̂, and the FSM and the autopilot fly on x̂ while the plant integrates x.

One call of :meth:`LoopEstimator.see` per control tick k (the packaged IMU runs at 1/T_s, so one
IMU tick is one control tick):

1. ẋ at t_k from ``plant.dynamics.evaluate`` with the inputs and wind held over the tick that
   ended at t_k (the motion actually followed up to the sample), for the IMU's instantaneous
   specific force; while the plant holds the vehicle on its skids (c.g. at its rest height and
   the rotor not lifting, the rule of ``plant.integrate``) (u̇, v̇, ẇ) = 0: the ground carries the
   weight. The IMU's increments, which drive the filter, come from the truth at t_(k−1) and t_k;
2. ``kinematics_from_plant`` → ``sense`` → ``step`` → ``estimate_as_plant_state``;
3. the sonar's height for the FSM (§6.5, "guidance by an independent sensor"): the latest
   in-range reading, held until the next sonar sample, at the skids (c.g. height − the rest
   offset, the FSM's frame); NaN when the last sample was out of range (the FSM then uses −ẑ).

Initialisation (§6.1: "initial values are fundamental for initialization of the state estimation
algorithm"): while the FSM is in Off or Ground the readings are collected with the vehicle at rest
and the control is given the true state (there is no estimate yet, and on the skids nothing but a
pilot's takeover reads it); at the first tick in any other state ``initialise_at_rest`` runs on
them and the filter steps on from there. Those rows of the estimate table stay NaN.

The sensors take their own seed, derived from the run seed (:func:`sensor_seed`), so the wind and
the sensor noise never share a stream. A sensor outage (``sim.faults.SensorOutage``) removes that
sensor's readings in its window; the filter predicts on without them. It may not start before the
readings at rest are all taken: the filter starts from one of each.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import StrEnum

import numpy as np

from smoothflight.errors import SmoothflightError
from smoothflight.estimation import EkfConfig, estimate_as_plant_state, initialise_at_rest, sonar_height, step
from smoothflight.estimation.consistency import error_state, nees
from smoothflight.estimation.ekf import EstimatorState
from smoothflight.fsm import Mode
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.dynamics import evaluate
from smoothflight.sensors import SensorParams, SensorReadings, load_sensor_params, sense, start_suite
from smoothflight.sensors.plant_state import kinematics_from_plant
from smoothflight.sim.faults import SensorOutage
from smoothflight.sim.log import ERROR_COLUMNS, ERROR_START, ESTIMATE_COLUMNS, ESTIMATE_INDEX, HAT_START

REST_MODES = frozenset({int(Mode.OFF), int(Mode.GROUND)})
"""m₀ of the states in which the vehicle stands still and the filter collects its initial readings."""

SENSOR_SEED_DOMAIN = 0x53454E534F5253
"""Mixed with the run seed ("SENSORS" in ASCII) so the sensors' seed differs from the wind's."""

HAT = slice(HAT_START, HAT_START + st.N_STATE)
ERROR = slice(ERROR_START, ERROR_START + len(ERROR_COLUMNS))
HEIGHT_COLUMN = ESTIMATE_INDEX["height_agl"]
NEES_COLUMN = ESTIMATE_INDEX["nees"]


class SimEstimatorError(SmoothflightError):
    """Estimator settings the loop cannot run with; the message names the setting and the rule."""


class EstimatorKind(StrEnum):
    """What the FSM and the autopilot fly on."""

    NONE = "none"
    """The true plant state, as the paper's tests (§7: "The Kalman filter was disabled")."""
    EKF = "ekf"
    """x̂ of the error-state EKF on the simulated sensors."""


@dataclass(frozen=True)
class EstimatorSettings:
    """The estimator of a run: its kind and the sensors' parameters (None: ``data/sensors.yaml``)."""

    kind: EstimatorKind = EstimatorKind.NONE
    sensors: SensorParams | None = None

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "kind", EstimatorKind(self.kind))
        except ValueError:
            choices = ", ".join(kind.value for kind in EstimatorKind)
            raise SimEstimatorError(
                f"estimator: unknown kind {self.kind!r} (choose one of {choices})"
            ) from None


def sensor_seed(run_seed: int) -> int:
    """The sensor suite's 64-bit seed for run seed ``run_seed``: the same run seed gives the same
    readings, and the stream is independent of the wind's ``SeedSequence(run_seed)``."""
    sequence = np.random.SeedSequence([SENSOR_SEED_DOMAIN, run_seed])
    return int(sequence.generate_state(1, dtype=np.uint64)[0])


def rest_readings_available(ground_time_s: float, ts_s: float) -> int:
    """Readings collected at rest at least: the Off tick and every Ground tick."""
    return 1 + math.floor(ground_time_s / ts_s + 1e-9)


def check_outages(outages: tuple[SensorOutage, ...], ground_time_s: float, ts_s: float) -> None:
    """With the EKF, no outage may start before the readings at rest are taken: the filter starts
    from at least one reading of each sensor (SimEstimatorError)."""
    at_rest = rest_readings_available(ground_time_s, ts_s)
    for outage in outages:
        if outage.ticks(ts_s)[0] < at_rest:
            raise SimEstimatorError(
                f"estimator: a {outage.sensor} outage at {outage.start_s:g} s starts before the readings at "
                f"rest are taken: start it at {at_rest * ts_s:g} s or later (the filter initialises on them)"
            )


class LoopEstimator:
    """One run's sensors and filter: the suite and filter states, the readings taken at rest, the
    held sonar height and the preallocated estimate table (one row per tick, NaN until filled)."""

    def __init__(self, settings: EstimatorSettings, run_seed: int, params: np.ndarray, ts_s: float,
                 ground_time_s: float, rows: int, reference_offset_m: float,
                 outages: tuple[SensorOutage, ...] = ()) -> None:
        sensors = settings.sensors if settings.sensors is not None else load_sensor_params()
        if abs(sensors.imu.period_s - ts_s) > 1e-12:
            raise SimEstimatorError(
                f"estimator: the IMU period {sensors.imu.period_s:g} s must equal the control period "
                f"T_s = {ts_s:g} s (one sensor tick and one filter step per control tick)"
            )
        needed = sensors.gps_latency_ticks + 1
        if rest_readings_available(ground_time_s, ts_s) < needed:
            raise SimEstimatorError(
                f"estimator: Ground time {ground_time_s:g} s is too short to initialise the filter: "
                f"it needs {needed} ticks at rest for one GPS fix ({sensors.gps.latency_s:g} s latency)"
            )
        check_outages(outages, ground_time_s, ts_s)
        self._outages = tuple((o.sensor, *o.ticks(ts_s)) for o in outages)
        self.sensors = sensors
        self.params = params
        self.gravity_m_s2 = float(params[prm.GRAVITY])
        self.config = EkfConfig(sensors, gravity_m_s2=self.gravity_m_s2)
        self.seed = sensor_seed(run_seed)
        self.suite = start_suite(sensors, self.seed)
        self.rest: list[SensorReadings] | None = []
        self.estimate: EstimatorState | None = None
        self.offset_m = reference_offset_m
        self.rest_z = st.rest_z(params)
        self.height_agl_m = math.nan
        self.table = np.full((rows, len(ESTIMATE_COLUMNS)), np.nan)

    def see(self, k: int, x: np.ndarray, xs: list[float], controls: np.ndarray, wind_ned: np.ndarray,
            m0: int) -> tuple[list[float], float]:
        """Tick k: x̂(t_k) as plain floats for the FSM and the autopilot (the true ``xs`` until the
        filter is initialised) and the sonar's height of the skids above ground (NaN: none)."""
        xdot = evaluate(x, controls, wind_ned, self.params)[0]
        if xs[st.Z] >= self.rest_z and xdot[st.W] >= 0.0:
            xdot[st.U:st.W + 1] = 0.0
        truth = kinematics_from_plant(x, xdot, self.gravity_m_s2)
        before = self.suite
        self.suite, readings = sense(self.sensors, before, truth)
        if self._outages:
            out = {sensor for sensor, first, end in self._outages if first <= k < end}
            if out:
                readings = replace(
                    readings, gps=None if "gps" in out else readings.gps,
                    magnetometer=None if "mag" in out else readings.magnetometer,
                    barometer=None if "baro" in out else readings.barometer,
                )
        if self.estimate is None:
            assert self.rest is not None, "the readings at rest are kept until the filter starts"
            if m0 in REST_MODES:
                self.rest.append(readings)
                return xs, math.nan
            self.estimate = initialise_at_rest(self.config, self.rest)
            self.rest = None
        estimate = self.estimate = step(self.config, self.estimate, readings)
        if readings.sonar is not None:
            height = sonar_height(estimate, readings.sonar)
            self.height_agl_m = math.nan if height is None else height - self.offset_m
        x_hat = estimate_as_plant_state(estimate, x)
        error = error_state(estimate, truth, before)
        row = self.table[k]
        row[HAT] = x_hat
        row[ERROR] = error
        row[HEIGHT_COLUMN] = self.height_agl_m
        row[NEES_COLUMN] = nees(estimate, error)
        return x_hat.tolist(), self.height_agl_m

    def meta(self) -> dict:
        """What the log records about the estimator."""
        return {"estimator": EstimatorKind.EKF.value, "sensor_seed": self.seed}


def start_estimator(settings: EstimatorSettings, run_seed: int, params: np.ndarray, ts_s: float,
                    ground_time_s: float, rows: int, reference_offset_m: float,
                    outages: tuple[SensorOutage, ...] = ()) -> LoopEstimator | None:
    """The run's estimator hook, or None when the loop flies on the true state."""
    if settings.kind is EstimatorKind.NONE:
        return None
    return LoopEstimator(settings, run_seed, params, ts_s, ground_time_s, rows, reference_offset_m, outages)
