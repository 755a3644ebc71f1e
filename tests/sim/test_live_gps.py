"""The live vehicle's GPS fix against the fixes the sensor suite gives the EKF, and its timing."""

from __future__ import annotations

import math

import pytest

import smoothflight.sim.estimator as estimator_module
from smoothflight.example_missions import example
from smoothflight.formats import load_mission
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.sensors import load_sensor_params
from smoothflight.sim.estimator import EstimatorKind, EstimatorSettings
from smoothflight.sim.faults import Faults, SensorOutage, StateBias
from smoothflight.sim.live import LiveVehicle
from smoothflight.sim.live_gps import SATELLITES
from smoothflight.sim.loop import SimSettings

CG_HEIGHT_M = prm.load_params().cg_height_m
GPS = load_sensor_params().gps


def flown(settings: SimSettings, ticks: int, monkeypatch) -> list:
    """(boot time, the vehicle's GPS reading, the fix the EKF was given at that tick or None) per
    tick of a hover flight armed at boot tick 10: the readings the filter's ``step`` is called with."""
    delivered: dict = {}
    real_step = estimator_module.step

    def recording(config, estimate, readings):
        delivered[readings.tick] = readings.gps
        return real_step(config, estimate, readings)

    monkeypatch.setattr(estimator_module, "step", recording)
    vehicle = LiveVehicle(settings, load_mission(example("hover")))
    for _ in range(10):
        vehicle.step()
    vehicle.start_mission()
    out = []
    for k in range(ticks):
        vehicle.step()
        out.append((vehicle.time_s, vehicle.gps_reading, delivered.get(k)))
    return out


def test_the_fix_is_the_one_the_ekf_is_given_bit_for_bit(monkeypatch):
    rows = flown(SimSettings(estimator=EstimatorSettings(EstimatorKind.EKF)), 600, monkeypatch)
    compared = 0
    for now, reading, fix in rows:
        assert reading.fix and reading.satellites == SATELLITES
        assert now - GPS.latency_s - 1.0 / GPS.rate_hz < reading.valid_s + 1e-9
        assert reading.valid_s <= now - GPS.latency_s + 1e-9
        if fix is not None:
            x, y, z = (float(c) for c in fix.position_ned_m)
            assert reading.position_ned_m == (x, y, z + CG_HEIGHT_M)
            assert reading.velocity_ned_mps == tuple(float(c) for c in fix.velocity_ned_m_s)
            assert reading.valid_s == pytest.approx(0.2 + fix.tick_measured * 0.02)  # armed at 0.2 s
            compared += 1
    # Measured every 10 ticks from the arm, delivered 5 ticks later; the filter steps from Runup on
    # (flight tick 101, after 2 s of Ground): the deliveries at 105, 115, ... 595.
    assert compared == 50


def test_in_an_outage_the_ekf_gets_no_fix_and_the_receiver_reports_none(monkeypatch):
    outage = SensorOutage("gps", 4.0, 2.0)
    settings = SimSettings(estimator=EstimatorSettings(EstimatorKind.EKF), faults=Faults(outages=(outage,)))
    rows = flown(settings, 400, monkeypatch)
    for now, reading, fix in rows:
        flight_s = now - 0.2 - 0.02  # the arm at 0.2 s; ``now`` is a tick after the last one flown
        in_window = 4.0 - 1e-9 <= flight_s < 6.0 - 1e-9
        if in_window:
            assert fix is None
        if fix is not None:
            assert reading.fix
        assert math.isnan(reading.position_ned_m[0]) != reading.fix
    lost = [r for _, r, _ in rows if not r.fix]
    assert len(lost) >= 2.0 / 0.02 - 10  # the window, less the last fix's age at its start


def test_a_bias_on_x_is_in_the_fix_from_its_start_and_clears_the_gps_bit():
    """Two flights on the true state, one with x biased by 3 m from 4 s: each fix less the truth of
    its tick is the same draw of noise in both (same sensor seed and tick), plus 3 m in the biased
    one once the bias has started."""
    def fixes(faults: Faults) -> list:
        vehicle = LiveVehicle(SimSettings(faults=faults), load_mission(example("hover")))
        vehicle.start_mission()
        out = []
        for _ in range(400):
            vehicle.step()
            reading = vehicle.gps_reading
            tick = round(reading.valid_s / 0.02)
            out.append((tick, reading.position_ned_m[0] - vehicle._sim.state_at(tick)[st.X],
                        vehicle.sensors_healthy["gps"]))
        return out

    plain, biased = fixes(Faults()), fixes(Faults(bias=StateBias((("x", 3.0),), 4.0)))
    assert [t for t, _, _ in plain] == [t for t, _, _ in biased]
    for (tick, error, healthy), (_, biased_error, _) in zip(plain, biased, strict=True):
        assert healthy
        shift = 3.0 if tick >= 200 else 0.0
        assert biased_error - error == pytest.approx(shift, abs=1e-9)
    # Entry i is read after tick i was flown; 4 s is tick 200.
    assert [h for _, _, h in biased][198:202] == [True, True, False, False]
