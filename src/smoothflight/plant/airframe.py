"""Fuselage, vertical fin, horizontal stabilizer and the main-rotor wake on the tail (S1 §15.4.3–6).

Velocities are air-relative, in body axes (z down). V_imr is the running main-rotor induced
velocity λ0·ΩR (decision, see ``dynamics``).
"""

from __future__ import annotations

import math

from smoothflight.plant.compiled import jit


@jit
def wake_factor(u_a, w_a, v_imr, g_i, g_f, k_full):
    """K_λ: how much of the main-rotor downwash reaches the tail (S1 Eqs. 15.41–15.43).

    The wake is skewed back by u_a/(V_imr − w_a); the tail starts to enter it at the slope g_i
    and is fully in it at g_f (slopes from the rotor-to-tail geometry, see ``params.to_array``).
    The slopes are compared as u_a against g·(V_imr − w_a): no division on the way to the tail
    rotor outside the transition.
    """
    wake_speed = v_imr - w_a
    if wake_speed <= 0.0 or u_a <= g_i * wake_speed:
        return 0.0
    if u_a >= g_f * wake_speed:
        return k_full
    return k_full * (u_a - g_i * wake_speed) / ((g_f - g_i) * wake_speed)


@jit
def fuselage_forces(u_a, v_a, w_a, v_imr, rho, s_x, s_y, s_z):
    """X_fus, Y_fus, Z_fus (S1 Eqs. 15.35–15.38); no moments (centre of pressure at the c.g.).

    ⚠ Decision: the fuselage sits in the rotor wake, which moves down (+z) at V_imr, so the
    vertical air-relative speed is w_a − V_imr: a download in hover. S1 prints w_a + V_imr,
    which gives an upward force in hover, against its own tail and stabilizer terms.
    """
    w_f = w_a - v_imr
    speed = math.sqrt(u_a * u_a + v_a * v_a + w_f * w_f)
    half_rho_speed = 0.5 * rho * speed
    return -half_rho_speed * s_x * u_a, -half_rho_speed * s_y * v_a, -half_rho_speed * s_z * w_f


@jit
def fin_force(u_a, v_vf, w_tr, rho, area, lift_slope):
    """Y_vf with the stall limit (S1 Eqs. 15.39–15.40); v_vf includes tail wash and yaw rate."""
    speed = math.sqrt(u_a * u_a + w_tr * w_tr)
    half_rho_s = 0.5 * rho * area
    force = -half_rho_s * (lift_slope * speed + abs(v_vf)) * v_vf
    limit = half_rho_s * (speed * speed + v_vf * v_vf)
    if force > limit:
        return limit
    if force < -limit:
        return -limit
    return force


@jit
def stabilizer_force(u_a, w_ht, rho, area, lift_slope):
    """Z_ht with the stall limit (S1 §15.4.5).

    ⚠ Decision: Z_ht = −½ρS(C_Lα|u_a| w_ht + |w_ht| w_ht). S1 prints "+", which with z down and
    the surface behind the c.g. makes M_ht = Z_ht l_ht pitch the nose further up in a nose-up
    rate (destabilising); every other surface carries the "−", and S1's text calls it stabilising.
    """
    half_rho_s = 0.5 * rho * area
    force = -half_rho_s * (lift_slope * abs(u_a) * w_ht + abs(w_ht) * w_ht)
    limit = half_rho_s * (u_a * u_a + w_ht * w_ht)
    if force > limit:
        return limit
    if force < -limit:
        return -limit
    return force
