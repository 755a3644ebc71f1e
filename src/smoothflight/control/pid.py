"""Discrete PID with the paper's parameters (Kp, Ti, Td, Kd), §5 "array of discrete time PID controllers".

The form is Åström & Hägglund's discrete PID (K. J. Åström, T. Hägglund, *Advanced PID Control*,
ISA 2006, §13.6; also Åström & Wittenmark, *Computer-Controlled Systems*, §8.5), with the
derivative filtered by a first-order lag of time constant Td / Kd (Kd is the paper's "relaxation
coefficient", A&H's N) and discretised with the backward difference:

    P_k = Kp (r_k − y_k)
    D_k = a_d D_(k−1) − b_d (y_k − y_(k−1)),   a_d = Td / (Td + Kd h),  b_d = Kp Td Kd / (Td + Kd h)
    v_k = P_k + I_k + D_k + ff_k,              u_k = sat(v_k)
    I_(k+1) = I_k + b_i (r_k − y_k) + a_r (u_k − v_k),   b_i = Kp h / Ti,  a_r = h / Tt

Decisions (docs/control.md):
- The derivative acts on the measurement, not the error (A&H's set-point weight c = 0), so a
  reference step kicks nothing. When the measurement's rate is known (body rates), it replaces the
  backward difference: (y_k − y_(k−1)) → h ẏ_k, the same filter driven by the true derivative.
- Anti-windup is back-calculation (A&H §3.5) with tracking time constant Tt; it acts only when the
  loop has integral action (Ti finite). A P or PD loop has no integrator to hold a bias, so the I
  left by a bumpless change or by tracking fades with the same Tt: I_(k+1) = (1 − h/Tt) I_k.
- I and D are stored in output units, so a change of Ti, Td or Kd moves no output; a change of Kp
  would step P = Kp e, and the integral absorbs it: I ← I + (Kp_old − Kp_new) e (A&H §13.6,
  "bumpless parameter changes").
- Tracking (bumpless transfer, Fig. 2): with a tracked value w the integral is set so that
  P + I + D + ff = w, the output is w, and the next automatic output differs from w only by one
  tick's change of P, D and ff.

The law is compiled (numba, ``pid_update``): the autopilot runs ten of these per 20 ms tick
inside one compiled cascade (``control.autopilot``), where a Python call per controller would cost
more than the closed loop's plant. Its state is a row of five floats updated in place;
``PidState`` wraps one row for use from Python, and ``pid_step`` is the one-controller call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from smoothflight.errors import RuleError

_INF = math.inf


class ControlError(RuleError):
    """Bad controller data; the message names the source, the item and the rule."""


class PidGains(NamedTuple):
    """The four scheduled parameters of §5: Kp (output unit per input unit), Ti (s, inf = no
    integral action), Td (s, 0 = no derivative action), Kd (relaxation coefficient, –)."""

    kp: float
    ti_s: float
    td_s: float
    kd: float


@dataclass(frozen=True)
class PidLimits:
    """Output limits (output units) and the back-calculation tracking time constant Tt (s)."""

    u_min: float
    u_max: float
    tt_s: float


INTEGRAL, DERIVATIVE, MEASUREMENT, KP, STARTED = range(5)
"""The state row of one PID: I and D (output units), the last measurement y, the Kp last used,
and 1.0 once the first sample has set y and Kp (0.0 before)."""

STATE_SIZE = STARTED + 1


class PidState:
    """One PID's state row (``INTEGRAL`` … ``STARTED``), by name; ``values`` is the row itself."""

    __slots__ = ("values",)

    def __init__(self, i: float = 0.0) -> None:
        self.values = np.zeros(STATE_SIZE)
        self.values[INTEGRAL] = i

    @property
    def i(self) -> float:
        return float(self.values[INTEGRAL])

    @property
    def d(self) -> float:
        return float(self.values[DERIVATIVE])

    @property
    def y(self) -> float:
        return float(self.values[MEASUREMENT])

    @property
    def kp(self) -> float:
        return float(self.values[KP])

    @property
    def started(self) -> bool:
        return bool(self.values[STARTED])

    def copy(self) -> PidState:
        """A snapshot, to replay a tick."""
        other = PidState()
        other.values[:] = self.values
        return other


