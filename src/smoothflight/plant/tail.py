"""Tail rotor (S1 §15.4.6): thrust/inflow iteration, induced velocity, torque, derivatives.

The tail rotor's thrust points to −y (it pushes the tail left against the clockwise main rotor's
torque). Its axial advance ratio μ_z^tr = v_tr/(Ω_tr R_tr) is positive along +y, opposite the
thrust, exactly like μ_z of the main rotor; so are λ0^tr and V_itr (the wake blows to +y).

⚠ Decision: the thrust comes from the same thrust/inflow iteration as the main rotor (S1
Eqs. 15.3–15.7 with the tail values) times the fin blockage f_t, rather than from S1's Eq. 15.47,
which is that iteration linearised about trim and then used through the origin in the total
pitch δ_r (it over-predicts the hover thrust by ~40 % at the pitch it trims with). S1's
derivatives Y_v^tr and Y_δr^tr (Figs. 15.8–15.9) are the local slopes of this relation at trim;
they are reported so that tests can compare them with S1's figures.
"""

from __future__ import annotations

import math

from smoothflight.plant.compiled import inlined, jit
from smoothflight.plant.rotor import inflow_mu_sq, inflow_sensitivities, torque_coefficient_mu_sq


@jit
def advance_ratios(u_a, w_tr, v_tr, tip_speed):
    """(μ_tr², μ_z^tr) of the tail rotor: the in-plane advance ratio squared, the axial one.

    ⚠ Decision: μ_tr = √(u_a² + w_tr²)/(Ω_tr R_tr); S1 prints it without the square root, which
    is not even dimensionless. Only μ_tr² enters the equations (``rotor``).
    """
    per_tip_speed = 1.0 / tip_speed
    return (u_a * u_a + w_tr * w_tr) * (per_tip_speed * per_tip_speed), v_tr * per_tip_speed


@inlined
def tail_rotor(
    u_a, w_tr, v_tr, omega_tr, delta_r, radius, disc, a_sigma, cd0_sigma, ct_max, bound, f_t,
    eta_w, f_j, lam_sq_floor, tol, max_iter, rho, lam_start,
):
    """Y_tr, V_itr, Q_tr (Eqs. 15.44–15.46, 15.48–15.50), thrust clipped at the stall limit C_T,max^tr.

    ``bound`` and ``lam_start`` are the inflow iteration's bracket and warm start (``rotor.inflow_mu_sq``).
    Returns (Y_tr [N], V_itr [m/s], Q_tr [N·m], λ0^tr, C_T^tr).
    """
    tip_speed = omega_tr * radius
    mu_sq, mu_z = advance_ratios(u_a, w_tr, v_tr, tip_speed)
    lambda0, ct = inflow_mu_sq(
        delta_r, mu_sq, mu_z, a_sigma, ct_max, bound, eta_w, f_j, lam_sq_floor, tol, max_iter, lam_start
    )
    force_scale = rho * tip_speed * tip_speed * disc
    y_tr = -ct * f_t * force_scale
    q_tr = torque_coefficient_mu_sq(ct, lambda0, mu_sq, mu_z, cd0_sigma) * force_scale * radius
    return y_tr, lambda0 * tip_speed, q_tr, lambda0, ct


@jit
def tail_rotor_derivatives(
    u_a, w_tr, v_tr, omega_tr, lambda0, ct, radius, disc, a_sigma, ct_max, f_t, eta_w, rho
):
    """∂Y_tr/∂v_tr [N·s/m], ∂Y_tr/∂δ_r [N/rad] at the converged inflow λ0^tr, C_T^tr (S1 Figs.
    15.8–15.9): by-products for the comparison with S1's table, not used by ẋ. Zero in stall."""
    if not abs(ct) < ct_max:
        return 0.0, 0.0
    tip_speed = omega_tr * radius
    mu_sq, mu_z = advance_ratios(u_a, w_tr, v_tr, tip_speed)
    dct_theta, dct_mu_z = inflow_sensitivities(math.sqrt(mu_sq), mu_z, lambda0, a_sigma, eta_w)
    force_scale = f_t * rho * tip_speed * tip_speed * disc
    return -dct_mu_z * force_scale / tip_speed, -dct_theta * force_scale
