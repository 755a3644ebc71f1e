"""The figure of one flight: rendered and flown path from above, and against time the altitude,
speeds, attitude, heading, inputs and FSM states (``smoothflight fly --plot``).

The title says what the run did (``sim.describe``: outcome and why, wind, estimator, faults,
touchdown); each fault's start and the safe landing's command are marked on every time panel; a
run on the EKF draws x̂ beside x; the heading is unwrapped, so a spin climbs instead of jumping
at ±180°; the top view's panel is as wide as its path at equal scale allows, within bounds.
"""

from __future__ import annotations

import textwrap
from typing import IO

import numpy as np
from matplotlib.figure import Figure

from smoothflight.angles import wrap_pi_array
from smoothflight.fsm import Mode
from smoothflight.sim.describe import estimator_text, fault_notes, outcome, touchdown_text, wind_text
from smoothflight.sim.log import FlightLog
from smoothflight.sim.metrics import REFERENCE_OFFSET_KEY, flight_metrics, ned_velocity

FIGURE_SIZE_IN = (16.0, 11.0)
FIGURE_DPI = 110
TITLE_CHARS = 190
"""Title lines are wrapped at this many characters (the figure's width at font size 10)."""
TOP_VIEW_WIDTH_IN = (2.5, 6.0)
"""The top view's panel width: from its path's aspect at the figure's height, within these bounds
(a line north is not given a third of the figure, nor a long line east all of it)."""
TIME_PANEL_HEIGHT_SHARE = 0.88
"""The share of the figure's height the panels get (the rest is the title and the margins)."""
PATH_MARGIN = 0.06
"""Room around the path in the top view, as a share of its larger extent."""
REFERENCE_STYLE = {"linestyle": "--", "linewidth": 1.0}
FLOWN_STYLE = {"linewidth": 1.2}
ESTIMATE_STYLE = {"linestyle": ":", "linewidth": 1.2, "color": "tab:purple"}
FAULT_STYLE = {"color": "tab:red", "linestyle": "-.", "linewidth": 1.0, "alpha": 0.8}
SAFE_LANDING_STYLE = {"color": "tab:brown", "linestyle": "-", "linewidth": 1.4, "alpha": 0.8}
MANUAL_SHADE = {"color": "tab:cyan", "alpha": 0.15, "linewidth": 0}
INPUTS = (("d_col", "δ_col", "tab:blue"), ("d_lon", "δ_lon", "tab:orange"), ("d_lat", "δ_lat", "tab:green"),
          ("d_ped", "δ_ped", "tab:red"), ("d_t", "δ_t", "0.6"))


def _title(log: FlightLog) -> str:
    meta = log.meta
    metrics = flight_metrics(log)
    ended = outcome(meta)
    faults = "; ".join(note.text for note in fault_notes(meta)) or "none"
    lines = [
        f"{meta['mission']} — {meta['configuration']} ({meta['position']} / {meta['speed']}), "
        f"{wind_text(meta)}; {estimator_text(meta)}; faults: {faults}",
        f"{ended.kind}: {ended.why}",
        f"{touchdown_text(meta)}; position error {metrics.position_error_m:.3f} m, "
        f"E_ψ {np.degrees(metrics.E['psi']):.2f}°",
    ]
    return "\n".join(textwrap.fill(line, TITLE_CHARS) for line in lines)


def _has_estimate(log: FlightLog) -> bool:
    return log.estimate is not None


def _path_extent(log: FlightLog, waypoints: np.ndarray | None) -> tuple[float, float]:
    """(east, north) extent in m of everything the top view draws, with its margin."""
    north = [log["x_fsm"], log["x"]]
    east = [log["y_fsm"], log["y"]]
    if waypoints is not None and len(waypoints):
        north.append(waypoints[:, 0])
        east.append(waypoints[:, 1])
    spans = []
    for values in (east, north):
        finite = np.concatenate(values)
        finite = finite[np.isfinite(finite)]
        spans.append(float(np.ptp(finite)) if finite.size else 0.0)
    margin = PATH_MARGIN * max(max(spans), 1.0)
    return spans[0] + 2.0 * margin, spans[1] + 2.0 * margin


def top_view_width_in(log: FlightLog, waypoints: np.ndarray | None) -> float:
    """The top view's width: its path's east/north aspect times the panel height, within bounds."""
    east, north = _path_extent(log, waypoints)
    height = TIME_PANEL_HEIGHT_SHARE * FIGURE_SIZE_IN[1]
    low, high = TOP_VIEW_WIDTH_IN
    return float(np.clip(height * east / north, low, high))


def _top_view(axes, log: FlightLog, waypoints: np.ndarray | None) -> None:
    axes.plot(log["y_fsm"], log["x_fsm"], color="k", label="rendered (x_fsm)", **REFERENCE_STYLE)
    axes.plot(log["y"], log["x"], color="tab:blue", label="flown x", **FLOWN_STYLE)
    if _has_estimate(log):
        axes.plot(log["y_hat"], log["x_hat"], label="estimate x̂", **ESTIMATE_STYLE)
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


def _unwrap(angle: np.ndarray) -> np.ndarray:
    """``np.unwrap`` over the finite samples (an estimate is NaN before its filter starts)."""
    out = np.array(angle, dtype=float)
    finite = np.isfinite(out)
    out[finite] = np.unwrap(out[finite])
    return out


