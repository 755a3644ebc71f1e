"""Faults in flight as frozen values, and what each does to one tick of the loop.

A flight's faults are one ``Faults`` value in ``SimSettings``; the loop prepares it once
(:func:`prepare`) and applies it at four marked points of the tick:

- wind: discrete gusts (``plant.gusts``) and Dryden turbulence (``plant.wind.DrydenWind``) added
  to the paper's turning wind (:func:`disturbance`);
- actuators: reduced travel (``Saturation``) and a stuck servo (``StuckActuator``) act on the
  autopilot's δ before the plant (:func:`actuate`);
- engine: ``PowerLoss`` cuts the engine's maximum power to a fraction from a time on, through the
  plant's parameter vector (:func:`plant_params`);
- sensing: white noise and a constant bias on the state the FSM and the autopilot fly on
  (:func:`sense`); the plant, the log and the safety envelope keep the true state;
- sensors: an outage silences the GPS, the magnetometer or the barometer for a window
  (``SensorOutage``); the EKF then runs without that sensor's readings (sim/estimator.py).

Random draws (turbulence, noise) come from their own child streams of the run's seed, so adding a
fault never changes the paper's wind, and the same seed and faults give the same flight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from smoothflight.control.manual import Sticks
from smoothflight.errors import SmoothflightError
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.gusts import Gust, gust_series
from smoothflight.plant.wind import DrydenWind, wind_series

CHANNELS = Sticks._fields
"""col, lon, lat, ped, t: the five inputs δ, in the order of ``Sticks``."""
MAIN_CHANNELS = ("col", "lon", "lat", "ped")

MAX_W20_MPS = 23.2
"""MIL-F-8785C's severe low-altitude turbulence (45 kt at 20 ft): the strongest accepted."""

TURBULENCE_LEVELS = {"light": 7.7, "moderate": 15.4, "severe": MAX_W20_MPS}
"""W20 (m/s) of MIL-F-8785C's low-altitude light, moderate and severe turbulence (15, 30, 45 kt)."""

NOISE_STREAM = 100
TURBULENCE_STREAM = 101
"""Spawn keys of the fault streams under the run's seed (the wind models use keys 0, 1, …)."""

SENSED_GROUPS = {
    "pos": (st.X, st.Y, st.Z),
    "vel": (st.U, st.V, st.W),
    "att": (st.PHI, st.THETA, st.PSI),
    "rate": (st.P, st.Q, st.R),
}
"""The navigation states a sensor error acts on, by group (body velocities and rates, NED position)."""
SENSED_STATES = (*(st.STATE_NAMES[j] for group in SENSED_GROUPS.values() for j in group), "Omega")
OUTAGE_SENSORS = ("gps", "mag", "baro")
"""The sensors an outage can silence (``SensorOutage``)."""


class FaultError(SmoothflightError):
    """A fault description that breaks a rule; the message names the fault, the item and the rule."""

    def __init__(self, fault: str, item: str, rule: str) -> None:
        super().__init__(f"{fault}: {item}: {rule}")


def _check(ok: bool, fault: str, item: str, rule: str) -> None:
    if not ok:
        raise FaultError(fault, item, rule)


def _start(fault: str, value: float) -> None:
    ok = math.isfinite(value) and value >= 0.0
    _check(ok, fault, "start_s", f"must be finite and >= 0 s, got {value!r}")


@dataclass(frozen=True)
class Turbulence:
    """MIL-F-8785C low-altitude Dryden turbulence of wind speed W20 at 20 ft (light 7.7 m/s, moderate
    15.4 m/s); frozen reference airspeed and altitude (``plant.wind.DrydenWind``)."""

    w20_mps: float
    airspeed_mps: float = 5.0
    altitude_m: float = 10.0

    def __post_init__(self) -> None:
        _check(math.isfinite(self.w20_mps) and 0.0 <= self.w20_mps <= MAX_W20_MPS, "turbulence", "w20_mps",
               f"must lie in [0, {MAX_W20_MPS:g}] m/s, got {self.w20_mps!r}")
        _check(math.isfinite(self.airspeed_mps) and self.airspeed_mps > 0.0, "turbulence", "airspeed_mps",
               f"must be finite and > 0 m/s, got {self.airspeed_mps!r}")
        _check(math.isfinite(self.altitude_m) and 0.0 < self.altitude_m <= 304.8, "turbulence", "altitude_m",
               f"must lie in (0, 304.8] m (the low-altitude form), got {self.altitude_m!r}")

    def model(self) -> DrydenWind:
        return DrydenWind(w20_mps=self.w20_mps, altitude_m=self.altitude_m, airspeed_mps=self.airspeed_mps)


@dataclass(frozen=True)
class Saturation:
    """The servos of ``channels`` reach only |δ| ≤ ``limit`` (a binding linkage, a weak servo)."""

    limit: float
    channels: tuple[str, ...] = MAIN_CHANNELS
    start_s: float = 0.0

    def __post_init__(self) -> None:
        _check(math.isfinite(self.limit) and 0.0 < self.limit <= 1.0, "saturation", "limit",
               f"must lie in (0, 1], got {self.limit!r}")
        _check(bool(self.channels) and set(self.channels) <= set(CHANNELS), "saturation", "channels",
               f"must be some of {', '.join(CHANNELS)}, got {self.channels!r}")
        _start("saturation", self.start_s)


