"""smoothflight: trajectory smoothing and transition management for a small autonomous helicopter.

The layers are those of docs/architecture.md: mission and formats → trajectory → fsm → plant →
control → sensors and estimation, with the simulator, experiments and the command line on top.
"""

__version__ = "0.1.0"

from smoothflight import compile_cache as _compile_cache

# Before any compiled module is imported: numba must not load a cache built from other sources.
_compile_cache.refresh()
