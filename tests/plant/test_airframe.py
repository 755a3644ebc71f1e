"""The vertical fin's and the horizontal stabilizer's force laws and stall limits (S1 §15.4.4–5),
against values computed by hand at a few points: below the stall, at it, and past it."""

from __future__ import annotations

import pytest

from smoothflight.plant.airframe import fin_force, stabilizer_force

RHO = 1.2
FIN_AREA = 0.012
FIN_LIFT_SLOPE = 5.0
STAB_AREA = 0.01
STAB_LIFT_SLOPE = 3.0
# ½ρS of each surface: 0.5 · 1.2 · 0.012 = 0.0072 and 0.5 · 1.2 · 0.01 = 0.006.


@pytest.mark.parametrize(
    ("u_a", "v_vf", "w_tr", "expected"),
    [
        # V∞ = 10: −0.0072 (5·10 + 1)·1 = −0.3672, limit 0.0072 (100 + 1) = 0.7272.
        (10.0, 1.0, 0.0, -0.3672),
        # Tail wash in V∞: √(3² + 4²) = 5, −0.0072 (5·5 + 0.5)·0.5 = −0.0918 under 0.0072·25.25.
        (3.0, 0.5, 4.0, -0.0918),
        # Hover: the cross-flow term alone, −0.0072·|3|·3 = −0.0648, which is the limit 0.0072·9.
        (0.0, 3.0, 0.0, -0.0648),
        # Stalled: −0.0072 (25 + 2)(−2) = +0.3888 is past 0.0072 (25 + 4) = 0.2088, so 0.2088.
        (3.0, -2.0, 4.0, 0.2088),
        (3.0, 2.0, 4.0, -0.2088),
    ],
)
def test_fin_force_by_hand(u_a, v_vf, w_tr, expected):
    """Y_vf = −½ρS (C_Lα V∞ + |v_vf|) v_vf with V∞ = √(u_a² + w_tr²), held within ±½ρS (V∞² + v_vf²)."""
    assert fin_force(u_a, v_vf, w_tr, RHO, FIN_AREA, FIN_LIFT_SLOPE) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("u_a", "w_ht", "expected"),
    [
        # −0.006 (3·10·1 + 1) = −0.186 under the limit 0.006·101; |u_a| makes the sign of u_a irrelevant.
        (10.0, 1.0, -0.186),
        (-10.0, 1.0, -0.186),
        (10.0, -1.0, 0.186),
        # Hover: −0.006·|2|·2 = −0.024, the limit 0.006·4.
        (0.0, 2.0, -0.024),
        # Stalled: −0.006 (3·2·(−3) − 9) = +0.162 is past 0.006 (4 + 9) = 0.078, so 0.078.
        (2.0, -3.0, 0.078),
        (2.0, 3.0, -0.078),
    ],
)
def test_stabilizer_force_by_hand(u_a, w_ht, expected):
    """Z_ht = −½ρS (C_Lα |u_a| w_ht + |w_ht| w_ht), held within ±½ρS (u_a² + w_ht²)."""
    assert stabilizer_force(u_a, w_ht, RHO, STAB_AREA, STAB_LIFT_SLOPE) == pytest.approx(expected, rel=1e-12)
