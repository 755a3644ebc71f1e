"""Main-rotor inflow, torque and flapping (S1 §15.4.1) against closed forms and finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from smoothflight.plant import state as st
from smoothflight.plant.dynamics import evaluate
from smoothflight.plant.rotor import flapping_derivatives, inflow_sensitivities
from tests.plant.rotor_mu import blade_thrust_coefficient, inflow, multiple_roots_possible, torque_coefficient

A_SIGMA = 5.5 * 2 * 0.058 / (math.pi * 0.775)
ETA = 0.9


def _inflow(theta0, mu, mu_z, ct_max=0.0055, tol=1e-9):
    return inflow(theta0, mu, mu_z, A_SIGMA, ct_max, ETA, 0.6, 1e-4, tol, 40)


def test_hover_inflow_is_the_root_of_the_momentum_blade_element_quadratic():
    # μ = μ_z = 0: 2η λ² = (aσ/2)(θ/3 − λ/2) → λ = (−aσ/4 + √((aσ/4)² + 8η aσ θ/6))/(4η).
    theta0 = 0.1
    k = A_SIGMA / 4
    expected = (-k + math.sqrt(k * k + 8 * ETA * A_SIGMA * theta0 / 6)) / (4 * ETA)
    lam, ct = _inflow(theta0, 0.0, 0.0)
    assert lam == pytest.approx(expected, rel=1e-12)
    assert ct == pytest.approx(2 * ETA * expected**2, rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(
    theta0=hs.floats(-0.183, 0.183),
    mu=hs.floats(0.0, 0.2),
    mu_z=hs.floats(-0.1, 0.1),
)
def test_inflow_satisfies_its_equation_across_the_envelope(theta0, mu, mu_z):
    lam, ct = _inflow(theta0, mu, mu_z)
    ideal = blade_thrust_coefficient(theta0, mu, mu_z, lam, A_SIGMA)
    assert ct == pytest.approx(min(max(ideal, -0.0055), 0.0055), abs=1e-15)
    big_lambda = max(mu * mu + (lam - mu_z) ** 2, 1e-4)
    # Newton's quadratic convergence leaves far less than the 1e-9 last step, also on the
    # floored vortex-ring corner, where the safeguard bisects across the kink.
    assert abs(lam - ct / (2 * ETA * math.sqrt(big_lambda))) < 1e-12


def test_inflow_in_the_vortex_ring_corner_finds_the_floored_root():
    # Descending at ≈ 2 × the induced velocity with little collective: plain Newton wanders
    # between 0.045 and 0.065 here; the safeguarded loop lands on the sign change of g.
    lam, ct = _inflow(0.015625, 0.0, 0.0703125)
    g = lam - ct / (2 * ETA * math.sqrt(max((lam - 0.0703125) ** 2, 1e-4)))
    assert abs(g) < 1e-12
    assert 0.06 < lam < 0.065


def _g(lam, theta0, mu, mu_z):
    """The inflow equation's residual λ − C_T/(2η√Λ), C_T clipped, Λ floored (written out here)."""
    ct = min(max(0.5 * A_SIGMA * (theta0 * (1 / 3 + 0.5 * mu * mu) + 0.5 * (mu_z - lam)), -0.0055), 0.0055)
    return lam - ct / (2 * ETA * math.sqrt(max(mu * mu + (lam - mu_z) ** 2, 1e-4)))


@settings(max_examples=400, deadline=None)
@given(
    theta0=hs.floats(-0.183, 0.183),
    mu=hs.floats(0.0, 0.2),
    mu_z=hs.floats(-0.1, 0.1),
    start=hs.floats(-0.3, 0.3),
)
def test_a_warm_start_anywhere_in_the_bracket_ends_on_the_cold_start_root(theta0, mu, mu_z, start):
    # Outside the three-root region the root is unique, so any start must reach it; inside,
    # the warm start is ignored. Either way the RK4 warm start cannot switch roots.
    cold, ct_cold = _inflow(theta0, mu, mu_z)
    warm, ct_warm = inflow(theta0, mu, mu_z, A_SIGMA, 0.0055, ETA, 0.6, 1e-4, 1e-9, 40, start)
    assert abs(_g(warm, theta0, mu, mu_z)) < 1e-12
    assert warm == pytest.approx(cold, abs=1e-12)
    assert ct_warm == pytest.approx(ct_cold, abs=1e-14)


def test_in_the_three_root_corner_a_warm_start_on_another_root_keeps_the_cold_root():
    # Slow vertical descent into the wake with little collective: a scan of the residual's sign
    # changes finds three roots; a start sitting on the upper one must not be followed there.
    theta0, mu, mu_z = 0.0166, 0.0, 0.08
    grid = np.linspace(-0.3, 0.3, 60001)
    g = np.array([_g(lam, theta0, mu, mu_z) for lam in grid])
    roots = grid[np.flatnonzero(np.sign(g[1:]) != np.sign(g[:-1]))]
    assert len(roots) == 3
    assert multiple_roots_possible(theta0, mu, mu_z, A_SIGMA)
    cold, _ = _inflow(theta0, mu, mu_z)
    assert np.min(np.abs(roots - cold)) < 2e-5
    for start in roots:
        if abs(start - cold) > 1e-3:
            warm, _ = inflow(theta0, mu, mu_z, A_SIGMA, 0.0055, ETA, 0.6, 1e-4, 1e-9, 40, start)
            assert warm == cold


