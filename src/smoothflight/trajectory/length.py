"""Segment lengths by 8-point Gauss-Legendre (Eq. 3), vectorised over segments.

The integrand |p'(u)| is evaluated as √Q(u), Q the quartic |p'(u)|² expanded once per segment:
one Horner pass per node instead of three derivatives, which is what makes 10,000 segments cheap.
Quartics are stored power-major, (5, n): each Horner pass then reads one contiguous row. The
weighted sums over the nodes are ``einsum`` loops, not matrix products: numpy hands those to
BLAS, whose threads spin for longer than these short sums take and slow a shared machine.
"""

from __future__ import annotations

import itertools

import numpy as np

from smoothflight.trajectory.segment import GL8_NODES, GL8_WEIGHTS

NODES = np.asarray(GL8_NODES)
WEIGHTS = np.asarray(GL8_WEIGHTS)
NODES_01 = 0.5 * (1.0 + NODES)

MAX_PANELS = 64
PANEL_TOLERANCE = 1e-12
"""A segment keeps the fewest panels whose length agrees with twice as many to this (relative)."""

KINK_SEARCH_PANELS = 16
"""A segment that needs more uniform panels than this is split adaptively instead."""

KINK_RATIO = 1e-3
"""A component of p' that changes sign where |p'| is below this fraction of its largest value
marks a turn-back: |p'| is then |polynomial| with a corner, where every uniform panel count that
puts the corner inside a panel's first node gives the same wrong length, so the doubling test of
:func:`adaptive_lengths` cannot see it."""

MIN_PIECE = 1e-9
"""Narrowest piece of u the adaptive split makes (a kink of |p'| inside it costs < 1e-18 l_i)."""


def derivative_coefficients(coefficients: np.ndarray) -> np.ndarray:
    """(…, 3, d) coefficients (3a, 2b, c) of dp/du from (…, 4, d) coefficients (a, b, c, d)."""
    return coefficients[..., :3, :] * np.array([3.0, 2.0, 1.0])[:, None]


