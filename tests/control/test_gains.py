"""``data/gains.yaml`` loading: the shipped file loads, bad files name the item and the rule."""

from __future__ import annotations

import copy

import pytest
import yaml

from smoothflight.control.autopilot import LOOPS
from smoothflight.control.gains import load_config
from smoothflight.control.pid import ControlError
from smoothflight.control.schedule import MODE_NAMES
from smoothflight.errors import SmoothflightError


@pytest.fixture(scope="module")
def shipped():
    from importlib import resources

    return yaml.safe_load(resources.files("smoothflight").joinpath("data", "gains.yaml").read_text())


def test_shipped_file_has_every_mode_and_loop(shipped):
    config = load_config()
    assert config.h_s == 0.02
    assert len(config.limits) == len(LOOPS)
    assert {"takeoff", "hover", "landing"} <= set(config.table.sets)
    assert [speed for speed, _ in config.table.speed_schedules["forward"]] == [0.0, 5.0, 10.0, 14.5]
    named = dict(zip(MODE_NAMES, config.table.mode_sets, strict=True))
    assert named["Takeoff"] == "takeoff" and named["Hover"] == "hover"
    assert named["WP_follow"] == "forward" and named["WP_land"] == "landing"
    assert config.table.sets["hover"][LOOPS.index("roll")].kp == shipped["sets"]["hover"]["roll"]["kp"]


def write(tmp_path, data):
    path = tmp_path / "gains.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    ("edit", "item", "rule"),
    [
        (lambda d: d["sets"]["hover"]["roll"].update(kp="x"), "sets.hover.roll.kp", "must be a number"),
        (lambda d: d["sets"]["hover"]["roll"].update(ti_s=-1.0), "sets.hover.roll", "Ti must be > 0"),
        (lambda d: d["sets"]["hover"].pop("yaw"), "sets.hover", "missing yaw"),
        (lambda d: d["modes"].update(Hover="cruise"), "Hover", "unknown gain set 'cruise'"),
        (lambda d: d["limits"]["gov"].update(u_min=2.0), "limits.gov", "u_min < u_max"),
        (lambda d: d["trim"]["sticks"].update(col=1.5), "trim.sticks.col", "[−1, 1]"),
        (lambda d: d.update(extra=1), None, "unknown key 'extra'"),
        (lambda d: d["speed_schedules"]["forward"][1].update(speed_mps=0.0), "forward", "must rise"),
        (lambda d: d["speed_schedules"]["forward"][0].update(set="x"), "forward", "unknown gain set 'x'"),
        (lambda d: d["speed_schedules"]["forward"][0].pop("set"), "speed_schedules.forward[0]", "missing"),
        (lambda d: d["speed_schedules"].update(hover=[]), "speed_schedules.hover", "non-empty list"),
    ],
)
def test_bad_file_names_the_item_and_rule(tmp_path, shipped, edit, item, rule):
    data = copy.deepcopy(shipped)
    edit(data)
    path = write(tmp_path, data)
    with pytest.raises(ControlError) as info:
        load_config(path)
    message = str(info.value)
    assert isinstance(info.value, SmoothflightError) and "\n" not in message
    assert message.startswith(str(path)) and rule in message
    if item:
        assert f": {item}: " in message


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(ControlError, match="no such file"):
        load_config(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("sets: [unclosed")
    with pytest.raises(ControlError, match="not valid YAML"):
        load_config(bad)
    bad.write_bytes(b"h_s: 0.02\n\xff\xfe\n")
    with pytest.raises(ControlError, match="not UTF-8 text"):
        load_config(bad)
    bad.write_text("h_s: 0.02\nh_s: 0.01\n")
    with pytest.raises(ControlError, match="duplicate key 'h_s'") as info:
        load_config(bad)
    assert str(info.value) == f"{bad}: line 2: not valid YAML: duplicate key 'h_s'"


@pytest.fixture(scope="module")
def rotor_speed():
    from importlib import resources

    return yaml.safe_load(resources.files("smoothflight").joinpath("data", "rotor_speed.yaml").read_text())


def test_the_rotor_speed_loop_loads_with_omega_nom_inside_its_range(rotor_speed):
    config = load_config()
    loop = config.rotor_speed
    assert loop.gains.kp == rotor_speed["gains"]["kp"] and loop.gains.ti_s == rotor_speed["gains"]["ti_s"]
    assert loop.limits.u_min < config.trim.omega_radps < loop.limits.u_max


@pytest.mark.parametrize(
    ("edit", "item", "rule"),
    [
        (lambda d: d["limits"].update(u_min=170.0), "limits", "must hold the trim Ω_c 167"),
        (lambda d: d["limits"].update(tt_s=0.001), "limits", "Tt must be ≥ the sample time"),
        (lambda d: d["gains"].update(ti_s=0.0), "gains", "Ti must be > 0"),
        (lambda d: d.update(per_climb_radps_per_mps=float("nan")), "per_climb_radps_per_mps", "finite"),
        (lambda d: d.pop("climb_accel_ff_max_mps2"), None, "missing climb_accel_ff_max_mps2"),
    ],
)
def test_a_bad_rotor_speed_file_names_the_item_and_rule(tmp_path, rotor_speed, edit, item, rule):
    assert_refused(tmp_path / "rotor_speed.yaml", rotor_speed, edit, "rotor_speed_path", item, rule)


def assert_refused(path, data, edit, keyword, item, rule):
    """``data`` edited, written to ``path`` and loaded as ``keyword``: one line naming the file, the
    item (if any) and the rule."""
    data = copy.deepcopy(data)
    edit(data)
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ControlError) as info:
        load_config(**{keyword: path})
    message = str(info.value)
    assert message.startswith(str(path)) and rule in message and "\n" not in message
    if item:
        assert f": {item}: " in message


