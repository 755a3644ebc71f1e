"""The transition-management machine of §6: M_d = ⟨Σ, Δ, S, δ_int, δ_ext, λ, s₀, Γ, t_a⟩ (Eq. 5).

A client (the simulator, a flight computer) builds ``initial_state(plan, config)``, reads its
``outputs`` (λ(Off), for the estimator), then calls ``step(state, report)`` once every T_s.
See docs/fsm.md.
"""

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)
from smoothflight.fsm.config import FsmConfig, FsmConfigError
from smoothflight.fsm.modes import Mode
from smoothflight.fsm.signals import Event, Outputs, VehicleReport
from smoothflight.fsm.state import FsmState, Machine, initial_state
from smoothflight.fsm.step import step

__all__ = [
    "Event",
    "FsmConfig",
    "FsmConfigError",
    "FsmState",
    "Machine",
    "Mode",
    "Outputs",
    "VehicleReport",
    "initial_state",
    "step",
]
