"""Sensor parameter files: the packaged defaults load, and every broken rule is one clear error."""

from __future__ import annotations

import math

import pytest
import yaml

from smoothflight.errors import SmoothflightError
from smoothflight.sensors.params import ParameterFileError, load_sensor_params, read_yaml_mapping


def write(tmp_path, data) -> str:
    path = tmp_path / "sensors.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return str(path)


def packaged() -> dict:
    return dict(read_yaml_mapping(None, "sensors.yaml")[1])


def test_packaged_file_loads_with_consistent_clock():
    params = load_sensor_params()
    assert params.imu.rate_hz == 50.0
    for rate in (params.gps.rate_hz, params.magnetometer.rate_hz, params.barometer.rate_hz,
                 params.sonar.rate_hz):
        assert params.decimation(rate) * params.imu.period_s == pytest.approx(1.0 / rate)
    assert params.gps_latency_ticks * params.imu.period_s == pytest.approx(params.gps.latency_s)
    assert 5.0 <= params.gps.rate_hz <= 10.0


def test_sample_noise_follows_density():
    imu = load_sensor_params().imu
    assert imu.gyro_noise_std_rad_s == pytest.approx(imu.gyro_noise_density_rad_s_per_rthz * math.sqrt(50.0))


@pytest.mark.parametrize(
    ("edit", "item", "words"),
    [
        (lambda d: d["imu"].pop("rate_hz"), "imu.rate_hz", "missing"),
        (lambda d: d["gps"].update(colour=1), "gps.colour", "unknown parameter"),
        (lambda d: d["barometer"].update(altitude_noise_m=-0.1), "barometer.altitude_noise_m", ">= 0"),
        (lambda d: d["sonar"].update(rate_hz=0), "sonar.rate_hz", "> 0"),
        (lambda d: d["magnetometer"].update(rate_hz=7.0), "magnetometer.rate_hz", "whole number"),
        (lambda d: d["gps"].update(latency_s=0.015), "gps.latency_s", "whole number"),
        (lambda d: d["sonar"].update(range_max_m=0.1), "sonar.range_max_m", "greater than"),
        (
            lambda d: d["imu"].update(gyro_bias_turn_on_rad_s="big"), "imu.gyro_bias_turn_on_rad_s",
            "must be a number",
        ),
        (lambda d: d.pop("sonar"), "sonar", "missing section"),
        (lambda d: d.update(lidar={}), "lidar", "unknown section"),
    ],
)
def test_broken_rules_name_file_item_and_rule(tmp_path, edit, item, words):
    data = packaged()
    data = {key: dict(value) for key, value in data.items()}
    edit(data)
    path = write(tmp_path, data)
    with pytest.raises(ParameterFileError) as caught:
        load_sensor_params(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: {item}: ")
    assert words in message
    assert "\n" not in message
    assert isinstance(caught.value, SmoothflightError)


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(ParameterFileError, match="no such file"):
        load_sensor_params(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("imu: [1, 2\n", encoding="utf-8")
    with pytest.raises(ParameterFileError, match="not valid YAML"):
        load_sensor_params(bad)
    bad.write_text("imu:\n  rate_hz: 100\nimu:\n  rate_hz: 50\n", encoding="utf-8")
    with pytest.raises(ParameterFileError, match="line 3: not valid YAML: duplicate key 'imu'"):
        load_sensor_params(bad)
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n", encoding="utf-8")
    with pytest.raises(ParameterFileError, match="mapping of sections"):
        load_sensor_params(listed)


def test_scaled_noise_scales_noise_only():
    params = load_sensor_params()
    half = params.scaled_noise(0.5)
    assert half.imu.gyro_noise_density_rad_s_per_rthz == 0.5 * params.imu.gyro_noise_density_rad_s_per_rthz
    assert half.imu.accel_bias_walk_m_s2_per_rts == 0.5 * params.imu.accel_bias_walk_m_s2_per_rts
    assert half.gps.position_noise_vertical_m == 0.5 * params.gps.position_noise_vertical_m
    assert half.sonar.range_noise_m == 0.5 * params.sonar.range_noise_m
    assert half.imu.rate_hz == params.imu.rate_hz
    assert half.gps.latency_s == params.gps.latency_s
    assert half.sonar.range_max_m == params.sonar.range_max_m
    assert half.sonar.max_tilt_rad == params.sonar.max_tilt_rad
