"""Imported first by every layer with compiled code: numba's on-disk cache is checked against the
sources (``smoothflight.compile_cache.ensure``) before any compiled function is compiled or loaded."""

from smoothflight.compile_cache import ensure

ensure()