@pytest.fixture(scope="module")
def spin():
    from importlib import resources

    return yaml.safe_load(resources.files("smoothflight").joinpath("data", "spin.yaml").read_text())


def test_the_spin_loads_with_the_design_models_rate_gains(shipped, spin):
    steering = load_config().spin
    assert steering.spin_rate_radps == spin["spin_rate_radps"]
    assert steering.rate_gains.kp == spin["rate_gains"]["kp"]
    assert steering.rate_limits.tt_s == spin["rate_limits"]["tt_s"]
    # K_roll and K_pitch are gains.yaml's design model, not a second copy.
    model = shipped["design"]["model"]
    assert (steering.k_roll_radps, steering.k_pitch_radps) == (model["k_roll_radps"], model["k_pitch_radps"])


@pytest.mark.parametrize(
    ("edit", "item", "rule"),
    [
        (lambda d: d.update(spin_rate_radps=0.0), "spin_rate_radps", "must be a finite number > 0"),
        (lambda d: d.update(tilt_gain_per_s=float("inf")), "tilt_gain_per_s", "must be a finite number > 0"),
        (lambda d: d.update(blend_s="1 s"), "blend_s", "must be a number"),
        (lambda d: d.update(direction=0.5), "direction", "must be 1 or -1"),
        (lambda d: d["rate_limits"].update(tt_s=0.001), "rate_limits", "Tt must be ≥ the sample time"),
        (lambda d: d["rate_gains"].update(kp=-0.3), "rate_gains", "Kp must be ≥ 0"),
        (lambda d: d.pop("velocity_gain_per_s"), None, "missing velocity_gain_per_s"),
        (lambda d: d.update(spin_sign=1), None, "unknown key 'spin_sign'"),
    ],
)
def test_a_bad_spin_file_names_the_item_and_rule(tmp_path, spin, edit, item, rule):
    assert_refused(tmp_path / "spin.yaml", spin, edit, "spin_path", item, rule)


def test_a_gains_file_without_the_design_models_roll_rate_is_refused(tmp_path, shipped):
    data = copy.deepcopy(shipped)
    del data["design"]["model"]["k_roll_radps"]
    path = tmp_path / "gains.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ControlError, match=r"design\.model: missing k_roll_radps"):
        load_config(path)
