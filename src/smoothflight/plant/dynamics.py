"""The X-Cell derivative ẋ = f(x, δ, wind) (paper Eq. 1, S1 §15.3–15.4), compiled with numba.

Evaluation order (docs/plant.md, model summary): air-relative speeds, main-rotor inflow and thrust, torque,
flapping, main-rotor forces, wake factor, tail rotor, fin, stabilizer, fuselage, engine and
governor, rotor speed, rigid body, kinematics.

Wind enters in the NED world frame (what the simulator's wind models produce) and is rotated
into body axes here; the paper's input vector lists the same wind in body axes, which is what
the equations below use after the rotation.

Decisions recorded where they act (docs/plant.md collects them):
- V_imr is the running induced velocity λ0·ΩR, not the constant hover value √(mg/2ρπR²): it
  falls in forward flight, vanishes with the rotor stopped, and its hover value (4.4 m/s with
  η_w = 0.9) is S1's "≈ 4.5 m/s" of the fuselage section.
- Below ``rotor_aero_min_speed_rad_s`` the rotors carry no load and the disc relaxes to the
  shaft (a1, b1 → 0 with τ_e of that speed): the normalised equations are singular at Ω = 0.
- Controls saturate at [−1, 1] and map linearly to blade angles (see ``derivatives``).
"""

from __future__ import annotations

import math

import numpy as np

from smoothflight.plant import outputs as out
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.airframe import fin_force, fuselage_forces, stabilizer_force, wake_factor
from smoothflight.plant.compiled import jit, kernel
from smoothflight.plant.engine import direct_throttle, engine_torque, governor, rotor_speed_derivative
from smoothflight.plant.rotor import flapping_derivatives, inflow_mu_sq, torque_coefficient_mu_sq
from smoothflight.plant.tail import tail_rotor, tail_rotor_derivatives

AIRFRAME_HELD = (st.U, st.V, st.W, st.P, st.Q, st.R, st.PHI, st.THETA, st.PSI, st.X, st.Y, st.Z)
"""States frozen while the skids are on the ground."""


@jit
def clip_unit(value):
    """Saturation of a normalised input at [−1, 1] (paper §3)."""
    if value > 1.0:
        return 1.0
    if value < -1.0:
        return -1.0
    return value


@kernel
def derivatives(x, controls, wind_ned, params, on_ground, xdot, aux):
    """Fill ``xdot`` (state order of ``state``) and ``aux`` (``outputs``) at (x, δ, wind).

    ``on_ground``: the skids' reaction holds the airframe (its rows of ẋ are zero, and the
    rotor feels no yaw-acceleration reaction); only rotor, flapping, governor and fuel evolve.
    ``aux`` may be None: numba then compiles a version that computes ẋ alone (the integrator's).
    Both inflow iterations start cold (``derivatives_warm`` with NaN starts).
    """
    derivatives_warm(x, controls, wind_ned, params, on_ground, math.nan, math.nan, xdot, aux)


