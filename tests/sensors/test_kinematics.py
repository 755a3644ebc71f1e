"""Rotations and specific force against scipy and hand values."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from smoothflight.sensors.kinematics import (
    euler_from_rotation,
    gravity_body,
    increments,
    rotation_from_euler,
    rotation_vector,
    specific_force_from_body_motion,
)
from smoothflight.sensors.trajectories import at_rest, climbing_circle, level_turn

angles = st.tuples(
    st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1)
)


@given(angles)
def test_rotation_matches_scipy_zyx(euler):
    phi, theta, psi = euler
    expected = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    np.testing.assert_allclose(rotation_from_euler(phi, theta, psi), expected, atol=1e-12)


@given(angles)
def test_euler_round_trip(euler):
    back = euler_from_rotation(rotation_from_euler(*euler))
    np.testing.assert_allclose(rotation_from_euler(*back), rotation_from_euler(*euler), atol=1e-9)


@given(angles)
def test_gravity_body_is_world_gravity_rotated(euler):
    expected = rotation_from_euler(*euler).T @ np.array([0.0, 0.0, 9.81])
    np.testing.assert_allclose(gravity_body(np.array(euler), 9.81), expected, atol=1e-12)


def test_accelerometer_at_rest_feels_the_ground_push_up():
    force = specific_force_from_body_motion(np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), 9.81)
    np.testing.assert_allclose(force, [0.0, 0.0, -9.81])


def test_free_fall_reads_zero():
    euler = np.array([0.3, -0.2, 1.0])
    falling = gravity_body(euler, 9.81)
    force = specific_force_from_body_motion(np.zeros(3), falling, np.zeros(3), euler, 9.81)
    np.testing.assert_allclose(force, np.zeros(3), atol=1e-12)


def test_steady_turn_centripetal_term():
    # level, flying 10 m/s forward, yawing at 0.5 rad/s: inertial acceleration 5 m/s² to the right
    force = specific_force_from_body_motion(
        np.array([10.0, 0.0, 0.0]), np.zeros(3), np.array([0.0, 0.0, 0.5]), np.zeros(3), 9.81
    )
    np.testing.assert_allclose(force, [0.0, 5.0, -9.81])
    assert math.isclose(force[1], 10.0 * 0.5)


@given(st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(-2.0, 2.0)))
def test_rotation_vector_matches_scipy(vector):
    rotation = Rotation.from_rotvec(vector)
    np.testing.assert_allclose(rotation_vector(rotation.as_matrix()), rotation.as_rotvec(), atol=1e-9)


def test_increments_at_rest_are_no_rotation_and_the_ground_reaction():
    rest = at_rest((1.0, 2.0, -0.2), heading_rad=0.7)
    delta_angle, delta_velocity = increments(rest.at(0.0), rest.at(0.02), 0.02)
    np.testing.assert_array_equal(delta_angle, np.zeros(3))
    np.testing.assert_allclose(delta_velocity, [0.0, 0.0, -9.81 * 0.02], atol=1e-15)


def test_increments_on_a_helix_are_the_closed_form_integrals():
    """On a helix the body turns at the constant body rate ω_b = Ω (R_y R_x)ᵀ e_z and feels a
    constant body specific force f, so Δθ = ω_b dt and Δv = (R_y R_x)ᵀ (∫₀^dt R_z(Ω t) dt) (R_y R_x) f,
    ∫ R_z = [[sin Ωdt, cos Ωdt − 1, 0], [1 − cos Ωdt, sin Ωdt, 0], [0, 0, Ω dt]] / Ω."""
    dt = 0.05
    for helix in (level_turn(5.0, 0.25, 10.0), climbing_circle(4.0, 2.5, 1.0, 5.0, -0.1)):
        start, end = helix.at(3.0), helix.at(3.0 + dt)
        delta_angle, delta_velocity = increments(start, end, dt)
        np.testing.assert_allclose(delta_angle, start.body_rate_rad_s * dt, atol=1e-13)
        omega = helix.turn_rate_rad_s
        c, s = math.cos(omega * dt), math.sin(omega * dt)
        turn = np.array([[s, c - 1.0, 0.0], [1.0 - c, s, 0.0], [0.0, 0.0, omega * dt]]) / omega
        tilt = rotation_from_euler(helix.roll_rad, helix.pitch_rad, 0.0)
        expected = tilt.T @ turn @ tilt @ start.specific_force_body_m_s2
        np.testing.assert_allclose(delta_velocity, expected, atol=1e-12)
        # the held sample f dt misses the rotation of f within the interval (sculling)
        assert np.linalg.norm(delta_velocity - dt * start.specific_force_body_m_s2) > 1e-4 * omega