@dataclass(frozen=True)
class StuckActuator:
    """From ``start_s`` the servo of ``channel`` stays at ``value`` (None: where it was then)."""

    channel: str
    start_s: float
    value: float | None = None

    def __post_init__(self) -> None:
        _check(self.channel in CHANNELS, "stuck actuator", "channel",
               f"must be one of {', '.join(CHANNELS)}, got {self.channel!r}")
        _start("stuck actuator", self.start_s)
        if self.value is not None:
            _check(math.isfinite(self.value) and abs(self.value) <= 1.0, "stuck actuator", "value",
                   f"must lie in [-1, 1], got {self.value!r}")


@dataclass(frozen=True)
class PowerLoss:
    """From ``start_s`` the engine gives at most ``fraction`` of its maximum power (S1 Eq. 15.25's P_max)."""

    start_s: float
    fraction: float

    def __post_init__(self) -> None:
        _start("power loss", self.start_s)
        _check(math.isfinite(self.fraction) and 0.0 <= self.fraction <= 1.0, "power loss", "fraction",
               f"must lie in [0, 1], got {self.fraction!r}")


@dataclass(frozen=True)
class StateNoise:
    """White Gaussian noise, standard deviation per axis, on the state flown on (every tick)."""

    position_m: float = 0.0
    velocity_mps: float = 0.0
    attitude_rad: float = 0.0
    rate_rad_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ("position_m", "velocity_mps", "attitude_rad", "rate_rad_s"):
            value = getattr(self, name)
            ok = math.isfinite(value) and value >= 0.0
            _check(ok, "state noise", name, f"must be finite and >= 0, got {value!r}")

    @property
    def std(self) -> tuple[float, float, float, float]:
        """In ``SENSED_GROUPS`` order: pos, vel, att, rate."""
        return (self.position_m, self.velocity_mps, self.attitude_rad, self.rate_rad_s)


@dataclass(frozen=True)
class StateBias:
    """Constant offsets (SI, radians) on named states of ``SENSED_STATES``, e.g. (("z", 0.5),), from
    ``start_s`` on (a bias present on the ground is absorbed by the autopilot's bumpless start)."""

    offsets: tuple[tuple[str, float], ...]
    start_s: float = 0.0

    def __post_init__(self) -> None:
        _start("state bias", self.start_s)
        for name, value in self.offsets:
            _check(name in SENSED_STATES, "state bias", name, f"must be one of {', '.join(SENSED_STATES)}")
            _check(math.isfinite(value), "state bias", name, f"must be finite, got {value!r}")


@dataclass(frozen=True)
class SensorOutage:
    """From ``start_s`` for ``duration_s`` (inf: to the end) ``sensor`` delivers nothing: a GPS
    dropout, a magnetometer or barometer that failed. The IMU has no outage: it drives the EKF's
    prediction, and a vehicle without it cannot fly."""

    sensor: str
    start_s: float
    duration_s: float = math.inf

    def __post_init__(self) -> None:
        _check(self.sensor in OUTAGE_SENSORS, "sensor outage", "sensor",
               f"must be one of {', '.join(OUTAGE_SENSORS)}, got {self.sensor!r}")
        _start("sensor outage", self.start_s)
        _check(not math.isnan(self.duration_s) and self.duration_s > 0.0, "sensor outage", "duration_s",
               f"must be > 0 s (inf: to the end), got {self.duration_s!r}")

    def ticks(self, ts: float) -> tuple[int, float]:
        """[first, end): the ticks at which the sensor delivers nothing (end inf: to the end)."""
        end = math.inf if math.isinf(self.duration_s) else tick_of(self.start_s + self.duration_s, ts)
        return tick_of(self.start_s, ts), end


@dataclass(frozen=True)
class Faults:
    """Everything that goes wrong in one flight; the default is a fault-free flight."""

    gusts: tuple[Gust, ...] = ()
    turbulence: Turbulence | None = None
    saturation: Saturation | None = None
    stuck: tuple[StuckActuator, ...] = ()
    power_loss: PowerLoss | None = None
    noise: StateNoise | None = None
    bias: StateBias | None = None
    outages: tuple[SensorOutage, ...] = ()

    @property
    def active(self) -> bool:
        return any((self.gusts, self.turbulence, self.saturation, self.stuck, self.power_loss, self.noise,
                    self.bias, self.outages))

    def describe(self) -> dict:
        """The faults as plain JSON values for the log's metadata (only those present)."""
        out: dict = {}
        if self.gusts:
            out["gusts"] = [_plain(g) for g in self.gusts]
        for name in ("turbulence", "saturation", "power_loss", "noise", "bias"):
            value = getattr(self, name)
            if value is not None:
                out[name] = _plain(value)
        if self.stuck:
            out["stuck"] = [_plain(s) for s in self.stuck]
        if self.outages:
            out["outages"] = [_plain(o) for o in self.outages]
        return out


