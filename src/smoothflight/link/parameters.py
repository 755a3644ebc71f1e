"""The MAVLink parameter protocol, vehicle side (mavlink.io "Parameter Protocol").

A small honest set: each parameter reads a value the live vehicle flies with and a set takes
effect on the vehicle, or is refused: the unchanged value is echoed and a STATUSTEXT says why.
PARAM_REQUEST_LIST answers every PARAM_VALUE with its index and the count, PARAM_REQUEST_READ one
by name or index, PARAM_SET the value in force after the set.

Types as PX4 gives them: REAL32, and INT32 for the smoothing configuration, its bytes carried in
``param_value`` (PX4's byte-wise encoding, MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE). A set of
an INT32 is also read as a C cast (the float 3.0 for 3) when the bytes name no valid value: the
two readings never both give a valid small whole number, so clients of either kind are understood.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Protocol

from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.errors import SmoothflightError
from smoothflight.link.statustext import StatusText
from smoothflight.mission import V_EPSILON, Settings
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.loop import SimSettings
from smoothflight.trajectory.plan import PlanOptions

__all__ = [
    "CONFIGURATION_NAMES",
    "HANDLED",
    "ID_BYTES",
    "ParameterVehicle",
    "Parameters",
    "int32_bytes",
]

ID_BYTES = 16
"""PARAM_VALUE.param_id: 16 characters, NUL-padded when shorter."""

HANDLED = frozenset({"PARAM_REQUEST_LIST", "PARAM_REQUEST_READ", "PARAM_SET"})
"""The message types :meth:`Parameters.handle` answers."""

CONFIGURATION_NAMES = tuple(CONFIGURATIONS)
"""SF_CONFIG's values: 0 nn, 1 nr, 2 sn, 3 sr, 4 ss (§7.1, in the paper's order)."""

REAL32 = mavlink2.MAV_PARAM_TYPE_REAL32
INT32 = mavlink2.MAV_PARAM_TYPE_INT32


class ParameterVehicle(Protocol):
    """What the parameters read and set on the vehicle (``sim.live.LiveVehicle``)."""

    takeoff_alt_m: float
    return_alt_m: float
    cruise_speed_mps: float
    options: PlanOptions
    settings: SimSettings


class _Rejected(SmoothflightError):
    """A value outside a parameter's range, refused before it reaches the vehicle."""


@dataclass(frozen=True)
class _Parameter:
    name: str
    kind: int
    read: Callable[[ParameterVehicle], float]
    write: Callable[[ParameterVehicle, float], None] | None
    fixed: str = ""
    """Why a read-only parameter cannot be set."""


def int32_bytes(value: int) -> float:
    """The float whose 4 bytes are the int32 ``value`` (PX4's byte-wise encoding)."""
    return struct.unpack("<f", struct.pack("<i", value))[0]


def _bytes_int32(value: float) -> int:
    return struct.unpack("<i", struct.pack("<f", value))[0]


def _range(name: str, value: float, low: float, high: float, unit: str, low_open: bool = True) -> float:
    """``value`` if in (low, high] (or [low, high]), else a refusal naming the range."""
    inside = math.isfinite(value) and (low < value if low_open else low <= value) and value <= high
    if not inside:
        bracket = "(" if low_open else "["
        raise _Rejected(f"{name}: must lie in {bracket}{low:g}, {high:g}] {unit}, got {value:g}")
    return value


def _configuration(options: PlanOptions) -> int:
    """The index of the §7.1 configuration ``options`` fly, or −1 for other options."""
    for index, configuration in enumerate(CONFIGURATIONS.values()):
        same = (options.position, options.speed) == (configuration.position, configuration.speed)
        if same and options.alpha == configuration.options().alpha:
            return index
    return -1


def _set_takeoff_alt(vehicle: ParameterVehicle, value: float) -> None:
    vehicle.takeoff_alt_m = value


