"""What a run did, in words, from its log's metadata: the outcome and why, the faults injected
(with their start times), the estimator and the touchdown. ``fly``'s summary, its JSON and the
flight plot's title all say it the same way, because they all read it from here."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from smoothflight.sim.touchdown import MAX_GROUND_SPEED_MPS, MAX_SINK_MPS, hard_touchdown

NOISE_UNITS = (
    ("position_m", "pos", 1.0, " m"),
    ("velocity_mps", "vel", 1.0, " m/s"),
    ("attitude_rad", "att", math.degrees(1.0), "°"),
    ("rate_rad_s", "rate", math.degrees(1.0), "°/s"),
)
BIAS_UNITS = {
    **dict.fromkeys(("x", "y", "z"), (1.0, " m")),
    **dict.fromkeys(("u", "v", "w"), (1.0, " m/s")),
    **dict.fromkeys(("phi", "theta", "psi"), (math.degrees(1.0), "°")),
    **dict.fromkeys(("p", "q", "r"), (math.degrees(1.0), "°/s")),
    "Omega": (1.0, " rad/s"),
}
"""How a bias on each sensed state is shown (as ``fly --state-bias`` takes it)."""


@dataclass(frozen=True)
class FaultNote:
    """One injected fault: its kind (the ``Faults`` field), when it starts (None: from the start,
    as turbulence and noise), a description and a label of a few characters (a plot's marker)."""

    kind: str
    start_s: float | None
    text: str
    label: str


@dataclass(frozen=True)
class Outcome:
    """How a run ended: ``kind`` is completed, safe landing, hard touchdown, pilot abort, lost,
    stopped (the time limit) or interrupted, and ``why`` the reason, first what decided it."""

    kind: str
    why: str


def _seconds(value: float) -> str:
    return f"{value:g} s"


def _gust(gust: Mapping[str, Any]) -> FaultNote:
    azimuth = math.degrees(float(gust["from_azimuth_rad"])) % 360.0
    elevation = math.degrees(float(gust["from_elevation_rad"]))
    shape = "step" if str(gust["shape"]) == "step" else "1 − cos"
    text = f"gust {float(gust['speed_mps']):g} m/s ({shape}) from {azimuth:.0f}°"
    if elevation:
        text += f", {elevation:+.0f}° elevation"
    text += f" at {_seconds(float(gust['start_s']))}"
    hold = float(gust["hold_s"])
    if math.isfinite(hold):
        text += f", held {_seconds(hold)}"
    return FaultNote("gusts", float(gust["start_s"]), text, "gust")


def fault_notes(meta: Mapping[str, Any]) -> tuple[FaultNote, ...]:
    """The faults of the log's ``faults`` metadata (``sim.faults.Faults.describe``), in its order."""
    faults = meta.get("faults") or {}
    notes = [_gust(g) for g in faults.get("gusts", ())]
    if "turbulence" in faults:
        w20 = float(faults["turbulence"]["w20_mps"])
        notes.append(FaultNote("turbulence", None, f"Dryden turbulence W20 {w20:g} m/s", "turbulence"))
    if "saturation" in faults:
        sat = faults["saturation"]
        channels = "+".join(sat["channels"])
        start = float(sat["start_s"])
        notes.append(
            FaultNote(
                "saturation",
                start,
                f"servos {channels} limited to |δ| ≤ {float(sat['limit']):g} from {_seconds(start)}",
                "saturation",
            )
        )
    if "power_loss" in faults:
        loss = faults["power_loss"]
        start = float(loss["start_s"])
        notes.append(
            FaultNote(
                "power_loss",
                start,
                f"engine power {100.0 * float(loss['fraction']):g} % from {_seconds(start)}",
                "power loss",
            )
        )
    if "noise" in faults:
        noise = faults["noise"]
        parts = [
            f"{label} {float(noise[key]) * scale:g}{unit}"
            for key, label, scale, unit in NOISE_UNITS
            if float(noise[key])
        ]
        notes.append(FaultNote("noise", None, "state noise σ " + (", ".join(parts) or "0"), "noise"))
    if "bias" in faults:
        bias = faults["bias"]
        start = float(bias["start_s"])
        parts = [
            f"{name} {float(value) * BIAS_UNITS[name][0]:+g}{BIAS_UNITS[name][1]}"
            for name, value in bias["offsets"]
        ]
        notes.append(
            FaultNote("bias", start, f"state bias {', '.join(parts)} from {_seconds(start)}", "bias")
        )
    for stuck in faults.get("stuck", ()):
        start = float(stuck["start_s"])
        value = stuck["value"]
        where = "where it was" if value is None else f"at {float(value):g}"
        channel = stuck["channel"]
        notes.append(
            FaultNote(
                "stuck",
                start,
                f"δ_{channel} servo stuck {where} from {_seconds(start)}",
                f"δ_{channel} stuck",
            )
        )
    for outage in faults.get("outages", ()):
        start, duration = float(outage["start_s"]), float(outage["duration_s"])
        sensor = str(outage["sensor"])
        span = f"for {_seconds(duration)}" if math.isfinite(duration) else "to the end"
        notes.append(
            FaultNote("outages", start, f"{sensor} outage from {_seconds(start)} {span}", f"{sensor} out")
        )
    return tuple(notes)


def faults_text(meta: Mapping[str, Any]) -> str:
    """ "faults: none", or each fault's description, separated by semicolons."""
    notes = fault_notes(meta)
    return "faults: " + ("; ".join(note.text for note in notes) if notes else "none")


def estimator_text(meta: Mapping[str, Any]) -> str:
    """What the FSM and the autopilot flew on."""
    if meta.get("estimator", "none") == "none":
        return "flown on the true state (no estimator)"
    return f"flown on the {str(meta['estimator']).upper()} estimate (sensor seed {meta['sensor_seed']})"


def wind_text(meta: Mapping[str, Any]) -> str:
    return f"wind {float(meta['wind_mps']):g} m/s {meta.get('wind_model', 'turning')}, seed {meta['seed']}"


def touchdown_text(meta: Mapping[str, Any]) -> str:
    """The last touchdown's sink rate and ground speed against the landing limits, or none."""
    touchdown = meta.get("touchdown")
    if touchdown is None:
        return "touchdown: none (the flight ends airborne or never left the ground)"
    sink, across = float(touchdown["sink_mps"]), float(touchdown["ground_speed_mps"])
    verdict = "hard" if hard_touchdown((sink, across)) else "soft"
    return (
        f"touchdown ({verdict}): {sink:.2f} m/s down (limit {MAX_SINK_MPS:g}), {across:.2f} m/s across "
        f"(limit {MAX_GROUND_SPEED_MPS:g})"
    )


def outcome(meta: Mapping[str, Any]) -> Outcome:
    """How the run ended and why, from the metadata the loop writes (``sim.loop.fly``)."""
    detail = str(meta.get("end_detail", ""))
    end = meta.get("end_reason")
    landing = meta.get("safe_landing")
    commanded = "" if landing is None else f"{landing['reason']} at t = {float(landing['t_s']):.2f} s"
    if meta.get("completed"):
        return Outcome("completed", detail)
    if end == "end":
        if landing is not None:
            return Outcome("safe landing", f"{commanded}; {detail}")
        touchdown = meta.get("touchdown")
        if touchdown is not None and hard_touchdown((touchdown["sink_mps"], touchdown["ground_speed_mps"])):
            return Outcome("hard touchdown", detail)
        return Outcome("pilot abort", f"{detail}, after the pilot's abort")
    if landing is not None:
        detail += f", after a safe landing commanded for {commanded}"
    if end == "interrupted":
        return Outcome("interrupted", detail)
    return Outcome("stopped" if end == "time-limit" else "lost", detail)
