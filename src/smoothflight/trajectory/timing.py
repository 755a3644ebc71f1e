"""Traversal times t_i = ∫₀^{l_i} ds / p_v(s / l_i) (Eq. 4), with p_v ≥ v_ε (§5).

Constant and linear schedules have exact closed forms, evaluated vectorised. A cubic schedule
that stays well above v_ε makes 1/p_v smooth: composite 8-point Gauss-Legendre, with the panels
doubled until two counts agree, is exact to rounding and vectorised. A cubic that comes near
v_ε (where the paper's Gauss-Legendre "failed at low speed", §5) goes to adaptive Gauss-Kronrod
(``scipy.integrate.quad``) split where the clamp at v_ε starts or stops and at every turning
point of p_v, where 1/p_v peaks. Either way a segment's time is good to 1 µs; the paper's
parallelogram rule erred 1–2 s in 15 min.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad

from smoothflight.mission import V_EPSILON
from smoothflight.trajectory.length import panel_nodes

QUAD_ABSOLUTE_TOLERANCE_S = 1e-9
"""Requested absolute error of one cubic segment's time (s): 1000× below the 1 µs promise."""

QUAD_RELATIVE_TOLERANCE = 1e-13
QUAD_SUBINTERVALS = 200
BREAK_SEPARATION = 1e-9

SMOOTH_MIN_SPEED_MPS = 0.1
"""A cubic whose minimum on [0, 1] is at least this (10 v_ε) takes the vectorised rule: its
1/p_v has no pole within 0.1 / max|p_v'| of the interval."""

GL_TOLERANCE = 1e-13
"""Relative agreement of two panel counts at which the composite rule's time is accepted."""

GL_MAX_PANELS = 64


def linear_times(lengths: np.ndarray, v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    """Exact t for p_v linear from v0 to v1 (both ≥ v_ε): l ln(v1/v0)/(v1 − v0), or l/v when equal."""
    difference = v1 - v0
    # log1p keeps full precision when the two speeds are close; the equal case is the limit l/v.
    close = np.abs(difference) <= 1e-12 * v0
    safe = np.where(close, 1.0, difference)
    return np.where(close, lengths / v0, lengths * np.log1p(safe / v0) / safe)


def _breakpoints(cubic: np.ndarray, upper: float = 1.0) -> list[float]:
    """Where on (0, upper) p_v crosses v_ε or turns: the integrand's kinks and peaks."""
    a, b, c, d = cubic
    candidates = np.concatenate(
        [np.roots([a, b, c, d - V_EPSILON]), np.roots([3.0 * a, 2.0 * b, c])]
    )
    real = np.sort(candidates[np.abs(candidates.imag) < 1e-12].real)
    # A break closer than BREAK_SEPARATION to an end or to another one only makes quad split a
    # sliver it cannot resolve; the kink stays inside a subinterval quad adapts to anyway.
    points: list[float] = []
    for root in real:
        if BREAK_SEPARATION < root < upper - BREAK_SEPARATION and (
            not points or root - points[-1] > BREAK_SEPARATION
        ):
            points.append(float(root))
    return points


def cubic_time(length: float, cubic: np.ndarray, upper: float = 1.0) -> float:
    """t = l ∫₀^upper dσ / max(p_v(σ), v_ε) for one cubic schedule (Eq. 4; ``upper`` < 1: the
    time to σ = upper)."""
    a, b, c, d = (float(x) for x in cubic)

    def inverse_speed(sigma: float) -> float:
        value = ((a * sigma + b) * sigma + c) * sigma + d
        return 1.0 / (value if value > V_EPSILON else V_EPSILON)

    points = _breakpoints(cubic, upper)
    value, _ = quad(
        inverse_speed,
        0.0,
        upper,
        points=points or None,
        epsabs=QUAD_ABSOLUTE_TOLERANCE_S / length,
        epsrel=QUAD_RELATIVE_TOLERANCE,
        limit=QUAD_SUBINTERVALS,
    )
    return length * value


def minimum_speeds(schedules: np.ndarray) -> np.ndarray:
    """min over σ ∈ [0, 1] of each cubic: at an end or at a real turning point inside."""
    a, b, c, d = schedules.T
    qa, qb = 3.0 * a, 2.0 * b
    discriminant = qb * qb - 4.0 * qa * c
    root = np.sqrt(np.maximum(discriminant, 0.0))
    quadratic = np.abs(qa) > 0.0
    safe_qa = np.where(quadratic, qa, 1.0)
    safe_qb = np.where(qb != 0.0, qb, 1.0)
    candidates = [
        np.zeros_like(a),
        np.ones_like(a),
        np.where(quadratic, (-qb + root) / (2.0 * safe_qa), -c / safe_qb),
        np.where(quadratic, (-qb - root) / (2.0 * safe_qa), -c / safe_qb),
    ]
    best = np.full_like(a, np.inf)
    for sigma in candidates:
        inside = np.clip(sigma, 0.0, 1.0)
        best = np.minimum(best, ((a * inside + b) * inside + c) * inside + d)
    return best


def _gl_inverse_integrals(schedules: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """∫₀¹ dσ / p_v by composite 8-point Gauss-Legendre, and which segments converged."""
    # One contiguous row per coefficient, evaluated at a column of nodes: (nodes, segments)
    # arrays, summed by einsum rather than a matrix product, whose BLAS threads cost more than
    # they save here (see length.py).
    cubics = np.ascontiguousarray(schedules.T)

    def integral(panels: int, rows: np.ndarray) -> np.ndarray:
        nodes, weights = panel_nodes(panels)
        a, b, c, d = cubics[:, rows]
        sigma = nodes[:, None]
        values = ((a * sigma + b) * sigma + c) * sigma + d
        return np.einsum("k,kn->n", weights, 1.0 / values)

    everything = np.arange(schedules.shape[0])
    result = integral(1, everything)
    done = np.zeros(result.size, dtype=bool)
    todo = everything
    panels = 1
    while todo.size and panels < GL_MAX_PANELS:
        finer = integral(2 * panels, todo)
        agree = np.abs(finer - result[todo]) <= GL_TOLERANCE * finer
        result[todo] = finer
        done[todo[agree]] = True
        todo = todo[~agree]
        panels *= 2
    return result, done


def traversal_times(lengths: np.ndarray, schedules: np.ndarray) -> np.ndarray:
    """t_i for every segment (Eq. 4); ``schedules`` is (n, 4) cubics in σ."""
    linear = (schedules[:, 0] == 0.0) & (schedules[:, 1] == 0.0)
    v0 = np.maximum(schedules[:, 3], V_EPSILON)
    v1 = np.maximum(schedules[:, 2] + schedules[:, 3], V_EPSILON)
    times = linear_times(lengths, v0, np.where(linear, v1, v0))
    cubic = np.flatnonzero(~linear)
    smooth = cubic[minimum_speeds(schedules[cubic]) >= SMOOTH_MIN_SPEED_MPS]
    integrals, converged = _gl_inverse_integrals(schedules[smooth])
    times[smooth[converged]] = lengths[smooth[converged]] * integrals[converged]
    for index in np.setdiff1d(cubic, smooth[converged]):
        times[index] = cubic_time(float(lengths[index]), schedules[index])
    return times
