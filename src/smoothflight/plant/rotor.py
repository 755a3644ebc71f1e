"""Main and tail rotor: thrust/inflow iteration, torque, lumped flapping (S1 §15.4.1, §15.4.6).

All rotor quantities are non-dimensional on the tip speed ΩR, as in S1: μ (in-plane advance
ratio), μ_z (axial, positive along +z, i.e. opposite the thrust), λ0 (inflow, positive through
the disc in the thrust's wake direction).

μ enters the rotor equations only squared. The ``*_mu_sq`` forms take μ² = (u² + v²)/(ΩR)²
directly: the plant's derivative calls them, so no square root (and no squaring of its result)
stands between the air-relative speeds and the inflow iteration. The μ forms are the same
equations for tables and tests.
"""

from __future__ import annotations

import math

from smoothflight.plant.compiled import inlined, jit

THIRD = 1.0 / 3.0

BISECTION_TOLERANCE = 1e-15
"""Bracket width at which a bisection step ends the inflow loop (λ0 is of order 0.01–0.1)."""


@jit
def thrust_coefficient_mu_sq(theta0, mu_sq, mu_z, lambda0, a_sigma):
    """Ideal thrust coefficient of an untwisted rotor (S1 Eq. 15.3), from μ²."""
    return 0.5 * a_sigma * (theta0 * (THIRD + 0.5 * mu_sq) + 0.5 * (mu_z - lambda0))


@jit
def inflow_guess(theta0, mu_sq, mu_z, a_sigma, eta_w):
    """Starting λ0 for the Newton loop: the axial-flight root of the momentum/blade-element
    pair (a quadratic), then two fixed-point passes with the in-plane advance ratio added."""
    k = 0.25 * a_sigma
    c0 = thrust_coefficient_mu_sq(theta0, mu_sq, mu_z, 0.0, a_sigma)
    if c0 >= 0.0:
        b = k - 2.0 * eta_w * mu_z
        lam_axial = (-b + math.sqrt(b * b + 8.0 * eta_w * c0)) / (4.0 * eta_w)
    else:
        b = k + 2.0 * eta_w * mu_z
        lam_axial = (b - math.sqrt(b * b - 8.0 * eta_w * c0)) / (4.0 * eta_w)
    lam = lam_axial
    for _ in range(2):
        lam = c0 / (2.0 * eta_w * math.sqrt(mu_sq + (lam - mu_z) ** 2) + k)
    return lam


@jit
def multiple_roots_possible_mu_sq(theta0, mu_sq, mu_z, a_sigma):
    """True where the inflow equation can have three roots (vortex ring): μ_z² > 8μ² with μ_z
    and C_T(λ0 = 0) of one sign. Elsewhere it has one root, reached from any start in the bracket."""
    ct_zero = thrust_coefficient_mu_sq(theta0, mu_sq, mu_z, 0.0, a_sigma)
    return mu_z * mu_z > 8.0 * mu_sq and mu_z * ct_zero > 0.0


@jit
def inflow_bound(ct_max, eta_w, lam_sq_floor):
    """B with |λ0| < B at every root: |C_T| ≤ C_T,max and Λ ≥ floor give |λ0| ≤ C_T,max/(2η_w√floor)."""
    return 1.001 * ct_max / (2.0 * eta_w * math.sqrt(lam_sq_floor))


@inlined
def inflow_mu_sq(
    theta0, mu_sq, mu_z, a_sigma, ct_max, bound, eta_w, f_j, lam_sq_floor, tol, max_iter, lam_start
):
    """Uniform inflow λ0 and thrust coefficient C_T by relaxed Newton steps (S1 Eqs. 15.3–15.7).

    g(λ) = λ − C_T(λ)/(2η_w√Λ), Λ = max(μ² + (λ − μ_z)², floor); with C_T clipped at ±C_T,max
    (stall) the slope dC_T/dλ is 0 instead of −aσ/4. S1's relaxation f_j damps steps larger than
    0.01 (far from the root); from the ``inflow_guess`` start, full Newton steps converge
    quadratically in two or three iterations. The iteration is safeguarded: |C_T| ≤ C_T,max and
    Λ ≥ floor bound the root within ±B (``inflow_bound``), every evaluation narrows that
    bracket by the sign of g, and a step that would leave it, or that is not at most half the
    previous one, bisects instead. So even in the vortex-ring corner (μ ≈ 0, λ0 ≈ μ_z, where g
    is not monotonic and plain Newton wanders) it ends on a root of the floored equation.
    ``lam_start`` (warm start, e.g. the previous RK4 stage's λ0) replaces the ``inflow_guess``
    start where the root is unique; NaN, a start outside the bracket or the three-root region
    (``multiple_roots_possible_mu_sq``) use the cold start, so both pick the same root.
    Compiled inline into its callers (the derivative calls it twice per evaluation).
    Returns (λ0, C_T).
    """
    lo, hi = -bound, bound
    lam = lam_start
    if not lo < lam < hi or multiple_roots_possible_mu_sq(theta0, mu_sq, mu_z, a_sigma):
        lam = inflow_guess(theta0, mu_sq, mu_z, a_sigma, eta_w)
        if not lo < lam < hi:
            lam = 0.0
    # C_T is linear in λ0 (Eq. 15.3): C_T = C_T(0) + dC_T/dλ0 · λ0, one fused step per pass.
    ct_zero = thrust_coefficient_mu_sq(theta0, mu_sq, mu_z, 0.0, a_sigma)
    dct_ideal = -0.25 * a_sigma
    last_step = math.inf
    for _ in range(int(max_iter)):
        ct = ct_zero + dct_ideal * lam
        dct = dct_ideal
        if ct > ct_max:
            ct = ct_max
            dct = 0.0
        elif ct < -ct_max:
            ct = -ct_max
            dct = 0.0
        big_lambda = mu_sq + (lam - mu_z) ** 2
        # Where Λ is floored it does not change with λ, and its term leaves the slope.
        dlambda_term = ct * (lam - mu_z)
        if big_lambda < lam_sq_floor:
            big_lambda = lam_sq_floor
            dlambda_term = 0.0
        root = math.sqrt(big_lambda)
        # num = g · 2η_w Λ^{3/2}: same sign as g.
        num = 2.0 * eta_w * lam * big_lambda * root - ct * big_lambda
        if num > 0.0:
            hi = lam
        else:
            lo = lam
        den = 2.0 * eta_w * big_lambda * root - dct * big_lambda + dlambda_term
        h = -num / den if den != 0.0 else 0.0
        new = lam + (h if abs(h) < 0.01 else f_j * h)
        # Bisect when Newton would leave the bracket or stops at least halving its steps
        # (a kink of the clip or the floor next to the root).
        newton = lo <= new <= hi and abs(new - lam) <= 0.5 * last_step
        if not newton:
            new = 0.5 * (lo + hi)
        last_step = abs(new - lam)
        lam = new
        # A Newton step below tol leaves an error ≈ K·tol² (quadratic convergence, K = g''/2g'
        # ≲ 100 here); a bisection step only bounds the error by itself.
        if last_step < (tol if newton else BISECTION_TOLERANCE):
            break
    ct = ct_zero + dct_ideal * lam
    if ct > ct_max:
        ct = ct_max
    elif ct < -ct_max:
        ct = -ct_max
    return lam, ct


