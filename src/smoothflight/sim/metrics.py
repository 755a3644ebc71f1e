"""The figures of merit of §7: tracking error (Eq. 6), its flight mean (Eq. 7), control effort.

Pure functions of a :class:`FlightLog`'s arrays and its metadata, so a saved log gives the same
figures as the run that wrote it.

- Position: e_x(k) = |x(k) − x_fsm(k)| per axis (Eq. 6). The FSM's positions are those of the
  mission's frame, where alt 0 is the skids on the ground; the plant's are the c.g.'s, which
  stands ``reference_point_below_cg_m`` higher (log metadata), so the vehicle's z is taken at
  that reference point: z + offset.
- Attitude: φ − φ_ref and θ − θ_ref against the autopilot's references, ψ − ψ_fsm wrapped to
  [−π, π).
- Speed: the body velocity (u, v, w) rotated to NED by (φ, θ, ψ) against v_fsm.
- E_x = Σ e_x(k) / m (Eq. 7) over the flight samples: the ticks in Takeoff … Pilot_assist
  (m₀ 3–8). Off, Ground and Runup (on the skids, reference = the resting vehicle, the rotor
  spinning up) and End (after the mission) are not "the flight" and would only dilute the mean
  by however long the ground phase lasted. Ticks of Takeoff before lift-off count: the
  reference is already climbing.
- Control effort: the standard deviation (population, ddof = 0) and max |δ| of δ_col, δ_lon,
  δ_lat, δ_ped over the same samples (§7.1, Fig. 7).

A run on the estimate adds, over the same samples, E of the estimate (Eq. 6–7 with x̂ in
place of x: the tracking error the autopilot believed it had, beside the true one of
``flight_metrics``) and the estimation error: RMS of |p − p̂|, |v − v̂| and of the attitude error
angle |δθ|, and the mean NEES.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothflight.angles import wrap_pi_array
from smoothflight.sim.log import ERROR_START, HAT_START, INPUT_START, STATE_START, FlightLog

REFERENCE_OFFSET_KEY = "reference_point_below_cg_m"
"""Metadata key: how far (m) the mission frame's vehicle point (the skids) lies below the c.g."""

FLIGHT_MODES = (3, 4, 5, 6, 7, 8)
"""m₀ of the samples Eq. 7 averages over: Takeoff, Hover, WP_follow, WP_land, Descent, Pilot_assist."""

ERROR_KEYS = ("x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz")
EFFORT_KEYS = ("col", "lon", "lat", "ped")


@dataclass(frozen=True)
class Metrics:
    """E per quantity (m, rad, m/s), effort per input as (std, max |δ|), and m."""

    E: dict[str, float]
    effort: dict[str, tuple[float, float]]
    samples: int

    @property
    def position_error_m(self) -> float:
        """√(E_x² + E_y² + E_z²)."""
        return math.sqrt(self.E["x"] ** 2 + self.E["y"] ** 2 + self.E["z"] ** 2)


def _rotated(u, v, w, cf, sf, ct, st, cp, sp):
    """(u, v, w) rotated to NED by the Z-Y-X Euler angles' cosines and sines (c/s of φ, θ, ψ)."""
    v_n = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    v_e = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    v_d = -st * u + sf * ct * v + cf * ct * w
    return v_n, v_e, v_d


