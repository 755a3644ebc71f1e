"""Benchmarks behind ``smoothflight bench``: each layer's module exposes ``measure() -> dict``.

A figure's key carries its unit (``_ms``, ``_us_median``, ``_per_s``, ``_rtf``). Benchmarks are
never timed unit tests: they report, and docs/performance.md is the page ``bench --markdown``
prints from what they reported.
"""

from __future__ import annotations

import importlib
import os
import platform
from importlib import metadata

from smoothflight import numba_ready  # noqa: F401  (numba's cache checked before this layer compiles)

__all__ = [
    "campaign",
    "control",
    "estimation",
    "fsm",
    "link",
    "montecarlo",
    "plant",
    "sim",
    "trajectory",
]
"""The public modules (``from smoothflight.bench import *`` imports them)."""

LAYERS = ("trajectory", "fsm", "plant", "control", "sim", "estimation", "link", "campaign", "montecarlo")
"""Modules ``smoothflight.bench.<layer>``, measured in this order when present."""

ON_REQUEST = ("campaign", "montecarlo")
"""Layers measured only when named (``--only``) or for the whole page (``--markdown``): they take minutes."""


def _cpu_model() -> str:
    """The CPU's model name (Linux's /proc/cpuinfo), else what ``platform`` knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


def load_average() -> str:
    """The 1-minute load average (runnable processes per machine), "unknown" where the OS has none."""
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except (AttributeError, OSError):
        return "unknown"


def machine() -> dict[str, str | int]:
    """What the figures were measured on, and how busy it was when they started."""
    return {
        "machine_load_start": load_average(),
        "machine_cpu": _cpu_model(),
        "machine_arch": platform.machine(),
        "machine_cores": os.cpu_count() or 1,
        "machine_python": platform.python_version(),
        "machine_numpy": _version("numpy"),
        "machine_numba": _version("numba"),
        "machine_system": f"{platform.system()} {platform.release()}",
    }


def run_all(only: tuple[str, ...] = (), everything: bool = False) -> dict[str, float | str | int]:
    """Every layer's figures (those of ``only``; the on-request layers too with ``everything``),
    after the machine description."""
    figures: dict[str, float | str | int] = dict(machine())
    for layer in LAYERS:
        if only and layer not in only:
            continue
        if not only and not everything and layer in ON_REQUEST:
            continue
        try:
            module = importlib.import_module(f"smoothflight.bench.{layer}")
        except ModuleNotFoundError as error:
            if error.name != f"smoothflight.bench.{layer}":
                raise
            continue
        figures.update(module.measure())
    figures["machine_load_end"] = load_average()
    return figures
