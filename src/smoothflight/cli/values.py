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


def whole_number(text: str, label: str, minimum: int) -> int:
    """An integer >= ``minimum`` given for ``label`` (an option), or a UsageError naming it."""
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"{label}: must be an integer >= {minimum}, got {text!r}") from None
    if value < minimum:
        raise UsageError(f"{label}: must be an integer >= {minimum}, got {value}")
    return value


def positive_int(text: str, label: str) -> int:
    """An integer >= 1 given for ``label`` (an option), or a UsageError naming it."""
    return whole_number(text, label, 1)
