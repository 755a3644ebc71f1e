"""Benchmarks behind ``smoothflight bench``: each layer's module exposes ``measure() -> dict``.

A figure's key carries its unit (``_ms``, ``_us_median``, ``_per_s``, ``_rtf``). Benchmarks are
never timed unit tests: they report, and the README quotes what they reported.
"""

from __future__ import annotations

import importlib
import os
import platform

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)

LAYERS = ("trajectory", "fsm", "plant", "control", "sim", "estimation")
"""Modules ``smoothflight.bench.<layer>``, measured in this order when present."""


def machine() -> dict[str, str | int]:
    """What the figures were measured on."""
    return {
        "machine_cpu": platform.processor() or platform.machine(),
        "machine_cores": os.cpu_count() or 1,
        "machine_python": platform.python_version(),
        "machine_system": f"{platform.system()} {platform.release()}",
    }


def run_all(only: tuple[str, ...] = ()) -> dict[str, float | str | int]:
    """Every layer's figures (or those of ``only``), after the machine description."""
    figures: dict[str, float | str | int] = dict(machine())
    for layer in LAYERS:
        if only and layer not in only:
            continue
        try:
            module = importlib.import_module(f"smoothflight.bench.{layer}")
        except ModuleNotFoundError as error:
            if error.name != f"smoothflight.bench.{layer}":
                raise
            continue
        figures.update(module.measure())
    return figures