def _set_return_alt(vehicle: ParameterVehicle, value: float) -> None:
    vehicle.return_alt_m = _range("RTL_RETURN_ALT", value, 0.0, MAX_ALT_M, "m")


def _set_cruise(vehicle: ParameterVehicle, value: float) -> None:
    vehicle.cruise_speed_mps = _range("MPC_XY_CRUISE", value, V_EPSILON, Settings().max_speed_mps, "m/s")


def _set_configuration(vehicle: ParameterVehicle, value: float) -> None:
    index = int(value)
    configuration = CONFIGURATIONS[CONFIGURATION_NAMES[index]]
    vehicle.options = configuration.options(vehicle.options.ends)


def _set_wind(vehicle: ParameterVehicle, value: float) -> None:
    wind = _range("SF_WIND_SPD", value, 0.0, MAX_WIND_MPS, "m/s", low_open=False)
    vehicle.settings = replace(vehicle.settings, wind_mps=wind)


def _set_hover(vehicle: ParameterVehicle, value: float) -> None:
    hold = _range("SF_HOVER_T", value, 0.0, MAX_HOVER_S, "s", low_open=False)
    settings = vehicle.settings
    vehicle.settings = replace(settings, fsm=replace(settings.fsm, rejoin_hold_s=hold))


MAX_ALT_M = 100.0
"""Highest return altitude a set may ask for (m), as the vehicle's takeoff altitude."""
MAX_WIND_MPS = 10.0
"""Strongest wind a set may ask for (m/s): the §7 wind is 1 m/s, the fastest trim 14.5 m/s."""
MAX_HOVER_S = 60.0
"""Longest rejoin hover a set may ask for (s)."""

_BASE = (
    _Parameter("MIS_TAKEOFF_ALT", REAL32, lambda v: v.takeoff_alt_m, _set_takeoff_alt),
    _Parameter("RTL_RETURN_ALT", REAL32, lambda v: v.return_alt_m, _set_return_alt),
    _Parameter("MPC_XY_CRUISE", REAL32, lambda v: v.cruise_speed_mps, _set_cruise),
    _Parameter("SF_CONFIG", INT32, lambda v: _configuration(v.options), _set_configuration),
    _Parameter("SF_WIND_SPD", REAL32, lambda v: v.settings.wind_mps, _set_wind),
    _Parameter("SF_HOVER_T", REAL32, lambda v: v.settings.fsm.rejoin_hold_s, _set_hover),
)
"""Takeoff height (m); return height (m); cruise speed (m/s: the default speed of an uploaded
mission and of the return); smoothing configuration; wind speed (m/s, from the next flight);
hover time (s) once stopped before a plan is rejoined (after a hold, a new mission, the pilot)."""


def _constant(value: float) -> Callable[[ParameterVehicle], float]:
    return lambda vehicle: value


def _schedule_parameters(schedules: Mapping[str, tuple[tuple[float, str], ...]]) -> tuple[_Parameter, ...]:
    """SF_GS_<NAME>_<k>: design speed k (from 1) of each speed-scheduled gain set, read-only."""
    parameters = []
    for name, points in schedules.items():
        for k, (speed, set_name) in enumerate(points, start=1):
            suffix = f"_{k}"
            stem = f"SF_GS_{name.upper()}"[: ID_BYTES - len(suffix)]
            why = (
                f"the gain set {set_name} is designed at {speed:g} m/s; design new gains"
                " (smoothflight design) and serve them with --gains"
            )
            parameters.append(_Parameter(stem + suffix, REAL32, _constant(speed), None, why))
    return tuple(parameters)


