"""The compiled ordinary ticks against ``Simulation.step``, the reference: whole flights, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from smoothflight.fsm import Mode, Outputs
from smoothflight.plant import state as st
from smoothflight.sim.health import HealthLimits, HealthState, health_step, rotor_ticks_after
from smoothflight.sim.loop import SimSettings, Simulation

from .flights import plan_of


def stepped(plan, settings: SimSettings) -> Simulation:
    """A run flown by ``Simulation.step`` alone, one tick at a time."""
    simulation = Simulation(plan, settings)
    while simulation.step():
        pass
    return simulation

@pytest.mark.parametrize(
    ("mission", "config", "settings"),
    [
        ("complex", "sr", SimSettings(seed=0)),
        ("square-30", "nn", SimSettings(seed=3, wind_mps=2.0)),
        ("hover", "sr", SimSettings(seed=1, manual=((12.0, 16.0),))),
    ],
)
def test_a_run_flies_the_log_the_reference_steps_fly_with_most_ticks_compiled(
    mission, config, settings, monkeypatch
):
    """``run`` (the ordinary ticks compiled, the rest by ``step``) against ``step`` alone: the same
    log bit for bit, the same events and end; ``step`` flew only the ticks around transitions,
    gain-set switches, speed re-interpolations and the pilot's window."""
    plan = plan_of(mission, config)
    reference = stepped(plan, settings).finish()
    calls = []
    original = Simulation.step

    def counted(self):
        calls.append(self.k)
        return original(self)

    monkeypatch.setattr(Simulation, "step", counted)
    simulation = Simulation(plan, settings)
    simulation.run()
    flight = simulation.finish()
    assert flight.log.data.tobytes() == reference.log.data.tobytes()
    assert flight.log.meta == reference.log.meta and flight.events == reference.events
    assert (flight.end, flight.detail) == (reference.end, reference.detail)
    manual_ticks = sum(round((t1 - t0) / 0.02) for t0, t1 in settings.manual)
    assert len(calls) - manual_ticks < 0.05 * len(flight.log)


LIMITS = HealthLimits()


@settings(max_examples=300, deadline=None)
@given(
    m0=hs.sampled_from(list(Mode)),
    offset=hs.tuples(*[hs.floats(-12.0, 12.0)] * 3),
    phi=hs.floats(-1.0, 1.0),
    theta=hs.floats(-1.0, 1.0),
    ratio=hs.floats(0.8, 1.1),
    rotor_ticks=hs.integers(0, 30),
)
def test_the_compiled_health_check_trips_and_counts_as_health_step(
    m0, offset, phi, theta, ratio, rotor_ticks
):
    """Without actuator faults: −1 exactly when ``health_step`` trips, else its rotor-speed count."""
    omega_nom = 167.0
    x = np.zeros(len(st.STATE_NAMES))
    x[[st.X, st.Y, st.Z]] = 3.0 + offset[0], -2.0 + offset[1], -10.2 + offset[2]
    x[[st.PHI, st.THETA, st.OMEGA]] = phi, theta, ratio * omega_nom
    state = HealthState(LIMITS, 0.02)
    state.rotor_ticks = rotor_ticks
    out = Outputs(3.0, -2.0, -10.0, 0.0, 0.0, 0.0, 0.0, int(m0))
    reason = health_step(LIMITS, state, x.tolist(), out, 0.2, omega_nom, None, None)
    compiled = rotor_ticks_after(
        x, 3.0, -2.0, -10.0, int(m0), 0.2, omega_nom, LIMITS.max_distance_m, LIMITS.max_tilt_rad,
        LIMITS.min_rotor_speed_ratio, rotor_ticks, state.persistent_ticks,
    )
    assert (compiled == -1) == bool(reason)
    if not reason:
        assert compiled == state.rotor_ticks
