"""The claims of §7 (and their restatement in §8), each one sentence, each checked on a table.

A claim is a set of comparisons "A < B" between trajectory means of a quantity (or of a sum of
quantities of one unit) for two (scenario, configuration) cases. The verdict:

- reproduced: every comparison holds (or, for a claim about "most cases", more than half do);
- partly reproduced: more than half hold (for "most cases" claims: at least a quarter);
- not reproduced: fewer;
- not tested: the table lacks a scenario or configuration the claim needs;
- no verdict (one seed): the table has one seed, so no difference can be set against the wind's
  noise; the comparisons are reported as measured, and none is a verdict.

Each failed comparison says whether its difference is within the wind's noise: the mean of the
per-seed differences (the seeds are common to all configurations, so the comparison is paired) is
smaller than twice its standard error. With one seed there is no standard error: "one seed: no
noise estimate".
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from smoothflight.experiments.quantities import (
    ANGLES,
    ATTITUDE,
    EFFORT_QUANTITIES,
    INPUTS,
    POSITION,
    VELOCITY,
)
from smoothflight.experiments.scenarios import GROUPS, SCENARIO_NAMES
from smoothflight.experiments.table import MetricTable

NOISE_STANDARD_ERRORS = 2.0
TIE_RELATIVE = 1e-9
YAW_RANGE_DEG = (10.0, 20.0)
"""§7.2: "large yaw errors of 10–20°"."""

STD = tuple(f"std_{name}" for name in INPUTS)
MAX = tuple(f"max_{name}" for name in INPUTS)


class Verdict(StrEnum):
    REPRODUCED = "reproduced"
    PARTLY = "partly reproduced"
    NOT = "not reproduced"
    UNTESTED = "not tested"
    ONE_SEED = "no verdict (one seed)"


ONE_SEED_NOTE = "one seed: no noise estimate"


@dataclass(frozen=True)
class Measure:
    """A quantity or a sum of quantities of one unit, named for the report."""

    name: str
    quantities: tuple[str, ...]

    @property
    def unit(self) -> str:
        if all(q in ANGLES for q in self.quantities):
            return "°"
        if all(q in POSITION for q in self.quantities) or self.quantities == ("wp_miss",):
            return "m"
        if all(q in VELOCITY for q in self.quantities):
            return "m/s"
        return ""

    @property
    def scale(self) -> float:
        """Display factor: radians are shown in degrees."""
        return math.degrees(1.0) if self.unit == "°" else 1.0


POS = Measure("E_x+E_y+E_z", POSITION)
ATT = Measure("E_φ+E_θ+E_ψ", ATTITUDE)
VEL = Measure("E_vx+E_vy+E_vz", VELOCITY)
XY = Measure("E_x+E_y", ("E_x", "E_y"))
VXY = Measure("E_vx+E_vy", ("E_vx", "E_vy"))
ALT = Measure("E_z", ("E_z",))
YAW = Measure("E_ψ", ("E_psi",))
SIGMA = Measure("Σσ(δ)", STD)
PEAK = Measure("Σmax|δ|", MAX)
MISS = Measure("waypoint miss", ("wp_miss",))


@dataclass(frozen=True)
class Comparison:
    """Whether ``measure`` of case ``lower`` is below that of case ``upper`` (scenario, config)."""

    measure: Measure
    lower: tuple[str, str]
    upper: tuple[str, str]
    lower_mean: float
    upper_mean: float
    within_noise: bool | None
    """The difference is within the seeds' noise; None with one seed (no noise estimate)."""

    @property
    def tied(self) -> bool:
        """The two means agree to TIE_RELATIVE: the same flight up to rounding."""
        return abs(self.lower_mean - self.upper_mean) <= TIE_RELATIVE * max(
            abs(self.lower_mean), abs(self.upper_mean)
        )

    @property
    def holds(self) -> bool:
        return self.lower_mean < self.upper_mean and not self.tied

    def text(self) -> str:
        def case(side: tuple[str, str], mean: float) -> str:
            return f"{side[1]} @ {side[0]} {mean * self.measure.scale:.3g}{self.measure.unit}"

        sign = "<" if self.holds else ("=" if self.tied else "≮")
        noise = " (within the seeds' noise)" if self.within_noise else ""
        if self.within_noise is None and not self.holds:
            noise = f" ({ONE_SEED_NOTE})"
        if self.tied:
            noise = " (equal to 1e-9: the same flight up to rounding)"
        mark = "✓" if self.holds else "✗"
        return (
            f"{mark} {self.measure.name}: {case(self.lower, self.lower_mean)} {sign} "
            f"{case(self.upper, self.upper_mean)}{noise}"
        )