def unwrapped_heading(log: FlightLog, name: str = "psi") -> tuple[np.ndarray, np.ndarray]:
    """(ψ_fsm, ψ) in rad, both continuous: the reference unwrapped, and column ``name`` (ψ or ψ̂)
    as the reference plus its unwrapped difference from it, so ±180° shows no jumps and a spin
    climbs by 360° a turn."""
    psi_fsm = _unwrap(log["psi_fsm"])
    return psi_fsm, psi_fsm + _unwrap(wrap_pi_array(log[name] - log["psi_fsm"]))


def _horizontal_and_climb(log: FlightLog, suffix: str = "") -> tuple[np.ndarray, np.ndarray]:
    names = ("u", "v", "w", "phi", "theta", "psi")
    v_n, v_e, v_d = ned_velocity(*(log[f"{name}{suffix}"] for name in names))
    return np.hypot(v_n, v_e), -v_d


def _mark_events(panels, log: FlightLog) -> None:
    """A line at each fault's start and at the safe landing's command, labelled on the top panel."""
    notes = fault_notes(log.meta)
    marks = [(note.start_s, note.label, FAULT_STYLE) for note in notes if note.start_s is not None]
    landing = log.meta.get("safe_landing")
    if landing is not None:
        marks.append((float(landing["t_s"]), "safe landing", SAFE_LANDING_STYLE))
    for start, label, style in marks:
        for axes in panels:
            axes.axvline(start, **style)
        panels[0].annotate(
            label, (start, 1.0), xycoords=("data", "axes fraction"), xytext=(2, 2),
            textcoords="offset points", va="bottom", ha="left", fontsize=7, color=style["color"],
        )


def _time_panels(panels, log: FlightLog) -> None:
    t = log["t"]
    offset = float(log.meta[REFERENCE_OFFSET_KEY])
    estimate = _has_estimate(log)
    altitude, speed, attitude, heading, inputs, states = panels

    altitude.plot(t, -log["z_fsm"], color="k", label="reference", **REFERENCE_STYLE)
    altitude.plot(t, -(log["z"] + offset), color="tab:blue", label="flown (skids)", **FLOWN_STYLE)
    if estimate:
        altitude.plot(t, -(log["z_hat"] + offset), label="estimate", **ESTIMATE_STYLE)
    altitude.set_ylabel("altitude (m)")

    horizontal, climb = _horizontal_and_climb(log)
    horizontal_ref = np.hypot(log["vx_fsm"], log["vy_fsm"])
    speed.plot(t, horizontal_ref, color="k", label="horizontal ref", **REFERENCE_STYLE)
    speed.plot(t, horizontal, color="tab:blue", label="horizontal", **FLOWN_STYLE)
    speed.plot(t, -log["vz_fsm"], color="0.4", label="climb ref", linestyle=":", linewidth=1.0)
    speed.plot(t, climb, color="tab:green", label="climb", **FLOWN_STYLE)
    if estimate:
        horizontal_hat, _ = _horizontal_and_climb(log, "_hat")
        speed.plot(t, horizontal_hat, label="horizontal estimate", **ESTIMATE_STYLE)
    speed.set_ylabel("speed (m/s)")

    for name, label, colour in (("phi", "φ", "tab:blue"), ("theta", "θ", "tab:orange")):
        attitude.plot(t, np.degrees(log[f"{name}_ref"]), color=colour, alpha=0.6, **REFERENCE_STYLE)
        attitude.plot(t, np.degrees(log[name]), color=colour, label=f"{label} (-- ref)", **FLOWN_STYLE)
        if estimate:
            attitude.plot(t, np.degrees(log[f"{name}_hat"]), color=colour, linestyle=":", linewidth=1.0,
                          label=f"{label} estimate")
    attitude.set_ylabel("attitude (deg)")

    psi_fsm, psi = unwrapped_heading(log)
    heading.plot(t, np.degrees(psi_fsm), color="k", label="ψ_fsm", **REFERENCE_STYLE)
    heading.plot(t, np.degrees(psi), color="tab:blue", label="ψ", **FLOWN_STYLE)
    if estimate:
        psi_hat = unwrapped_heading(log, "psi_hat")[1]
        heading.plot(t, np.degrees(psi_hat), label="ψ estimate", **ESTIMATE_STYLE)
    heading.set_ylabel("heading (deg, unwrapped)")

    for name, label, colour in INPUTS:
        inputs.plot(t, log[name], color=colour, label=label, linewidth=1.0)
    inputs.set_ylabel("inputs δ")
    inputs.set_ylim(-1.05, 1.05)

    _states(states, log)
    states.set_xlabel("time (s)")
    _mark_events(panels, log)
    for axes in panels:
        _shade_manual(axes, log)
        if axes is not states:
            axes.grid(True, linewidth=0.3)
            axes.legend(fontsize=7, loc="upper right", ncol=5 if axes is inputs else 2)


def flight_figure(log: FlightLog, waypoints: np.ndarray | None = None) -> Figure:
    """The figure of ``log``; ``waypoints`` (NED, (n, 3)) are marked on the top view."""
    figure = Figure(figsize=FIGURE_SIZE_IN, dpi=FIGURE_DPI, layout="constrained")
    top_width = top_view_width_in(log, waypoints)
    grid = figure.add_gridspec(6, 2, width_ratios=(top_width, FIGURE_SIZE_IN[0] - top_width))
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
