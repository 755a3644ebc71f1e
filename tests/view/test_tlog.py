"""Telemetry logs read back: the positions, attitude, servos and modes pymavlink wrote."""

from __future__ import annotations

import numpy as np
import pytest

from smoothflight.view.tlog import TlogError, track_from_tlog
from tests.view.logs import OFFSET_M, made_log
from tests.view.tlogs import write_tlog


def test_a_tlog_reads_back_as_the_flight_it_was_written_from(tmp_path):
    log = made_log(400)
    path = tmp_path / "flight.tlog"
    write_tlog(path, log, every=4)
    track = track_from_tlog(path)
    rows = np.arange(0, 400, 4)
    assert np.allclose(track.t_s, log["t"][rows], rtol=0.0, atol=2e-6)
    expected = np.column_stack([log["x"], log["y"], log["z"] + OFFSET_M])[rows]
    assert np.allclose(track.position_ned_m, expected, rtol=1e-6, atol=1e-6)  # MAVLink floats are float32
    attitude = np.column_stack([log["phi"], log["theta"], log["psi"]])[rows]
    assert np.allclose(track.attitude_rad, attitude, atol=1e-6)
    # Servo pulses are whole microseconds: δ to within half of 1/500.
    assert np.abs(track.inputs - log.inputs[rows]).max() <= 0.5 / 500 + 1e-12
    assert np.allclose(track.speed_mps, np.abs(log["u"][rows]), rtol=1e-6)
    assert track.reference_ned_m is None and track.error_m is None and track.rotor_rad_s is None
    # Heartbeats on the written ticks that are multiples of 50 (0, 100, 200, 300): Ground at tick 0
    # (AUTO.READY), WP_follow (AUTO.MISSION) from tick 100 on.
    assert [b.state for b in track.bands] == ["READY", "MISSION"]
    assert track.bands[1].t0_s == pytest.approx(log["t"][100], abs=2e-6)
    assert "100 LOCAL_POSITION_NED" in track.header[0] and "4 HEARTBEAT" in track.header[0]


def test_a_tlog_without_local_positions_is_placed_by_its_gps_fixes(tmp_path):
    log = made_log(200)
    path = tmp_path / "gps.tlog"
    write_tlog(path, log, every=2, local=False)
    track = track_from_tlog(path)
    rows = np.arange(0, 200, 2)
    expected = np.column_stack([log["x"], log["y"], log["z"] + OFFSET_M])[rows]
    expected[:, :2] -= expected[0, :2]  # about the first fix
    # 1e-7° is 1.1 cm of latitude; the test's spherical earth differs from WGS-84 by under 0.5 %.
    assert np.abs(track.position_ned_m[:, 2] - expected[:, 2]).max() <= 0.5e-3 + 1e-9
    horizontal = track.position_ned_m[:, :2] - expected[:, :2]
    assert np.abs(horizontal).max() <= 0.02 + 0.005 * np.abs(expected[:, :2]).max()


@pytest.mark.parametrize("content", [b"", b"# smoothflight flight log\nt,m0\n", bytes(range(256)) * 40])
def test_a_file_without_vehicle_positions_is_refused_naming_it(tmp_path, content):
    path = tmp_path / "junk.tlog"
    path.write_bytes(content)
    with pytest.raises(TlogError, match=r"junk\.tlog: no LOCAL_POSITION_NED or GLOBAL_POSITION_INT"):
        track_from_tlog(path)


def test_a_missing_tlog_is_refused_naming_it(tmp_path):
    with pytest.raises(TlogError, match=r"nothere\.tlog: cannot be read"):
        track_from_tlog(tmp_path / "nothere.tlog")