def compare(
    table: MetricTable, measure: Measure, lower: tuple[str, str], upper: tuple[str, str]
) -> Comparison:
    a = table.total(*lower, measure.quantities)
    b = table.total(*upper, measure.quantities)
    difference = a - b
    noise: bool | None = None
    if difference.size > 1:
        standard_error = float(np.std(difference, ddof=1)) / math.sqrt(difference.size)
        noise = abs(float(np.mean(difference))) < NOISE_STANDARD_ERRORS * standard_error
    return Comparison(measure, lower, upper, float(np.mean(a)), float(np.mean(b)), noise)


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: Verdict
    comparisons: tuple[Comparison, ...]
    note: str = ""

    @property
    def held(self) -> int:
        return sum(c.holds for c in self.comparisons)

    def summary(self) -> str:
        if self.verdict is Verdict.UNTESTED:
            return self.note
        failed = [c for c in self.comparisons if not c.holds]
        noisy = sum(bool(c.within_noise) and not c.tied for c in failed)
        tied = sum(c.tied for c in failed)
        text = f"{self.held} of {len(self.comparisons)} comparisons hold"
        if self.verdict is Verdict.ONE_SEED:
            text += f" on the one seed ({ONE_SEED_NOTE}, so no verdict)"
            text += f"; {tied} of those that fail are ties (equal flights)" if tied else ""
        elif failed:
            text += f"; of the {len(failed)} that fail, {noisy} are within the seeds' noise"
            text += f" and {tied} are ties (equal flights)" if tied else ""
        text += f". {self.note}" if self.note else "."
        return text + (f" Context: {self.claim.context}" if self.claim.context else "")


@dataclass(frozen=True)
class Claim:
    """One claim: where the paper makes it, the sentence, the scenarios and configurations it needs,
    and the comparisons that test it."""

    ident: str
    where: str
    sentence: str
    scenarios: tuple[str, ...]
    configs: tuple[str, ...]
    comparisons: Callable[[MetricTable, tuple[str, ...]], list[Comparison]]
    most: bool = False
    """True for a claim about "most cases": more than half must hold."""
    judge: Callable[[MetricTable, tuple[str, ...], list[Comparison]], tuple[Verdict, str]] | None = None
    context: str = ""
    """What in this implementation bears on the claim, whatever the numbers."""


def verdict_of(comparisons: Sequence[Comparison], most: bool) -> Verdict:
    held = sum(c.holds for c in comparisons)
    share = held / len(comparisons)
    if (share > 0.5) if most else (held == len(comparisons)):
        return Verdict.REPRODUCED
    if share > (0.25 if most else 0.5):
        return Verdict.PARTLY
    return Verdict.NOT


