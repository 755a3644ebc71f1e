"""Hand-built flight logs for the viewer's tests: every value chosen, so what is drawn can be
checked against the numbers put in."""

from __future__ import annotations

import numpy as np

from smoothflight.sim.log import INDEX, FlightLog, empty_table
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY

TS = 0.02
OFFSET_M = 0.25


def made_log(rows: int, seed: int = 0) -> FlightLog:
    """``rows`` ticks of a vehicle wandering at random (a seeded walk) around a reference, in
    WP_follow (m₀ 5) after 10 ticks of Ground (1), every input and angle moving."""
    rng = np.random.default_rng(seed)
    table = empty_table(rows)
    table[:] = 0.0
    table[:, INDEX["t"]] = np.arange(rows) * TS
    table[:, INDEX["m0"]] = np.where(np.arange(rows) < 10, 1, 5)
    walk = np.cumsum(rng.normal(0.0, 0.05, (rows, 3)), axis=0)
    for k, name in enumerate(("x", "y", "z")):
        table[:, INDEX[f"{name}_fsm"]] = walk[:, k] + (-10.0 if name == "z" else 0.0)
        table[:, INDEX[name]] = table[:, INDEX[f"{name}_fsm"]] + rng.normal(0.0, 0.1, rows)
    table[:, INDEX["z"]] -= OFFSET_M
    for name in ("phi", "theta", "psi", "phi_ref", "theta_ref", "psi_fsm"):
        table[:, INDEX[name]] = rng.uniform(-0.3, 0.3, rows)
    table[:, INDEX["u"]] = rng.uniform(0.0, 5.0, rows)
    for name in ("d_col", "d_lon", "d_lat", "d_ped", "d_t"):
        table[:, INDEX[name]] = rng.uniform(-0.9, 0.9, rows)
    table[:, INDEX["Omega"]] = 167.0 + rng.normal(0.0, 1.0, rows)
    meta = {
        REFERENCE_OFFSET_KEY: OFFSET_M,
        "ts_s": TS,
        "mission": "made",
        "configuration": "ss",
        "seed": 3,
        "wind_mps": 1.0,
        "wind_model": "turning",
        "completed": True,
        "end_reason": "end",
        "end_detail": "End reached",
        "source": "/nonexistent/made.yaml",
    }
    return FlightLog(table, meta)
