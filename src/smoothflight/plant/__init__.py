"""The nonlinear X-Cell plant (paper §3, Eq. 1; Gavrilets' model): parameters as data, the
compiled derivative and RK4 integrator with ground contact, trim, linearisation and wind.

Modules: ``params`` (vehicle data), ``state`` (vector layouts), ``dynamics`` (ẋ), ``integrate``
(``step``), ``trim`` (trim, linearise), ``wind`` (wind models); docs/plant.md describes the API.
"""

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)

__all__ = [
    "airframe",
    "compiled",
    "dynamics",
    "engine",
    "errors",
    "gusts",
    "integrate",
    "outputs",
    "params",
    "rotor",
    "state",
    "tail",
    "trim",
    "wind",
]
"""The public modules (``from smoothflight.plant import *`` imports them)."""