def evaluate(claim: Claim, table: MetricTable) -> ClaimResult:
    """Test ``claim`` on ``table``; needs every configuration and at least one scenario it names
    (a claim over a family needs the whole family), and two seeds or more for a verdict."""
    present = tuple(s for s in claim.scenarios if all(table.has(s, c, "E_x") for c in claim.configs))
    family = claim.scenarios not in (SCENARIO_NAMES, CURVED)
    if not present or (family and len(present) < len(claim.scenarios)):
        missing = [s for s in claim.scenarios if s not in present]
        return ClaimResult(
            claim,
            Verdict.UNTESTED,
            (),
            f"needs {', '.join(missing)} with {', '.join(claim.configs)}, not in this suite",
        )
    comparisons = claim.comparisons(table, present)
    verdict, note = verdict_of(comparisons, claim.most), ""
    if claim.judge is not None:
        verdict, note = claim.judge(table, present, comparisons)
    if len(table.seeds) < 2:
        verdict = Verdict.ONE_SEED
    return ClaimResult(claim, verdict, tuple(comparisons), note)


def _increasing(table, scenarios, configs, measures) -> list[Comparison]:
    return [
        compare(table, m, (a, c), (b, c))
        for c in configs
        for m in measures
        for a, b in itertools.pairwise(scenarios)
    ]


def _pairs(table, scenarios, pairs, measures) -> list[Comparison]:
    return [
        compare(table, m, (s, low), (s, high)) for s in scenarios for m in measures for low, high in pairs
    ]


ALL = ("nn", "nr", "sn", "sr", "ss")
LINE, SQUARE, CIRCLE, COMPLEX = GROUPS["line"], GROUPS["square"], GROUPS["circle"], GROUPS["complex"]
CURVED = SQUARE + CIRCLE + COMPLEX
"""Where smoothing changes the path: on the lines the smooth and the straight paths are the same."""
RAMP_PAIRS = (("nr", "nn"), ("sr", "sn"))
"""Same trajectory, ramp speeds below step speeds."""


def _yaw_judge(table: MetricTable, scenarios, comparisons) -> tuple[Verdict, str]:
    low, high = YAW_RANGE_DEG
    values = {(s, c): table.mean(s, c, "E_psi") * math.degrees(1.0) for s in scenarios for c in ("nn", "nr")}
    inside = sum(low <= v <= high for v in values.values())
    listed = ", ".join(f"{c} @ {s} {v:.1f}°" for (s, c), v in values.items())
    note = f"Non-smooth E_ψ: {listed}; {inside} of {len(values)} within {low:g}–{high:g}°"
    larger = all(c.holds for c in comparisons)
    if inside == len(values) and larger:
        return Verdict.REPRODUCED, note + "."
    if larger:
        return Verdict.PARTLY, note + "."
    return Verdict.NOT, note + "."


def _effort_circle(table, scenarios) -> list[Comparison]:
    out = []
    for s in scenarios:
        for smooth in ("sn", "sr", "ss"):
            for rough in ("nn", "nr"):
                for q in EFFORT_QUANTITIES:
                    if smooth == "sn" and q.endswith("_lon"):
                        continue
                    out.append(compare(table, Measure(q, (q,)), (s, smooth), (s, rough)))
    return out


def _sn_lon_note(table: MetricTable, scenarios, comparisons) -> tuple[Verdict, str]:
    exception = [
        compare(table, Measure(q, (q,)), (s, "nn"), (s, "sn"))
        for s in scenarios
        for q in ("std_lon", "max_lon")
    ]
    held = sum(c.holds for c in exception)
    note = (
        f"The stated exception, sn not reducing δ_lon below nn: {held} of {len(exception)} "
        "δ_lon statistics are higher for sn than for nn"
    )
    return verdict_of(comparisons, most=False), note


def _flight_time_note(table: MetricTable, scenarios, comparisons) -> tuple[Verdict, str]:
    ratios = [table.mean(s, "ss", "flight_time") / table.mean(s, "sr", "flight_time") for s in scenarios]
    note = (
        f"E is a time average: ss flights last {min(ratios):.2f}–{max(ratios):.2f} × as long as sr "
        "(Catmull–Rom speeds start slowly between waypoints)"
    )
    return verdict_of(comparisons, most=True), note


