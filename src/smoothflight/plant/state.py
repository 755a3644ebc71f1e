"""State and input vectors of the plant (paper Eq. 1, the order of docs/architecture.md) and their names.

State: the paper's twelve [u, v, w, p, q, r, φ, θ, ψ, a1, b1, Ω], then NED position [x, y, z] of
the c.g., the governor integrator ω_i (S1 §15.4.2) and the fuel mass on board. Body velocities
are inertial (ground) velocities in body axes; ψ is not wrapped, so it is continuous in time.

Controls: the paper's five δ ∈ [−1, 1], then the governor's rotor-speed command Ω_c (rad/s) and
the governor switch (1 = the S1 governor sets the throttle and δ_t is ignored; 0 = δ_t is the
throttle). Wind is a separate NED vector (see ``dynamics``).
"""

from __future__ import annotations

import numpy as np

from smoothflight.plant import params as prm

(U, V, W, P, Q, R, PHI, THETA, PSI, A1, B1, OMEGA, X, Y, Z, OMEGA_I, FUEL, N_STATE) = range(18)

STATE_NAMES = (
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "a1", "b1", "Omega",
    "x", "y", "z", "omega_i", "fuel",
)
STATE_UNITS = (
    "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "rad", "rad", "rad/s",
    "m", "m", "m", "rad", "kg",
)

(COL, LON, LAT, PED, THR, OMEGA_C, GOVERNOR, N_CONTROLS) = range(8)

CONTROL_NAMES = ("d_col", "d_lon", "d_lat", "d_ped", "d_t", "Omega_c", "governor")
INPUT_NAMES = CONTROL_NAMES[:5]
"""The paper's five normalised inputs, the columns of ``Linearisation.B``."""

WIND_NAMES = ("wind_n", "wind_e", "wind_d")
"""The wind vector's components (NED, m/s), the columns of ``Linearisation.B_wind``."""


def controls(
    col: float = 0.0,
    lon: float = 0.0,
    lat: float = 0.0,
    ped: float = 0.0,
    throttle: float = -1.0,
    omega_c_rad_s: float | None = None,
) -> np.ndarray:
    """A control vector; giving ``omega_c_rad_s`` switches the S1 governor on."""
    out = np.zeros(N_CONTROLS)
    out[COL], out[LON], out[LAT], out[PED], out[THR] = col, lon, lat, ped, throttle
    if omega_c_rad_s is not None:
        out[OMEGA_C] = omega_c_rad_s
        out[GOVERNOR] = 1.0
    return out


def ground_state(
    params: np.ndarray,
    x_m: float = 0.0,
    y_m: float = 0.0,
    psi_rad: float = 0.0,
    omega_rad_s: float = 0.0,
) -> np.ndarray:
    """At rest on the skids (alt 0), level, full tank; c.g. at z = −cg_height (NED, down)."""
    out = np.zeros(N_STATE)
    out[X], out[Y], out[Z] = x_m, y_m, -params[prm.CG_HEIGHT]
    out[PSI] = psi_rad
    out[OMEGA] = omega_rad_s
    out[FUEL] = params[prm.FUEL_CAPACITY]
    return out


def rest_z(params: np.ndarray) -> float:
    """NED z of the c.g. when the skids touch the ground plane z = 0."""
    return -float(params[prm.CG_HEIGHT])
