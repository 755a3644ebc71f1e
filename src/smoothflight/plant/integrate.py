"""Fixed-step RK4 with ground contact (S1 §15.3: RK4 at 0.01 s), compiled with numba.

Ground contact is a constraint, not a spring: the ground plane is NED z = 0 and the c.g. rests
``cg_height_m`` above it. On the ground the airframe is held level and still (skid friction
holds it horizontally and in yaw) and only the rotor, flapping, governor and fuel states
evolve; it lifts off in the sub-step where the net vertical force points up. An airborne
sub-step that ends at or below the rest height is a touchdown: the c.g. is put back at the rest
height and the airframe comes to rest level (skids absorb the impact). So there is no sinking,
no bouncing and no stiff spring to limit the step. Contact is read from the state alone
(z == rest height), so no extra state is carried.

``step`` returns contact flags: bit ``ON_GROUND`` (on the ground at the end), ``TOUCHDOWN`` and
``LIFTOFF`` (the event happened during this call).

Each derivative evaluation starts both inflow iterations from earlier solutions of the same
call (``dynamics.derivatives_warm``, ``rk4_substep``); the first of each ``step`` or ``simulate``
call starts cold. The chain of starts lives inside one call, so a call's result depends on its
arguments alone. The integrator asks for ẋ only (``aux`` None).
"""

from __future__ import annotations

import math

import numpy as np

from smoothflight.plant import params as prm
from smoothflight.plant import state as st
from smoothflight.plant.compiled import jit, kernel
from smoothflight.plant.dynamics import derivatives_warm
from smoothflight.plant.errors import PlantError

ON_GROUND = 1
TOUCHDOWN = 2
LIFTOFF = 4

MAX_STEP_S = 0.01
"""Largest sub-step accepted (S1 integrated at 0.01 s)."""


def check_step(dt: float, substeps: int) -> float:
    """The sub-step dt/substeps, or a ``PlantError`` if it is not a positive step ≤ MAX_STEP_S.

    ``step`` is compiled and does not check its arguments; a caller validates its tick once.
    """
    if not (isinstance(substeps, int) and not isinstance(substeps, bool) and substeps >= 1):
        raise PlantError("plant step", "must be a positive integer", f"substeps {substeps!r}")
    if not (math.isfinite(dt) and dt > 0.0):
        raise PlantError("plant step", "must be a positive number of seconds", f"dt {dt!r}")
    h = dt / substeps
    if h > MAX_STEP_S:
        raise PlantError("plant step", f"sub-step {h:g} s exceeds {MAX_STEP_S:g} s; use more sub-steps",
                         f"dt {dt:g} / substeps {substeps}")
    return h

@kernel
def rk4_substep(x, controls, wind_ned, h, params, held, lam, lam_tr, stages):
    """One classical RK4 step of length h in place on ``x``; ``held`` freezes the airframe.

    ``stages`` is the 5 × N scratch of ``_scratch``: the slopes k1…k4 and the stage state. The
    loops run over the constant ``st.N_STATE``, unrolled to scalar code: vector loads of a slope
    just written element by element by the derivative would wait for the stores to retire.
    (lam, lam_tr) start the inflow iterations of stage 1; stages 2 and 3 start from the stage
    before, stage 4 (t + h) from the line through stages 1 (t) and 3 (t + h/2). Returns the last
    stage's solutions.
    """
    n = st.N_STATE
    k1, k2, k3, k4, tmp = stages[0], stages[1], stages[2], stages[3], stages[4]
    lam1, lam1_tr = derivatives_warm(x, controls, wind_ned, params, held, lam, lam_tr, k1, None)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    lam, lam_tr = derivatives_warm(tmp, controls, wind_ned, params, held, lam1, lam1_tr, k2, None)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    lam, lam_tr = derivatives_warm(tmp, controls, wind_ned, params, held, lam, lam_tr, k3, None)
    for i in range(n):
        tmp[i] = x[i] + h * k3[i]
    lam, lam_tr = derivatives_warm(
        tmp, controls, wind_ned, params, held, 2.0 * lam - lam1, 2.0 * lam_tr - lam1_tr, k4, None
    )
    for i in range(n):
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return lam, lam_tr


@kernel
def _settle(x, z_rest):
    """Touchdown: c.g. at the rest height, airframe level and at rest (heading and rotor kept)."""
    x[st.Z] = z_rest
    for i in (st.U, st.V, st.W, st.P, st.Q, st.R, st.PHI, st.THETA):
        x[i] = 0.0


@kernel
def _advance(x, controls, wind_ned, h, params, lam, lam_tr, stages):
    """One sub-step with the ground constraint; returns its event bits and the inflow solutions."""
    z_rest = -params[prm.CG_HEIGHT]
    events = 0
    # The airframe flags as run-time booleans: numba would compile the derivative and the RK4
    # step once for each literal True and False passed.
    free, held = bool(False), bool(True)  # noqa: UP018
    if x[st.Z] >= z_rest:
        lam, lam_tr = derivatives_warm(x, controls, wind_ned, params, free, lam, lam_tr, stages[0], None)
        # Level and at rest, body z is world down: ẇ < 0 means the rotor lifts more than weight.
        if stages[0, st.W] >= 0.0:
            lam, lam_tr = rk4_substep(
                x, controls, wind_ned, h, params, held, lam, lam_tr, stages
            )
            return events, lam, lam_tr
        events |= LIFTOFF
    lam, lam_tr = rk4_substep(x, controls, wind_ned, h, params, free, lam, lam_tr, stages)
    if x[st.Z] >= z_rest:
        _settle(x, z_rest)
        events |= TOUCHDOWN
    return events, lam, lam_tr


@jit
def _scratch(n):
    """The RK4 stages k1…k4 and the stage state, one 5 × n allocation per ``step`` call."""
    return np.empty((5, n))


@jit
def advance_tick(x, controls, wind_ned, dt, substeps, params):
    """``step`` in place: advance the state array ``x`` itself by one tick; returns the flags.

    The closed loop keeps one state array and calls this every T_s: returning a new array from
    compiled code costs about 1 µs per call in boxing, a sixth of the tick's integration.
    """
    stages = _scratch(x.shape[0])
    h = dt / substeps
    events = 0
    lam = lam_tr = math.nan
    for _ in range(substeps):
        bits, lam, lam_tr = _advance(x, controls, wind_ned, h, params, lam, lam_tr, stages)
        events |= bits
    if x[st.Z] >= -params[prm.CG_HEIGHT]:
        events |= ON_GROUND
    return events


@jit
def step(state, controls, wind_ned, dt, substeps, params):
    """Advance one control tick of ``dt`` seconds in ``substeps`` equal RK4 sub-steps.

    Controls and wind are held over the tick (zero-order hold). Returns (new state, flags).
    """
    x = state.copy()
    return x, advance_tick(x, controls, wind_ned, dt, substeps, params)


@jit
def simulate(state, controls, wind_ned, dt, n_steps, params):
    """Open-loop run at fixed controls and wind: the (n_steps + 1) × N trajectory, every step dt."""
    n = state.shape[0]
    trajectory = np.empty((n_steps + 1, n))
    x = state.copy()
    trajectory[0] = x
    stages = _scratch(n)
    lam = lam_tr = math.nan
    for k in range(n_steps):
        _events, lam, lam_tr = _advance(
            x, controls, wind_ned, dt, params, lam, lam_tr, stages
        )
        trajectory[k + 1] = x
    return trajectory
