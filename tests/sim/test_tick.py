"""The compiled middle of a tick: the log row it writes, its envelope and finiteness flags, and that
the fused call is the cascade followed by the row and the plant."""

from __future__ import annotations

import math

import numpy as np
import pytest

from smoothflight.control.autopilot import FLY, MANUAL, SPIN_ON_LON, AutopilotState, begin_tick, cascade
from smoothflight.control.gains import load_config
from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.integrate import ON_GROUND, step
from smoothflight.sim import tick
from smoothflight.sim.log import COLUMNS, INDEX, empty_table
from smoothflight.sim.tick import (
    NOT_FINITE,
    OUTSIDE_ENVELOPE,
    control,
    control_and_advance,
    record_and_advance,
)

TS, SUBSTEPS = 0.02, 4
OFFSET = 0.2
LOOSE = (math.radians(60.0), 20.0**2, 20.0**2)
"""The envelope (tilt, speed², distance²) of ``sim.loop.Envelope``."""


@pytest.fixture(scope="module")
def params():
    return prm.to_array(prm.load_params())


def hovering(params, z=-10.0):
    x = st.ground_state(params, 3.0, -4.0, psi_rad=0.5)
    x[st.Z] = z
    return x


def reference_of(x):
    """Δ at the vehicle (skids 0.2 m below the c.g.): x, y, z, v_x, v_y, v_z, ψ."""
    return (x[st.X], x[st.Y], x[st.Z] + OFFSET, 0.5, -0.25, 0.125, 0.5)


def packed(ref, m0=4, k=1, m_a=1, contact=0, copy=True, hold=0, held=(0.0,) * 5, last=(0.0, 0.0)):
    """The tick's ``reference`` and ``run`` arrays, entry by entry."""
    reference = np.zeros(tick.REFERENCE_SIZE)
    reference[[tick.REF_X, tick.REF_Y, tick.REF_Z, tick.REF_VX, tick.REF_VY, tick.REF_VZ, tick.REF_PSI]] = ref
    reference[tick.REF_M0] = m0
    reference[[tick.REF_PSI_LAST, tick.REF_V_D_LAST]] = last
    reference[tick.REF_HELD:tick.REF_HELD + 5] = held
    reference[[tick.REF_K, tick.REF_M_A, tick.REF_CONTACT, tick.REF_HOLD]] = (k, m_a, contact, hold)
    run = np.zeros(tick.RUN_SIZE)
    run[[tick.RUN_MAX_TILT, tick.RUN_MAX_SPEED_SQ, tick.RUN_MAX_DISTANCE_SQ]] = LOOSE
    run[[tick.RUN_OFFSET, tick.RUN_TS]] = (OFFSET, TS)
    run[[tick.RUN_SUBSTEPS, tick.RUN_COPY_STICKS]] = (SUBSTEPS, copy)
    return reference, run


def record(params, x, controls, out, table, k=1, copy=True, ref=None, envelope=LOOSE, m0=4, m_a=1, contact=0):
    wind = np.zeros((3, 3))
    wind[k] = (0.7, -0.3, 0.1)
    reference, run = packed(ref or reference_of(x), m0, k, m_a, contact, copy)
    run[[tick.RUN_MAX_TILT, tick.RUN_MAX_SPEED_SQ, tick.RUN_MAX_DISTANCE_SQ]] = envelope
    return record_and_advance(table, reference, run, out, x, controls, wind, params)


def test_the_row_holds_the_reference_the_state_before_the_tick_and_the_sticks(params):
    x = hovering(params)
    before = x.copy()
    controls = st.controls()
    out = np.arange(11, dtype=np.float64) / 20.0
    table = empty_table(3)
    flags = record(params, x, controls, out, table, m0=5, m_a=0, contact=1)
    row = dict(zip(COLUMNS, table[1], strict=True))
    assert (row["m0"], row["m_a"], row["contact"]) == (5, 0, 1)
    ref = reference_of(before)
    assert [row[c] for c in ("x_fsm", "y_fsm", "z_fsm", "vx_fsm", "vy_fsm", "vz_fsm", "psi_fsm")] == list(ref)
    assert (row["phi_ref"], row["theta_ref"]) == (out[5], out[6])
    assert [row[name] for name in st.STATE_NAMES] == before.tolist()
    assert [row[c] for c in ("d_col", "d_lon", "d_lat", "d_ped", "d_t")] == out[:5].tolist()
    assert controls[:5].tolist() == out[:5].tolist()
    # The time and the wind columns are the loop's, and the other rows are untouched.
    assert math.isnan(row["t"]) and math.isnan(row["wind_n"])
    assert np.isnan(table[0]).all() and np.isnan(table[2]).all()
    # The plant's tick is plant.integrate.step with the wind of row k.
    expected, expected_flags = step(before, controls, np.array([0.7, -0.3, 0.1]), TS, SUBSTEPS, params)
    assert x.tobytes() == expected.tobytes()
    assert flags == expected_flags


def test_without_copy_the_row_logs_the_servos_the_caller_put_in_the_control_vector(params):
    x = hovering(params)
    controls = st.controls()
    controls[:5] = (0.1, -0.2, 0.3, -0.4, 0.5)
    out = np.zeros(11)
    table = empty_table(3)
    record(params, x, controls, out, table, copy=False)
    assert table[1, INDEX["d_col"]:INDEX["d_t"] + 1].tolist() == [0.1, -0.2, 0.3, -0.4, 0.5]


