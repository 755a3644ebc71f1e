"""The one reader of user files: text limits and strict YAML, each refusal in the caller's error type."""

from __future__ import annotations

import pytest

from smoothflight.errors import RuleError
from smoothflight.user_files import parse_strict_yaml, read_parameter_file, read_user_text


class LayerError(RuleError):
    """Stands for a layer's own error type."""


def test_text_is_utf8_with_an_optional_bom(tmp_path):
    path = tmp_path / "f.yaml"
    path.write_bytes("\ufeffa: é\n".encode())
    assert read_user_text(path, LayerError, "test file", 100) == "a: é\n"


@pytest.mark.parametrize(
    ("content", "rule"),
    [
        (b"a: 1\n\xff\n", "not UTF-8 text (byte 5: 0xff)"),
        (b"a: 1\x00\n", "contains NUL bytes: not a text test file"),
        (b"a: " + b"1" * 200, "file is 203 bytes; test files are limited to 100 bytes"),
    ],
)
def test_bad_text_is_refused_with_the_callers_error(tmp_path, content, rule):
    path = tmp_path / "f.yaml"
    path.write_bytes(content)
    with pytest.raises(LayerError) as info:
        read_user_text(path, LayerError, "test file", 100)
    assert str(info.value) == f"{path}: {rule}"


def test_a_missing_file_and_a_directory(tmp_path):
    with pytest.raises(LayerError, match="no such file"):
        read_user_text(tmp_path / "absent.yaml", LayerError, "test file", 100)
    with pytest.raises(LayerError, match="is a directory, not a test file"):
        read_user_text(tmp_path, LayerError, "test file", 100)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: 1\nb: 2\na: 3\n", "src: line 3: not valid YAML: duplicate key 'a'"),
        ("a: [1, 2\n", "src: line 2: not valid YAML: did not find expected ',' or ']'"),
        ("? [1, 2]\n: x\n", "src: line 1: not valid YAML: a mapping key must be a plain value"),
        ("a:\n\t- 1\n", "src: line 2: not valid YAML: tabs are not allowed in YAML; use spaces"),
        ("a:\n  b: 1\n\tc: 2\n", "src: line 3: not valid YAML: tabs are not allowed in YAML; use spaces"),
    ],
)
def test_strict_yaml_refuses_with_the_line(text, message):
    with pytest.raises(LayerError) as info:
        parse_strict_yaml(text, "src", LayerError)
    assert str(info.value) == message


def test_tabs_the_parser_reads_as_separation_are_accepted():
    assert parse_strict_yaml("a: 'x\tb'\nc:\t[1,\t2]\n", "src", LayerError) == {"a": "x\tb", "c": [1, 2]}


def test_strict_yaml_reads_exponents_without_a_dot_as_numbers():
    """YAML 1.2 and JSON read 1e3 as a number; PyYAML's YAML 1.1 would give the string '1e3'."""
    assert parse_strict_yaml("a: 1e3\nb: -2.5E-2\nc: '1e3'\n", "src", LayerError) == {
        "a": 1000.0, "b": -0.025, "c": "1e3"
    }


def test_a_packaged_parameter_file_is_named_by_its_package_path():
    document, source = read_parameter_file(None, "sensors.yaml", LayerError)
    assert source == "smoothflight/data/sensors.yaml"
    assert isinstance(document, dict) and "imu" in document
