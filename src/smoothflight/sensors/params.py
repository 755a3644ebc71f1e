"""Sensor parameters as data (``data/sensors.yaml``): frozen values with units in their names.

Noise densities are continuous-time: a white sequence sampled at ``rate_hz`` has the standard
deviation ``density * sqrt(rate_hz)``; a bias random walk grows by ``walk * sqrt(dt)`` per step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from smoothflight.errors import RuleError
from smoothflight.user_files import parameter_float, read_parameter_file

RATIO_TOLERANCE = 1e-9
"""How close ``rate_imu / rate`` and ``latency * rate_imu`` must be to whole numbers."""


class ParameterFileError(RuleError):
    """A parameter file that breaks a rule; the message names the file, item and rule."""


@dataclass(frozen=True)
class ImuParams:
    """Rate gyro and accelerometer: white noise, turn-on bias and bias random walk per axis."""

    rate_hz: float
    gyro_noise_density_rad_s_per_rthz: float
    gyro_bias_turn_on_rad_s: float
    gyro_bias_walk_rad_s_per_rts: float
    accel_noise_density_m_s2_per_rthz: float
    accel_bias_turn_on_m_s2: float
    accel_bias_walk_m_s2_per_rts: float

    @property
    def period_s(self) -> float:
        return 1.0 / self.rate_hz

    @property
    def gyro_noise_std_rad_s(self) -> float:
        """Standard deviation of one gyro sample's white noise."""
        return self.gyro_noise_density_rad_s_per_rthz * math.sqrt(self.rate_hz)

    @property
    def accel_noise_std_m_s2(self) -> float:
        """Standard deviation of one accelerometer sample's white noise."""
        return self.accel_noise_density_m_s2_per_rthz * math.sqrt(self.rate_hz)


@dataclass(frozen=True)
class GpsParams:
    """GPS position and velocity (NED) with white noise, delivered ``latency_s`` after validity."""

    rate_hz: float
    latency_s: float
    position_noise_horizontal_m: float
    position_noise_vertical_m: float
    velocity_noise_horizontal_m_s: float
    velocity_noise_vertical_m_s: float


@dataclass(frozen=True)
class MagnetometerParams:
    """Tilt-compensated magnetic heading ψ (rad, from north towards east) with white noise."""

    rate_hz: float
    heading_noise_rad: float


@dataclass(frozen=True)
class BarometerParams:
    """Barometric altitude above the home datum (positive up, = −z) with white noise."""

    rate_hz: float
    altitude_noise_m: float


@dataclass(frozen=True)
class SonarParams:
    """Downward sonar: slant range along body z to flat ground, valid only inside its limits (§6.5)."""

    rate_hz: float
    range_noise_m: float
    range_min_m: float
    range_max_m: float
    max_tilt_rad: float


@dataclass(frozen=True)
class SensorParams:
    """The whole suite, as read from one parameter file."""

    imu: ImuParams
    gps: GpsParams
    magnetometer: MagnetometerParams
    barometer: BarometerParams
    sonar: SonarParams

    def decimation(self, rate_hz: float) -> int:
        """IMU ticks per sample of a sensor running at ``rate_hz``."""
        return round(self.imu.rate_hz / rate_hz)

    @property
    def gps_latency_ticks(self) -> int:
        return round(self.gps.latency_s * self.imu.rate_hz)

    def scaled_noise(self, factor: float) -> SensorParams:
        """Every noise, bias and drift magnitude multiplied by ``factor`` (rates and limits kept)."""
        def scale(section: Any) -> Any:
            values = {}
            for spec in fields(section):
                value = getattr(section, spec.name)
                noisy = "noise" in spec.name or "bias" in spec.name
                values[spec.name] = value * factor if noisy else value
            return type(section)(**values)

        return SensorParams(*(scale(getattr(self, spec.name)) for spec in fields(self)))


SECTIONS: dict[str, type] = {
    "imu": ImuParams,
    "gps": GpsParams,
    "magnetometer": MagnetometerParams,
    "barometer": BarometerParams,
    "sonar": SonarParams,
}

DEFAULT_SENSORS_FILE = "sensors.yaml"


def read_section(source: str, name: str, data: Any, cls: type, positive: tuple[str, ...] = ()) -> Any:
    """One mapping → the frozen dataclass ``cls``: every field present, finite, ≥ 0 (> 0 if in
    ``positive``), no unknown keys."""
    if not isinstance(data, Mapping):
        raise ParameterFileError(source, "must be a mapping of parameter: value", name)
    expected = [spec.name for spec in fields(cls)]
    for key in data:
        if key not in expected:
            raise ParameterFileError(source, f"unknown parameter (expected one of {', '.join(expected)})",
                                     f"{name}.{key}")
    values = {}
    for key in expected:
        if key not in data:
            raise ParameterFileError(source, "missing", f"{name}.{key}")
        value = parameter_float(data[key], source, f"{name}.{key}", ParameterFileError)
        if not math.isfinite(value):
            raise ParameterFileError(source, f"must be a finite number, got {value!r}", f"{name}.{key}")
        if value < 0 or (key in positive and value == 0):
            bound = "> 0" if key in positive else ">= 0"
            raise ParameterFileError(source, f"must be {bound}, got {value!r}", f"{name}.{key}")
        values[key] = value
    return cls(**values)


def read_yaml_mapping(path: str | Path | None, default_name: str) -> tuple[str, Mapping]:
    """The top-level mapping of a YAML parameter file (the packaged ``default_name`` if no path)."""
    data, source = read_parameter_file(path, default_name, ParameterFileError)
    if not isinstance(data, Mapping):
        raise ParameterFileError(source, "must be a mapping of sections")
    return source, data


def check_whole(source: str, item: str, value: float, what: str) -> None:
    if value < 1 - RATIO_TOLERANCE or abs(value - round(value)) > RATIO_TOLERANCE * max(1.0, value):
        raise ParameterFileError(source, f"{what} must be a whole number, got {value:.6g}", item)


def load_sensor_params(path: str | Path | None = None) -> SensorParams:
    """Read and check a sensor parameter file; ``None`` reads the packaged ``data/sensors.yaml``."""
    source, data = read_yaml_mapping(path, DEFAULT_SENSORS_FILE)
    for key in data:
        if key not in SECTIONS:
            raise ParameterFileError(source, f"unknown section (expected one of {', '.join(SECTIONS)})", key)
    sections = {}
    for name, cls in SECTIONS.items():
        if name not in data:
            raise ParameterFileError(source, "missing section", name)
        sections[name] = read_section(source, name, data[name], cls, positive=("rate_hz",))
    params = SensorParams(**sections)
    imu_rate = params.imu.rate_hz
    for name in ("gps", "magnetometer", "barometer", "sonar"):
        rate = sections[name].rate_hz
        check_whole(source, f"{name}.rate_hz", imu_rate / rate, f"imu.rate_hz / {name}.rate_hz")
    latency_ticks = params.gps.latency_s * imu_rate
    if params.gps.latency_s > 0:
        check_whole(source, "gps.latency_s", latency_ticks, "gps.latency_s * imu.rate_hz")
    if params.sonar.range_max_m <= params.sonar.range_min_m:
        raise ParameterFileError(source, "must be greater than sonar.range_min_m", "sonar.range_max_m")
    if params.sonar.max_tilt_rad >= math.pi / 2:
        raise ParameterFileError(source, "must be below pi/2 rad", "sonar.max_tilt_rad")
    return params
