"""Number-valued command-line options, each refused in one line that names the option and the rule."""

from __future__ import annotations

import math

from smoothflight.errors import UsageError


def bounded_float(text: str, label: str, low: float, high: float = math.inf, unit: str = "") -> float:
    """``text`` as a finite float in [low, high]; ``label`` opens the message ("--ts:")."""
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{label} must be a number{unit and ' (' + unit + ')'}, got {text!r}") from None
    if not (math.isfinite(value) and low <= value <= high):
        suffix = f" {unit}" if unit else ""
        bound = f"finite and >= {low:g}" if high == math.inf else f"within [{low:g}, {high:g}]"
        raise UsageError(f"{label} must be {bound}{suffix}, got {text}")
    return value


def positive_int(text: str, label: str) -> int:
    """An integer >= 1 given for ``label`` (an option), or a UsageError naming it."""
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"{label}: must be an integer >= 1, got {text!r}") from None
    if value < 1:
        raise UsageError(f"{label}: must be an integer >= 1, got {value}")
    return value
