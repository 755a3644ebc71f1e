from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)
