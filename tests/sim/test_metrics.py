"""Eq. 6–7 and the control effort against values worked out by hand on tiny logs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as hs

from smoothflight.sim.metrics import (
    flight_metrics,
    flight_samples,
    ned_velocity,
    ned_velocity_at,
    tracking_errors,
)
from tests.sim.synthetic import synthetic_log


def test_position_errors_use_the_reference_point_below_the_cg_and_skip_ground_ticks():
    # Row 0 is Ground (m0 = 1): its large error must not count. Rows 1-3 fly (Takeoff, Hover, WP_follow).
    # The c.g. is 0.2 m above the skids, so a c.g. at z = -10.2 sits exactly on z_fsm = -10.
    log = synthetic_log([
        {"m0": 1, "x": 5.0, "z": -0.2},
        {"m0": 3, "x": 1.0, "x_fsm": 0.0, "y": -2.0, "z": -10.2, "z_fsm": -10.0},
        {"m0": 4, "x": 0.0, "x_fsm": 0.5, "y": 0.0, "z": -10.0, "z_fsm": -10.0},
        {"m0": 5, "x": 2.0, "x_fsm": 2.0, "y": 1.0, "z": -10.5, "z_fsm": -10.0},
    ])
    metrics = flight_metrics(log)
    assert metrics.samples == 3
    assert metrics.E["x"] == pytest.approx((1.0 + 0.5 + 0.0) / 3, abs=1e-15)
    assert metrics.E["y"] == pytest.approx((2.0 + 0.0 + 1.0) / 3, abs=1e-15)
    assert metrics.E["z"] == pytest.approx((0.0 + 0.2 + 0.3) / 3, abs=1e-15)
    assert metrics.position_error_m == pytest.approx(math.sqrt(0.5**2 + 1.0**2 + (0.5 / 3) ** 2), abs=1e-15)


def test_heading_error_is_wrapped_and_attitude_uses_the_autopilot_references():
    log = synthetic_log([
        {"m0": 4, "psi": math.radians(179.0), "psi_fsm": math.radians(-179.0), "phi": 0.1, "phi_ref": 0.05},
        {"m0": 4, "psi": 4 * math.pi + 0.1, "psi_fsm": 0.0, "theta": -0.2, "theta_ref": 0.1},
    ])
    metrics = flight_metrics(log)
    assert metrics.E["psi"] == pytest.approx((math.radians(2.0) + 0.1) / 2, abs=1e-12)
    assert metrics.E["phi"] == pytest.approx(0.05 / 2, abs=1e-15)
    assert metrics.E["theta"] == pytest.approx(0.3 / 2, abs=1e-15)


def test_body_velocity_is_rotated_to_ned_before_comparing_with_v_fsm():
    # Heading 90° (east), level: body forward u = 2 is NED east 2. Pitched 30° nose up, u = 2 climbs
    # at 2 sin 30° = 1 (v_d = -1) and goes north at 2 cos 30°.
    log = synthetic_log([
        {"m0": 5, "u": 2.0, "psi": math.pi / 2, "vy_fsm": 1.5},
        {"m0": 5, "u": 2.0, "theta": math.radians(30.0), "vx_fsm": 0.0, "vz_fsm": 0.0},
    ])
    errors = tracking_errors(log)
    assert errors["vx"][0] == pytest.approx(0.0, abs=1e-15)
    assert errors["vy"][0] == pytest.approx(0.5, abs=1e-15)
    assert errors["vx"][1] == pytest.approx(math.sqrt(3.0), abs=1e-15)
    assert errors["vz"][1] == pytest.approx(1.0, abs=1e-15)


def test_control_effort_is_the_population_std_and_the_largest_magnitude_over_the_flight():
    log = synthetic_log([
        {"m0": 2, "d_col": 1.0},  # Runup: not part of the flight
        {"m0": 3, "d_col": 0.2, "d_ped": -0.6},
        {"m0": 4, "d_col": 0.4, "d_ped": 0.2},
        {"m0": 9, "d_col": -1.0},  # End: not part of the flight
    ])
    effort = flight_metrics(log).effort
    assert effort["col"] == pytest.approx((0.1, 0.4), abs=1e-15)
    assert effort["ped"] == pytest.approx((0.4, 0.6), abs=1e-15)
    assert effort["lon"] == (0.0, 0.0)


def test_a_log_with_no_flight_samples_has_nan_figures():
    metrics = flight_metrics(synthetic_log([{"m0": 1}, {"m0": 2}]))
    assert metrics.samples == 0
    assert math.isnan(metrics.E["x"]) and math.isnan(metrics.effort["col"][0])


def test_flight_samples_are_takeoff_to_pilot_assist():
    log = synthetic_log([{"m0": m} for m in range(10)])
    assert flight_samples(log).tolist() == [False] * 3 + [True] * 6 + [False]


angles = hs.floats(-3.0, 3.0)


@given(angles, angles, angles, hs.floats(-10, 10), hs.floats(-10, 10), hs.floats(-10, 10))
def test_the_rotation_to_ned_keeps_the_speed(phi, theta, psi, u, v, w):
    v_n, v_e, v_d = ned_velocity(np.array(u), np.array(v), np.array(w), phi, theta, psi)
    assert math.hypot(v_n, v_e, v_d) == pytest.approx(math.hypot(u, v, w), abs=1e-9)


@given(hs.floats(-50, 50), hs.floats(-50, 50), hs.floats(-50, 50))
def test_a_constant_position_offset_is_its_own_mean_error(dx, dy, dz):
    row = {"m0": 5, "x": 3.0 + dx, "x_fsm": 3.0, "y": dy, "z": -10.2 + dz, "z_fsm": -10.0}
    E = flight_metrics(synthetic_log([row] * 7)).E
    assert (E["x"], E["y"], E["z"]) == pytest.approx((abs(dx), abs(dy), abs(dz)), abs=1e-9)


@given(
    hs.lists(hs.floats(-20.0, 20.0), min_size=3, max_size=3),
    hs.lists(hs.floats(-3.2, 3.2), min_size=3, max_size=3),
)
def test_ned_velocity_of_one_state_is_the_array_rotation(body, angles):
    one = ned_velocity_at(*body, *angles)
    arrays = ned_velocity(*(np.array([c]) for c in (*body, *angles)))
    assert one == pytest.approx([float(a[0]) for a in arrays], abs=1e-12)
