"""``smoothflight table1``: the paper's Table 1 (§5) recomputed, with the reference it lacks."""

from __future__ import annotations

import argparse
import math
import textwrap

from smoothflight.experiments.table1 import (
    PAPER_GAUSS_LEGENDRE_M,
    PAPER_PARALLELOGRAM_M,
    PAPER_REAL_M,
    POINTS,
    RADIUS_M,
    Table1Row,
    matching_digits,
    table1_rows,
)

IN_DISC_M = 1e-12
"""A curve no further than this outside the circle counts as inside: the points themselves are
the circle's to within a few 1e-15 m (cos and sin rounded)."""


WIDTH = 100
"""The findings' line width."""


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "table1",
        help="the paper's Table 1: the 360-point circle's length by Gauss-Legendre and quad",
        description="Length of the path through 360 equally spaced points of a circle of radius 10 m, "
        "closed back to the start: Catmull-Rom with periodic, repeated and extrapolated ends, and "
        "straight segments, by one 8-point Gauss-Legendre rule per piece (Eq. 3) and by scipy's "
        "adaptive quadrature, against 2πr and the paper's figures.",
    )
    parser.set_defaults(func=run)


def _line(row: Table1Row, real: float) -> str:
    inside = "yes" if row.outside_m <= IN_DISC_M else f"no (+{row.outside_m:.1e} m)"
    return (
        f"{row.path:<18} {row.ends:<13} {row.gauss_legendre_m:>19.13f} {row.quad_m:>19.13f} "
        f"{row.gauss_legendre_m - real:>+10.2e} {row.quad_m - real:>+10.2e} "
        f"{row.gauss_legendre_m - row.quad_m:>+10.1e}  {inside:<7} {'yes' if row.convex else 'no':<7}"
        f"{matching_digits(row.gauss_legendre_m, PAPER_GAUSS_LEGENDRE_M):>3}"
    )


def table1_text() -> str:
    """The table and what it shows, as printed."""
    real = 2.0 * math.pi * RADIUS_M
    rows = table1_rows()
    paper = PAPER_GAUSS_LEGENDRE_M
    header = (
        f"{'path':<18} {'ends':<13} {'Gauss-Legendre (m)':>19} {'quad (m)':>19} {'GL − 2πr':>10} "
        f"{'quad − 2πr':>10} {'GL − quad':>10}  {'in disc':<7} {'convex':<7}{'dig':>3}"
    )
    blank = ""
    lines = [
        f"Table 1: the path through {POINTS} equally spaced points of the circle of radius "
        f"{RADIUS_M:g} m, closed back to the start",
        header,
        *(_line(row, real) for row in rows),
        f"{'2πr':<32} {real:>19.13f}",
        f"{'paper: Gauss-Legendre':<32} {paper:>19.13f} {blank:>19} {paper - real:>+10.2e}",
        f"{'paper: parallelogram':<32} {PAPER_PARALLELOGRAM_M:>19.13f} {blank:>19} "
        f"{PAPER_PARALLELOGRAM_M - real:>+10.2e}",
        f"{'paper: real (2πr)':<32} {PAPER_REAL_M:>19.13f} {blank:>19} {PAPER_REAL_M - real:>+10.2e}",
        "dig: significant digits to which it rounds as the paper's Gauss-Legendre 62.8318530735243; "
        "in disc: |p(u)| ≤ r; convex: turns one way only",
    ]
    best = max(rows, key=lambda row: matching_digits(row.gauss_legendre_m, paper))
    periodic, repeated, extrapolated = rows[0], rows[1], rows[2]
    findings = [
        f"The paper's Gauss-Legendre figure agrees with 2πr to {matching_digits(real, paper)} digits and "
        f"at most {matching_digits(best.gauss_legendre_m, paper)} with any path here ({best.path}, "
        f"{best.ends}); its real figure is 2πr to {matching_digits(real, PAPER_REAL_M)} digits.",
        f"It lies {paper - real:.2e} m above 2πr. The periodic Catmull-Rom spline stays in the disc "
        "and is convex, so its length is at most the circle's (Cauchy: a perimeter is the integral of "
        f"the widths, none above 2r): {periodic.quad_m - real:+.2e} m. The repeated and extrapolated "
        "paths have its pieces but the first and last (every other tangent is the same); those two "
        f"bend both ways, and the paths are {periodic.quad_m - repeated.quad_m:.2e} and "
        f"{periodic.quad_m - extrapolated.quad_m:.2e} m shorter than the periodic one. The straight "
        "segments are chords, each shorter than its arc. A length above 2πr needs a curve that "
        "leaves the disc or winds, which none of these does.",
    ]
    return "\n".join(lines + [textwrap.fill(text, WIDTH) for text in findings])


def run(args: argparse.Namespace) -> int:
    print(table1_text())
    return 0
