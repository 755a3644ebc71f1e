"""Each claim evaluator on hand-made tables where the answer is known.

``paper_world`` is a table built to satisfy every claim of §7 as the paper states it (the factors
below are chosen by hand so each ordering holds); each test then breaks one claim and checks
that exactly the verdict it should get is given.
"""

from __future__ import annotations

import math

import pytest

from smoothflight.experiments.claims import (
    CLAIMS,
    POS,
    Comparison,
    Measure,
    Verdict,
    compare,
    evaluate,
    verdict_of,
)
from smoothflight.experiments.quantities import QUANTITIES
from smoothflight.experiments.scenarios import CONFIG_NAMES, SCENARIO_NAMES
from smoothflight.experiments.table import table_from_rows

SIZE = {
    "line-1": 1.0,
    "line-3": 3.0,
    "line-5": 5.0,  # error grows with speed (C1, C2)
    "square-10": 5.0,
    "square-30": 5 / 3,
    "square-50": 1.0,  # and falls with size (C5)
    "circle-10": 1.0,
    "circle-30": 1.0,
    "circle-50": 1.0,
    "complex": 1.0,
}
# Position and speed in x, y: nr lowest, then sr < ss < sn < nn (C3, C4, C6, C11, C13, C15, C18).
PLANAR = {"nn": 4.0, "nr": 1.0, "sn": 3.0, "sr": 1.5, "ss": 2.0}
# Altitude, attitude, effort: smooth below non-smooth, sr lowest (C7, C9, C12, C14, C16, C17).
SMOOTHED = {"nn": 4.0, "nr": 3.0, "sn": 2.0, "sr": 1.0, "ss": 1.2}
YAW_DEG = 4.0
"""E_ψ = 4° × factor: nn 16°, nr 12° (C8's 10–20°), smooth ones 4–8°."""
MISS = {"circle-10": 1.0, "circle-30": 0.3, "circle-50": 0.2}


def paper_value(scenario: str, config: str, quantity: str, seed: int) -> float:
    wobble = 1.0 + 0.001 * seed  # seeds differ a little, never enough to reorder anything
    size = SIZE[scenario] * wobble
    if quantity in ("E_x", "E_y", "E_vx", "E_vy"):
        return size * PLANAR[config]
    if quantity in ("E_z", "E_vz"):
        return 0.1 * size * (SMOOTHED[config] if quantity == "E_z" else PLANAR[config])
    if quantity == "E_psi":
        return math.radians(YAW_DEG) * size * SMOOTHED[config] / SIZE[scenario]
    if quantity in ("E_phi", "E_theta"):
        return 0.01 * size * SMOOTHED[config]
    if quantity in ("std_lon", "max_lon") and config == "sn":
        return 0.1 * size * 5.0  # §7.2's exception: sn above nn in δ_lon
    if quantity.startswith(("std_", "max_")):
        return 0.1 * size * SMOOTHED[config]
    if quantity == "wp_miss":
        return MISS.get(scenario, 0.5) * (4.0 if config.startswith("n") else 1.0) * wobble
    return 1.0


def make_table(value=paper_value, scenarios=SCENARIO_NAMES, seeds=(0, 1, 2)):
    return table_from_rows(
        (s, c, seed, q, value(s, c, q, seed))
        for s in scenarios
        for c in CONFIG_NAMES
        for seed in seeds
        for q in QUANTITIES
    )


CLAIM = {c.ident: c for c in CLAIMS}


def test_every_claim_is_reproduced_in_the_paper_world():
    table = make_table()
    for claim in CLAIMS:
        result = evaluate(claim, table)
        assert result.verdict is Verdict.REPRODUCED, (claim.ident, result.summary())
        assert result.held == len(result.comparisons) > 0


def altered(change):
    """paper_value with ``change(s, c, q, seed, value)`` applied."""
    return lambda s, c, q, seed: change(s, c, q, seed, paper_value(s, c, q, seed))


