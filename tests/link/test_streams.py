"""The telemetry schedule, PX4's mode layout and the anchored geodesy, against independent values."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smoothflight.errors import UsageError
from smoothflight.formats.geodesy import to_geodetic
from smoothflight.link.links import is_loopback, parse_link
from smoothflight.link.modes import custom_mode, flight_mode
from smoothflight.link.streams import PX4_SITL_HOME, LocalGeodesy, Streams
from smoothflight.sim.live import FlightMode


def count_due(streams: Streams, start: float, seconds: float, ts: float = 0.02) -> dict[int, int]:
    """Messages due per id over the ticks after ``start``."""
    counts: dict[int, int] = {}
    for k in range(1, round(seconds / ts) + 1):
        for msg_id in streams.due(start + k * ts):
            counts[msg_id] = counts.get(msg_id, 0) + 1
    return counts


def test_streams_send_at_their_rates_and_follow_set_interval():
    streams = Streams({1: 1.0, 2: 15.0, 3: 0.5})
    counts = count_due(streams, 0.0, 100.0)
    assert counts == {1: pytest.approx(100, abs=1), 2: pytest.approx(1500, abs=2),
                      3: pytest.approx(50, abs=1)}
    streams.set_interval(2, 250_000, 100.0)  # 4 Hz
    streams.set_interval(3, -1, 100.0)  # off
    streams.set_interval(7, 1_000_000, 100.0)  # a message with no default stream, now at 1 Hz
    later = count_due(streams, 100.0, 10.0)
    assert later.get(3, 0) == 0
    assert later[2] == pytest.approx(40, abs=1) and later[7] == pytest.approx(10, abs=1)
    streams.set_interval(2, 0, 110.0)  # back to the default
    assert streams.interval_s(2) == pytest.approx(1 / 15)


@pytest.mark.parametrize(("mode", "main", "sub"), [
    (FlightMode.READY, 4, 1), (FlightMode.TAKEOFF, 4, 2), (FlightMode.LOITER, 4, 3),
    (FlightMode.MISSION, 4, 4), (FlightMode.RTL, 4, 5), (FlightMode.LAND, 4, 6),
    (FlightMode.MANUAL, 1, 0), (FlightMode.POSCTL, 3, 0),
])
def test_modes_in_px4_custom_mode_layout(mode, main, sub):
    assert custom_mode(mode) == main * 65536 + sub * 16777216
    assert flight_mode(main, sub) is mode


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-2000, 2000), y=st.floats(-2000, 2000))
def test_anchored_geodesy_matches_pymap3d_to_micrometres(x, y):
    geodesy = LocalGeodesy(PX4_SITL_HOME)
    geodesy.lat_lon_deg(x + 7.0, y - 6.0)  # anchor 9.2 m away
    lat, lon = geodesy.lat_lon_deg(x, y)
    exact_lat, exact_lon, _ = to_geodetic(PX4_SITL_HOME, x, y, 0.0)
    metres_per_degree = 6.37e6 * math.pi / 180.0
    assert abs(lat - exact_lat) * metres_per_degree < 1e-4
    assert abs(lon - exact_lon) * metres_per_degree * math.cos(math.radians(lat)) < 1e-4


@pytest.mark.parametrize("text", ["udp:1.2.3.4:5", "udpout:127.0.0.1", "udpout:127.0.0.1:0", "tcpin::80",
                                  "udpin:127.0.0.1:70000", "udpin:127.0.0.1:x"])
def test_bad_link_urls_are_refused_naming_the_url_and_the_rule(text):
    with pytest.raises(UsageError, match="udpout:HOST:PORT") as error:
        parse_link(text)
    assert repr(text) in str(error.value)


def test_loopback_links():
    assert is_loopback(parse_link("udpout:127.0.0.1:14550")) and is_loopback(parse_link("udpin:localhost:1"))
    assert not is_loopback(parse_link("udpin:0.0.0.0:14550"))
    assert not is_loopback(parse_link("udpout:10.0.0.2:1"))
