"""Closed-loop flights on the EKF estimate: completion in the paper's wind, the log's
estimate and error columns, determinism, the sensors' own seed, the sonar for Descent, the CLI."""

from __future__ import annotations

import functools
import hashlib
import json
import math
import re
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs
from scipy.stats import chi2

from smoothflight.cli.main import main
from smoothflight.experiments.cache import code_fingerprint, run_fingerprint
from smoothflight.experiments.flight import RunSpec, run_one
from smoothflight.experiments.quantities import ESTIMATE_QUANTITIES, QUANTITIES
from smoothflight.experiments.scenarios import Scenario
from smoothflight.experiments.table import metrics_csv_text
from smoothflight.formats import load_mission
from smoothflight.fsm import FsmConfig, Mode
from smoothflight.mission import Settings
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sensors import load_sensor_params
from smoothflight.sensors.suite import SEED_LIMIT
from smoothflight.sim.check import flight_problems
from smoothflight.sim.configurations import configuration
from smoothflight.sim.estimator import (
    EstimatorKind,
    EstimatorSettings,
    LoopEstimator,
    SimEstimatorError,
    sensor_seed,
)
from smoothflight.sim.faults import Faults, SensorOutage
from smoothflight.sim.log import ESTIMATE_COLUMNS, HAT_COLUMNS, read_log, write_log
from smoothflight.sim.loop import SimSettings, fly
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, estimate_metrics, flight_metrics, flight_samples
from smoothflight.trajectory.build import build_plan
from smoothflight.trajectory.plan import EndTangents
from tests.sim.flights import EXAMPLES, plan_of

SHORT_MISSION = """\
name: short
takeoff_speed: 1.5
landing_speed: 1.0
waypoints:
  - {x: 0, y: 0, alt: 0, v: 0}
  - {x: 0, y: 0, alt: 3, v: 0}
  - {x: 4, y: 0, alt: 3, v: 2}
  - {x: 8, y: 0, alt: 3, v: 0}
  - {x: 8, y: 0, alt: 0, v: 0}
"""
"""Takeoff to 3 m, an 8 m leg through one waypoint at speed, a landing: every flight state in 38 s."""

EKF = EstimatorSettings(EstimatorKind.EKF)


@functools.cache
def short_path() -> Path:
    folder = Path(tempfile.mkdtemp(prefix="smoothflight-short-"))
    path = folder / "short.yaml"
    path.write_text(SHORT_MISSION)
    return path


@functools.cache
def short_plan():
    return build_plan(load_mission(short_path()), configuration("sr").options())


@functools.lru_cache(maxsize=8)
def short_flight(seed: int = 0, estimator: str = "ekf"):
    return fly(short_plan(), SimSettings(seed=seed, estimator=EstimatorSettings(estimator)))


def test_a_short_mission_on_the_estimate_flies_every_state_and_passes_the_flight_checks():
    flight = short_flight()
    assert flight.completed, flight.detail
    assert flight_problems(flight.log, lands=True, flies=True) == []
    assert {"Takeoff", "Hover", "WP_follow", "WP_land", "Descent", "End"} <= set(flight.states)
    assert flight.log.meta["estimator"] == "ekf"


def test_mean_nees_is_taken_airborne_and_the_touchdown_is_in_the_imu_increments():
    # The reported mean is over the airborne flight samples, the rows ``log["contact"] == 0``. The
    # skids stop the vehicle within a plant sub-step at touchdown; the IMU's delta-velocity holds
    # that stop, so the contact ticks stay inside χ²₁₅'s 99.99 % point as well.
    log = short_flight().log
    samples = flight_samples(log)
    airborne = samples & (log["contact"] == 0)
    assert 0 < airborne.sum() < samples.sum()
    nees = log["nees"]
    assert estimate_metrics(log).nees_mean == float(nees[airborne].mean())
    assert nees[samples & (log["contact"] == 1)].max() < chi2.ppf(0.9999, 15)


NEES_RUNS = 4


@functools.cache
def complex_nn_nees() -> np.ndarray:
    """NEES per tick of complex.yaml under nn on the estimate, one row per run seed (NaN where that
    run is not airborne in its flight samples)."""
    plan = plan_of("complex", "nn")
    rows = []
    for seed in range(NEES_RUNS):
        log = fly(plan, SimSettings(seed=seed, estimator=EKF)).log
        airborne = flight_samples(log) & (log["contact"] == 0)
        rows.append(np.where(airborne, log["nees"], np.nan))
    length = min(len(row) for row in rows)
    return np.array([row[:length] for row in rows])