def slower_is_worse(s, c, q, seed, v):
    return v / SIZE[s] ** 2 if s.startswith("line") else v


def bigger_squares_worse(s, c, q, seed, v):
    # E_ψ is left alone so that C8's 10–20° still holds.
    if s.startswith("square") and q != "E_psi":
        return v * {"square-10": 1.0, "square-30": 4.0, "square-50": 9.0}[s] ** 2
    return v


def sr_beats_nr_on_lines(s, c, q, seed, v):
    return v * 0.5 if s.startswith("line") and c == "sr" and q in ("E_x", "E_y") else v


def small_yaw(s, c, q, seed, v):
    return v * 0.25 if q == "E_psi" else v


def smooth_yaw_worse(s, c, q, seed, v):
    return v * 10.0 if q == "E_psi" and c.startswith("s") else v


def ss_beats_sr(s, c, q, seed, v):
    if c in ("sr", "ss") and q in ("E_x", "E_y", "E_vx", "E_vy"):
        return paper_value(s, "ss" if c == "sr" else "sr", q, seed)
    return v


def rough_effort_lower(s, c, q, seed, v):
    return v * 0.1 if q.startswith(("std_", "max_")) and c.startswith("n") else v


@pytest.mark.parametrize(
    ("change", "broken"),
    [
        (slower_is_worse, {"C1": Verdict.NOT, "C2": Verdict.NOT}),
        (bigger_squares_worse, {"C5": Verdict.NOT}),
        (
            sr_beats_nr_on_lines,
            {"C4": Verdict.NOT},
        ),  # x, y fail, v_x, v_y hold: 3 of 6 is not "more than half"
        (small_yaw, {"C8": Verdict.PARTLY}),  # still above the smooth ones, but 3–4°, not 10–20°
        # C14: only its 4 attitude comparisons fail, 12 of 16 hold.
        (smooth_yaw_worse, {"C7": Verdict.NOT, "C8": Verdict.NOT, "C14": Verdict.PARTLY, "C17": Verdict.NOT}),
        (ss_beats_sr, {"C15": Verdict.NOT}),
        # C14: altitude and attitude still hold, effort fails: 8 of 16.
        (rough_effort_lower, {"C9": Verdict.NOT, "C12": Verdict.NOT, "C14": Verdict.NOT, "C16": Verdict.NOT}),
    ],
)
def test_breaking_a_claim_changes_its_verdict_and_no_other(change, broken):
    table = make_table(altered(change))
    for claim in CLAIMS:
        expected = broken.get(claim.ident, Verdict.REPRODUCED)
        result = evaluate(claim, table)
        assert result.verdict is expected, (claim.ident, result.summary())


def test_yaw_claim_reports_the_degrees():
    result = evaluate(CLAIM["C8"], make_table())
    # nn: 4° × 4 = 16°, nr: 4° × 3 = 12°, the same on every square.
    assert "nn @ square-10 16.0°" in result.note and "nr @ square-50 12.0°" in result.note
    assert "6 of 6 within 10–20°" in result.note


def test_the_sn_lon_exception_is_counted():
    result = evaluate(CLAIM["C12"], make_table())
    assert "6 of 6 δ_lon statistics are higher for sn than for nn" in result.note
    assert all(not c.measure.name.endswith("_lon") or c.lower[1] != "sn" for c in result.comparisons)


def test_claims_without_their_scenarios_are_not_tested():
    table = make_table(scenarios=("line-3", "square-10", "circle-10"))
    results = {c.ident: evaluate(c, table) for c in CLAIMS}
    assert results["C1"].verdict is Verdict.UNTESTED and "line-1, line-5" in results["C1"].note
    assert results["C13"].verdict is Verdict.UNTESTED
    # Claims over every trajectory use the ones present.
    assert results["C16"].verdict is Verdict.REPRODUCED
    assert {c.lower[0] for c in results["C16"].comparisons} == {"line-3", "square-10", "circle-10"}


