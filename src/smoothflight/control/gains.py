"""The autopilot's parameters as data: ``data/gains.yaml``, ``data/rotor_speed.yaml``,
``data/spin.yaml`` ↔ ``AutopilotConfig``.

``gains.yaml`` holds the gain sets (one PidGains per loop), the sets scheduled on speed (design
speeds and the set designed at each), which set each flight mode uses, the
transition time, the output limits and anti-windup constants, the hover trim and the design
inputs it was generated from (``smoothflight design`` regenerates it).
``rotor_speed.yaml`` holds the climb loop flown on rotor speed when the collective is stuck (its
gains, Ω_c range and feed-forward, with their derivation), outside the generated file;
``spin.yaml`` the spin flown when a cyclic is stuck (its rates and gains; the rate loops'
feed-forward uses the design model's K_roll and K_pitch from ``gains.yaml``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from smoothflight.control.autopilot import LOOPS, AutopilotConfig, RotorSpeedClimb, SpinSteering, Trim
from smoothflight.control.manual import Sticks
from smoothflight.control.pid import ControlError, PidGains, PidLimits, check_gains, check_limits
from smoothflight.control.schedule import MODE_NAMES, GainTable
from smoothflight.user_files import parameter_float, read_parameter_file

GAINS_FILE = "gains.yaml"
ROTOR_SPEED_FILE = "rotor_speed.yaml"
SPIN_FILE = "spin.yaml"


def _number(source: str, item: str, value: Any) -> float:
    return parameter_float(value, source, item, ControlError)


def _mapping(source: str, item: str, value: Any, keys: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ControlError(source, "must be a mapping", item)
    missing = [k for k in keys if k not in value]
    unknown = [k for k in value if k not in keys]
    if missing:
        raise ControlError(source, f"missing {', '.join(missing)}", item)
    if unknown:
        raise ControlError(source, f"unknown key {unknown[0]!r}", item)
    return value


def _sticks(source: str, item: str, value: Any) -> Sticks:
    raw = _mapping(source, item, value, Sticks._fields)
    sticks = Sticks(*(_number(source, f"{item}.{k}", raw[k]) for k in Sticks._fields))
    for k, v in zip(Sticks._fields, sticks, strict=True):
        if abs(v) > 1.0:
            raise ControlError(source, f"must lie in [−1, 1], got {v!r}", f"{item}.{k}")
    return sticks


TOP_KEYS = (
    "sample_time_s",
    "gravity_m_s2",
    "transition_s",
    "yaw_rate_ff_max_radps",
    "modes",
    "trim",
    "ground",
    "limits",
    "sets",
    "speed_schedules",
    "design",
)
TRIM_KEYS = ("sticks", "phi_rad", "theta_rad", "omega_radps", "ped_per_col")
LIMIT_KEYS = ("u_min", "u_max", "tt_s")
ROTOR_SPEED_KEYS = (
    "gains", "limits", "per_climb_radps_per_mps", "per_climb_accel_radps_per_mps2", "climb_accel_ff_max_mps2",
)
SPIN_KEYS = (
    "spin_rate_radps", "spin_accel_radps2", "blend_s", "tilt_gain_per_s", "velocity_gain_per_s",
    "position_gain_per_s", "direction_margin_radps", "direction", "rate_gains", "rate_limits",
)
DESIGN_RATE_KEYS = ("k_roll_radps", "k_pitch_radps")


def _gains(source: str, item: str, value: Any) -> PidGains:
    raw = _mapping(source, item, value, PidGains._fields)
    gains = PidGains(*(_number(source, f"{item}.{k}", raw[k]) for k in PidGains._fields))
    return check_gains(gains, source, item)


def _limits(source: str, item: str, value: Any, h_s: float) -> PidLimits:
    raw = _mapping(source, item, value, LIMIT_KEYS)
    limits = PidLimits(*(_number(source, f"{item}.{k}", raw[k]) for k in LIMIT_KEYS))
    return check_limits(limits, h_s, source, item)


def _speed_schedules(source: str, value: Any) -> dict[str, tuple[tuple[float, str], ...]]:
    """``speed_schedules``: name → list of {speed_mps, set}, the design speeds rising."""
    if not isinstance(value, Mapping):
        raise ControlError(source, "must be a mapping of speed-scheduled gain sets", "speed_schedules")
    schedules = {}
    for name, points in value.items():
        item = f"speed_schedules.{name}"
        if not isinstance(points, list) or not points:
            raise ControlError(source, "must be a non-empty list of {speed_mps, set}", item)
        pairs = []
        for k, point in enumerate(points):
            raw = _mapping(source, f"{item}[{k}]", point, ("speed_mps", "set"))
            speed = _number(source, f"{item}[{k}].speed_mps", raw["speed_mps"])
            pairs.append((speed, str(raw["set"])))
        schedules[str(name)] = tuple(pairs)
    return schedules


def rotor_speed_from_dict(data: Any, source: str, h_s: float, omega_nom: float) -> RotorSpeedClimb:
    """The climb loop on rotor speed from the parsed ``rotor_speed.yaml``; ControlError names
    ``source``, the item and the rule. Its Ω_c range must hold the governor's Ω_nom, which the
    loop follows while the collective flies (a clipped Ω_c there would change every flight)."""
    top = _mapping(source, "", data, ROTOR_SPEED_KEYS)
    limits = _limits(source, "limits", top["limits"], h_s)
    if not limits.u_min <= omega_nom <= limits.u_max:
        raise ControlError(
            source, f"the Ω_c range must hold the trim Ω_c {omega_nom:g} rad/s, got "
            f"[{limits.u_min:g}, {limits.u_max:g}]", "limits",
        )
    feed = [_number(source, k, top[k]) for k in ROTOR_SPEED_KEYS[2:]]
    for key, value in zip(ROTOR_SPEED_KEYS[2:], feed, strict=True):
        if not math.isfinite(value):
            raise ControlError(source, f"must be a finite number, got {value!r}", key)
    return RotorSpeedClimb(_gains(source, "gains", top["gains"]), limits, *feed)


def _positive(source: str, item: str, value: Any) -> float:
    number = _number(source, item, value)
    if not (math.isfinite(number) and number > 0.0):
        raise ControlError(source, f"must be a finite number > 0, got {value!r}", item)
    return number


def design_rates(design: Any, source: str) -> tuple[float, float]:
    """K_roll, K_pitch (steady rate per unit stick) from ``gains.yaml``'s design section."""
    model = design.get("model") if isinstance(design, Mapping) else None
    if not isinstance(model, Mapping):
        raise ControlError(source, "must be a mapping holding the design model", "design.model")
    missing = [k for k in DESIGN_RATE_KEYS if k not in model]
    if missing:
        raise ControlError(source, f"missing {', '.join(missing)}", "design.model")
    roll, pitch = (_positive(source, f"design.model.{k}", model[k]) for k in DESIGN_RATE_KEYS)
    return roll, pitch