def test_complex_under_step_speeds_keeps_the_nees_in_its_band():
    """The step speeds turn the body at 2–2.7 rad/s; the IMU's exact increments keep the filter
    consistent there. The average over M runs of NEES has the 95 % band χ²(15 M)/M per epoch
    (Bar-Shalom et al. 2001, §5.4.2); the errors are correlated in time, so, as the open-loop plant
    test, ≥ 80 % of the epochs inside and the time average within 25 % of 15."""
    nees = complex_nn_nees()
    every = np.isfinite(nees).all(axis=0)
    assert every.sum() > 1000
    average = nees[:, every].mean(axis=0)
    low, high = chi2.ppf([0.025, 0.975], NEES_RUNS * 15) / NEES_RUNS
    inside = np.mean((average >= low) & (average <= high))
    assert inside >= 0.8, (inside, low, high)
    assert abs(average.mean() / 15.0 - 1.0) < 0.25, average.mean()


def test_rows_are_nan_until_the_ground_initialisation_and_finite_from_runup_on():
    log = short_flight().log
    resting = np.isin(log["m0"], (int(Mode.OFF), int(Mode.GROUND)))
    hat = log.estimate[:, : len(HAT_COLUMNS)]
    assert np.isnan(hat[resting]).all()
    assert np.isfinite(hat[~resting]).all()
    # The FSM is in Ground for ground_time_s = 2 s after the Off tick: 101 readings at rest.
    assert int(resting.sum()) == 1 + round(FsmConfig().ground_time_s / FsmConfig().ts_s)


def test_the_error_columns_are_the_true_state_minus_the_estimate_of_the_same_row():
    log = short_flight().log
    flying = flight_samples(log)
    for axis, name in zip("xyz", ("x", "y", "z"), strict=True):
        np.testing.assert_allclose(
            log[f"err_p{axis}"][flying], (log[name] - log[f"{name}_hat"])[flying], rtol=0, atol=1e-12
        )
    # Fields the filter does not estimate are passed through from the true state (docs/estimation.md).
    for name in ("a1", "b1", "Omega", "omega_i", "fuel"):
        np.testing.assert_array_equal(log[f"{name}_hat"][flying], log[name][flying])


def test_metrics_of_the_estimate_match_their_definitions_and_bound_the_true_error():
    log = short_flight().log
    flying = flight_samples(log)
    true, estimated = flight_metrics(log), estimate_metrics(log)
    offset = log.meta[REFERENCE_OFFSET_KEY]
    assert estimated.E_hat["z"] == pytest.approx(
        np.abs(log["z_hat"] + offset - log["z_fsm"])[flying].mean(), rel=1e-12
    )
    error = np.column_stack([log["err_px"], log["err_py"], log["err_pz"]])[flying]
    assert estimated.position_rms_m == pytest.approx(math.sqrt(np.mean(np.sum(error**2, axis=1))), rel=1e-12)
    # |x − x_fsm| ≤ |x̂ − x_fsm| + |x − x̂| per tick and axis, so the means obey it too.
    for axis in "xyz":
        assert true.E[axis] <= estimated.E_hat[axis] + np.abs(log[f"err_p{axis}"][flying]).mean() + 1e-12
    # The closed-loop estimate is as good as the filter is on the open-loop plant (tests/estimation:
    # position RMS under 0.6 m, velocity under 0.15 m/s, attitude under 1.5°).
    assert estimated.position_rms_m < 0.6
    assert estimated.velocity_rms_m_s < 0.15
    assert math.degrees(estimated.attitude_rms_rad) < 1.5


def test_the_same_seed_gives_a_bit_identical_log_on_the_estimate():
    first = short_flight(0).log
    again = fly(short_plan(), SimSettings(seed=0, estimator=EKF)).log
    np.testing.assert_array_equal(first.data, again.data)
    np.testing.assert_array_equal(first.estimate, again.estimate)
    assert first.meta == again.meta


def test_another_run_seed_gives_other_sensor_readings():
    params = prm.to_array(prm.load_params())
    rest = st.ground_state(params)
    seen = []
    for seed in (0, 1):
        hook = LoopEstimator(EKF, seed, params, 0.02, 2.0, 120, 0.2)
        for k in range(102):  # the Off tick, 100 Ground ticks, then the first Runup tick initialises
            hook.see(k, rest, rest.tolist(), np.zeros(st.N_CONTROLS), np.zeros(3), 1 if k < 101 else 2)
        seen.append(hook.table[101])
    hat = len(HAT_COLUMNS)
    assert np.isfinite(seen[0][:hat]).all() and np.isfinite(seen[1][:hat]).all()
    assert not np.array_equal(seen[0][:hat], seen[1][:hat])


def test_the_sensors_do_not_draw_from_the_wind_stream():
    on_x, on_x_hat = short_flight(0, "none").log, short_flight(0).log
    rows = min(len(on_x), len(on_x_hat))
    for name in ("wind_n", "wind_e", "wind_d"):
        np.testing.assert_array_equal(on_x[name][:rows], on_x_hat[name][:rows])
    assert on_x_hat.meta["sensor_seed"] == sensor_seed(0)
    assert on_x.estimate is None and "estimator" not in on_x.meta