@jit
def torque_coefficient_mu_sq(ct, lambda0, mu_sq, mu_z, cd0_sigma):
    """C_Q = C_T(λ0 − μ_z) + (C_D0 σ/8)(1 + 7μ²/3) (S1 Eqs. 15.11–15.12), from μ²."""
    return ct * (lambda0 - mu_z) + cd0_sigma / 8.0 * (1.0 + 7.0 / 3.0 * mu_sq)


@jit
def inflow_sensitivities(mu, mu_z, lambda0, a_sigma, eta_w):
    """∂C_T/∂θ0 and ∂C_T/∂μ_z of the converged thrust/inflow pair (S1 §15.4.6, Figs. 15.8–15.9).

    S1 computes these numerically; here they come from implicit differentiation of the two
    relations f1 = C_T − C_T^ideal(θ0, μ_z, λ0) = 0 and G = 2η_w λ0 √Λ − C_T = 0. At hover this
    is (8/3) aσ η_w λ0 / (16 η_w λ0 + aσ), Padfield's form with the wake coefficient.
    """
    big_lambda = mu * mu + (lambda0 - mu_z) ** 2
    root = math.sqrt(big_lambda)
    g_lambda = 2.0 * eta_w * (root + lambda0 * (lambda0 - mu_z) / root)
    g_mu_z = -2.0 * eta_w * lambda0 * (lambda0 - mu_z) / root
    det = g_lambda + 0.25 * a_sigma
    f1_theta = -0.5 * a_sigma * (THIRD + 0.5 * mu * mu)
    f1_mu_z = -0.25 * a_sigma
    dlam_theta = -f1_theta / det
    dlam_mu_z = -(f1_mu_z + g_mu_z) / det
    dct_theta = -f1_theta - 0.25 * a_sigma * dlam_theta
    dct_mu_z = -f1_mu_z - 0.25 * a_sigma * dlam_mu_z
    return dct_theta, dct_mu_z


@jit
def flapping_derivatives(
    a1, b1, p, q, u_a, v_a, w_a, tip_speed, theta0, lambda0, tau_e, gain_lon, gain_lat,
    k_mu, a_sigma, d_lon, d_lat,
):
    """ȧ1, ḃ1 of the tip-path plane with the stabilizer bar lumped (S1 Eqs. 15.13–15.20).

    ∂a1/∂μ = 2K_μ(4θ0/3 − λ0). ⚠ Decision: the lateral speed term uses ∂a1/∂μ with the sign
    that makes the disc flap away from the oncoming air (S1 prints a form under which a side
    wind tilts the disc into the wind, against its own text). ∂a1/∂μ_z uses the signed
    longitudinal advance ratio μ_x = u_a/ΩR (sign(μ) is meant for backward flight).
    """
    mu_x = u_a / tip_speed
    da1_dmu = 2.0 * k_mu * (4.0 / 3.0 * theta0 - lambda0)
    abs_mu_x = abs(mu_x)
    da1_dmu_z = k_mu * 16.0 * mu_x * abs_mu_x / ((1.0 - 0.5 * mu_x * mu_x) * (8.0 * abs_mu_x + a_sigma))
    a1_dot = -q + (-a1 + da1_dmu * mu_x + da1_dmu_z * w_a / tip_speed + gain_lon * d_lon) / tau_e
    b1_dot = -p + (-b1 - da1_dmu * v_a / tip_speed + gain_lat * d_lat) / tau_e
    return a1_dot, b1_dot