def test_paired_noise_flag():
    # E_x of nr − nn = +0.1, −0.3, +0.5 over three seeds: mean 0.1 > 0, so nr < nn fails, but the
    # differences' standard deviation is 0.4, standard error 0.4/√3 = 0.23: 0.1 < 2 × 0.23, noise.
    def noisy(s, c, q, seed, v):
        if s == "line-1" and q == "E_x":
            return {"nn": 1.0, "nr": 1.0 + (0.1, -0.3, 0.5)[seed]}[c] if c in ("nn", "nr") else v
        return v

    table = make_table(altered(noisy))
    e_x = Measure("E_x", ("E_x",))
    comparison = compare(table, e_x, ("line-1", "nr"), ("line-1", "nn"))
    assert not comparison.holds and comparison.within_noise
    clear = compare(table, e_x, ("line-1", "sr"), ("line-1", "sn"))
    assert clear.holds and not clear.within_noise


def comparisons(held: int, total: int) -> list[Comparison]:
    return [
        Comparison(POS, ("a", "x"), ("b", "y"), 0.0 if k < held else 2.0, 1.0, False) for k in range(total)
    ]


@pytest.mark.parametrize(
    ("held", "total", "most", "verdict"),
    [
        (4, 4, False, Verdict.REPRODUCED),
        (3, 4, False, Verdict.PARTLY),
        (2, 4, False, Verdict.NOT),
        (3, 4, True, Verdict.REPRODUCED),
        (2, 4, True, Verdict.PARTLY),
        (1, 4, True, Verdict.NOT),
    ],
)
def test_verdict_thresholds(held, total, most, verdict):
    assert verdict_of(comparisons(held, total), most) is verdict


def test_equal_flights_are_ties_not_wins():
    def same(s, c, q, seed, v):
        return paper_value(s, "sr", q, seed) * (1.0 + 1e-13) if c == "nr" and s.startswith("line") else v

    result = evaluate(CLAIM["C4"], make_table(altered(same)))
    assert result.verdict is Verdict.NOT and result.held == 0
    assert all(c.tied for c in result.comparisons)
    assert "6 are ties" in result.summary() and "Context:" in result.summary()


def test_one_seed_gives_no_noise_estimate_and_no_verdict():
    # ss below sr breaks C15 on every scenario; with three seeds that is "not reproduced", with one
    # there is no noise to weigh the differences against.
    one = make_table(altered(ss_beats_sr), seeds=(0,))
    assert evaluate(CLAIM["C15"], make_table(altered(ss_beats_sr))).verdict is Verdict.NOT
    result = evaluate(CLAIM["C15"], one)
    assert result.verdict is Verdict.ONE_SEED
    assert all(c.within_noise is None for c in result.comparisons)
    assert result.held == 0
    summary = result.summary()
    assert "one seed: no noise estimate" in summary and "within the seeds' noise" not in summary
    assert all("(one seed: no noise estimate)" in c.text() for c in result.comparisons)
    # Every claim the suite can test gets no verdict on one seed, whatever its comparisons say.
    for claim in CLAIMS:
        assert evaluate(claim, make_table(seeds=(0,))).verdict is Verdict.ONE_SEED, claim.ident


def test_one_seed_leaves_untested_claims_untested():
    table = make_table(scenarios=("line-3", "square-10", "circle-10"), seeds=(0,))
    results = {c.ident: evaluate(c, table) for c in CLAIMS}
    assert results["C1"].verdict is Verdict.UNTESTED
    assert results["C16"].verdict is Verdict.ONE_SEED
    # 3 scenarios × (sr, ss below nn) × (Σσ, Σmax): 12 comparisons, all holding in the paper world.
    assert "12 of 12 comparisons hold on the one seed" in results["C16"].summary()
