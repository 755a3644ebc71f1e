"""smoothflight: trajectory smoothing and transition management for a small autonomous helicopter.

``import smoothflight as sf``: ``sf.load_mission``, ``sf.example``, ``sf.plan``, ``sf.fly``,
``sf.trim``, ``sf.campaign``, ``sf.montecarlo`` (``smoothflight.api``).

The layers are those of docs/architecture.md: mission and formats → trajectory → fsm → plant →
control → sensors and estimation, with the simulator, experiments and the command line on top.
"""

__version__ = "0.1.0"

__all__ = [
    "Flight",
    "SmoothflightError",
    "__version__",
    "campaign",
    "configuration",
    "example",
    "example_names",
    "fly",
    "load_mission",
    "load_vehicle",
    "montecarlo",
    "plan",
    "trim",
]

_LAZY = {
    "Flight": "smoothflight.api",
    "campaign": "smoothflight.api",
    "fly": "smoothflight.api",
    "montecarlo": "smoothflight.api",
    "plan": "smoothflight.api",
    "trim": "smoothflight.api",
    "configuration": "smoothflight.sim.configurations",
    "example": "smoothflight.example_missions",
    "example_names": "smoothflight.example_missions",
    "load_mission": "smoothflight.formats",
    "load_vehicle": "smoothflight.sim.vehicle",
    "SmoothflightError": "smoothflight.errors",
}
"""The API's names and the module each comes from, imported on first use: ``import smoothflight``
loads neither numpy nor numba."""


def __getattr__(name: str) -> object:
    if name not in _LAZY:
        raise AttributeError(f"module 'smoothflight' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