def spin_from_dict(data: Any, source: str, h_s: float, k_roll: float, k_pitch: float) -> SpinSteering:
    """The spin flown with a cyclic stuck from the parsed ``spin.yaml``; ControlError names
    ``source``, the item and the rule. Every rate, time and gain must be finite and positive."""
    top = _mapping(source, "", data, SPIN_KEYS)
    rate, accel, blend, tilt, velocity, position, margin = (
        _positive(source, k, top[k]) for k in SPIN_KEYS[:7]
    )
    direction = _number(source, "direction", top["direction"])
    if direction not in (1.0, -1.0):
        rule = f"must be 1 or -1 (the sign of the spin's yaw rate), got {top['direction']!r}"
        raise ControlError(source, rule, "direction")
    rate_gains = _gains(source, "rate_gains", top["rate_gains"])
    if rate_gains.kp < 0.0:
        raise ControlError(
            source, f"Kp must be ≥ 0 (a rate loop damps), got {rate_gains.kp!r}", "rate_gains"
        )
    rate_limits = _limits(source, "rate_limits", top["rate_limits"], h_s)
    return SpinSteering(
        rate, accel, direction, margin, blend, tilt, velocity, position, k_roll, k_pitch, rate_gains,
        rate_limits,
    )


def config_from_dict(
    data: Any, source: str, rotor_speed: Any, rotor_speed_source: str, spin: Any, spin_source: str
) -> AutopilotConfig:
    """An AutopilotConfig from the parsed ``gains.yaml`` (``data``), ``rotor_speed.yaml`` and
    ``spin.yaml``; ControlError names the file, the item and the rule."""
    top = _mapping(source, "", data, TOP_KEYS)
    h_s = _number(source, "sample_time_s", top["sample_time_s"])
    if not (math.isfinite(h_s) and h_s > 0.0):
        raise ControlError(source, f"must be > 0 s, got {h_s!r}", "sample_time_s")
    modes = _mapping(source, "modes", top["modes"], MODE_NAMES)
    sets_raw = top["sets"]
    if not isinstance(sets_raw, Mapping) or not sets_raw:
        raise ControlError(source, "must be a non-empty mapping of gain sets", "sets")
    sets: dict[str, tuple[PidGains, ...]] = {}
    for name, loops in sets_raw.items():
        loops = _mapping(source, f"sets.{name}", loops, LOOPS)
        sets[str(name)] = tuple(_gains(source, f"sets.{name}.{loop}", loops[loop]) for loop in LOOPS)
    schedules = _speed_schedules(source, top["speed_schedules"])
    limits_raw = _mapping(source, "limits", top["limits"], LOOPS)
    limits = [_limits(source, f"limits.{loop}", limits_raw[loop], h_s) for loop in LOOPS]
    trim_raw = _mapping(source, "trim", top["trim"], TRIM_KEYS)
    trim = Trim(
        _sticks(source, "trim.sticks", trim_raw["sticks"]),
        *(_number(source, f"trim.{k}", trim_raw[k]) for k in TRIM_KEYS[1:]),
    )
    try:
        table = GainTable(
            LOOPS,
            sets,
            tuple(str(modes[m]) for m in MODE_NAMES),
            _number(source, "transition_s", top["transition_s"]),
            schedules,
        )
    except ControlError as error:
        raise ControlError(source, error.rule, error.item) from None
    return AutopilotConfig(
        table=table,
        limits=tuple(limits),
        trim=trim,
        ground=_sticks(source, "ground", top["ground"]),
        h_s=h_s,
        g_mps2=_number(source, "gravity_m_s2", top["gravity_m_s2"]),
        yaw_rate_ff_max_radps=_number(source, "yaw_rate_ff_max_radps", top["yaw_rate_ff_max_radps"]),
        rotor_speed=rotor_speed_from_dict(rotor_speed, rotor_speed_source, h_s, trim.omega_radps),
        spin=spin_from_dict(spin, spin_source, h_s, *design_rates(top["design"], source)),
    )


def load_config(
    path: str | Path | None = None,
    rotor_speed_path: str | Path | None = None,
    spin_path: str | Path | None = None,
) -> AutopilotConfig:
    """The packaged ``data/gains.yaml``, ``data/rotor_speed.yaml`` and ``data/spin.yaml`` (or the
    files at ``path``, ``rotor_speed_path`` and ``spin_path``) as an AutopilotConfig."""
    return config_from_dict(
        *read_parameter_file(path, GAINS_FILE, ControlError),
        *read_parameter_file(rotor_speed_path, ROTOR_SPEED_FILE, ControlError),
        *read_parameter_file(spin_path, SPIN_FILE, ControlError),
    )
