"""The parameter micro-service on the real live vehicle, every message through pymavlink's
MAVLink 2 packing and parsing: what a list shows, reads, sets that take effect, refusals.

One flavour only: the service has none. Both of serve's flavours name the parameters as here
(PX4's names and smoothflight's own); ArduPilot's names (WPNAV_SPEED, RTL_ALT) are not served."""

from __future__ import annotations

import struct
from importlib import resources

import pytest
import yaml
from pymavlink.dialects.v20 import common as mavlink2

from smoothflight.link.parameters import ID_BYTES, Parameters, int32_bytes
from smoothflight.mission import Waypoint, make_mission
from smoothflight.sim.live import LiveVehicle
from smoothflight.trajectory.plan import PositionMode, SpeedMode
from tests.link.test_mission_protocol import GCS, VEHICLE, texts, wire

REAL32, INT32 = mavlink2.MAV_PARAM_TYPE_REAL32, mavlink2.MAV_PARAM_TYPE_INT32


def packaged_schedules() -> dict:
    """The speed schedules of data/gains.yaml, read from the file itself."""
    data = yaml.safe_load(resources.files("smoothflight.data").joinpath("gains.yaml").read_text())
    return {
        name: tuple((point["speed_mps"], point["set"]) for point in points)
        for name, points in data["speed_schedules"].items()
    }


@pytest.fixture
def vehicle() -> LiveVehicle:
    return LiveVehicle()


@pytest.fixture
def params(vehicle) -> Parameters:
    return Parameters(vehicle, packaged_schedules())


def send(params: Parameters, msg) -> list:
    return [wire(answer, VEHICLE) for answer in params.handle(wire(msg, GCS), 0.0)]


def set_msg(name: str, value: float, kind: int = REAL32):
    return mavlink2.MAVLink_param_set_message(*VEHICLE, name.encode(), value, kind)


def values(answers) -> list:
    return [m for m in answers if m.get_type() == "PARAM_VALUE"]


def as_int(value: float) -> int:
    return struct.unpack("<i", struct.pack("<f", value))[0]


def test_the_list_shows_every_parameter_with_its_index_and_the_count(params):
    answers = send(params, mavlink2.MAVLink_param_request_list_message(*VEHICLE))
    count = len(answers)
    assert [m.param_index for m in answers] == list(range(count))
    assert {m.param_count for m in answers} == {count}
    shown = {m.param_id: m for m in answers}
    assert all(len(name) <= ID_BYTES for name in shown)
    # the vehicle's defaults (sim.live, sim.loop.SimSettings, fsm.FsmConfig, PlanOptions: sr)
    expected = {
        "MIS_TAKEOFF_ALT": 2.5, "RTL_RETURN_ALT": 10.0, "MPC_XY_CRUISE": 5.0, "SF_WIND_SPD": 1.0,
        "SF_HOVER_T": 2.0, "SF_GS_FORWARD_1": 0.0, "SF_GS_FORWARD_2": 5.0, "SF_GS_FORWARD_3": 10.0,
        "SF_GS_FORWARD_4": 14.5,
    }  # fmt: skip
    for name, value in expected.items():
        assert (shown[name].param_value, shown[name].param_type) == (value, REAL32), name
    config = shown["SF_CONFIG"]
    assert config.param_type == INT32 and as_int(config.param_value) == 3  # sr, byte-wise
    assert set(shown) == {*expected, "SF_CONFIG"}


def test_a_read_by_name_or_index_gives_that_parameter(params):
    (by_name,) = send(params, mavlink2.MAVLink_param_request_read_message(*VEHICLE, b"MPC_XY_CRUISE", -1))
    index = by_name.param_index
    (by_index,) = send(params, mavlink2.MAVLink_param_request_read_message(*VEHICLE, b"", index))
    assert by_name.param_id == by_index.param_id == "MPC_XY_CRUISE" and by_index.param_value == 5.0
    assert send(params, mavlink2.MAVLink_param_request_read_message(*VEHICLE, b"NO_SUCH", -1)) == []
    assert send(params, mavlink2.MAVLink_param_request_read_message(*VEHICLE, b"", 999)) == []


