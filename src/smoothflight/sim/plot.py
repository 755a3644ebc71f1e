"""The figure of one flight: rendered and flown path from above, and against time the altitude,
speeds, attitude, heading, inputs and FSM states (``smoothflight fly --plot``)."""

from __future__ import annotations

from typing import IO

import numpy as np
from matplotlib.figure import Figure

from smoothflight.angles import wrap_pi
from smoothflight.fsm import Mode
from smoothflight.sim.log import FlightLog
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, flight_metrics, ned_velocity

FIGURE_SIZE_IN = (16.0, 11.0)
FIGURE_DPI = 110
REFERENCE_STYLE = {"linestyle": "--", "linewidth": 1.0}
FLOWN_STYLE = {"linewidth": 1.2}
MANUAL_SHADE = {"color": "tab:cyan", "alpha": 0.15, "linewidth": 0}
INPUTS = (("d_col", "δ_col", "tab:blue"), ("d_lon", "δ_lon", "tab:orange"), ("d_lat", "δ_lat", "tab:green"),
          ("d_ped", "δ_ped", "tab:red"), ("d_t", "δ_t", "0.6"))


def _title(log: FlightLog) -> str:
    meta = log.meta
    metrics = flight_metrics(log)
    verdict = "completed" if meta.get("completed") else f"NOT completed ({meta.get('end_reason')})"
    return (
        f"{meta['mission']} — {meta['configuration']} ({meta['position']} / {meta['speed']}), wind "
        f"{meta['wind_mps']:g} m/s turning, seed {meta['seed']}: {verdict}, {log['t'][-1]:.1f} s; "
        f"position error {metrics.position_error_m:.3f} m, E_ψ {np.degrees(metrics.E['psi']):.2f}°"
    )


def _top_view(axes, log: FlightLog, waypoints: np.ndarray | None) -> None:
    axes.plot(log["y_fsm"], log["x_fsm"], color="k", label="rendered (x_fsm)", **REFERENCE_STYLE)
    axes.plot(log["y"], log["x"], color="tab:blue", label="flown", **FLOWN_STYLE)
    if waypoints is not None and len(waypoints):
        axes.plot(waypoints[:, 1], waypoints[:, 0], "o", color="tab:orange", markersize=4, label="waypoints")
    axes.set_xlabel("east y (m)")
    axes.set_ylabel("north x (m)")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, linewidth=0.3)
    axes.legend(fontsize=8, loc="best")
    axes.set_title("path from above", fontsize=9)


def _states(axes, log: FlightLog) -> None:
    t, m0 = log["t"], log["m0"].astype(int)
    axes.step(t, m0, where="post", color="k", linewidth=1.2)
    visited = sorted(set(m0.tolist()))
    axes.set_yticks(visited, [Mode(m).label for m in visited], fontsize=7)
    axes.set_ylim(min(visited) - 0.5, max(visited) + 0.5)
    axes.set_ylabel("FSM state")
    axes.grid(True, linewidth=0.3)


def _shade_manual(axes, log: FlightLog) -> None:
    manual = log["m_a"] == 0
    if not manual.any():
        return
    padded = np.concatenate([[0], manual.astype(np.int8), [0]])
    edges = np.flatnonzero(np.diff(padded))
    t = log["t"]
    ts = float(log.meta["ts_s"])
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        axes.axvspan(t[start], t[stop - 1] + ts, **MANUAL_SHADE)


def _time_panels(panels, log: FlightLog) -> None:
    t = log["t"]
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    altitude, speed, attitude, heading, inputs, states = panels

    altitude.plot(t, -log["z_fsm"], color="k", label="reference", **REFERENCE_STYLE)
    altitude.plot(t, -(log["z"] + offset), color="tab:blue", label="flown (skids)", **FLOWN_STYLE)
    altitude.set_ylabel("altitude (m)")

    v_n, v_e, v_d = ned_velocity(log["u"], log["v"], log["w"], log["phi"], log["theta"], log["psi"])
    horizontal_ref = np.hypot(log["vx_fsm"], log["vy_fsm"])
    speed.plot(t, horizontal_ref, color="k", label="horizontal ref", **REFERENCE_STYLE)
    speed.plot(t, np.hypot(v_n, v_e), color="tab:blue", label="horizontal", **FLOWN_STYLE)
    speed.plot(t, -log["vz_fsm"], color="0.4", label="climb ref", linestyle=":", linewidth=1.0)
    speed.plot(t, -v_d, color="tab:green", label="climb", **FLOWN_STYLE)
    speed.set_ylabel("speed (m/s)")

    for name, label, colour in (("phi", "φ", "tab:blue"), ("theta", "θ", "tab:orange")):
        attitude.plot(t, np.degrees(log[f"{name}_ref"]), color=colour, alpha=0.6, **REFERENCE_STYLE)
        attitude.plot(t, np.degrees(log[name]), color=colour, label=f"{label} (-- ref)", **FLOWN_STYLE)
    attitude.set_ylabel("attitude (deg)")

    # Unwrapped, with the flown heading drawn about the reference, so ±180° shows no jumps.
    psi_fsm = np.unwrap(log["psi_fsm"])
    heading.plot(t, np.degrees(psi_fsm), color="k", label="ψ_fsm", **REFERENCE_STYLE)
    heading.plot(t, np.degrees(psi_fsm + wrap_pi(log["psi"] - log["psi_fsm"])), color="tab:blue", label="ψ",
                 **FLOWN_STYLE)
    heading.set_ylabel("heading (deg)")

    for name, label, colour in INPUTS:
        inputs.plot(t, log[name], color=colour, label=label, linewidth=1.0)
    inputs.set_ylabel("inputs δ")
    inputs.set_ylim(-1.05, 1.05)

    _states(states, log)
    states.set_xlabel("time (s)")
    for axes in panels:
        _shade_manual(axes, log)
        if axes is not states:
            axes.grid(True, linewidth=0.3)
            axes.legend(fontsize=7, loc="upper right", ncol=5 if axes is inputs else 2)


def flight_figure(log: FlightLog, waypoints: np.ndarray | None = None) -> Figure:
    """The figure of ``log``; ``waypoints`` (NED, (n, 3)) are marked on the top view."""
    figure = Figure(figsize=FIGURE_SIZE_IN, dpi=FIGURE_DPI, layout="constrained")
    grid = figure.add_gridspec(6, 2, width_ratios=(1.0, 1.6))
    _top_view(figure.add_subplot(grid[:, 0]), log, waypoints)
    first = figure.add_subplot(grid[0, 1])
    panels = [first] + [figure.add_subplot(grid[row, 1], sharex=first) for row in range(1, 6)]
    for axes in panels[:-1]:
        axes.tick_params(labelbottom=False)
    _time_panels(panels, log)
    figure.suptitle(_title(log), fontsize=10)
    return figure


def write_flight_plot(log: FlightLog, handle: IO, fmt: str, waypoints: np.ndarray | None = None) -> None:
    """Draw ``log``'s figure into the open binary ``handle`` in format ``fmt`` (png, svg, pdf)."""
    flight_figure(log, waypoints).savefig(handle, format=fmt)
