"""Perturbations of a Monte Carlo study: ``NAME=DIST`` items, their draws per run, and the vehicle and
sensor parameters a run flies with them.

Grammar of one item (``--vary``)::

    ITEM := NAME "=" DIST
    DIST := "normal(" MEAN "," SD ")"        SD > 0
          | "uniform(" LO "," HI ")"         LO < HI
          | "lognormal(" MU "," SIGMA ")"    SIGMA > 0; the draw is exp(N(MU, SIGMA))

The numbers are finite decimals (spaces allowed around them). NAME is

- a vehicle parameter: a field of ``plant.params.XCellParams`` (``mass_full_kg``) or a group of
  them (``VEHICLE_GROUPS``: ``mass``, ``inertia_xx`` …). The draw d is a relative spread: the
  parameter flies as value · (1 + d), so ``mass=normal(0,0.05)`` is a 5 % standard deviation;
- a sensor parameter: ``SECTION.FIELD`` for a noise, bias or walk magnitude of
  ``sensors.params`` (``gps.position_noise_horizontal_m``), or ``SECTION.noise`` /
  ``SECTION.bias`` for all of a section's noise or bias magnitudes. The draw d is a factor: the
  parameter flies as value · d, so ``gps.noise=uniform(0.5,2)`` halves to doubles the GPS noise.

Every item has its own random stream per run: ``SeedSequence(seed, spawn_key=(DRAW_STREAM,
crc32(NAME)))``, so a run's draw of one item depends only on the run's seed and the item's name
and distribution, never on the other items, the number of runs or the workers. The wind and the
faults use other spawn keys of the same seed (``plant.wind``, ``sim.faults``).
"""

from __future__ import annotations

import dataclasses
import math
import re
import zlib
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from smoothflight.errors import SmoothflightError
from smoothflight.plant.errors import PlantError
from smoothflight.plant.params import FIELD_NAMES, XCellParams
from smoothflight.sensors.params import SECTIONS, SensorParams

__all__ = [
    "DISTRIBUTIONS",
    "DRAW_STREAM",
    "VEHICLE_GROUPS",
    "Distribution",
    "DrawError",
    "Perturbed",
    "VaryItem",
    "apply_draws",
    "draw",
    "parse_vary",
]

DRAW_STREAM = 200
"""Spawn key of the draws under a run's seed (the wind models use 0, 1, …; the faults 100, 101)."""

DISTRIBUTIONS = ("normal", "uniform", "lognormal")

VEHICLE_GROUPS = {
    "mass": ("mass_full_kg",),
    "inertia_xx": ("inertia_xx_full_kg_m2", "inertia_xx_empty_kg_m2"),
    "inertia_yy": ("inertia_yy_full_kg_m2", "inertia_yy_empty_kg_m2"),
    "inertia_zz": ("inertia_zz_full_kg_m2", "inertia_zz_empty_kg_m2"),
}
"""Short names for vehicle parameters varied together (one draw scales every field of a group)."""

SENSOR_MAGNITUDES = ("noise", "bias", "walk")
"""A sensor field may vary when its name holds one of these: the magnitudes
``SensorParams.scaled_noise`` scales. Rates, latency and the sonar's limits must keep the suite's
whole-number ratios and stay fixed."""

_DIST = re.compile(r"^\s*([a-z]+)\s*\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)\s*$")


class DrawError(SmoothflightError):
    """A perturbation that breaks a rule; the message names the item and the rule."""


@dataclass(frozen=True)
class Distribution:
    """One of ``DISTRIBUTIONS`` with its two numbers (normal: mean, sd; uniform: lo, hi;
    lognormal: μ, σ of the draw's natural logarithm)."""

    kind: str
    a: float
    b: float

    @property
    def text(self) -> str:
        return f"{self.kind}({self.a!r},{self.b!r})"

    def sample(self, rng: np.random.Generator) -> float:
        if self.kind == "normal":
            return float(rng.normal(self.a, self.b))
        if self.kind == "uniform":
            return float(rng.uniform(self.a, self.b))
        return float(rng.lognormal(self.a, self.b))


@dataclass(frozen=True)
class VaryItem:
    """A parsed ``NAME=DIST``: the name as given, whether it is a sensor item, the fields it scales
    (vehicle field names, or (section, field) pairs) and the distribution of its draw."""

    name: str
    sensor: bool
    fields: tuple[str, ...]
    distribution: Distribution

    @property
    def text(self) -> str:
        return f"{self.name}={self.distribution.text}"

    def factor(self, d: float) -> float:
        """What the fields are multiplied by for the draw ``d`` (module docstring)."""
        return d if self.sensor else 1.0 + d