def test_a_set_takes_effect_on_the_vehicle_and_is_echoed(params, vehicle):
    (echo,) = send(params, set_msg("MIS_TAKEOFF_ALT", 7.5))
    assert (echo.param_id, echo.param_value) == ("MIS_TAKEOFF_ALT", 7.5) and vehicle.takeoff_alt_m == 7.5
    send(params, set_msg("MPC_XY_CRUISE", 3.0))
    assert vehicle.cruise_speed_mps == 3.0
    send(params, set_msg("SF_WIND_SPD", 2.5))
    send(params, set_msg("SF_HOVER_T", 4.0))
    assert vehicle.settings.wind_mps == 2.5 and vehicle.settings.fsm.rejoin_hold_s == 4.0


def test_the_configuration_is_set_byte_wise_or_as_a_cast_float(params, vehicle):
    (echo,) = send(params, set_msg("SF_CONFIG", int32_bytes(0), INT32))
    assert as_int(echo.param_value) == 0
    assert (vehicle.options.position, vehicle.options.speed) == (PositionMode.LINEAR, SpeedMode.STEP)
    (echo,) = send(params, set_msg("SF_CONFIG", 4.0, INT32))  # MAVProxy's C cast
    assert as_int(echo.param_value) == 4
    assert (vehicle.options.position, vehicle.options.speed) == (PositionMode.CARDINAL, SpeedMode.CATMULL_ROM)


def refused(params, name: str, value: float, kind: int, *phrases: str) -> None:
    before = params.value(name)
    answers = send(params, set_msg(name, value, kind))
    (echo,) = values(answers)
    shown = as_int(echo.param_value) if kind == INT32 else echo.param_value
    assert shown == before and params.value(name) == before
    line = texts(answers)
    assert line.startswith(f"{name}: ")
    for phrase in phrases:
        assert phrase in line


def test_values_outside_a_range_are_refused_with_why(params):
    refused(params, "MIS_TAKEOFF_ALT", 500.0, REAL32, "must be a height in (0, 100] m")
    refused(params, "MPC_XY_CRUISE", 12.0, REAL32, "must lie in (0.01, 10] m/s, got 12")
    refused(params, "SF_WIND_SPD", -1.0, REAL32, "must lie in [0, 10] m/s")
    refused(params, "SF_CONFIG", int32_bytes(7), INT32, "must be 0-4 (nn, nr, sn, sr, ss), got 7")


def test_a_configuration_the_mission_cannot_fly_is_refused_with_the_planners_reason(params, vehicle):
    # 90° corners at 6 m/s: smooth paths fly them; straight lines make the velocity jump 8.5 m/s
    corners = [(0, 0, 0, 0), (0, 0, 10, 0), (40, 0, 10, 6), (40, 40, 10, 6), (80, 40, 10, 0)]
    vehicle.set_mission(make_mission("corners", [Waypoint(*w) for w in corners]))
    refused(params, "SF_CONFIG", int32_bytes(0), INT32, "the reference velocity jumps by 8.49 m/s")
    assert vehicle.options.position is PositionMode.CARDINAL


def test_wind_and_hover_time_are_refused_while_armed(params, vehicle):
    vehicle.arm()
    refused(params, "SF_WIND_SPD", 3.0, REAL32, "disarm first")
    refused(params, "SF_HOVER_T", 1.0, REAL32, "disarm first")


def test_the_gain_schedule_speeds_are_read_only(params):
    refused(params, "SF_GS_FORWARD_2", 6.0, REAL32, "read-only", "forward@5 is designed at 5 m/s")


def test_an_unknown_parameter_or_another_vehicle_gets_no_value(params):
    answers = send(params, set_msg("NO_SUCH", 1.0))
    assert values(answers) == [] and texts(answers) == "parameter NO_SUCH: no such parameter"
    other = mavlink2.MAVLink_param_request_list_message(7, 1)
    assert send(params, other) == []