@kernel
def derivatives_warm(x, controls, wind_ned, params, on_ground, lambda0_start, lambda0_tr_start, xdot, aux):
    """``derivatives`` with warm starts for the main- and tail-rotor inflow iterations; returns
    this point's (λ0, λ0^tr), the starts for the next evaluation nearby (an RK4 stage).

    The starts change only how the Newton loops begin, not the root they end on (``rotor.inflow``
    keeps the cold start where the root may not be unique): ẋ agrees with the cold-started one
    to the inflow tolerance, and is a function of all the arguments, so runs stay reproducible.
    With ``aux`` None the by-products, among them the tail rotor's ∂Y/∂v and ∂Y/∂δ_r, are
    skipped.
    """
    sphi, cphi = math.sin(x[st.PHI]), math.cos(x[st.PHI])
    sth, cth = math.sin(x[st.THETA]), math.cos(x[st.THETA])
    spsi, cpsi = math.sin(x[st.PSI]), math.cos(x[st.PSI])
    # Body-from-NED rotation (3-2-1 Euler angles), row by row.
    r11, r12, r13 = cth * cpsi, cth * spsi, -sth
    r21 = sphi * sth * cpsi - cphi * spsi
    r22 = sphi * sth * spsi + cphi * cpsi
    r23 = sphi * cth
    r31 = cphi * sth * cpsi + sphi * spsi
    r32 = cphi * sth * spsi - sphi * cpsi
    r33 = cphi * cth
    wn, we, wd = wind_ned[0], wind_ned[1], wind_ned[2]
    u, v, w = x[st.U], x[st.V], x[st.W]
    p, q, r = x[st.P], x[st.Q], x[st.R]
    u_a = u - (r11 * wn + r12 * we + r13 * wd)
    v_a = v - (r21 * wn + r22 * we + r23 * wd)
    w_a = w - (r31 * wn + r32 * we + r33 * wd)

    # Mass and inertia vary linearly with the fuel on board (paper §3).
    fuel = x[st.FUEL] if x[st.FUEL] > 0.0 else 0.0
    mass = params[prm.M_EMPTY] + fuel
    ixx = params[prm.IXX_EMPTY] + params[prm.IXX_PER_FUEL] * fuel
    iyy = params[prm.IYY_EMPTY] + params[prm.IYY_PER_FUEL] * fuel
    izz = params[prm.IZZ_EMPTY] + params[prm.IZZ_PER_FUEL] * fuel

    # δ → blade angles (S1 §15.5, Eq. 15.51): θ0 = 0.183 δ_col, δ_lon = 0.096 δ_lon,
    # δ_lat = 0.096 δ_lat, δ_r = 0.1 + 0.38 δ_ped. +δ_col climbs, +δ_lon tilts the disc back
    # (pitch up), +δ_lat tilts it right (roll right), +δ_ped adds tail thrust to −y (yaw right).
    theta0 = params[prm.COL_MAX] * clip_unit(controls[st.COL])
    d_lon = params[prm.LON_MAX] * clip_unit(controls[st.LON])
    d_lat = params[prm.LAT_MAX] * clip_unit(controls[st.LAT])
    delta_r = params[prm.DR_TRIM] + params[prm.PED_MAX] * clip_unit(controls[st.PED])
    rho = params[prm.RHO]
    omega = x[st.OMEGA]
    a1, b1 = x[st.A1], x[st.B1]
    rotor_on = omega >= params[prm.OMEGA_AERO_MIN]

    lambda0 = 0.0
    lambda0_tr = lambda0_tr_start
    ct = 0.0
    thrust = 0.0
    q_mr = 0.0
    if rotor_on:
        tip_speed = omega * params[prm.R_MR]
        tip_speed_sq = tip_speed * tip_speed
        per_tip_speed = 1.0 / tip_speed
        # μ² directly: the rotor needs only μ², so no square root precedes its iteration.
        mu_sq = (u_a * u_a + v_a * v_a) * (per_tip_speed * per_tip_speed)
        mu_z = w_a * per_tip_speed
        a_sigma = params[prm.A_SIGMA_MR]
        lambda0, ct = inflow_mu_sq(
            theta0, mu_sq, mu_z, a_sigma, params[prm.CTMAX_MR], params[prm.INFLOW_BOUND_MR],
            params[prm.ETA_W], params[prm.F_J], params[prm.LAMBDA_SQ_FLOOR], params[prm.INFLOW_TOL],
            params[prm.INFLOW_MAX_ITER], lambda0_start,
        )
        force_scale = rho * tip_speed_sq * params[prm.DISC_MR]
        thrust = ct * force_scale
        cq = torque_coefficient_mu_sq(ct, lambda0, mu_sq, mu_z, params[prm.CD0_SIGMA_MR])
        q_mr = cq * force_scale * params[prm.R_MR]
        v_imr = lambda0 * tip_speed
        tau_e = 16.0 / (params[prm.GAMMA_FB] * omega)
        speed_sq = (omega / params[prm.OMEGA_NOM]) ** 2
        a1_dot, b1_dot = flapping_derivatives(
            a1, b1, p, q, u_a, v_a, w_a, tip_speed, theta0, lambda0, tau_e,
            params[prm.A_LON] * speed_sq, params[prm.B_LAT] * speed_sq, params[prm.K_MU], a_sigma,
            d_lon, d_lat,
        )
        hub = params[prm.K_BETA] + thrust * params[prm.H_MR]
        x_mr, y_mr, z_mr = -thrust * a1, thrust * b1, -thrust
        l_mr, m_mr = hub * b1, hub * a1
    else:
        tau_e = 16.0 / (params[prm.GAMMA_FB] * params[prm.OMEGA_AERO_MIN])
        a1_dot, b1_dot = -a1 / tau_e, -b1 / tau_e
        x_mr = y_mr = z_mr = l_mr = m_mr = v_imr = 0.0

    k_lambda = wake_factor(u_a, w_a, v_imr, params[prm.G_I], params[prm.G_F], params[prm.K_LAMBDA_FULL])
    l_tr, h_tr = params[prm.L_TR], params[prm.H_TR]
    w_tr = w_a + l_tr * q - k_lambda * v_imr
    v_tr = v_a - l_tr * r + h_tr * p
    y_tr = v_itr = q_tr = ct_tr = 0.0
    omega_tr = omega * params[prm.N_TR]
    if rotor_on:
        y_tr, v_itr, q_tr, lambda0_tr, ct_tr = tail_rotor(
            u_a, w_tr, v_tr, omega_tr, delta_r, params[prm.R_TR], params[prm.DISC_TR],
            params[prm.A_SIGMA_TR], params[prm.CD0_SIGMA_TR], params[prm.CTMAX_TR],
            params[prm.INFLOW_BOUND_TR], params[prm.F_T], params[prm.ETA_W], params[prm.F_J],
            params[prm.LAMBDA_SQ_FLOOR], params[prm.INFLOW_TOL], params[prm.INFLOW_MAX_ITER], rho,
            lambda0_tr_start,
        )
    v_vf = v_a - params[prm.EPS_VF] * v_itr - l_tr * r
    y_vf = fin_force(u_a, v_vf, w_tr, rho, params[prm.S_VF], params[prm.CLA_VF])
    w_ht = w_a + params[prm.L_HT] * q - k_lambda * v_imr
    z_ht = stabilizer_force(u_a, w_ht, rho, params[prm.S_HT], params[prm.CLA_HT])
    x_fus, y_fus, z_fus = fuselage_forces(
        u_a, v_a, w_a, v_imr, rho, params[prm.S_X], params[prm.S_Y], params[prm.S_Z]
    )

    if controls[st.GOVERNOR] > 0.5:
        throttle, omega_i_dot = governor(
            controls[st.OMEGA_C], omega, x[st.OMEGA_I], params[prm.KP], params[prm.KI]
        )
    else:
        throttle, omega_i_dot = direct_throttle(controls[st.THR]), 0.0
    q_e = engine_torque(throttle, omega, params[prm.P_IDLE], params[prm.P_MAX], params[prm.OMEGA_KNEE])

    g = params[prm.GRAVITY]
    m_ht = z_ht * params[prm.L_HT]
    y_tail = y_vf + y_tr
    # Gravity in body axes: g times NED down, the rotation's third column (−sθ, sφcθ, cφcθ).
    xdot[st.U] = v * r - w * q + g * r13 + (x_mr + x_fus) / mass
    xdot[st.V] = w * p - u * r + g * r23 + (y_mr + y_fus + y_tail) / mass
    xdot[st.W] = u * q - v * p + g * r33 + (z_mr + z_fus + z_ht) / mass
    xdot[st.P] = (q * r * (iyy - izz) + l_mr + y_tail * h_tr) / ixx
    xdot[st.Q] = (p * r * (izz - ixx) + m_mr + m_ht) / iyy
    r_dot = (p * q * (ixx - iyy) - q_e - y_tail * l_tr) / izz
    xdot[st.R] = r_dot
    psi_dot = (q * sphi + r * cphi) / cth
    xdot[st.PHI] = p + psi_dot * sth
    xdot[st.THETA] = q * cphi - r * sphi
    xdot[st.PSI] = psi_dot
    xdot[st.A1] = a1_dot
    xdot[st.B1] = b1_dot
    # Ground velocity in NED: transpose of the body-from-NED rotation.
    xdot[st.X] = r11 * u + r21 * v + r31 * w
    xdot[st.Y] = r12 * u + r22 * v + r32 * w
    xdot[st.Z] = r13 * u + r23 * v + r33 * w
    if on_ground:
        for i in AIRFRAME_HELD:
            xdot[i] = 0.0
        r_dot = 0.0
    xdot[st.OMEGA] = rotor_speed_derivative(
        omega, r_dot, q_e, q_mr, params[prm.N_TR] * q_tr, params[prm.I_ROT]
    )
    xdot[st.OMEGA_I] = omega_i_dot
    power_e = q_e * (omega if omega > 0.0 else 0.0)
    burning = params[prm.FUEL_BURN] > 0.5 and x[st.FUEL] > 0.0
    xdot[st.FUEL] = -params[prm.FUEL_RATE] * power_e if burning else 0.0

    if aux is None:
        return lambda0, lambda0_tr
    dy_dv = dy_ddr = 0.0
    if rotor_on:
        dy_dv, dy_ddr = tail_rotor_derivatives(
            u_a, w_tr, v_tr, omega_tr, lambda0_tr, ct_tr, params[prm.R_TR], params[prm.DISC_TR],
            params[prm.A_SIGMA_TR], params[prm.CTMAX_TR], params[prm.F_T],
            params[prm.ETA_W], rho,
        )
    aux[out.THRUST_N] = thrust
    aux[out.TORQUE_MR_NM] = q_mr
    aux[out.POWER_MR_W] = q_mr * omega
    aux[out.LAMBDA0] = lambda0
    aux[out.V_IMR_MPS] = v_imr
    aux[out.CT_MR] = ct
    aux[out.COLLECTIVE_RAD] = theta0
    aux[out.LON_CYCLIC_RAD] = d_lon
    aux[out.LAT_CYCLIC_RAD] = d_lat
    aux[out.TAIL_PITCH_RAD] = delta_r
    aux[out.THROTTLE] = throttle
    aux[out.Y_TR_N] = y_tr
    aux[out.TORQUE_TR_NM] = q_tr
    aux[out.V_ITR_MPS] = v_itr
    aux[out.K_LAMBDA] = k_lambda
    aux[out.YV_TR_PER_S] = dy_dv / mass
    aux[out.YDR_TR_MPS2_PER_RAD] = dy_ddr / mass
    aux[out.Y_VF_N] = y_vf
    aux[out.Z_HT_N] = z_ht
    aux[out.M_HT_NM] = m_ht
    aux[out.X_FUS_N] = x_fus
    aux[out.Y_FUS_N] = y_fus
    aux[out.Z_FUS_N] = z_fus
    aux[out.ENGINE_TORQUE_NM] = q_e
    aux[out.TAU_E_S] = tau_e
    aux[out.MASS_KG] = mass
    return lambda0, lambda0_tr


def evaluate(
    state: np.ndarray, controls: np.ndarray, wind_ned: np.ndarray, params: np.ndarray, on_ground: bool = False
):
    """Plain-Python convenience: (ẋ, aux) at one point (allocates; not for hot loops)."""
    xdot = np.empty(st.N_STATE)
    aux = np.empty(out.N_OUTPUTS)
    derivatives(
        np.asarray(state, dtype=np.float64), np.asarray(controls, dtype=np.float64),
        np.asarray(wind_ned, dtype=np.float64), params, on_ground, xdot, aux,
    )
    return xdot, aux
