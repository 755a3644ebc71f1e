"""The companion's flight as a ``sim`` flight log: the reference it streamed against the state
the autopilot reported, one row per FSM tick, so ``fly``'s metrics (Eq. 6–7) and summary apply.

Columns the autopilot does not report stay NaN: the attitude references φ_ref, θ_ref (its own
cascade's), the rotor, fuel and flapping states, the inputs δ and the wind. Positions are the
autopilot's, moved to the mission's frame; its LOCAL_POSITION_NED places the vehicle itself, so
the reference-point offset is 0. Body velocities are the reported NED velocity in body axes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from smoothflight.fsm import Event, FsmConfig, Outputs
from smoothflight.fsm.variant import variant_of
from smoothflight.sim.log import INDEX, FlightLog, empty_table
from smoothflight.sim.loop import EndReason, Flight, configuration_name
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY
from smoothflight.sim.touchdown import hard_touchdown, touchdown_speeds_mps
from smoothflight.trajectory.plan import Plan

__all__ = ["FlightRecord", "body_velocity"]

_REFERENCE = [INDEX[name] for name in ("x_fsm", "y_fsm", "z_fsm", "vx_fsm", "vy_fsm", "vz_fsm", "psi_fsm")]
_STATE = [INDEX[name] for name in ("x", "y", "z", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r")]


def body_velocity(
    ned: tuple[float, float, float], attitude: tuple[float, float, float]
) -> tuple[float, float, float]:
    """(u, v, w): the NED velocity in body axes of the Z-Y-X Euler angles (φ, θ, ψ), the inverse
    of ``sim.metrics.ned_velocity``."""
    phi, theta, psi = attitude
    cf, sf, ct, sth, cp, sp = (
        math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    )
    n, e, d = ned
    u = ct * cp * n + ct * sp * e - sth * d
    v = (sf * sth * cp - cf * sp) * n + (sf * sth * sp + cf * cp) * e + sf * ct * d
    w = (cf * sth * cp + sf * sp) * n + (cf * sth * sp - sf * cp) * e + cf * ct * d
    return u, v, w


@dataclass
class FlightRecord:
    """Rows appended tick by tick, turned into a :class:`Flight` at the end."""

    plan: Plan
    fsm: FsmConfig
    flavour: str
    rows: list[np.ndarray] = field(default_factory=list)

    def add(
        self,
        t_s: float,
        reference: Outputs,
        m_a: int,
        contact: bool,
        position: tuple[float, float, float] | None,
        velocity: tuple[float, float, float],
        attitude: tuple[float, float, float],
        rates: tuple[float, float, float],
    ) -> None:
        """One tick: the reference streamed (mission frame) and the vehicle's reported state."""
        row = empty_table(1)[0]
        row[INDEX["t"]] = t_s
        row[INDEX["m0"]] = reference.m0
        row[INDEX["m_a"]] = m_a
        row[INDEX["contact"]] = 1.0 if contact else 0.0
        row[_REFERENCE] = reference[:7]
        if position is not None:
            row[_STATE] = (*position, *body_velocity(velocity, attitude), *attitude, *rates)
        self.rows.append(row)

    def flight(
        self,
        events: tuple[Event, ...],
        end: EndReason,
        detail: str,
        safe_landing: tuple[float, str] | None = None,
    ) -> Flight:
        """The flight of the rows recorded, with the metadata ``fly``'s summary reads."""
        table = np.vstack(self.rows) if self.rows else empty_table(0)
        options = self.plan.options
        meta: dict = {
            "mission": self.plan.mission.name,
            "source": str(self.plan.mission.source),
            "configuration": configuration_name(self.plan),
            "position": options.position_name,
            "alpha": options.alpha,
            "ends": options.ends.value,
            "speed": options.speed.value,
            "render": self.fsm.render.value,
            "heading": self.fsm.heading.value,
            "takeoff": options.takeoff.value,
            "variant": variant_of(options, self.fsm).name,
            "autopilot": self.flavour,
            "wind_model": "external",
            "wind_mps": None,
            "seed": None,
            "ts_s": self.fsm.ts_s,
            REFERENCE_OFFSET_KEY: 0.0,
            "predicted_time_s": self.plan.total_time_s,
            "end_reason": end.value,
            "end_detail": detail,
            "events": [str(e).strip() for e in events],
        }
        if safe_landing is not None:
            meta["safe_landing"] = {"t_s": safe_landing[0], "reason": safe_landing[1]}
        log = FlightLog(table, meta)
        speeds = touchdown_speeds_mps(log) if len(table) > 1 else None
        if speeds is not None and all(map(math.isfinite, speeds)):
            meta["touchdown"] = {"sink_mps": speeds[0], "ground_speed_mps": speeds[1]}
            reason = hard_touchdown(speeds)
            if reason and end is EndReason.END:
                detail = f"{detail}, after a {reason}"
                meta["end_detail"] = detail
        flight = Flight(log, events, end, detail)
        meta.update(completed=flight.completed, states=list(flight.states))
        return flight