@pytest.mark.parametrize(
    ("change", "outside"),
    [
        ((st.PHI, math.radians(59.9)), False),
        ((st.PHI, math.radians(60.1)), True),
        ((st.THETA, -math.radians(60.1)), True),
        ((st.U, 19.9), False),
        ((st.W, 20.1), True),
        ((st.X, 3.0 + 19.9), False),
        ((st.Y, -4.0 - 20.1), True),
    ],
)
def test_the_envelope_flag_is_set_by_the_state_before_the_tick(params, change, outside):
    x = hovering(params)
    ref = reference_of(x)
    index, value = change
    x[index] = value
    flags = record(params, x, st.controls(), np.zeros(11), empty_table(3), ref=ref)
    assert bool(flags & OUTSIDE_ENVELOPE) is outside


def test_the_distance_check_adds_the_cg_offset_to_the_plants_height(params):
    """The reference is the skids' point: a c.g. 19.9 m above a reference that is itself 0.2 m below
    the c.g. rest point is inside; 20.1 m is outside."""
    for height, outside in ((19.9, False), (20.1, True)):
        x = hovering(params, z=-10.0)
        ref = (x[st.X], x[st.Y], -10.0 + OFFSET + height, 0.0, 0.0, 0.0, 0.5)
        flags = record(params, x, st.controls(), np.zeros(11), empty_table(3), ref=ref)
        assert bool(flags & OUTSIDE_ENVELOPE) is outside


def test_a_state_that_becomes_not_finite_is_flagged(params):
    x = hovering(params)
    x[st.OMEGA] = math.nan
    flags = record(params, x, st.controls(), np.zeros(11), empty_table(3))
    assert flags & NOT_FINITE
    x = hovering(params)
    assert not record(params, x, st.controls(), np.zeros(11), empty_table(3)) & NOT_FINITE


def test_on_the_ground_the_plant_flag_comes_through(params):
    x = st.ground_state(params)
    flags = record(params, x, st.controls(), np.zeros(11), empty_table(3))
    assert flags & ON_GROUND


def test_the_fused_call_is_the_cascade_then_the_row_and_the_plant(params):
    config = load_config()
    results = []
    for fused in (True, False):
        ap = AutopilotState(config, 5)
        x = hovering(params)
        x[st.U] = 2.0
        controls = st.controls()
        table = empty_table(3)
        ref = reference_of(x)
        held = begin_tick(config, ap, ref[6], ref[5], 5, 1, None, None)
        assert ap.hold == FLY
        wind = np.zeros((3, 3))
        reference, run = packed(ref, 5, hold=ap.hold, held=held, last=(ap.psi_fsm, ap.v_d_fsm))
        tail = (table, reference, run, ap.out, x, controls, wind, params)
        autopilot = (ap.pids, ap.gains, ap.limits, ap.constants, x)
        if fused:
            flags = control_and_advance(*autopilot, *tail)
        else:
            control(*autopilot, reference, run, ap.out)
            flags = record_and_advance(*tail)
        results.append((flags, x.tobytes(), table.tobytes(), ap.pids.tobytes(), ap.out.tobytes()))
    assert results[0] == results[1]


@pytest.mark.parametrize("hold", [FLY, MANUAL, SPIN_ON_LON])
def test_the_packed_cascade_is_the_cascade_on_the_skids_reference_moved_to_the_cg(params, hold):
    """``control`` unpacks Δ_k, the feed-forward's last values and the held sticks in
    ``control.autopilot.cascade``'s order, with z_fsm − offset."""
    config = load_config()
    outs = []
    for packed_call in (True, False):
        ap = AutopilotState(config, 5)
        x = hovering(params)
        x[st.V] = -1.5
        ref = (3.5, -4.25, -9.0, 1.0, -0.5, 0.25, 0.75)
        held = (0.1, 0.2, 0.3, 0.4, 0.5)
        if packed_call:
            reference, run = packed(ref, 5, hold=hold, held=held, last=(0.7, 0.2))
            control(ap.pids, ap.gains, ap.limits, ap.constants, x, reference, run, ap.out)
        else:
            cascade(
                ap.pids, ap.gains, ap.limits, ap.constants, x, ref[0], ref[1], ref[2] - OFFSET, *ref[3:7],
                0.7, 0.2, hold, *held, ap.out,
            )
        outs.append((ap.out.tobytes(), ap.pids.tobytes()))
    assert outs[0] == outs[1]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ((st.U, 0.0), tick.INSIDE),
        ((st.THETA, math.radians(61.0)), tick.ATTITUDE),
        ((st.V, -20.5), tick.SPEED),
        ((st.X, 3.0 + 20.5), tick.DISTANCE),
    ],
)
def test_the_envelope_predicate_names_the_first_limit_left(params, change, expected):
    x = hovering(params)
    reference, run = packed(reference_of(x))
    index, value = change
    x[index] = value
    assert tick.envelope_breach(x, reference, run) == expected
    # Past every limit at once, the attitude is named first, then the speed.
    x[st.PHI], x[st.U] = 1.2, 25.0
    assert tick.envelope_breach(x, reference, run) == tick.ATTITUDE
    x[st.PHI] = x[st.THETA] = 0.0
    assert tick.envelope_breach(x, reference, run) == tick.SPEED
