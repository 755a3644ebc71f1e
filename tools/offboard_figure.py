"""The figure of docs/offboard.md: one mission flown by ``offboard`` on an external autopilot,
against the same mission flown by ``fly`` with the FSM and autopilot on board.

    python tools/offboard_figure.py OFFBOARD_LOG FLY_LOG OUT.png

OFFBOARD_LOG is ``smoothflight offboard --log``'s flight log (the streamed reference and the
autopilot's reported position), FLY_LOG is ``smoothflight fly --log``'s for the same mission,
configuration and seed. Three panels: the plan view, the altitude over time from the takeoff, and
the position error |x − x_fsm| of each (Eq. 6) over the same time.
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from smoothflight.atomic import atomic_save
from smoothflight.fsm import Mode
from smoothflight.sim.log import FlightLog, read_log
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY


def _from_takeoff(log: FlightLog) -> tuple[np.ndarray, np.ndarray]:
    """Times from the first Takeoff tick, and the mask of the ticks from there to End."""
    m0 = log["m0"]
    start = int(np.flatnonzero(m0 == Mode.TAKEOFF)[0])
    mask = np.zeros(len(log), dtype=bool)
    mask[start:] = m0[start:] != Mode.END
    return log["t"] - log["t"][start], mask


def _position(log: FlightLog) -> np.ndarray:
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    return np.column_stack([log["x"], log["y"], log["z"] + offset])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("offboard_log")
    parser.add_argument("fly_log")
    parser.add_argument("out")
    args = parser.parse_args()
    external, onboard = read_log(args.offboard_log), read_log(args.fly_log)
    t_ext, in_ext = _from_takeoff(external)
    t_fly, in_fly = _from_takeoff(onboard)
    reference = np.column_stack([external["x_fsm"], external["y_fsm"], external["z_fsm"]])
    flown, fly_flown = _position(external), _position(onboard)
    fly_reference = np.column_stack([onboard["x_fsm"], onboard["y_fsm"], onboard["z_fsm"]])

    fig, (plan, alt, err) = plt.subplots(1, 3, figsize=(15, 4.6))
    plan.plot(reference[in_ext, 1], reference[in_ext, 0], "k--", lw=1.2, label="reference (streamed)")
    label = f"external autopilot ({external.meta['autopilot']})"
    plan.plot(flown[in_ext, 1], flown[in_ext, 0], "C0", lw=1.2, label=label)
    plan.plot(fly_flown[in_fly, 1], fly_flown[in_fly, 0], "C1", lw=1.0, alpha=0.8, label="on-board fly")
    plan.set(xlabel="east y (m)", ylabel="north x (m)", title=f"{external.meta['mission']}: plan view")
    plan.set_aspect("equal", adjustable="datalim")
    plan.legend(loc="best", fontsize=8)
    alt.plot(t_ext[in_ext], -reference[in_ext, 2], "k--", lw=1.2, label="reference")
    alt.plot(t_ext[in_ext], -flown[in_ext, 2], "C0", lw=1.2, label="external autopilot")
    alt.plot(t_fly[in_fly], -fly_flown[in_fly, 2], "C1", lw=1.0, alpha=0.8, label="on-board fly")
    alt.set(xlabel="time from takeoff (s)", ylabel="altitude (m)", title="altitude")
    alt.legend(loc="best", fontsize=8)
    e_ext = np.linalg.norm(flown - reference, axis=1)
    e_fly = np.linalg.norm(fly_flown - fly_reference, axis=1)
    err.plot(t_ext[in_ext], e_ext[in_ext], "C0", lw=1.0, label="external autopilot")
    err.plot(t_fly[in_fly], e_fly[in_fly], "C1", lw=1.0, alpha=0.8, label="on-board fly")
    err.set(xlabel="time from takeoff (s)", ylabel="|x − x_fsm| (m)", title="position error (Eq. 6)")
    err.legend(loc="best", fontsize=8)
    fig.tight_layout()
    atomic_save(args.out, lambda handle: fig.savefig(handle, format="png", dpi=110))


if __name__ == "__main__":
    main()