@settings(max_examples=50, deadline=None)
@given(hs.integers(min_value=0, max_value=2**40), hs.integers(min_value=1, max_value=1000))
def test_sensor_seeds_are_valid_repeatable_and_distinct_per_run_seed(seed, step):
    derived = sensor_seed(seed)
    assert 0 <= derived < SEED_LIMIT
    assert derived == sensor_seed(seed)
    assert derived != sensor_seed(seed + step)
    assert derived != seed


def test_descent_is_entered_on_the_sonar_height_not_on_the_estimated_altitude():
    """§6.5: the Descent state takes the independent sensor. The sonar (10 Hz, held between
    samples) and −ẑ differ; the WP_land → Descent handover follows the sonar's reading on every
    seed, and on some seed the estimate reads another height at the handover or crosses on another
    tick (else the flights could not tell the two apart)."""
    crossings_differ = []
    for seed in range(4):
        flight = short_flight(seed)
        log = flight.log
        event = next(e for e in flight.events if e.target is Mode.DESCENT)
        # The report of tick k decides the transition at t_(k+1).
        tick = round(event.t_s / FsmConfig().ts_s) - 1
        landing = np.flatnonzero(log["m0"] == int(Mode.WP_LAND))
        sonar = log["height_agl"]
        below = landing[sonar[landing] <= Settings().descent_height_m]
        assert below[0] == tick
        assert event.reason == f"height {sonar[tick]:.2f} m"
        offset = log.meta[REFERENCE_OFFSET_KEY]
        estimated = -(log["z_hat"] + offset)
        below_estimate = landing[estimated[landing] <= Settings().descent_height_m]
        crossings_differ.append(
            below_estimate[0] != tick or f"{estimated[tick]:.2f}" != f"{sonar[tick]:.2f}"
        )
        # The sonar height is the skids' true height within its noise (σ 0.02 m) and a 0.1 s hold.
        true_height = -(log["z"] + offset)
        assert abs(sonar[tick] - true_height[tick]) < 0.02 * 4 + 0.1 * abs(log["vz_fsm"][tick])
    assert any(crossings_differ)


def test_the_hover_example_flies_to_completion_on_the_estimate_in_the_papers_wind():
    flight = fly(plan_of("hover"), SimSettings(seed=0, estimator=EKF))
    assert flight.completed, flight.detail
    assert flight_problems(flight.log, lands=True, flies=False) == []
    # The filter's open-loop accuracy on the plant (tests/estimation: position RMS under 0.6 m) holds
    # in the loop, and the vehicle tracks within it: on the true state it holds about 0.02 m (docs/sim.md),
    # so nearly all of the error on the estimate is what the estimate gets wrong.
    assert estimate_metrics(flight.log).position_rms_m < 0.6
    assert flight_metrics(flight.log).position_error_m < 0.6


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_a_log_with_the_estimate_reads_back_bit_identical(tmp_path, suffix):
    log = short_flight().log
    path = tmp_path / f"flight{suffix}"
    write_log(log, path)
    back = read_log(path)
    np.testing.assert_array_equal(back.data, log.data)
    np.testing.assert_array_equal(back.estimate, log.estimate)
    assert back.columns[-len(ESTIMATE_COLUMNS):] == ESTIMATE_COLUMNS
    assert estimate_metrics(back) == estimate_metrics(log)


def test_the_imu_must_run_at_the_control_rate_and_ground_must_last_long_enough():
    params = prm.to_array(prm.load_params())
    sensors = load_sensor_params()
    fast = replace(sensors, imu=replace(sensors.imu, rate_hz=100.0))
    with pytest.raises(SimEstimatorError, match=r"IMU period 0\.01 s must equal the control period"):
        LoopEstimator(EstimatorSettings(EstimatorKind.EKF, fast), 0, params, 0.02, 2.0, 10, 0.2)
    # The first GPS fix is delivered 0.1 s (5 ticks) after the first tick: 6 ticks at rest at least.
    with pytest.raises(SimEstimatorError, match=r"Ground time 0\.06 s is too short .* needs 6 ticks"):
        LoopEstimator(EKF, 0, params, 0.02, 0.06, 10, 0.2)
    LoopEstimator(EKF, 0, params, 0.02, 0.1, 10, 0.2)
    with pytest.raises(SimEstimatorError, match="unknown kind 'kalman'"):
        EstimatorSettings("kalman")


