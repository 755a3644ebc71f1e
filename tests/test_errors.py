"""The project's error types: one line, naming the source, the item and the rule."""

from __future__ import annotations

from smoothflight.errors import RuleError


def test_a_rule_error_names_the_source_the_item_and_the_rule():
    assert str(RuleError("m.yaml", "must be a number", "waypoints[2].v")) == (
        "m.yaml: waypoints[2].v: must be a number"
    )
    assert str(RuleError("m.yaml", "is empty")) == "m.yaml: is empty"


def test_an_item_with_a_line_break_from_the_users_file_is_shown_as_its_repr():
    # A key "\n" under imu (the fuzzer's find) made the sensor file's refusal two lines.
    message = str(RuleError("s.yaml", "unknown parameter", "imu.\n"))
    assert message == "s.yaml: 'imu.\\n': unknown parameter" and "\n" not in message
