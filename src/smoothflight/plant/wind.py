"""Wind models (NED, m/s), sampled once per control tick: steady, the paper's turning wind, Dryden.

All are pure functions of (model, duration, step, seed): the same seed gives a bit-identical
series (numpy ``Generator(PCG64)``, one independent child stream per model of a sum).

- ``SteadyWind``: a constant NED vector.
- ``TurningWind``: the paper's "wind perturbation of 1 m/s in a randomly changing direction"
  (§7). Horizontal, constant speed; the direction χ it blows towards turns at a rate ω that is an
  Ornstein–Uhlenbeck process (standard deviation ``turn_rate_std_rad_s``, correlation time
  ``turn_rate_tau_s``), so χ is a smooth random walk: χ_{k+1} = χ_k + ω_k Δt,
  ω_{k+1} = e^{−Δt/τ} ω_k + σ √(1 − e^{−2Δt/τ}) n_k (exact discretisation), χ_0 uniform on
  [0, 2π) unless given.
- ``DrydenWind``: MIL-F-8785C / MIL-HDBK-1797 low-altitude Dryden turbulence added to a mean
  wind. Scale lengths and intensities from the altitude (h in ft inside the formulas):
  L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2, σ_w = 0.1 W20,
  σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4. Forming filters
  H_u = σ_u √(2L_u/πV) / (1 + L_u s/V), H_{v,w} = σ √(L/πV) (1 + √3 L s/V)/(1 + L s/V)²,
  driven by white noise of intensity π (so that σ² = ∫₀^∞ |H|² dω), discretised exactly
  (matrix exponential and Van Loan covariance). Frozen reference airspeed V and altitude h
  (Taylor's hypothesis at a fixed V); u_g along ``heading_rad``, v_g to its right, w_g down.
  The recursion x_{k+1} = Φ x_k + C n_k, y_k = H x_k runs compiled (``_forming_filter``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numba import njit, types
from scipy.linalg import expm
from scipy.signal import lfilter

from smoothflight.plant.errors import PlantError

FT_PER_M = 1.0 / 0.3048


@dataclass(frozen=True)
class SteadyWind:
    """Constant wind, NED m/s (the direction it blows towards)."""

    ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class TurningWind:
    """Horizontal wind of constant speed whose direction turns smoothly at random (paper §7)."""

    speed_mps: float = 1.0
    turn_rate_std_rad_s: float = 0.1
    turn_rate_tau_s: float = 10.0
    initial_direction_rad: float | None = None


@dataclass(frozen=True)
class DrydenWind:
    """Mean NED wind plus low-altitude Dryden turbulence (MIL-F-8785C)."""

    mean_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    w20_mps: float = 7.7
    altitude_m: float = 10.0
    airspeed_mps: float = 5.0
    heading_rad: float = 0.0


WindModel = SteadyWind | TurningWind | DrydenWind


@dataclass(frozen=True)
class WindSeries:
    """Wind held over each tick: ``ned_mps[k]`` applies on [k·dt, (k+1)·dt)."""

    dt_s: float
    ned_mps: np.ndarray

    def at(self, t_s: float) -> np.ndarray:
        """The NED wind at time t (zero-order hold; the last sample after the end)."""
        k = min(max(math.floor(t_s / self.dt_s + 1e-9), 0), len(self.ned_mps) - 1)
        return self.ned_mps[k]


def _require(ok: bool, model: str, item: str, rule: str) -> None:
    if not ok:
        raise PlantError(f"wind {model}", rule, item)


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def _steady(model: SteadyWind, n: int) -> np.ndarray:
    ok = len(model.ned_mps) == 3 and _finite(*model.ned_mps)
    _require(ok, "steady", "ned_mps", "must be 3 finite numbers")
    return np.tile(np.asarray(model.ned_mps, dtype=np.float64), (n, 1))


def _turning(model: TurningWind, n: int, dt: float, rng: np.random.Generator) -> np.ndarray:
    _require(_finite(model.speed_mps) and model.speed_mps >= 0.0, "turning", "speed_mps", "must be >= 0")
    _require(_finite(model.turn_rate_std_rad_s) and model.turn_rate_std_rad_s >= 0.0, "turning",
             "turn_rate_std_rad_s", "must be >= 0")
    _require(_finite(model.turn_rate_tau_s) and model.turn_rate_tau_s > 0.0, "turning", "turn_rate_tau_s",
             "must be > 0")
    start = model.initial_direction_rad
    if start is None:
        start = float(rng.uniform(0.0, 2.0 * math.pi))
    _require(_finite(start), "turning", "initial_direction_rad", "must be finite")
    decay = math.exp(-dt / model.turn_rate_tau_s)
    drive = model.turn_rate_std_rad_s * math.sqrt(1.0 - decay * decay)
    noise = rng.standard_normal(n)
    # The turn rate is an AR(1) sequence, rate_k = decay rate_(k-1) + drive noise_k from
    # rate_0 = std noise_0, and χ_k = χ_(k-1) + rate_(k-1) dt. lfilter and add.accumulate run
    # these recursions in order with the same products and sums as a Python loop over k, so the
    # series is the loop's bit for bit, at a fiftieth of its cost (≈ 25 ms for a 10-minute flight).
    rate = np.empty(n)
    rate[0] = model.turn_rate_std_rad_s * noise[0]
    if n > 1:
        rate[1:] = lfilter([drive], [1.0, -decay], noise[1:], zi=[decay * rate[0]])[0]
    steps = np.empty(n)
    steps[0] = start
    steps[1:] = rate[:-1] * dt
    chi = np.add.accumulate(steps)
    out = np.zeros((n, 3))
    out[:, 0] = model.speed_mps * np.cos(chi)
    out[:, 1] = model.speed_mps * np.sin(chi)
    return out


def dryden_scales(altitude_m: float, w20_mps: float) -> tuple[float, float, float, float]:
    """(L_u = L_v, L_w) in m and (σ_u = σ_v, σ_w) in m/s, MIL-F-8785C low altitude (h < 1000 ft)."""
    h_ft = altitude_m * FT_PER_M
    base = 0.177 + 0.000823 * h_ft
    length_uv = altitude_m / base**1.2
    sigma_w = 0.1 * w20_mps
    return length_uv, altitude_m, sigma_w / base**0.4, sigma_w


def dryden_filters(model: DrydenWind) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Continuous state-space (F, G, H) of the u, v, w forming filters (white-noise input)."""
    length_uv, length_w, sigma_uv, sigma_w = dryden_scales(model.altitude_m, model.w20_mps)
    speed = model.airspeed_mps
    t_u = length_uv / speed
    f_u = np.array([[-1.0 / t_u]])
    g_u = np.array([[1.0]])
    h_u = np.array([[sigma_uv * math.sqrt(2.0 * length_uv / (math.pi * speed)) / t_u]])
    filters = [(f_u, g_u, h_u)]
    for length, sigma in ((length_uv, sigma_uv), (length_w, sigma_w)):
        t_c = length / speed
        gain = sigma * math.sqrt(length / (math.pi * speed))
        # (1 + √3 T s)/(1 + T s)² in controllable canonical form.
        f = np.array([[0.0, 1.0], [-1.0 / t_c**2, -2.0 / t_c]])
        g = np.array([[0.0], [1.0]])
        h = np.array([[gain / t_c**2, gain * math.sqrt(3.0) * t_c / t_c**2]])
        filters.append((f, g, h))
    return filters


