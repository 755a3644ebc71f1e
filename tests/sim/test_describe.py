"""What a run did, in words: the faults and their starts, the outcome and why, the touchdown."""

from __future__ import annotations

import json
import math

import pytest

from smoothflight.plant.gusts import Gust, GustShape
from smoothflight.sim.describe import (
    estimator_text,
    fault_notes,
    faults_text,
    outcome,
    touchdown_text,
    wind_text,
)
from smoothflight.sim.faults import (
    Faults,
    PowerLoss,
    Saturation,
    SensorOutage,
    StateBias,
    StateNoise,
    StuckActuator,
    Turbulence,
)

FAULTS = Faults(
    gusts=(Gust(20.0, 4.0, math.radians(90.0), math.radians(-30.0), GustShape.STEP, 1.0, 3.0),),
    turbulence=Turbulence(7.7),
    saturation=Saturation(0.6, ("col", "lon"), 12.5),
    stuck=(StuckActuator("lat", 30.0), StuckActuator("ped", 40.0, 0.25)),
    power_loss=PowerLoss(25.0, 0.6),
    noise=StateNoise(position_m=0.5, attitude_rad=math.radians(2.0)),
    bias=StateBias((("z", 0.5), ("psi", math.radians(5.0))), 8.0),
    outages=(SensorOutage("gps", 15.0, 4.0), SensorOutage("mag", 50.0)),
)
EXPECTED = [
    ("gusts", 20.0, "gust 4 m/s (step) from 90°, -30° elevation at 20 s, held 3 s", "gust"),
    ("turbulence", None, "Dryden turbulence W20 7.7 m/s", "turbulence"),
    ("saturation", 12.5, "servos col+lon limited to |δ| ≤ 0.6 from 12.5 s", "saturation"),
    ("power_loss", 25.0, "engine power 60 % from 25 s", "power loss"),
    ("noise", None, "state noise σ pos 0.5 m, att 2°", "noise"),
    ("bias", 8.0, "state bias z +0.5 m, psi +5° from 8 s", "bias"),
    ("stuck", 30.0, "δ_lat servo stuck where it was from 30 s", "δ_lat stuck"),
    ("stuck", 40.0, "δ_ped servo stuck at 0.25 from 40 s", "δ_ped stuck"),
    ("outages", 15.0, "gps outage from 15 s for 4 s", "gps out"),
    ("outages", 50.0, "mag outage from 50 s to the end", "mag out"),
]


def _notes(meta) -> list[tuple]:
    return [
        (n.kind, None if n.start_s is None else pytest.approx(n.start_s), n.text, n.label)
        for n in fault_notes(meta)
    ]


def test_every_fault_is_named_with_its_start_as_given():
    assert _notes({"faults": FAULTS.describe()}) == EXPECTED


def test_the_faults_read_back_from_a_log_file_are_named_the_same():
    # A log file holds the metadata as JSON: tuples become lists, an unbounded hold the string "inf".
    meta = json.loads(json.dumps({"faults": FAULTS.describe()}))
    assert _notes(meta) == EXPECTED
    held = json.loads(json.dumps({"faults": Faults(gusts=(Gust(5.0, 2.0),)).describe()}))
    assert faults_text(held) == "faults: gust 2 m/s (1 − cos) from 0° at 5 s"


def test_a_run_without_faults_says_so():
    assert fault_notes({}) == () and faults_text({}) == "faults: none"


def test_wind_and_estimator_are_named():
    meta = {"wind_mps": 1.0, "wind_model": "turning", "seed": 3, "estimator": "ekf", "sensor_seed": 42}
    assert wind_text(meta) == "wind 1 m/s turning, seed 3"
    assert estimator_text(meta) == "flown on the EKF estimate (sensor seed 42)"
    assert estimator_text({}) == "flown on the true state (no estimator)"


def test_touchdown_is_given_against_the_landing_limits():
    soft = {"touchdown": {"sink_mps": 0.3, "ground_speed_mps": 0.1}}
    assert touchdown_text(soft) == "touchdown (soft): 0.30 m/s down (limit 1), 0.10 m/s across (limit 2)"
    hard = {"touchdown": {"sink_mps": 1.5, "ground_speed_mps": 0.1}}
    assert touchdown_text(hard).startswith("touchdown (hard): 1.50 m/s down")
    assert touchdown_text({}).startswith("touchdown: none")


SOFT = {"sink_mps": 0.3, "ground_speed_mps": 0.1}
LANDING = {"t_s": 42.0, "reason": "10.0 m from the reference (limit 10 m)"}


@pytest.mark.parametrize(
    ("meta", "kind", "why"),
    [
        (
            {
                "completed": True,
                "end_reason": "end",
                "end_detail": "End reached at t = 60.00 s",
                "touchdown": SOFT,
            },
            "completed",
            "End reached at t = 60.00 s",
        ),
        # The safe landing leads with the monitor's reason and when it tripped, then the landing.
        (
            {
                "completed": False,
                "end_reason": "end",
                "end_detail": "End reached at t = 60.00 s",
                "safe_landing": LANDING,
                "touchdown": SOFT,
            },
            "safe landing",
            "10.0 m from the reference (limit 10 m) at t = 42.00 s; End reached at t = 60.00 s",
        ),
        (
            {
                "completed": False,
                "end_reason": "end",
                "touchdown": {"sink_mps": 2.0, "ground_speed_mps": 0.0},
                "end_detail": "End reached at t = 60.00 s, after a hard touchdown: ...",
            },
            "hard touchdown",
            "End reached at t = 60.00 s, after a hard touchdown: ...",
        ),
        (
            {
                "completed": False,
                "end_reason": "end",
                "end_detail": "End reached at t = 60.00 s",
                "touchdown": SOFT,
            },
            "pilot abort",
            "End reached at t = 60.00 s, after the pilot's abort",
        ),
        (
            {
                "completed": False,
                "end_reason": "distance",
                "safe_landing": LANDING,
                "end_detail": "20.1 m from the reference (limit 20 m) at t = 45.00 s",
            },
            "lost",
            "20.1 m from the reference (limit 20 m) at t = 45.00 s, after a safe landing commanded for "
            "10.0 m from the reference (limit 10 m) at t = 42.00 s",
        ),
        (
            {"completed": False, "end_reason": "time-limit", "end_detail": "End not reached within 99.0 s"},
            "stopped",
            "End not reached within 99.0 s",
        ),
        (
            {"completed": False, "end_reason": "interrupted", "end_detail": "interrupted at t = 1.00 s"},
            "interrupted",
            "interrupted at t = 1.00 s",
        ),
    ],
    ids=[
        "completed",
        "safe-landing",
        "hard-touchdown",
        "pilot-abort",
        "lost-after-safe-landing",
        "time-limit",
        "interrupted",
    ],
)
def test_the_outcome_leads_with_what_decided_it(meta, kind, why):
    ended = outcome(meta)
    assert (ended.kind, ended.why) == (kind, why)