def _number(item: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise DrawError(f"{item}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise DrawError(f"{item}: the numbers must be finite, got {text!r}")
    return value


def parse_distribution(item: str, text: str) -> Distribution:
    """``normal(m,sd)``, ``uniform(lo,hi)`` or ``lognormal(mu,sigma)``; a bad one is refused."""
    match = _DIST.match(text)
    if match is None:
        kinds = ", ".join(DISTRIBUTIONS)
        raise DrawError(f"{item}: the distribution must read KIND(A,B), KIND one of {kinds}")
    kind, a_text, b_text = match.groups()
    if kind not in DISTRIBUTIONS:
        raise DrawError(f"{item}: unknown distribution {kind!r} (choose one of {', '.join(DISTRIBUTIONS)})")
    a, b = _number(item, a_text), _number(item, b_text)
    if kind == "uniform" and not a < b:
        raise DrawError(f"{item}: uniform(lo,hi) needs lo < hi")
    if kind == "normal" and not b > 0.0:
        raise DrawError(f"{item}: normal(mean,sd) needs sd > 0")
    if kind == "lognormal" and not b > 0.0:
        raise DrawError(f"{item}: lognormal(mu,sigma) needs sigma > 0")
    return Distribution(kind, a, b)


def _sensor_fields(item: str, name: str) -> tuple[str, ...]:
    section, _, field = name.partition(".")
    if section not in SECTIONS:
        raise DrawError(f"{item}: unknown sensor {section!r} (choose one of {', '.join(SECTIONS)})")
    names = [spec.name for spec in dataclasses.fields(SECTIONS[section])]
    if field in ("noise", "bias"):
        chosen = tuple(f"{section}.{n}" for n in names if field in n)
        if not chosen:
            raise DrawError(f"{item}: {section} has no {field} parameter")
        return chosen
    if field not in names:
        raise DrawError(
            f"{item}: unknown parameter {field!r} of {section} "
            f"(choose noise, bias or one of {', '.join(names)})"
        )
    if not any(word in field for word in SENSOR_MAGNITUDES):
        raise DrawError(f"{item}: only noise, bias and walk magnitudes can vary, not {section}.{field}")
    return (f"{section}.{field}",)


def parse_vary(text: str) -> VaryItem:
    """One ``NAME=DIST`` item (module docstring); an unknown name or a bad distribution is refused
    in one line naming the item and the rule."""
    name, sep, dist = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise DrawError(f"{text!r}: must read NAME=DIST, e.g. mass=normal(0,0.05)")
    distribution = parse_distribution(text, dist)
    if "." in name:
        return VaryItem(name, True, _sensor_fields(text, name), distribution)
    if name in VEHICLE_GROUPS:
        return VaryItem(name, False, VEHICLE_GROUPS[name], distribution)
    if name in FIELD_NAMES:
        return VaryItem(name, False, (name,), distribution)
    groups = ", ".join(VEHICLE_GROUPS)
    raise DrawError(
        f"{text}: unknown parameter {name!r} (a field of the vehicle file, one of {groups}, "
        "or SENSOR.FIELD for a sensor)"
    )


def check_items(items: Sequence[VaryItem]) -> None:
    """No parameter varied by two items."""
    seen: dict[str, str] = {}
    for item in items:
        for field in item.fields:
            if field in seen:
                raise DrawError(f"{item.text}: {field} is already varied by {seen[field]}")
            seen[field] = item.text


def draw(item: VaryItem, seed: int) -> float:
    """The draw d of ``item`` for the run of ``seed`` (its own stream, module docstring)."""
    key = (DRAW_STREAM, zlib.crc32(item.name.encode("utf-8")))
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))
    return item.distribution.sample(rng)


@dataclass(frozen=True)
class Perturbed:
    """The parameters one run flies: the vehicle's and the sensors' (None: the base ones unchanged)."""

    params: XCellParams | None
    sensors: SensorParams | None


def _scaled_sensors(base: SensorParams, factors: dict[str, float], item_of: dict[str, str]) -> SensorParams:
    sections = {}
    for section in SECTIONS:
        values = dataclasses.asdict(getattr(base, section))
        for field in list(values):
            key = f"{section}.{field}"
            if key in factors:
                values[field] *= factors[key]
                if not (math.isfinite(values[field]) and values[field] >= 0.0):
                    raise DrawError(f"{item_of[key]}: draws {key} = {values[field]!r}: must be >= 0")
        sections[section] = type(getattr(base, section))(**values)
    return SensorParams(**sections)


def apply_draws(
    items: Sequence[VaryItem], draws: Sequence[float], params: XCellParams, sensors: SensorParams | None
) -> Perturbed:
    """The base ``params`` and ``sensors`` with each item's draw applied (module docstring); a drawn
    value outside its parameter's rules is refused, naming the item, the parameter and the rule."""
    vehicle: dict[str, float] = {}
    sensor: dict[str, float] = {}
    item_of: dict[str, str] = {}
    for item, d in zip(items, draws, strict=True):
        factor = item.factor(d)
        for field in item.fields:
            item_of[field] = item.text
            if item.sensor:
                sensor[field] = factor
            else:
                vehicle[field] = getattr(params, field) * factor
    new_params = None
    if vehicle:
        try:
            new_params = params.replace(**vehicle)
        except PlantError as error:
            field = error.item or ""
            drawn = f"draws {field} = {vehicle[field]!r}" if field in vehicle else f"breaks {field}"
            culprit = item_of.get(field, " and ".join(sorted(set(item_of.values()))))
            raise DrawError(f"{culprit}: {drawn}: {error.rule}") from None
    new_sensors = None
    if sensor:
        assert sensors is not None, "sensor items need the base sensor parameters"
        new_sensors = _scaled_sensors(sensors, sensor, item_of)
    return Perturbed(new_params, new_sensors)