def ned_velocity(u, v, w, phi, theta, psi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body velocity rotated to NED by the Z-Y-X Euler angles (ψ, θ, φ): (v_n, v_e, v_d)."""
    return _rotated(u, v, w, np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi))


def ned_velocity_at(
    u: float, v: float, w: float, phi: float, theta: float, psi: float
) -> tuple[float, float, float]:
    """:func:`ned_velocity` of one state, in floats (telemetry at stream rates: no arrays)."""
    return _rotated(
        u, v, w, math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    )


def flight_samples(log: FlightLog) -> np.ndarray:
    """Boolean mask of the ticks Eq. 7 averages over (m₀ in FLIGHT_MODES)."""
    return np.isin(log["m0"], FLIGHT_MODES)


def tracking_errors(log: FlightLog) -> dict[str, np.ndarray]:
    """e_x(k) of Eq. 6 at every tick, for each of ERROR_KEYS."""
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    v_n, v_e, v_d = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    return {
        "x": np.abs(log["x"] - log["x_fsm"]),
        "y": np.abs(log["y"] - log["y_fsm"]),
        "z": np.abs(log["z"] + offset - log["z_fsm"]),
        "phi": np.abs(log["phi"] - log["phi_ref"]),
        "theta": np.abs(log["theta"] - log["theta_ref"]),
        "psi": np.abs(wrap_pi_array(log["psi"] - log["psi_fsm"])),
        "vx": np.abs(v_n - log["vx_fsm"]),
        "vy": np.abs(v_e - log["vy_fsm"]),
        "vz": np.abs(v_d - log["vz_fsm"]),
    }


def flight_metrics(log: FlightLog) -> Metrics:
    """E_x (Eq. 7) and the control effort over the flight samples; NaN when there are none."""
    mask = flight_samples(log)
    m = int(mask.sum())
    errors = tracking_errors(log)
    E = {key: float(errors[key][mask].mean()) if m else math.nan for key in ERROR_KEYS}
    effort = {}
    for key in EFFORT_KEYS:
        delta = log[f"d_{key}"][mask]
        effort[key] = (float(delta.std()), float(np.abs(delta).max())) if m else (math.nan, math.nan)
    return Metrics(E, effort, m)


@dataclass(frozen=True)
class EstimateMetrics:
    """E of x̂ (Eq. 7 on the estimate) and the RMS estimation errors over the flight samples."""

    E_hat: dict[str, float]
    position_rms_m: float
    velocity_rms_m_s: float
    attitude_rms_rad: float
    nees_mean: float
    """Mean NEES over the airborne flight samples (contact 0). On the skids the plant's ground
    reaction stops the vehicle within a sub-step, an impulse no IMU-driven filter model contains:
    the touchdown ticks alone reach NEES ≈ 40,000 and would double a flight's mean."""
    samples: int

    @property
    def position_error_hat_m(self) -> float:
        """√(Ê_x² + Ê_y² + Ê_z²)."""
        return math.sqrt(self.E_hat["x"] ** 2 + self.E_hat["y"] ** 2 + self.E_hat["z"] ** 2)


def estimated_view(log: FlightLog) -> FlightLog:
    """The log with x̂ in place of the plant state: the flight as the FSM and the autopilot saw it."""
    assert log.estimate is not None, "the log of a flight without an estimator has no x̂"
    data = log.data.copy()
    data[:, STATE_START:INPUT_START] = log.estimate[:, HAT_START:HAT_START + INPUT_START - STATE_START]
    return FlightLog(data, log.meta)


def _rms_norm(errors: np.ndarray) -> float:
    """√(mean over rows of |e|²)."""
    return float(np.sqrt(np.mean(np.sum(errors * errors, axis=1))))


def _airborne_mean(values: np.ndarray, airborne: np.ndarray) -> float:
    return float(values[airborne].mean()) if airborne.any() else math.nan


def estimate_metrics(log: FlightLog) -> EstimateMetrics | None:
    """E of the estimate and the estimation errors; None for a run on the true state."""
    if log.estimate is None:
        return None
    mask = flight_samples(log)
    m = int(mask.sum())
    E_hat = flight_metrics(estimated_view(log)).E
    if not m:
        return EstimateMetrics(E_hat, math.nan, math.nan, math.nan, math.nan, 0)
    error = log.estimate[mask, ERROR_START:ERROR_START + 9]
    return EstimateMetrics(
        E_hat,
        _rms_norm(error[:, 0:3]),
        _rms_norm(error[:, 3:6]),
        _rms_norm(error[:, 6:9]),
        _airborne_mean(log["nees"], mask & (log["contact"] == 0)),
        m,
    )