def test_fly_json_reports_the_estimate_beside_the_true_state(tmp_path, capsys):
    log_path = tmp_path / "flight.npz"
    assert main(["fly", str(short_path()), "--estimator", "ekf", "--json", "--log", str(log_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    log = read_log(log_path)
    estimated = estimate_metrics(log)
    assert result["estimator"] == "ekf" and result["sensor_seed"] == sensor_seed(0)
    assert result["position_error_m"] == flight_metrics(log).position_error_m
    assert result["position_error_hat_m"] == estimated.position_error_hat_m
    assert result["E_hat"]["psi"] == estimated.E_hat["psi"]
    assert result["estimation_error"] == {
        "position_rms_m": estimated.position_rms_m,
        "velocity_rms_m_s": estimated.velocity_rms_m_s,
        "attitude_rms_rad": estimated.attitude_rms_rad,
        "nees_mean": estimated.nees_mean,
    }


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--estimator", "kalman"], "--estimator: unknown estimator 'kalman' (choose one of none, ekf)"),
        (["--sensors", "s.yaml"], "--sensors: only used with --estimator ekf"),
        (["--estimator", "ekf", "--sensors", "missing.yaml"], "missing.yaml"),
    ],
)
def test_bad_estimator_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    out.mkdir()
    code = main(["fly", str(EXAMPLES / "hover.yaml"), *args, "--log", str(out / "x.csv")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err
    assert list(out.iterdir()) == []


def test_a_broken_sensor_file_names_file_item_and_rule(tmp_path, capsys):
    text = (Path(prm.__file__).parents[1] / "data" / "sensors.yaml").read_text()
    broken = tmp_path / "my-sensors.yaml"
    broken.write_text(re.sub(r"(magnetometer:\n  rate_hz:) 10.0", r"\1 7.0", text))
    assert main(["fly", str(EXAMPLES / "hover.yaml"), "--estimator", "ekf", "--sensors", str(broken)]) == 2
    err = capsys.readouterr().err
    rule = "imu.rate_hz / magnetometer.rate_hz must be a whole number"
    assert f"my-sensors.yaml: magnetometer.rate_hz: {rule}" in err and err.count("\n") == 1


def test_a_campaign_run_on_the_estimate_reports_the_estimation_quantities():
    digest = hashlib.sha256(SHORT_MISSION.encode()).hexdigest()
    scenario = Scenario("short", load_mission(short_path()), digest)
    # The ends of short_plan(), so the campaign's flight is short_flight(0) (same plan, wind, seeds).
    on_x_hat = RunSpec(scenario, "sr", 0, EndTangents.EXTRAPOLATE, estimator="ekf")
    code = code_fingerprint()
    on_x = RunSpec(scenario, "sr", 0, EndTangents.EXTRAPOLATE)
    assert run_fingerprint(on_x_hat, code) != run_fingerprint(on_x, code)
    record = run_one(on_x_hat)
    log = short_flight(0).log
    estimated = estimate_metrics(log)
    assert record.metrics["completed"] == 1.0
    assert record.metrics["est_pos_rms"] == estimated.position_rms_m
    assert record.metrics["Ehat_psi"] == estimated.E_hat["psi"]
    assert record.metrics["E_x"] == flight_metrics(log).E["x"]
    rows = metrics_csv_text([on_x_hat.key], {on_x_hat.key: record}).splitlines()[1:]
    assert [row.split(",")[4] for row in rows] == list(QUANTITIES + ESTIMATE_QUANTITIES)


OUTAGE = SensorOutage("gps", 12.0, 6.0)


def test_a_gps_outage_takes_the_fixes_of_its_window_from_the_filter_only():
    """The flight is the plain one bit for bit up to the outage; in it the filter predicts without
    fixes, so the estimate and then the flown state part from the plain flight's."""
    plain = short_flight()
    out = fly(short_plan(), SimSettings(estimator=EKF, faults=Faults(outages=(OUTAGE,))))
    first = round(OUTAGE.start_s / 0.02)
    assert np.array_equal(out.log.data[:first], plain.log.data[:first])
    assert np.array_equal(out.log.estimate[:first], plain.log.estimate[:first], equal_nan=True)
    window = slice(first, first + round(OUTAGE.duration_s / 0.02))
    assert not np.array_equal(out.log.estimate[window], plain.log.estimate[window])
    assert out.log.meta["faults"]["outages"] == [{"sensor": "gps", "start_s": 12.0, "duration_s": 6.0}]


def test_on_the_true_state_a_gps_outage_leaves_the_flight_as_it_was():
    out = fly(short_plan(), SimSettings(faults=Faults(outages=(OUTAGE,))))
    assert np.array_equal(out.log.data, short_flight(estimator="none").log.data)


def test_an_outage_before_the_readings_at_rest_are_taken_is_refused():
    early = Faults(outages=(SensorOutage("mag", 1.0, 5.0),))
    with pytest.raises(SimEstimatorError, match="a mag outage at 1 s starts before the readings at rest"):
        fly(short_plan(), SimSettings(estimator=EKF, faults=early))

