"""Trim and linearisation against S1's published figures and derivations from S1's equations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.plant import outputs as out
from smoothflight.plant import state as st
from smoothflight.plant.dynamics import evaluate
from smoothflight.plant.errors import PlantError
from smoothflight.plant.integrate import simulate
from smoothflight.plant.trim import linearise, trim, trim_sweep

# S1 Figs. 15.8–15.9 as digitised in the reference (§2.11): U_e, Y_v^tr (1/s), Y_δr^tr (m/s²/rad).
S1_TAIL_DERIVATIVES = [
    (0.0, -0.042, -5.15), (2.5, -0.046, -4.92), (5.0, -0.0485, -4.80), (7.5, -0.054, -4.73),
    (10.0, -0.060, -4.79), (12.5, -0.066, -4.99), (15.0, -0.072, -5.26), (20.0, -0.080, -5.80),
]


@pytest.fixture(scope="module")
def sweep(params):
    return trim_sweep([row[0] for row in S1_TAIL_DERIVATIVES] + [14.5], params)


def test_trim_residuals_and_ranges(sweep):
    for point in sweep:
        assert point.residual <= 1e-9
        assert np.all(np.abs(point.controls[:4]) <= 1.0)


def test_hover_roll_angle(hover):
    # Derived from S1's equations: φ ≈ +4.5° (tail pushes left, disc tilts right). That figure takes the tail
    # thrust as 7.0 N; here it also balances the tail-rotor torque (n_tr Q_tr ≈ 0.7 N·m), 7.9 N,
    # which adds ≈ 0.6°: 1° tolerance.
    assert math.degrees(hover.phi_rad) == pytest.approx(4.5, abs=1.0)
    assert hover.b1_rad > 0.0
    assert abs(hover.theta_rad) < 1e-3  # no c.g. offset or shaft tilt: level in pitch


def test_pitch_attitude_at_fourteen_and_a_half_metres_per_second(sweep):
    point = next(p for p in sweep if p.speed_mps == 14.5)
    # S1 §15.4.3 fitted S_x = 0.1 to θ ≈ −10° at 14.5 m/s: the thrust vector must lean forward
    # by that much (fuselage drag over weight); 1° tolerance for S1's rounding. The thrust is
    # normal to the disc: it leans by the fuselage pitch plus the forward flapping (a1 < 0 is
    # forward, X_mr = −T a1).
    thrust_inclination = math.degrees(point.theta_rad + point.a1_rad)
    assert thrust_inclination == pytest.approx(-10.0, abs=1.0)
    # The fuselage itself sits ≈ 0.7° less nose-down, because the stabilizer's down-load needs
    # forward flapping (a1 < 0) to balance pitch: 2° tolerance on the attitude.
    assert math.degrees(point.theta_rad) == pytest.approx(-10.0, abs=2.0)
    assert point.a1_rad < 0.0


def test_tail_rotor_derivatives_within_15_percent_of_s1_figures(params, sweep):
    for (speed, y_v, y_dr), point in zip(S1_TAIL_DERIVATIVES, sweep, strict=False):
        assert point.speed_mps == speed
        _, aux = evaluate(point.state, point.controls, np.zeros(3), params)
        assert aux[out.YV_TR_PER_S] == pytest.approx(y_v, rel=0.15), speed
        assert aux[out.YDR_TR_MPS2_PER_RAD] == pytest.approx(y_dr, rel=0.15), speed


def test_sweep_matches_single_trims(params, sweep):
    single = trim(5.0, params)
    from_sweep = next(p for p in sweep if p.speed_mps == 5.0)
    np.testing.assert_allclose(single.state, from_sweep.state, rtol=0, atol=1e-8)


def test_trim_refuses_speeds_outside_the_envelope(params):
    with pytest.raises(PlantError, match=r"speed must be within \[0, 20\]"):
        trim(25.0, params)
    with pytest.raises(PlantError, match="speed must be within"):
        trim(float("nan"), params)


def test_hover_heave_derivatives_match_s1_closed_forms(params, hover):
    lin = linearise(hover, params)
    i_w = lin.index("w")
    # S1 Eqs. 15.9–15.10 at hover, per the reference: Z_w ≈ −0.80 1/s (rotor only; the fuselage
    # download adds a little damping), Z_col ≈ −137…−139 m/s²/rad of blade pitch. 10 % / 5 %.
    assert lin.A[i_w, i_w] == pytest.approx(-0.80, rel=0.10)
    assert lin.B[i_w, st.COL] / 0.183 == pytest.approx(-138.0, rel=0.05)


def test_linearised_pitch_rotor_mode(params, hover):
    # S1 Eq. 15.21: q/δ_lon has the fuselage–rotor mode ω_nq² = (T h_mr + K_β)/I_yy, damping
    # 2ζω = 1/τ_e. The eigenvalues of the (q, a1) block of A are that mode.
    lin = linearise(hover, params)
    block = lin.A[np.ix_([st.Q, st.A1], [st.Q, st.A1])]
    eigenvalues = np.linalg.eigvals(block)
    omega_nq = math.sqrt((hover.thrust_n * 0.235 + 54.0) / 0.34)
    assert np.abs(eigenvalues).max() == pytest.approx(omega_nq, rel=1e-3)
    assert -2 * eigenvalues.real.max() == pytest.approx(1.0 / 0.1198, rel=1e-3)


def test_linearisation_predicts_a_small_step(params, cruise):
    lin = linearise(cruise, params)

    def mismatch(scale):
        dx = np.zeros(st.N_STATE)
        dx[[st.U, st.W, st.Q, st.B1, st.OMEGA]] = scale * np.array([0.1, -0.1, 0.02, 0.01, 1.0])
        du = scale * np.array([0.1, -0.1, 0.05, 0.1, 0.0])
        c = cruise.controls.copy()
        c[:5] += du
        xdot, _ = evaluate(cruise.state + dx, c, np.zeros(3), params)
        change = xdot - lin.xdot_trim
        return np.linalg.norm(lin.A @ dx + lin.B @ du - change), np.linalg.norm(change)

    big, size = mismatch(0.1)
    small, _ = mismatch(0.05)
    assert big < 0.01 * size  # the linear model carries the response
    assert 3.5 < big / small < 4.5  # and what it misses is second order in the step
    np.testing.assert_allclose(lin.xdot_trim[[st.X, st.Y, st.Z]], [10.0, 0.0, 0.0], atol=1e-9)
    assert lin.state_names == st.STATE_NAMES
    assert lin.input_names == ("d_col", "d_lon", "d_lat", "d_ped", "d_t")
    assert np.all(lin.B[:, st.THR] == 0.0)  # the governor owns the throttle


def test_linearisation_without_governor_has_a_throttle_column(params, cruise):
    lin = linearise(cruise, params, governor=False)
    # ∂Q_e/∂δ_t = P_max/(2Ω) acts on the rotor (1/I_rot) and, through −ṙ, on the fuselage's
    # reaction (1/I_zz): Ω̇ = −ṙ + (Q_e − …)/I_rot with I_zz ṙ = −Q_e + ….
    expected = 2000.0 / 2 / 167.0 * (1 / 0.142 + 1 / 0.28)
    assert lin.B[st.OMEGA, st.THR] == pytest.approx(expected, rel=1e-4)
    assert lin.B[st.R, st.THR] == pytest.approx(-2000.0 / 2 / 167.0 / 0.28, rel=1e-4)
    assert np.all(lin.A[st.OMEGA_I] == 0.0)


def test_full_lateral_stick_roll_rate_settles_at_b_delta_over_tau_e(params, hover):
    # At a steady roll rate the disc leads the shaft by nothing (ḃ1 = 0 and no net roll moment,
    # so b1 ≈ 0): p = B δ_lat,max/τ_e = 4.2 · 0.096/0.1198 = 3.37 rad/s (193 °/s), the rate the
    # γ_fb decision sets (S1 Fig. 15.5 shows a 150–160 °/s plateau with an unknown stick input).
    c = hover.controls.copy()
    c[st.LAT] = 1.0
    trajectory = simulate(hover.state, c, np.zeros(3), 0.002, 500, params)
    settled = trajectory[300:, st.P].mean()  # 0.6–1.0 s, after the rotor–fuselage transient
    # 5 %: the fin, tail rotor and gravity still roll the airframe a little.
    assert settled == pytest.approx(4.2 * 0.096 / (16.0 / (0.8 * 167.0)), rel=0.05)