def test_thrust_coefficient_saturates_at_ct_max():
    # Full collective while the rotor moves down into its own wake (μ_z > 0, fast descent) and
    # full negative collective moving up: both beyond the stall limit.
    _, ct_up = _inflow(0.183, 0.1, 0.1)
    _, ct_down = _inflow(-0.183, 0.1, -0.1)
    assert ct_up == pytest.approx(0.0055, abs=1e-15)
    assert ct_down == pytest.approx(-0.0055, abs=1e-15)


@pytest.mark.parametrize(("theta0", "mu", "mu_z"), [(0.1, 0.0, 0.0), (0.25, 0.05, 0.0), (0.09, 0.11, -0.02)])
def test_inflow_sensitivities_agree_with_finite_differences(theta0, mu, mu_z):
    a_sigma = 5.0 * 0.142  # a tail-rotor-like rotor, far from the stall limit
    lam, _ct = inflow(theta0, mu, mu_z, a_sigma, 0.05, ETA, 0.6, 1e-4, 1e-13, 40)
    dct_theta, dct_mu_z = inflow_sensitivities(mu, mu_z, lam, a_sigma, ETA)
    h = 1e-6

    def ct_at(t, z):
        return inflow(t, mu, z, a_sigma, 0.05, ETA, 0.6, 1e-4, 1e-14, 40)[1]

    assert dct_theta == pytest.approx((ct_at(theta0 + h, mu_z) - ct_at(theta0 - h, mu_z)) / (2 * h), rel=1e-6)
    assert dct_mu_z == pytest.approx((ct_at(theta0, mu_z + h) - ct_at(theta0, mu_z - h)) / (2 * h), rel=1e-6)


def test_hover_sensitivity_is_padfields_form_with_the_wake_coefficient():
    a_sigma = 5.0 * 0.142
    lam, _ct = inflow(0.25, 0.0, 0.0, a_sigma, 0.05, ETA, 0.6, 1e-4, 1e-13, 40)
    dct_theta, dct_mu_z = inflow_sensitivities(0.0, 0.0, lam, a_sigma, ETA)
    assert dct_theta == pytest.approx(8 / 3 * a_sigma * ETA * lam / (16 * ETA * lam + a_sigma), rel=1e-12)
    assert dct_mu_z == pytest.approx(2 * a_sigma * ETA * lam / (16 * ETA * lam + a_sigma), rel=1e-12)


def test_torque_coefficient_is_induced_plus_profile():
    # C_Q = C_T(λ0 − μ_z) + C_D0 σ/8 (1 + 7μ²/3), term by term.
    assert torque_coefficient(0.002, 0.03, 0.1, 0.01, 0.024 * 0.0476) == pytest.approx(
        0.002 * 0.02 + 0.024 * 0.0476 / 8 * (1 + 7 * 0.01 / 3), rel=1e-14
    )


def _steady_flap(u_a, v_a, w_a=0.0, d_lon=0.0, d_lat=0.0, theta0=0.1, lam=0.034):
    """Steady a1, b1 (p = q = 0): the flapping derivative is linear in (a1, b1), so solve it."""
    args = (0.0, 0.0, u_a, v_a, w_a, 129.4, theta0, lam, 0.12, 4.2, 4.2, 0.2, A_SIGMA, d_lon, d_lat)
    a0, b0 = flapping_derivatives(0.0, 0.0, *args)
    a1, _ = flapping_derivatives(1.0, 0.0, *args)
    _, b1 = flapping_derivatives(0.0, 1.0, *args)
    return -a0 / (a1 - a0), -b0 / (b1 - b0)


def test_side_speed_tilts_the_disc_away_from_the_oncoming_air():
    # Decision (docs/plant.md, lateral dihedral sign): moving right (v_a > 0, air from the right)
    # flaps the disc left.
    _, b1 = _steady_flap(0.0, 5.0)
    assert b1 < 0.0
    # and by the same amount as forward speed tilts it back: −2K_μ(4θ0/3 − λ0) v_a/ΩR.
    assert b1 == pytest.approx(-2 * 0.2 * (4 / 3 * 0.1 - 0.034) * 5.0 / 129.4, rel=1e-12)
    a1, _ = _steady_flap(5.0, 0.0)
    assert a1 == pytest.approx(-b1, rel=1e-12)


def test_cyclic_steady_gains():
    a1, b1 = _steady_flap(0.0, 0.0, d_lon=0.01, d_lat=-0.02)
    assert a1 == pytest.approx(4.2 * 0.01, rel=1e-12)
    assert b1 == pytest.approx(-4.2 * 0.02, rel=1e-12)


def test_flapping_time_constant_measured_from_the_model(params, hover):
    """ȧ₁ = −q − a₁/τ_e + …, so a flapping perturbation decays at ∂ȧ₁/∂a₁ = ∂ḃ₁/∂b₁ = −1/τ_e:
    τ_e = 16/(γ_fb Ω) = 0.120 s with γ_fb = 0.8 at 167 rad/s (S1 §15.4.1.3)."""
    step_rad = 1e-4
    base, _ = evaluate(hover.state, hover.controls, np.zeros(3), params)
    for index in (st.A1, st.B1):
        x = hover.state.copy()
        x[index] += step_rad
        perturbed, _ = evaluate(x, hover.controls, np.zeros(3), params)
        tau_e = -step_rad / (perturbed[index] - base[index])
        assert tau_e == pytest.approx(16.0 / (0.8 * 167.0), rel=1e-3)