def _plain(value) -> dict:
    out = {}
    for name in value.__dataclass_fields__:
        item = getattr(value, name)
        out[name] = item if not isinstance(item, float) or math.isfinite(item) else str(item)
    return out


def disturbance(faults: Faults, rows: int, ts: float, seed: int) -> np.ndarray | None:
    """Gusts plus turbulence, (rows, 3) NED m/s held over each tick; None when there are none."""
    if not faults.gusts and faults.turbulence is None:
        return None
    total = gust_series(faults.gusts, rows, ts)
    if faults.turbulence is not None:
        stream = _stream_seed(seed, TURBULENCE_STREAM)
        total += wind_series(faults.turbulence.model(), (rows - 1) * ts, ts, stream).ned_mps[:rows]
    return total


def _stream_seed(seed: int, key: int) -> int:
    """An integer seed of the run seed's child stream ``key`` (for APIs that take an int)."""
    return int(np.random.SeedSequence(seed, spawn_key=(key,)).generate_state(1, np.uint64)[0] >> 1)


def plant_params(faults: Faults, params: np.ndarray) -> np.ndarray | None:
    """The plant's parameter vector after a power loss (P_max, and P_idle if above it, cut); None without."""
    loss = faults.power_loss
    if loss is None:
        return None
    degraded = params.copy()
    degraded[prm.P_MAX] = loss.fraction * params[prm.P_MAX]
    degraded[prm.P_IDLE] = min(params[prm.P_IDLE], degraded[prm.P_MAX])
    return degraded


def tick_of(t_s: float, ts: float) -> int:
    """The first tick k with k T_s ≥ t (within 1e-9 s)."""
    return math.ceil(t_s / ts - 1e-9)


@dataclass(frozen=True)
class Actuators:
    """Saturation and stuck servos, prepared for the tick: channel index, first tick, value."""

    limit: float
    limited: tuple[int, ...]
    limit_tick: int
    stuck: tuple[tuple[int, int, float | None], ...]


@dataclass
class ActuatorState:
    """The value each stuck servo froze at (filled on its first stuck tick)."""

    frozen: dict[int, float] = field(default_factory=dict)


def actuators(faults: Faults, ts: float) -> Actuators | None:
    """The actuator faults of ``faults`` for :func:`actuate`; None when there are none."""
    if faults.saturation is None and not faults.stuck:
        return None
    sat = faults.saturation
    limited: tuple[int, ...]
    limit, limited, limit_tick = 1.0, (), 0
    if sat is not None:
        limited = tuple(CHANNELS.index(c) for c in sat.channels)
        limit, limit_tick = sat.limit, tick_of(sat.start_s, ts)
    stuck = tuple((CHANNELS.index(s.channel), tick_of(s.start_s, ts), s.value) for s in faults.stuck)
    return Actuators(limit, limited, limit_tick, stuck)


def actuate(faults: Actuators, state: ActuatorState, commanded: Sticks, k: int) -> Sticks:
    """δ the plant gets at tick k: the command, clipped to the reduced travel, stuck servos held."""
    delta = list(commanded)
    if k >= faults.limit_tick:
        limit = faults.limit
        for j in faults.limited:
            delta[j] = limit if delta[j] > limit else -limit if delta[j] < -limit else delta[j]
    for j, first, value in faults.stuck:
        if k >= first:
            if j not in state.frozen:
                state.frozen[j] = value if value is not None else max(-1.0, min(1.0, delta[j]))
            delta[j] = state.frozen[j]
    return Sticks(*delta)


@dataclass(frozen=True)
class Sensing:
    """Bias and noise on the sensed states, drawn for the whole run: ``noise[k]`` at tick k."""

    bias: tuple[tuple[int, float], ...]
    bias_tick: int
    indices: tuple[int, ...]
    noise: np.ndarray | None


def sensing(faults: Faults, rows: int, seed: int, ts: float) -> Sensing | None:
    """The sensor errors of ``faults`` for :func:`sense`; None when there are none."""
    if faults.noise is None and faults.bias is None:
        return None
    bias = tuple((st.STATE_NAMES.index(n), v) for n, v in faults.bias.offsets) if faults.bias else ()
    indices: tuple[int, ...] = ()
    noise = None
    if faults.noise is not None:
        indices = tuple(j for group in SENSED_GROUPS.values() for j in group)
        std = np.repeat(np.asarray(faults.noise.std), 3)
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(NOISE_STREAM,))))
        noise = rng.standard_normal((rows, len(indices))) * std
    bias_tick = tick_of(faults.bias.start_s, ts) if faults.bias else 0
    return Sensing(bias, bias_tick, indices, noise)


def sense(errors: Sensing, xs: list[float], k: int) -> list[float]:
    """The state as the FSM and autopilot see it at tick k: x + bias + noise_k."""
    seen = list(xs)
    if k >= errors.bias_tick:
        for j, value in errors.bias:
            seen[j] += value
    if errors.noise is not None:
        for j, value in zip(errors.indices, errors.noise[k].tolist(), strict=True):
            seen[j] += value
    return seen