def check_gains(gains: PidGains, source: str, item: str) -> PidGains:
    """``gains`` if it is a usable parameter set, else ControlError naming ``source`` and ``item``."""
    kp, ti, td, kd = gains
    if not math.isfinite(kp):
        raise ControlError(source, f"Kp must be a finite number, got {kp!r}", item)
    if not ti > 0.0:
        raise ControlError(source, f"Ti must be > 0 s (inf for no integral action), got {ti!r}", item)
    if not (math.isfinite(td) and td >= 0.0):
        raise ControlError(source, f"Td must be a finite number ≥ 0 s, got {td!r}", item)
    if not (math.isfinite(kd) and kd > 0.0):
        raise ControlError(
            source, f"Kd (derivative relaxation) must be a finite number > 0, got {kd!r}", item
        )
    return gains


def check_limits(limits: PidLimits, h_s: float, source: str, item: str) -> PidLimits:
    """``limits`` if u_min < u_max and h ≤ Tt (a_r = h/Tt ≤ 1 keeps back-calculation stable)."""
    if not (math.isfinite(limits.u_min) and math.isfinite(limits.u_max) and limits.u_min < limits.u_max):
        raise ControlError(
            source, f"needs finite u_min < u_max, got {limits.u_min!r}, {limits.u_max!r}", item
        )
    if not (math.isfinite(limits.tt_s) and limits.tt_s >= h_s):
        raise ControlError(source, f"Tt must be ≥ the sample time {h_s} s, got {limits.tt_s!r}", item)
    return limits


_SIGNATURE = "float64(float64[::1], " + "float64, " * 12 + "boolean, float64, boolean)"
"""One compiled version, whatever numbers the caller passes (ints are converted, not recompiled)."""


@njit(cache=True, inline="always")
def pid_row_update(
    rows, j, kp, ti, td, kd, u_min, u_max, tt, h, r, y, ff, rate, measured_rate, track, tracking
):
    """:func:`pid_update` on row ``j`` of the state rows ``rows`` (an array of PIDs): compiled into
    its caller, with no array view per call (each view costs two reference counts)."""
    e = r - y
    if rows[j, STARTED] == 0.0:
        rows[j, MEASUREMENT] = y
        rows[j, KP] = kp
        rows[j, STARTED] = 1.0
    elif kp != rows[j, KP]:
        rows[j, INTEGRAL] += (rows[j, KP] - kp) * e
        rows[j, KP] = kp
    if td > 0.0:
        a_d = td / (td + kd * h)
        d = a_d * (rows[j, DERIVATIVE] - kp * kd * (h * rate if measured_rate else y - rows[j, MEASUREMENT]))
    else:
        d = 0.0
    rows[j, DERIVATIVE] = d
    rows[j, MEASUREMENT] = y
    if tracking:
        rows[j, INTEGRAL] = track - kp * e - d - ff
        return u_min if track < u_min else u_max if track > u_max else track
    v = kp * e + rows[j, INTEGRAL] + d + ff
    u = u_min if v < u_min else u_max if v > u_max else v
    if ti != _INF:
        rows[j, INTEGRAL] += kp * h / ti * e + h / tt * (u - v)
    else:
        # No integrator holds a P or PD loop's bias: the offset left by a bumpless change or by
        # tracking fades with Tt, or it would stay as a steady error for the rest of the flight.
        rows[j, INTEGRAL] -= h / tt * rows[j, INTEGRAL]
    return u


@njit(_SIGNATURE, cache=True)
def pid_update(
    s: np.ndarray,
    kp: float,
    ti: float,
    td: float,
    kd: float,
    u_min: float,
    u_max: float,
    tt: float,
    h: float,
    r: float,
    y: float,
    ff: float,
    rate: float,
    measured_rate: bool,
    track: float,
    tracking: bool,
) -> float:
    """One sample of the PID (module docstring) on the state row ``s``: returns u_k, advances ``s``.

    With ``measured_rate`` the derivative is driven by ``rate`` = ẏ_k; with ``tracking`` the
    controller follows ``track`` (bumpless transfer).
    """
    return pid_row_update(
        s.reshape((1, STATE_SIZE)), 0, kp, ti, td, kd, u_min, u_max, tt, h, r, y, ff, rate, measured_rate,
        track, tracking,
    )


def pid_step(
    state: PidState,
    gains: PidGains,
    limits: PidLimits,
    h_s: float,
    r: float,
    y: float,
    ff: float = 0.0,
    rate: float | None = None,
    track: float | None = None,
) -> float:
    """One sample of one PID from Python: returns u_k and advances ``state`` to k + 1.

    ``rate`` is ẏ_k when measured; ``track`` is the value to follow (manual mode), else None.
    """
    kp, ti, td, kd = gains
    return pid_update(
        state.values, kp, ti, td, kd, limits.u_min, limits.u_max, limits.tt_s, h_s, r, y, ff,
        0.0 if rate is None else rate, rate is not None, 0.0 if track is None else track, track is not None,
    )
