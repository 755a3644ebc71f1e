"""Forces and moments of the full derivative: hover figures of S1, the ⚠ decisions' physical
consequences, closed forms for free fall and torque-free rotation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.plant import outputs as out
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.dynamics import derivatives_warm, evaluate
from smoothflight.plant.integrate import simulate, step

STILL = np.zeros(3)


def test_hover_induced_velocity(params, hover):
    _, aux = evaluate(hover.state, hover.controls, STILL, params)
    thrust = aux[out.THRUST_N]
    # Momentum theory with the wake coefficient: V_i = √(T/(2 η_w ρ π R²)), exact for the model.
    momentum = math.sqrt(thrust / (2 * 0.9 * 1.225 * math.pi * 0.775**2))
    assert aux[out.V_IMR_MPS] == pytest.approx(momentum, rel=1e-9)
    # S1 Eq. 15.2 prints 4.2 m/s, the ideal (η_w = 1) value; η_w = 0.9 raises it by 1/√0.9 = 5.4 %
    # (S1's fuselage section says ≈ 4.5): 6 % tolerance.
    assert aux[out.V_IMR_MPS] == pytest.approx(4.2, rel=0.06)


def test_hover_main_rotor_torque_and_collective(hover):
    # S1 §15.4.2: Q_mr ≈ 6.3 N·m; a derivation from S1's equations spans 6.28–6.47 over ρ and the
    # Z_fus sign, so 5 % covers the published rounding and that spread.
    assert hover.torque_nm == pytest.approx(6.3, rel=0.05)
    # Derived from S1's equations: hover θ0 = 0.098–0.100 rad: 3 % tolerance.
    assert hover.collective_rad == pytest.approx(0.1, rel=0.03)
    # Shaft power ≈ 1.05–1.08 kW (P = Q_mr Ω with the hover torque ≈ 6.3 N·m of S1).
    assert hover.power_w == pytest.approx(1065, rel=0.03)


def test_fuselage_download_acts_downwards_in_hover(params, hover):
    _, aux = evaluate(hover.state, hover.controls, STILL, params)
    # Decision (docs/plant.md, Z_fus downwash sign): in the wake the fuselage sees V_imr from above: +z force
    # ½ρ S_z V_imr² (here u_a = v_a = w_a = 0).
    assert aux[out.Z_FUS_N] > 0.0
    assert aux[out.Z_FUS_N] == pytest.approx(0.5 * 1.225 * 0.15 * aux[out.V_IMR_MPS] ** 2, rel=1e-12)


def test_horizontal_stabilizer_damps_pitch_rate(params, cruise):
    # Decision (docs/plant.md, stabilizer sign): a nose-up rate must give a nose-down stabilizer moment.
    moments = []
    for q in (-0.2, 0.0, 0.2):
        x = cruise.state.copy()
        x[st.Q] = q
        moments.append(evaluate(x, cruise.controls, STILL, params)[1][out.M_HT_NM])
    assert moments[2] < moments[1] < moments[0]


def test_stabilizer_adds_pitch_damping_to_the_airframe(xcell, cruise):
    # ∂q̇/∂q with and without the stabilizer: the difference is its damping, and it is negative.
    def dq_dq(p):
        arr = prm.to_array(p)
        h = 1e-5
        plus, minus = cruise.state.copy(), cruise.state.copy()
        plus[st.Q] += h
        minus[st.Q] -= h
        return (evaluate(plus, cruise.controls, STILL, arr)[0][st.Q]
                - evaluate(minus, cruise.controls, STILL, arr)[0][st.Q]) / (2 * h)

    assert dq_dq(xcell) < dq_dq(xcell.replace(ht_area_m2=0.0))


def test_side_wind_on_the_ground_tilts_the_disc_away_from_the_wind(params):
    # On the skids (airframe held), rotor at speed with a low positive collective (thrust well
    # below weight), a 5 m/s wind from the right (blowing west): the disc must settle tilted
    # left (b1 < 0), away from the wind.
    x = st.ground_state(params, omega_rad_s=167.0)
    c = st.controls(col=0.3, omega_c_rad_s=167.0)
    # Governor integrator at the torque balance, so that Ω stays at 167 rad/s during the run.
    _, aux = evaluate(x, c, np.array([0.0, -5.0, 0.0]), params)
    load_nm = aux[out.TORQUE_MR_NM] + params[prm.N_TR] * aux[out.TORQUE_TR_NM]
    x[st.OMEGA_I] = load_nm * 167.0 / params[prm.P_MAX] / params[prm.KI]
    wind_from_right = np.array([0.0, -5.0, 0.0])
    trajectory = simulate(x, c, wind_from_right, 0.005, 400, params)
    final = trajectory[-1]
    assert final[st.Z] == x[st.Z]  # still on the ground
    _, aux = evaluate(final, c, wind_from_right, params)
    # Steady value of the chosen form: b1 = −2K_μ(4θ0/3 − λ0)·v_a/ΩR with v_a = +5 m/s.
    tip_speed = final[st.OMEGA] * 0.775
    expected = -2 * 0.2 * (4 / 3 * aux[out.COLLECTIVE_RAD] - aux[out.LAMBDA0]) * 5.0 / tip_speed
    assert expected < 0.0
    assert final[st.B1] == pytest.approx(expected, rel=1e-3)
    # and a wind from ahead tilts it back (a1 > 0) by the same amount.
    final = simulate(x, c, np.array([-5.0, 0.0, 0.0]), 0.005, 400, params)[-1]
    assert final[st.A1] == pytest.approx(-expected, rel=1e-3)


def test_tail_rotor_pushes_left_and_balances_engine_torque_in_hover(params, hover):
    _, aux = evaluate(hover.state, hover.controls, STILL, params)
    assert aux[out.Y_TR_N] < 0.0
    # ṙ = 0: −Q_e − (Y_tr + Y_vf) l_tr = 0.
    assert -(aux[out.Y_TR_N] + aux[out.Y_VF_N]) * 0.91 == pytest.approx(aux[out.ENGINE_TORQUE_NM], rel=1e-9)


def test_wake_factor_off_in_hover_and_full_at_cruise(params, hover, cruise):
    # Hover: u_a = 0 → the tail is clear of the wake. 10 m/s: u/(V_imr − w) ≈ 3.5 > g_f = 1.71.
    assert evaluate(hover.state, hover.controls, STILL, params)[1][out.K_LAMBDA] == 0.0
    assert evaluate(cruise.state, cruise.controls, STILL, params)[1][out.K_LAMBDA] == 1.5


def test_controls_saturate_at_unit_range(params, hover):
    beyond = hover.controls.copy()
    at_limit = hover.controls.copy()
    beyond[[st.COL, st.LON, st.LAT, st.PED]] = [3.0, -7.0, 1.5, -2.0]
    at_limit[[st.COL, st.LON, st.LAT, st.PED]] = [1.0, -1.0, 1.0, -1.0]
    xa, aa = evaluate(hover.state, beyond, STILL, params)
    xb, _ab = evaluate(hover.state, at_limit, STILL, params)
    np.testing.assert_array_equal(xa, xb)
    assert aa[out.COLLECTIVE_RAD] == pytest.approx(0.183)
    assert aa[out.TAIL_PITCH_RAD] == pytest.approx(0.1 - 0.38)


def test_direct_throttle_maps_minus_one_to_idle_and_one_to_full(params, hover):
    c = hover.controls.copy()
    c[st.GOVERNOR] = 0.0
    for d_t, fraction in ((-1.0, 0.0), (0.0, 0.5), (1.0, 1.0), (2.0, 1.0)):
        c[st.THR] = d_t
        _, aux = evaluate(hover.state, c, STILL, params)
        assert aux[out.THROTTLE] == fraction
        assert aux[out.ENGINE_TORQUE_NM] == pytest.approx(2000.0 * fraction / 167.0)


def _vacuum(xcell, **changes):
    return prm.to_array(xcell.replace(air_density_kg_m3=0.0, **changes))


def test_free_fall_in_vacuum_with_the_rotor_stopped(xcell):
    params = _vacuum(xcell)
    x = st.ground_state(params)
    x[st.Z] = -500.0
    trajectory = simulate(x, st.controls(), STILL, 0.01, 300, params)
    t = np.arange(301) * 0.01
    # RK4 integrates the quadratic z(t) exactly: z = z0 + g t²/2, w = g t.
    np.testing.assert_allclose(trajectory[:, st.W], 9.81 * t, rtol=0, atol=1e-11)
    np.testing.assert_allclose(trajectory[:, st.Z], -500.0 + 0.5 * 9.81 * t**2, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(trajectory[:, [st.U, st.V, st.P, st.Q, st.R, st.PHI, st.THETA]], 0.0)


def test_free_fall_with_fuselage_drag_reaches_the_closed_form_terminal_speed(xcell):
    # Rotor stopped, bare fuselage (no stabilizer): m ẇ = m g − ½ρ S_z w², so
    # w(t) = v_t tanh(g t / v_t), v_t = √(2 m g/(ρ S_z)).
    params = prm.to_array(xcell.replace(ht_area_m2=0.0))
    x = st.ground_state(params)
    x[st.Z] = -2000.0
    trajectory = simulate(x, st.controls(), STILL, 0.01, 1000, params)
    t = np.arange(1001) * 0.01
    v_t = math.sqrt(2 * 8.2 * 9.81 / (1.225 * 0.15))
    np.testing.assert_allclose(trajectory[:, st.W], v_t * np.tanh(9.81 * t / v_t), rtol=0, atol=1e-8)


def test_torque_free_rotation_conserves_energy_and_world_angular_momentum(xcell):
    params = _vacuum(xcell)
    x = st.ground_state(params)
    x[st.Z] = -1e6
    x[st.P], x[st.Q], x[st.R] = 0.5, -0.2, 0.6
    trajectory = simulate(x, st.controls(), STILL, 0.005, 600, params)
    assert np.abs(trajectory[:, st.THETA]).max() < math.radians(60)  # clear of the Euler singularity
    inertia = np.array([0.18, 0.34, 0.28])

    def world_momentum(row):
        phi, theta, psi = row[st.PHI], row[st.THETA], row[st.PSI]
        cf, sf, ct, stt = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        body_to_ned = np.array([
            [ct * cp, sf * stt * cp - cf * sp, cf * stt * cp + sf * sp],
            [ct * sp, sf * stt * sp + cf * cp, cf * stt * sp - sf * cp],
            [-stt, sf * ct, cf * ct],
        ])
        return body_to_ned @ (inertia * row[[st.P, st.Q, st.R]])

    energy = 0.5 * (inertia * trajectory[:, [st.P, st.Q, st.R]] ** 2).sum(axis=1)
    np.testing.assert_allclose(energy, energy[0], rtol=1e-9)
    h0 = world_momentum(trajectory[0])
    for row in trajectory[::100]:
        np.testing.assert_allclose(world_momentum(row), h0, rtol=0, atol=1e-8)
    assert np.ptp(trajectory[:, st.P]) > 0.03  # the rates really did change (not a trivial spin)


def test_pure_spin_about_a_principal_axis(xcell):
    params = _vacuum(xcell)
    x = st.ground_state(params)
    x[st.Z] = -1e6
    x[st.R] = 0.7
    trajectory = simulate(x, st.controls(), STILL, 0.01, 500, params)
    np.testing.assert_allclose(trajectory[:, st.PSI], 0.7 * np.arange(501) * 0.01, rtol=0, atol=1e-12)


def test_engine_torque_reaction_conserves_yaw_angular_momentum(xcell):
    # Decision (docs/plant.md, ṙ in Ω̇: Ω̇ = −ṙ + …): in vacuum the engine torque is internal, so
    # I_zz r + I_rot (r + Ω) stays constant while the engine spins the rotor up and the
    # fuselage the other way.
    params = _vacuum(xcell)
    x = st.ground_state(params, omega_rad_s=100.0)
    x[st.Z] = -1e6
    c = st.controls(throttle=0.0)  # half throttle: 1 kW into the rotor
    trajectory = simulate(x, c, STILL, 0.01, 200, params)
    momentum = 0.28 * trajectory[:, st.R] + 0.142 * (trajectory[:, st.R] + trajectory[:, st.OMEGA])
    assert trajectory[-1, st.OMEGA] > 110.0 and trajectory[-1, st.R] < -1.0
    np.testing.assert_allclose(momentum, momentum[0], rtol=0, atol=1e-9)


def test_fuel_burn_reduces_mass_at_the_specific_consumption_rate(xcell, hover):
    params = prm.to_array(xcell.replace(fuel_burn=1.0))
    xdot, aux = evaluate(hover.state, hover.controls, STILL, params)
    power = aux[out.ENGINE_TORQUE_NM] * hover.state[st.OMEGA]
    assert xdot[st.FUEL] == pytest.approx(-5e-7 * power, rel=1e-12)
    off_xdot, _ = evaluate(hover.state, hover.controls, STILL, prm.to_array(xcell))
    assert off_xdot[st.FUEL] == 0.0


def test_mass_and_inertia_interpolate_linearly_with_fuel(xcell, params, hover):
    x = hover.state.copy()
    x[st.FUEL] = 0.5 * xcell.fuel_capacity_kg
    x[st.P], x[st.Q], x[st.R] = 0.0, 0.0, 0.0
    _, aux = evaluate(x, hover.controls, STILL, params)
    assert aux[out.MASS_KG] == pytest.approx(xcell.mass_full_kg - 0.5 * xcell.fuel_capacity_kg)
    # At half a tank the pitch inertia is the mean of full and empty: check through q̇ = M/I_yy.
    x_full = hover.state.copy()
    x_full[st.A1] = 0.01
    x_half = x_full.copy()
    x_half[st.FUEL] = 0.5 * xcell.fuel_capacity_kg
    m_full = evaluate(x_full, hover.controls, STILL, params)[0][st.Q] * xcell.inertia_yy_full_kg_m2
    i_half = 0.5 * (xcell.inertia_yy_full_kg_m2 + xcell.inertia_yy_empty_kg_m2)
    q_dot_half = evaluate(x_half, hover.controls, STILL, params)[0][st.Q]
    assert q_dot_half == pytest.approx(m_full / i_half, rel=1e-6)


def test_step_is_deterministic_bit_for_bit(params, cruise):
    wind = np.array([1.0, -0.5, 0.2])
    a = step(cruise.state, cruise.controls, wind, 0.02, 4, params)[0]
    b = step(cruise.state, cruise.controls, wind, 0.02, 4, params)[0]
    assert a.tobytes() == b.tobytes()


def test_warm_started_derivative_matches_the_cold_one_and_returns_its_inflows(params, hover, cruise):
    # Start the cruise point's inflow loops from the hover solutions, far off:
    # λ0 0.034 vs 0.015, λ0_tr 0.089 vs 0.058.
    xdot_cold, aux_cold = evaluate(cruise.state, cruise.controls, STILL, params)
    _xdot_h, aux_h = evaluate(hover.state, hover.controls, STILL, params)
    tail_speed = hover.state[st.OMEGA] * params[prm.N_TR] * params[prm.R_TR]
    xdot, aux = np.empty(st.N_STATE), np.empty(out.N_OUTPUTS)
    lam, lam_tr = derivatives_warm(
        cruise.state, cruise.controls, STILL, params, False, aux_h[out.LAMBDA0],
        aux_h[out.V_ITR_MPS] / tail_speed, xdot, aux,
    )
    np.testing.assert_allclose(xdot, xdot_cold, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(aux, aux_cold, rtol=1e-10, atol=1e-12)
    assert lam == aux[out.LAMBDA0]
    cruise_tail_speed = cruise.state[st.OMEGA] * params[prm.N_TR] * params[prm.R_TR]
    assert lam_tr * cruise_tail_speed == pytest.approx(aux[out.V_ITR_MPS], rel=1e-14)


def test_simulate_is_deterministic_and_each_step_depends_only_on_its_arguments(params, cruise):
    # The inflow warm starts chain only inside one call: a step from a state gives the same bits
    # whatever was computed before it.
    wind = np.array([1.0, -0.5, 0.2])
    a = simulate(cruise.state, cruise.controls, wind, 0.005, 400, params)
    b = simulate(cruise.state, cruise.controls, wind, 0.005, 400, params)
    assert a.tobytes() == b.tobytes()
    first = step(a[200], cruise.controls, wind, 0.02, 4, params)[0]
    step(a[0], cruise.controls, -wind, 0.02, 4, params)
    again = step(a[200], cruise.controls, wind, 0.02, 4, params)[0]
    assert first.tobytes() == again.tobytes()