def _complex(table, scenarios) -> list[Comparison]:
    out = _pairs(table, scenarios, RAMP_PAIRS, (POS, VEL))
    # nr below nn is already a ramp pair; "lowest" adds the smooth trajectories.
    out += [compare(table, POS, (s, "nr"), (s, c)) for s in scenarios for c in ("sn", "sr", "ss")]
    return out


CLAIMS = (
    Claim(
        "C1",
        "§7.1, Fig. 6",
        "Higher speed gives larger error: on the straight line every configuration's "
        "position, attitude and speed errors grow from 1 to 3 to 5 m/s.",
        LINE,
        ALL,
        lambda t, s: _increasing(t, s, ALL, (POS, ATT, VEL)),
    ),
    Claim(
        "C2",
        "§7.1, Fig. 7",
        "Higher speed gives larger control effort: σ and max |δ| of the commands grow with the line's speed.",
        LINE,
        ALL,
        lambda t, s: _increasing(t, s, ALL, (SIGMA, PEAK)),
    ),
    Claim(
        "C3",
        "§7.1, Fig. 6",
        "Ramp-like speed changes give lower error at slow speed: at 1 m/s ramps (nr, sr) "
        "beat steps (nn, sn) in position and speed error.",
        ("line-1",),
        ALL,
        lambda t, s: _pairs(t, s, RAMP_PAIRS, (POS, VEL)),
    ),
    Claim(
        "C4",
        "§7.1, Fig. 6",
        "On a straight line the non-smooth trajectory with a ramp (nr) has lower x, y, "
        "v_x, v_y error than the smooth one (sr), from the spline's curvature on its first segment.",
        LINE,
        ("nr", "sr"),
        lambda t, s: _pairs(t, s, (("nr", "sr"),), (XY, VXY)),
        context="Here the takeoff is a segment of its own (trajectory.build), so the spline starts at the "
        "hover waypoint and its first tangent, repeated or extrapolated, lies along the line: the smooth "
        "line is straight and nr and sr fly the same path. With the ground start in the spline "
        "(--takeoff in-spline, as the paper) the first leg bends and the claim is tested for real.",
    ),
    Claim(
        "C5",
        "§7.2, Fig. 8",
        "Larger squares give lower error, for every configuration.",
        SQUARE,
        ALL,
        lambda t, s: _increasing(t, tuple(reversed(s)), ALL, (POS, ATT, VEL)),
    ),
    Claim(
        "C6",
        "§7.2, Fig. 8",
        "Ramp-like speed changes give lower positional and speed errors on the squares.",
        SQUARE,
        ALL,
        lambda t, s: _pairs(t, s, RAMP_PAIRS, (POS, VEL)),
    ),
    Claim(
        "C7",
        "§7.2, Fig. 8",
        "Smooth trajectories reduce attitude error in all instances on the squares "
        "(sn below nn, sr below nr).",
        SQUARE,
        ALL,
        lambda t, s: _pairs(t, s, (("sn", "nn"), ("sr", "nr")), (ATT,)),
    ),
    Claim(
        "C8",
        "§7.2, Fig. 8",
        "Non-smooth trajectories cause large yaw errors of 10–20° on the squares, even "
        "with progressive speed changes.",
        SQUARE,
        ALL,
        lambda t, s: _pairs(t, s, [(sm, ro) for sm in ("sn", "sr", "ss") for ro in ("nn", "nr")], (YAW,)),
        judge=_yaw_judge,
        context="The FSM's heading reference turns at most yaw_rate_limit_rad_s (45°/s, fsm.config), so a "
        "corner of a non-smooth square is a rate-limited turn of ψ_fsm, never a step the yaw loop must "
        "absorb; --heading paper gives the paper's step.",
    ),
    Claim(
        "C9",
        "§7.2, Fig. 9",
        "Control effort on the squares shows larger variations and impulses for nn, nr "
        "and sn than for sr and ss.",
        SQUARE,
        ALL,
        lambda t, s: _pairs(
            t, s, [(lo, hi) for lo in ("sr", "ss") for hi in ("nn", "nr", "sn")], (SIGMA, PEAK)
        ),
    ),
    Claim(
        "C10",
        "§7.2, Figs. 10–12",
        "On circles of 30 and 50 m the non-smooth trajectory (nn) misses waypoints "
        "the smooth one (ss) meets, and on the 10 m circle even the smooth trajectory misses more.",
        CIRCLE,
        ("nn", "ss"),
        lambda t, s: [
            compare(t, MISS, ("circle-30", "ss"), ("circle-30", "nn")),
            compare(t, MISS, ("circle-50", "ss"), ("circle-50", "nn")),
            compare(t, MISS, ("circle-30", "ss"), ("circle-10", "ss")),
            compare(t, MISS, ("circle-50", "ss"), ("circle-10", "ss")),
        ],
    ),
    Claim(
        "C11",
        "§7.2, Fig. 14",
        "On the circles a smooth trajectory alone (sn) does not absorb the 0.5 m/s speed "
        "steps: sn's position and speed errors exceed sr's and ss's.",
        CIRCLE,
        ALL,
        lambda t, s: _pairs(t, s, (("sr", "sn"), ("ss", "sn")), (POS, VEL)),
    ),
    Claim(
        "C12",
        "§7.2, Fig. 15",
        "Smooth trajectories (sn, sr, ss) reduce control effort (σ and max |δ| of every "
        "input) on the circles compared with nn and nr, except sn in δ_lon.",
        CIRCLE,
        ALL,
        _effort_circle,
        judge=_sn_lon_note,
    ),
    Claim(
        "C13",
        "§7.3, Fig. 17",
        "On the complex trajectory ramp speeds decrease position and speed error "
        "(nr below nn, sr below sn), and nr has the lowest positional error.",
        COMPLEX,
        ALL,
        _complex,
    ),
    Claim(
        "C14",
        "§7.3, Figs. 17–18",
        "On the complex trajectory altitude and attitude errors and control effort "
        "are smaller for smooth trajectories and speeds (sr, ss) than for nn and nr.",
        COMPLEX,
        ALL,
        lambda t, s: _pairs(
            t, s, [(lo, hi) for lo in ("sr", "ss") for hi in ("nn", "nr")], (ALT, ATT, SIGMA, PEAK)
        ),
    ),
    Claim(
        "C15",
        "§7, §8",
        "Linear (ramp) speed transitions give less error than smooth Catmull–Rom speeds in "
        "most cases (sr below ss in position and speed error).",
        SCENARIO_NAMES,
        ("sr", "ss"),
        lambda t, s: _pairs(t, s, (("sr", "ss"),), (POS, VEL)),
        most=True,
        judge=_flight_time_note,
    ),
    Claim(
        "C16",
        "§8",
        "Smoothing reduces control effort: sr and ss need less σ and max |δ| than nn on every trajectory.",
        SCENARIO_NAMES,
        ("nn", "sr", "ss"),
        lambda t, s: _pairs(t, s, (("sr", "nn"), ("ss", "nn")), (SIGMA, PEAK)),
    ),
    Claim(
        "C17",
        "§8",
        "Smooth trajectories improve attitude more than smooth speeds: on the squares, circles and "
        "the complex trajectory sn has lower attitude error than nr.",
        CURVED,
        ("nr", "sn"),
        lambda t, s: _pairs(t, s, (("sn", "nr"),), (ATT,)),
        most=True,
    ),
    Claim(
        "C18",
        "§8",
        "Progressive speeds decrease positional error: nr below nn and sr below sn on every trajectory.",
        SCENARIO_NAMES,
        ALL,
        lambda t, s: _pairs(t, s, RAMP_PAIRS, (POS,)),
    ),
)


def evaluate_all(table: MetricTable) -> tuple[ClaimResult, ...]:
    return tuple(evaluate(claim, table) for claim in CLAIMS)
