"""The rotor's functions of μ² (``plant.rotor``) taken at the advance ratio μ, as the tests state
their closed forms, compiled with the plant's settings; the plant itself passes μ²."""

from __future__ import annotations

import math

from smoothflight.plant.compiled import jit
from smoothflight.plant.rotor import (
    inflow_bound,
    inflow_mu_sq,
    multiple_roots_possible_mu_sq,
    thrust_coefficient_mu_sq,
    torque_coefficient_mu_sq,
)


@jit
def blade_thrust_coefficient(theta0, mu, mu_z, lambda0, a_sigma):
    """Ideal thrust coefficient of an untwisted rotor (S1 Eq. 15.3)."""
    return thrust_coefficient_mu_sq(theta0, mu * mu, mu_z, lambda0, a_sigma)


@jit
def multiple_roots_possible(theta0, mu, mu_z, a_sigma):
    """``multiple_roots_possible_mu_sq`` for the advance ratio μ."""
    return multiple_roots_possible_mu_sq(theta0, mu * mu, mu_z, a_sigma)


@jit
def inflow(theta0, mu, mu_z, a_sigma, ct_max, eta_w, f_j, lam_sq_floor, tol, max_iter, lam_start=math.nan):
    """``inflow_mu_sq`` for the advance ratio μ: returns (λ0, C_T)."""
    bound = inflow_bound(ct_max, eta_w, lam_sq_floor)
    return inflow_mu_sq(
        theta0, mu * mu, mu_z, a_sigma, ct_max, bound, eta_w, f_j, lam_sq_floor, tol, max_iter, lam_start
    )


@jit
def torque_coefficient(ct, lambda0, mu, mu_z, cd0_sigma):
    """C_Q = C_T(λ0 − μ_z) + (C_D0 σ/8)(1 + 7μ²/3) (S1 Eqs. 15.11–15.12)."""
    return torque_coefficient_mu_sq(ct, lambda0, mu * mu, mu_z, cd0_sigma)