def panel_nodes(panels: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes on [0, 1] and weights of the 8-point rule applied on ``panels`` equal parts.

    The weights include the interval factor, so ∫₀¹ f ≈ Σ weights · f(nodes)."""
    nodes = (np.arange(panels)[:, None] + 0.5 * (1.0 + NODES)).ravel() / panels
    weights = np.tile(WEIGHTS, panels) * (0.5 / panels)
    return nodes, weights


def quartic_lengths(quartics: np.ndarray, panels: int = 1) -> np.ndarray:
    """∫₀¹ √Q by the 8-point rule on ``panels`` equal parts, for (5, n) quartics Q = |p'|²."""
    u, weights = panel_nodes(panels)
    return np.einsum("k,kn->n", weights, quartic_sqrt(quartics[:, None, :], u[:, None]))


def gl_lengths(coefficients: np.ndarray, panels: int = 1) -> np.ndarray:
    """l_i ≈ ½ Σ_k w_k |p'((1 + u_k)/2)| for every segment (Eq. 3, over all three axes), the
    rule applied on ``panels`` equal parts of [0, 1]. ``coefficients`` is (n, 4, d)."""
    return quartic_lengths(speed_norm_quartic(coefficients), panels)


def adaptive_lengths(coefficients: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """l_i by Eq. 3 and the panel count each segment needs for PANEL_TOLERANCE accuracy
    (:func:`panel_lengths` of the segments' quartics)."""
    return panel_lengths(speed_norm_quartic(coefficients))


def panel_lengths(quartics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """∫₀¹ √Q and the panel count each of the (5, n) quartics needs for PANEL_TOLERANCE accuracy.

    A sharply bent spline piece has |p'| with branch points near [0, 1], where one 8-point rule
    errs by 1e-7; halving the panels until two counts agree restores full precision."""
    lengths = quartic_lengths(quartics)
    panels = np.ones(lengths.size, dtype=int)
    todo = np.arange(lengths.size)
    count = 1
    while todo.size and count < MAX_PANELS:
        finer = quartic_lengths(quartics[:, todo], 2 * count)
        refine = np.abs(finer - lengths[todo]) > PANEL_TOLERANCE * finer
        todo = todo[refine]
        lengths[todo] = finer[refine]
        count *= 2
        panels[todo] = count
    return lengths, panels


def speed_norm_quartic(coefficients: np.ndarray) -> np.ndarray:
    """(5, n) coefficients (highest power first) of Q(u) = |p'(u)|², so |p'| = √Q."""
    # (3a, 2b, c) as contiguous (d, n) blocks, so the sums over the axes run along rows.
    a, b, c = np.ascontiguousarray(np.moveaxis(derivative_coefficients(coefficients), 0, -1))
    return np.stack(
        [
            (a * a).sum(axis=0),
            2.0 * (a * b).sum(axis=0),
            (b * b + 2.0 * a * c).sum(axis=0),
            2.0 * (b * c).sum(axis=0),
            (c * c).sum(axis=0),
        ]
    )


def quartic_sqrt(quartic: np.ndarray, u: np.ndarray | float) -> np.ndarray:
    """√Q(u) elementwise; ``quartic`` holds the five coefficients on its first axis, each
    broadcasting against ``u``."""
    q = quartic[0] * u
    q += quartic[1]
    for coefficient in quartic[2:]:
        q *= u
        q += coefficient
    np.maximum(q, 0.0, out=q)
    return np.sqrt(q, out=q)


def _rule(quartic: np.ndarray, left: float, right: float) -> float:
    """One 8-point rule on [left, right]."""
    half = 0.5 * (right - left)
    return half * float(quartic_sqrt(quartic, left + half * (1.0 + NODES)) @ WEIGHTS)


def turning_points(quartic: np.ndarray) -> list[float]:
    """Real u in (0, 1) where Q' = 0: where |p'| may (nearly) vanish and √Q bends sharply."""
    if not np.any(quartic[:-2] != 0.0):
        return []
    roots = np.roots(np.polyder(quartic))
    real = roots[np.abs(roots.imag) < 1e-9].real
    return sorted(float(u) for u in real if 0.0 < u < 1.0)


def adaptive_breaks(quartic: np.ndarray) -> tuple[float, tuple[float, ...]]:
    """l_i and the pieces for a segment uniform panels cannot resolve (|p'| (nearly) vanishing
    inside, as Catmull-Rom does where unevenly spaced points make it stop and turn back).

    Pieces start at Q's turning points and are halved where one 8-point rule and its two halves
    disagree by more than the piece's share of PANEL_TOLERANCE; the pieces' rules sum to l_i."""
    edges = [0.0, *turning_points(quartic), 1.0]
    scale = sum(_rule(quartic, a, b) for a, b in itertools.pairwise(edges))
    budget = PANEL_TOLERANCE * scale
    pending = list(itertools.pairwise(edges))
    leaves: list[tuple[float, float, float]] = []
    while pending:
        left, right = pending.pop()
        mid = 0.5 * (left + right)
        whole = _rule(quartic, left, right)
        halves = _rule(quartic, left, mid) + _rule(quartic, mid, right)
        if abs(whole - halves) <= budget * (right - left) or right - left < MIN_PIECE:
            leaves.append((left, right, whole))
        else:
            pending += [(left, mid), (mid, right)]
    leaves.sort()
    return sum(leaf[2] for leaf in leaves), tuple(leaf[0] for leaf in leaves[1:])


def _turns_back(coefficients: np.ndarray, quartics: np.ndarray) -> np.ndarray:
    """Segments where a component of p' changes sign at a u where |p'| < KINK_RATIO · max |p'|."""
    slope = derivative_coefficients(coefficients)
    a, b, c = slope[:, 0], slope[:, 1], slope[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.sqrt(b * b - 4.0 * a * c)
        candidates = np.concatenate(
            [
                np.where(a != 0.0, (-b - root) / (2.0 * a), -c / b),
                np.where(a != 0.0, (-b + root) / (2.0 * a), np.nan),
            ],
            axis=1,
        )
    segment, column = np.nonzero((candidates > 0.0) & (candidates < 1.0))
    quartic = quartics[:, segment]
    # The ends and one rule's nodes bound max |p'| well enough for a ratio of 1e-3.
    largest = quartic_sqrt(quartic[:, None, :], np.concatenate([[0.0, 1.0], NODES_01])[:, None]).max(axis=0)
    near_zero = quartic_sqrt(quartic, candidates[segment, column]) < KINK_RATIO * largest
    turns = np.zeros(quartics.shape[1], dtype=bool)
    turns[segment[near_zero]] = True
    return turns


def segment_lengths(coefficients: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[tuple[float, ...]]]:
    """l_i, panels and breaks of every segment: :func:`panel_lengths`, then the rare segment
    that needs more than KINK_SEARCH_PANELS panels gets :func:`adaptive_breaks` (one panel per
    piece) instead."""
    quartics = speed_norm_quartic(coefficients)
    lengths, panels = panel_lengths(quartics)
    breaks: list[tuple[float, ...]] = [()] * lengths.size
    for index in np.flatnonzero((panels > KINK_SEARCH_PANELS) | _turns_back(coefficients, quartics)):
        lengths[index], breaks[index] = adaptive_breaks(quartics[:, index])
        panels[index] = 1
    return lengths, panels, breaks
