"""The companion's pure parts: mode numbers, the watches, the frame at home, body velocities."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from smoothflight.errors import MissionError
from smoothflight.link.companion import TYPE_MASK
from smoothflight.link.companion_flavour import FLAVOURS, Flavour, flavour_of_autopilot
from smoothflight.link.companion_frame import frame_at_home, home_distance_m
from smoothflight.link.companion_lead import MAX_LEAD_S, LeadEstimate
from smoothflight.link.companion_monitor import DEVIATION_HOLD_S, SILENCE_S, DeviationWatch, LinkWatch
from smoothflight.link.companion_record import body_velocity
from smoothflight.mission import Home, Mission, Waypoint
from smoothflight.sim.metrics import ned_velocity

PX4 = FLAVOURS[Flavour.PX4]
COPTER = FLAVOURS[Flavour.ARDUPILOT]


def test_the_type_mask_ignores_acceleration_and_yaw_rate_only():
    # common.xml's ignore bits: AX 64, AY 128, AZ 256, YAW_RATE 2048.
    assert TYPE_MASK == 64 + 128 + 256 + 2048 == 0x09C0


def test_px4_modes_are_main_and_sub_in_the_custom_mode():
    assert PX4.custom_mode(PX4.guided) == 6 << 16 == 393216
    assert PX4.custom_mode(PX4.hold) == 4 << 16 | 3 << 24
    assert PX4.is_guided(6 << 16) and not PX4.is_guided(3 << 16)
    assert PX4.mode_name(3 << 16) == "POSCTL"
    assert PX4.mode_name(4 << 16 | 3 << 24) == "AUTO.LOITER"


def test_copter_modes_are_plain_numbers():
    assert COPTER.custom_mode(COPTER.guided) == 4
    assert COPTER.is_guided(4) and not COPTER.is_guided(5)
    assert COPTER.mode_name(5) == "LOITER" and COPTER.mode_name(0) == "STABILIZE"
    assert COPTER.takeoff_first and not PX4.takeoff_first


def test_the_heartbeat_names_the_family():
    assert flavour_of_autopilot(12) is Flavour.PX4
    assert flavour_of_autopilot(3) is Flavour.ARDUPILOT
    assert flavour_of_autopilot(0) is None


def test_the_link_is_lost_after_a_second_of_silence():
    watch = LinkWatch(0.0, 0.0)
    assert watch.lost(SILENCE_S) == ""
    assert "nothing from the autopilot" in watch.lost(SILENCE_S + 0.01)
    for k in range(30):  # positions keep coming, the heartbeat stopped at 0
        watch.heard(0.1 * k, heartbeat=False)
    assert "no HEARTBEAT for 2.9 s" in watch.lost(2.9)


def test_a_deviation_must_last_over_two_seconds():
    watch = DeviationWatch(limit_m=1.0)
    ts = np.arange(0.0, 5.0, 0.02)
    fired = [watch.step(t, 1.5) for t in ts]
    first = ts[fired.index(True)]
    assert DEVIATION_HOLD_S < first <= DEVIATION_HOLD_S + 0.02 + 1e-9
    watch.reset()
    assert not watch.step(10.0, 1.5)
    assert not watch.step(13.0, 0.5)  # back inside: the count starts again
    assert not watch.step(13.02, 1.5)


HOME = Home(47.397742, 8.545594, 488.0)


def _mission(home: Home | None) -> Mission:
    return Mission(
        "m", (Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(0.0, 0.0, 5.0, 0.0, 1.0), Waypoint(0.0, 0.0, 0.0, 0.0)),
        home=home, source="m.yaml",
    )


def test_the_mission_frame_is_placed_at_the_autopilots_home():
    frame = frame_at_home(_mission(None), HOME, (3.0, -2.0, 0.5), tolerance_m=5.0)
    assert frame.to_autopilot(1.0, 2.0, -10.0) == (4.0, 0.0, -9.5)
    assert frame.to_mission(*frame.to_autopilot(1.0, 2.0, -10.0)) == (1.0, 2.0, -10.0)


def test_a_mission_home_is_checked_against_the_autopilots():
    # 0.001° of latitude at 47.4° N is 111.2 m (WGS-84 meridian arc, 1° ≈ 111.19 km there).
    away = Home(HOME.lat_deg + 0.001, HOME.lon_deg, HOME.alt_amsl_m)
    assert home_distance_m(away, HOME) == pytest.approx(111.2, abs=0.1)
    assert home_distance_m(Home(HOME.lat_deg, HOME.lon_deg, 491.0), HOME) == pytest.approx(3.0, abs=1e-6)
    frame_at_home(_mission(away), HOME, (0.0, 0.0, 0.0), tolerance_m=120.0)
    with pytest.raises(MissionError, match=r"m\.yaml: home: 111\.2 m from the autopilot's home"):
        frame_at_home(_mission(away), HOME, (0.0, 0.0, 0.0), tolerance_m=100.0)


angles = st.floats(-math.pi, math.pi)
speeds = st.floats(-20.0, 20.0)


@given(st.tuples(speeds, speeds, speeds), angles, st.floats(-1.5, 1.5), angles)
def test_body_velocity_inverts_the_ned_rotation(ned, phi, theta, psi):
    u, v, w = body_velocity(ned, (phi, theta, psi))
    back = ned_velocity(np.array(u), np.array(v), np.array(w), phi, theta, psi)
    assert np.allclose([float(c) for c in back], ned, atol=1e-9)


def test_the_lead_is_the_median_echo_delay_of_moving_setpoints():
    lead = LeadEstimate(0.02)
    assert lead.ticks == 0
    for k in range(40):
        t = 0.02 * k
        lead.sent(t, (float(k), 0.0, -3.0), speed_mps=1.0)
        lead.sent(t, (99.0, 0.0, -3.0), speed_mps=0.0)  # a hover's repeat: never sampled
        lead.echoed(t + 0.14 + (0.02 if k % 5 == 0 else 0.0), (float(k), 0.0, -3.0))
        lead.echoed(t + 0.5, (99.0, 0.0, -3.0))
    assert lead.delay_s == pytest.approx(0.14)
    assert lead.ticks == 7
    for k in range(40, 80):  # an echo of a position never sent changes nothing
        lead.echoed(0.02 * k, (-1.0, -1.0, -1.0))
    assert lead.ticks == 7


def test_the_lead_is_bounded():
    lead = LeadEstimate(0.02)
    lead.sent(0.0, (1.0, 2.0, 3.0), speed_mps=2.0)
    lead.echoed(3.0, (1.0, 2.0, 3.0))
    assert lead.ticks == round(MAX_LEAD_S / 0.02)