def _discretise(f: np.ndarray, g: np.ndarray, dt: float, intensity: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact transition Φ and the Cholesky factor of the noise covariance (Van Loan)."""
    n = f.shape[0]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -f
    block[:n, n:] = intensity * g @ g.T
    block[n:, n:] = f.T
    e = expm(block * dt)
    phi = e[n:, n:].T
    cov = phi @ e[:n, n:]
    cov = 0.5 * (cov + cov.T)
    return phi, np.linalg.cholesky(cov)


@functools.lru_cache(maxsize=8)
def _discrete_filters(
    w20_mps: float, altitude_m: float, airspeed_mps: float, dt: float
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], ...]:
    """Per axis: Φ, C, the output row H and the Cholesky factor of the stationary covariance.

    Kept for the next series: a Monte Carlo study draws thousands of series of one model, and
    the three matrix exponentials cost more than a flight's whole recursion. Read-only arrays.
    """
    model = DrydenWind(w20_mps=w20_mps, altitude_m=altitude_m, airspeed_mps=airspeed_mps)
    filters = []
    for f, g, h in dryden_filters(model):
        phi, chol = _discretise(f, g, dt, math.pi)
        start = np.linalg.cholesky(_stationary_covariance(phi, chol))
        # C order for each, the layout of ``_forming_filter``'s one signature.
        arrays = (np.ascontiguousarray(phi), chol, np.ascontiguousarray(h[0]), start)
        for array in arrays:
            array.flags.writeable = False
        filters.append(arrays)
    return tuple(filters)


def _dryden(model: DrydenWind, n: int, dt: float, rng: np.random.Generator) -> np.ndarray:
    _require(len(model.mean_ned_mps) == 3 and _finite(*model.mean_ned_mps), "dryden", "mean_ned_mps",
             "must be 3 finite numbers")
    _require(_finite(model.w20_mps) and model.w20_mps >= 0.0, "dryden", "w20_mps", "must be >= 0")
    _require(_finite(model.altitude_m) and 0.0 < model.altitude_m <= 304.8, "dryden", "altitude_m",
             "must be within (0, 304.8] m (the low-altitude form, h <= 1000 ft)")
    ok = _finite(model.airspeed_mps) and model.airspeed_mps > 0.0
    _require(ok, "dryden", "airspeed_mps", "must be > 0")
    _require(_finite(model.heading_rad), "dryden", "heading_rad", "must be finite")
    gusts = np.empty((n, 3))
    filters = _discrete_filters(model.w20_mps, model.altitude_m, model.airspeed_mps, dt)
    for axis, (phi, chol, h, start) in enumerate(filters):
        # Start in the stationary distribution so the series has no start-up transient.
        state = start @ rng.standard_normal(len(phi))
        noise = rng.standard_normal((n, len(phi)))
        gusts[:, axis] = _forming_filter(phi, chol, h, state, noise)
    c, s = math.cos(model.heading_rad), math.sin(model.heading_rad)
    out = np.empty((n, 3))
    out[:, 0] = model.mean_ned_mps[0] + c * gusts[:, 0] - s * gusts[:, 1]
    out[:, 1] = model.mean_ned_mps[1] + s * gusts[:, 0] + c * gusts[:, 1]
    out[:, 2] = model.mean_ned_mps[2] + gusts[:, 2]
    return out


_KEPT_2D, _KEPT_1D = (types.Array(types.float64, n, "C", readonly=True) for n in (2, 1))
_FILTER = types.float64[::1](_KEPT_2D, _KEPT_2D, _KEPT_1D, types.float64[::1], types.float64[:, ::1])
"""Φ, C and H as ``_discrete_filters`` keeps them (read-only), the start state and the noise rows:
compiled (or loaded from the cache) when the module loads, so a process that forks workers
hands them the compiled filter."""


# A compiled loop rather than scipy.signal.lfilter on the transfer functions: the second-order
# filters are driven by two noise channels (C is a 2×2 Cholesky factor), which lfilter would need
# as two filters summed, with the stationary start converted to its own state form; the loop keeps
# the state-space recursion as it is discretised, with the same products in the same order.
# No fastmath: no contraction into fused multiply-adds, so the loop rounds as plain Python floats.
@njit(_FILTER, cache=True)
def _forming_filter(
    phi: np.ndarray, chol: np.ndarray, h: np.ndarray, state0: np.ndarray, noise: np.ndarray
) -> np.ndarray:
    """y_k = H x_k, x_{k+1} = Φ x_k + C n_k from x_0 = ``state0``, for the rows n_k of ``noise``."""
    n, m = noise.shape
    state = state0.copy()
    nxt = np.empty(m)
    out = np.empty(n)
    for k in range(n):
        y = 0.0
        for i in range(m):
            y += h[i] * state[i]
        out[k] = y
        for i in range(m):
            acc = 0.0
            for j in range(m):
                acc += phi[i, j] * state[j]
            drive = 0.0
            for j in range(m):
                drive += chol[i, j] * noise[k, j]
            nxt[i] = acc + drive
        for i in range(m):  # not state[:] = nxt: a slice assignment compiles a shape check (seconds)
            state[i] = nxt[i]
    return out


def _stationary_covariance(phi: np.ndarray, chol: np.ndarray) -> np.ndarray:
    """P = Φ P Φᵀ + Q solved as a linear system (the discrete Lyapunov equation)."""
    n = phi.shape[0]
    q = chol @ chol.T
    lhs = np.eye(n * n) - np.kron(phi, phi)
    return np.linalg.solve(lhs, q.reshape(-1)).reshape(n, n)


def wind_series(
    models: WindModel | tuple[WindModel, ...], duration_s: float, dt_s: float, seed: int = 0
) -> WindSeries:
    """The sum of one or more wind models sampled every ``dt_s`` over ``duration_s``."""
    _require(_finite(duration_s) and duration_s >= 0.0, "series", "duration_s", "must be >= 0")
    _require(_finite(dt_s) and dt_s > 0.0, "series", "dt_s", "must be > 0")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise PlantError("wind series", "must be a non-negative integer", "seed")
    parts = models if isinstance(models, tuple) else (models,)
    n = math.floor(duration_s / dt_s + 1e-9) + 1
    streams = np.random.SeedSequence(seed).spawn(len(parts))
    total = np.zeros((n, 3))
    for model, stream in zip(parts, streams, strict=True):
        rng = np.random.Generator(np.random.PCG64(stream))
        if isinstance(model, SteadyWind):
            total += _steady(model, n)
        elif isinstance(model, TurningWind):
            total += _turning(model, n, dt_s, rng)
        elif isinstance(model, DrydenWind):
            total += _dryden(model, n, dt_s, rng)
        else:
            raise PlantError("wind series", "unknown wind model", type(model).__name__)
    return WindSeries(dt_s, total)