class Parameters:
    """The vehicle's parameter micro-service (system ``sysid``, component ``compid``).

    ``schedules`` are the speed-scheduled gain sets of the autopilot the vehicle flies
    (``GainTable.speed_schedules``), shown read-only."""

    def __init__(
        self,
        vehicle: ParameterVehicle,
        schedules: Mapping[str, tuple[tuple[float, str], ...]],
        sysid: int = 1,
        compid: int = mavlink2.MAV_COMP_ID_AUTOPILOT1,
        statustext: StatusText | None = None,
    ) -> None:
        self.vehicle = vehicle
        self.sysid = sysid
        self.compid = compid
        self._text = statustext or StatusText()
        self._parameters = _BASE + _schedule_parameters(schedules)
        names = [p.name for p in self._parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"parameter names must differ: {names}")
        self._index = {name: k for k, name in enumerate(names)}

    @property
    def names(self) -> tuple[str, ...]:
        """The parameters in index order."""
        return tuple(p.name for p in self._parameters)

    def value(self, name: str) -> float:
        """The parameter's value as a number (INT32 ones as the whole number)."""
        return float(self._parameters[self._index[name]].read(self.vehicle))

    def handle(self, msg: mavlink2.MAVLink_message, now_s: float) -> list[mavlink2.MAVLink_message]:
        """The answer to one parameter message addressed to this vehicle (others: no answer)."""
        kind = msg.get_type()
        addressed = msg.target_system == self.sysid and msg.target_component in (0, self.compid)
        if kind not in HANDLED or not addressed:
            return []
        if kind == "PARAM_REQUEST_LIST":
            return [self._value(k) for k in range(len(self._parameters))]
        index = self._find(msg.param_id, msg.param_index if kind == "PARAM_REQUEST_READ" else -1)
        if index is None:
            if kind == "PARAM_SET":
                reason = f"parameter {_name(msg.param_id)}: no such parameter"
                return self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason)
            return []
        if kind == "PARAM_REQUEST_READ":
            return [self._value(index)]
        return self._set(index, msg.param_value)

    def poll(self, now_s: float) -> list[mavlink2.MAVLink_message]:
        """Nothing: the vehicle side of the parameter protocol has no timeouts (the client
        repeats what it misses)."""
        return []

    def _find(self, param_id: str | bytes, index: int) -> int | None:
        if index >= 0:
            return index if index < len(self._parameters) else None
        return self._index.get(_name(param_id))

    def _set(self, index: int, raw: float) -> list[mavlink2.MAVLink_message]:
        parameter = self._parameters[index]
        try:
            if parameter.write is None:
                raise _Rejected(f"{parameter.name}: read-only: {parameter.fixed}")
            parameter.write(self.vehicle, self._decode(parameter, raw))
        except SmoothflightError as error:
            reason = str(error) if str(error).startswith(parameter.name) else f"{parameter.name}: {error}"
            return [self._value(index), *self._text.messages(mavlink2.MAV_SEVERITY_ERROR, reason)]
        return [self._value(index)]

    def _decode(self, parameter: _Parameter, raw: float) -> float:
        if parameter.kind == REAL32:
            return raw
        count = len(CONFIGURATION_NAMES)
        for candidate in (_bytes_int32(raw), raw):
            if math.isfinite(candidate) and candidate == int(candidate) and 0 <= candidate < count:
                return float(candidate)
        names = ", ".join(CONFIGURATION_NAMES)
        shown = f"{_bytes_int32(raw)} (or {raw:g} as a float)"
        raise _Rejected(f"{parameter.name}: must be 0-{count - 1} ({names}), got {shown}")

    def _value(self, index: int) -> mavlink2.MAVLink_param_value_message:
        parameter = self._parameters[index]
        value = parameter.read(self.vehicle)
        wire = int32_bytes(int(value)) if parameter.kind == INT32 else float(value)
        return mavlink2.MAVLink_param_value_message(
            parameter.name.encode("ascii"), wire, parameter.kind, len(self._parameters), index
        )


def _name(param_id: str | bytes) -> str:
    """A param_id as received: pymavlink gives str (cut at the first NUL) or bytes."""
    text = param_id.decode("ascii", "replace") if isinstance(param_id, bytes) else param_id
    return text.split("\0", 1)[0]
