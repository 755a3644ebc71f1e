"""Table 1 (§5) recomputed, against closed forms: the chord polygon 2nr sin(π/n), the periodic
Catmull-Rom piece r Δ (1 − Δ⁴/80 + O(Δ⁶)) (the series of the Hermite piece with tangents r sin Δ),
and 2πr; the bound that keeps every path below 2πr; the command's output."""

from __future__ import annotations

import math

import pytest

from smoothflight.cli.main import main
from smoothflight.experiments.table1 import (
    PAPER_GAUSS_LEGENDRE_M,
    PAPER_REAL_M,
    circle_points,
    matching_digits,
    table1_rows,
)

R, N = 10.0, 360
TWO_PI_R = 2.0 * math.pi * R
DELTA = 2.0 * math.pi / N


@pytest.fixture(scope="module")
def rows():
    return {(row.path, row.ends): row for row in table1_rows()}


def test_the_points_are_the_shipped_missions(rows):
    from tests.trajectory.missions import example

    mission = example("circle-360")
    flown = [(w.x, w.y) for w in mission.waypoints[1:-1]]  # the top of the takeoff … the last before landing
    assert [tuple(p) for p in circle_points()[:, :2].tolist()] == flown


def test_the_polygon_is_the_chord_sum(rows):
    chords = N * 2.0 * R * math.sin(math.pi / N)
    polygon = rows[("straight segments", "—")]
    assert polygon.gauss_legendre_m == pytest.approx(chords, rel=1e-13)
    assert polygon.quad_m == pytest.approx(chords, rel=1e-13)
    assert polygon.convex and polygon.outside_m <= 1e-12


def test_the_periodic_spline_is_n_equal_pieces_of_the_series_length(rows):
    periodic = rows[("Catmull-Rom", "periodic")]
    series = N * R * DELTA * (1.0 - DELTA**4 / 80.0)
    assert periodic.quad_m == pytest.approx(series, rel=1e-12)
    assert periodic.gauss_legendre_m == pytest.approx(periodic.quad_m, rel=1e-13)
    assert periodic.convex and periodic.outside_m <= 1e-12
    assert TWO_PI_R - periodic.quad_m == pytest.approx(TWO_PI_R * DELTA**4 / 80.0, rel=1e-3)


def test_the_open_paths_are_shorter_than_the_periodic_one_and_bend_both_ways_at_the_ends(rows):
    periodic = rows[("Catmull-Rom", "periodic")].quad_m
    for ends in ("repeated", "extrapolated"):
        row = rows[("Catmull-Rom", ends)]
        assert 2e-6 < periodic - row.quad_m < 3e-6
        assert not row.convex and row.outside_m <= 1e-12
        assert row.gauss_legendre_m == pytest.approx(row.quad_m, rel=1e-12)


def test_no_path_reaches_the_papers_figure_above_two_pi_r(rows):
    assert pytest.approx(1.73e-9, rel=1e-2) == PAPER_GAUSS_LEGENDRE_M - TWO_PI_R
    assert all(row.quad_m < TWO_PI_R < PAPER_GAUSS_LEGENDRE_M for row in rows.values())
    assert matching_digits(TWO_PI_R, PAPER_GAUSS_LEGENDRE_M) == 10
    assert matching_digits(TWO_PI_R, PAPER_REAL_M) == 15
    assert max(matching_digits(r.gauss_legendre_m, PAPER_GAUSS_LEGENDRE_M) for r in rows.values()) == 8


@pytest.mark.parametrize(
    ("a", "b", "digits"),
    [
        (1.0, 1.0, 17), (1.26, 1.2, 1), (1.0, 2.0, 0), (9.5, 10.5, 1), (123.456, 123.457, 5),
        (62.8318530735243, 62.8318530717959, 10),
    ],
)
def test_matching_digits(a, b, digits):
    assert matching_digits(a, b) == digits


def test_the_command_prints_every_row_and_the_finding(rows, capsys):
    assert main(["table1"]) == 0
    out = capsys.readouterr().out
    for row in rows.values():
        assert f"{row.gauss_legendre_m:.13f}" in out and f"{row.quad_m:.13f}" in out
    assert f"{TWO_PI_R:.13f}" in out and "62.8318530735243" in out
    words = " ".join(out.split())
    assert "agrees with 2πr to 10 digits and at most 8 with any path here (Catmull-Rom, periodic)" in words
