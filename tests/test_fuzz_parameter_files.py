"""Property-based fuzzing of the parameter-file loaders — the X-Cell parameters, the
gains, the rotor-speed climb, the spin and the sensors. Whatever the file, the only exception that
may come out is the project's own SmoothflightError, one line starting with the file's path."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.control.gains import load_config
from smoothflight.errors import SmoothflightError
from smoothflight.plant.params import load_params
from smoothflight.sensors.params import load_sensor_params
from tests.test_fuzz_loaders import FUZZ, _yaml_text, damaged

LOADERS: dict[str, Callable[[Path], object]] = {
    "xcell.yaml": load_params,
    "gains.yaml": lambda path: load_config(path),
    "rotor_speed.yaml": lambda path: load_config(rotor_speed_path=path),
    "spin.yaml": lambda path: load_config(spin_path=path),
    "sensors.yaml": load_sensor_params,
}
"""Each packaged parameter file and how a user's copy of it is read."""


def shipped(name: str) -> object:
    return yaml.safe_load(resources.files("smoothflight").joinpath("data", name).read_text())


def read(name: str, path: Path, content: str | bytes) -> None:
    """Write ``content`` to ``path`` and load it as ``name``: it loads, or a one-line SmoothflightError
    naming the file comes out."""
    if isinstance(content, str):
        path.write_text(content, encoding="utf-8")
    else:
        path.write_bytes(content)
    try:
        LOADERS[name](path)
    except SmoothflightError as error:
        message = str(error)
        assert message.startswith(f"{path}: ") and "\n" not in message, message


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_the_packaged_file_loads_from_a_users_copy(tmp_path, name):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(shipped(name)), encoding="utf-8")
    LOADERS[name](path)


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_damaged_parameter_files(tmp_path, name):
    @FUZZ
    @given(document=damaged(shipped(name)))
    def check(document):
        read(name, tmp_path / name, _yaml_text(document))

    check()


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_raw_bytes_and_text_after_a_valid_prefix(tmp_path, name):
    prefix = yaml.safe_dump(shipped(name))[:200]

    @FUZZ
    @given(noise=st.one_of(st.binary(max_size=64), st.text(max_size=64)))
    def check(noise):
        tail = noise if isinstance(noise, bytes) else noise.encode("utf-8", "surrogatepass")
        read(name, tmp_path / name, prefix.encode() + tail)

    check()


@pytest.mark.parametrize(
    ("name", "place"),
    [
        ("xcell.yaml", ("gravity_m_s2", "value")),
        ("gains.yaml", ("transition_s",)),
        ("sensors.yaml", ("imu", "rate_hz")),
    ],
)
def test_an_integer_too_large_for_a_float_is_refused_in_one_line(tmp_path, name, place):
    # The fuzzer's find: 10**400 written out is a YAML int, and float() of it raised OverflowError.
    document = shipped(name)
    parent = document
    for key in place[:-1]:
        parent = parent[key]
    parent[place[-1]] = 10**400
    path = tmp_path / name
    path.write_text(yaml.safe_dump(document), encoding="utf-8")
    with pytest.raises(SmoothflightError, match="integer too large for a float") as info:
        LOADERS[name](path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
