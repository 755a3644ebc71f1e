"""Wind models: reproducibility, the turning wind's invariants, Dryden statistics (closed forms)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from smoothflight.plant.errors import PlantError
from smoothflight.plant.wind import (
    DrydenWind,
    SteadyWind,
    TurningWind,
    _discretise,
    _stationary_covariance,
    dryden_filters,
    dryden_scales,
    wind_series,
)


@settings(max_examples=25, deadline=None)
@given(seed=hs.integers(0, 2**32), speed=hs.floats(0.0, 5.0))
def test_same_seed_same_bits(seed, speed):
    models = (TurningWind(speed_mps=speed), DrydenWind(altitude_m=20.0))
    a = wind_series(models, 5.0, 0.02, seed)
    b = wind_series(models, 5.0, 0.02, seed)
    assert a.ned_mps.tobytes() == b.ned_mps.tobytes()


def test_different_seeds_differ():
    a = wind_series(TurningWind(), 10.0, 0.02, 1).ned_mps
    b = wind_series(TurningWind(), 10.0, 0.02, 2).ned_mps
    assert not np.array_equal(a, b)


def test_steady_wind_and_sampling():
    series = wind_series(SteadyWind((1.0, -2.0, 0.5)), 1.0, 0.02, 0)
    assert series.ned_mps.shape == (51, 3)
    np.testing.assert_array_equal(series.at(0.37), [1.0, -2.0, 0.5])


def test_turning_wind_keeps_its_speed_and_turns_smoothly():
    dt = 0.02
    model = TurningWind(speed_mps=1.0, turn_rate_std_rad_s=0.1, turn_rate_tau_s=10.0)
    series = wind_series(model, 2000.0, dt, 7)
    wind = series.ned_mps
    np.testing.assert_allclose(np.linalg.norm(wind, axis=1), 1.0, rtol=1e-12)  # the paper's 1 m/s
    assert np.all(wind[:, 2] == 0.0)  # horizontal
    chi = np.unwrap(np.arctan2(wind[:, 1], wind[:, 0]))
    rate = np.diff(chi) / dt
    # The turn rate is the OU process: stationary std 0.1 rad/s. With τ = 10 s, 2000 s hold ≈ 100
    # independent stretches, so the sample std is within ≈ 15 % (3/√(2·100)).
    assert np.std(rate) == pytest.approx(0.1, rel=0.15)
    # Smooth direction: the rate changes by at most a few σ√(2Δt/τ) between ticks (no jumps).
    assert np.max(np.abs(np.diff(rate))) < 6 * 0.1 * math.sqrt(2 * dt / 10.0)


@pytest.mark.parametrize("seed", [0, 5])
def test_turning_wind_is_the_turn_rate_recursion_step_by_step(seed):
    """The model written out as a loop over ticks (the same draws: the direction, then the noise):
    rate_0 = σ n_0, rate_k = a rate_(k−1) + σ √(1 − a²) n_k, χ_k = χ_(k−1) + rate_(k−1) dt."""
    model, dt, n = TurningWind(speed_mps=1.5), 0.02, 700
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed).spawn(1)[0]))
    chi = float(rng.uniform(0.0, 2.0 * math.pi))
    noise = rng.standard_normal(n)
    decay = math.exp(-dt / model.turn_rate_tau_s)
    drive = model.turn_rate_std_rad_s * math.sqrt(1.0 - decay * decay)
    rate = model.turn_rate_std_rad_s * noise[0]
    directions = []
    for k in range(n):
        if k:
            chi += rate * dt
            rate = decay * rate + drive * noise[k]
        directions.append(chi)
    series = wind_series(model, (n - 1) * dt, dt, seed).ned_mps
    # The direction, bit for bit; cos and sin are numpy's in both.
    assert series[:, 0].tolist() == (1.5 * np.cos(directions)).tolist()
    assert series[:, 1].tolist() == (1.5 * np.sin(directions)).tolist()
    assert not series[:, 2].any()


def test_turning_wind_initial_direction_can_be_fixed():
    wind = wind_series(TurningWind(initial_direction_rad=math.pi / 2), 1.0, 0.02, 3).ned_mps
    np.testing.assert_allclose(wind[0], [0.0, 1.0, 0.0], atol=1e-15)


def test_dryden_scales_follow_mil_f_8785c():
    # h = 50 ft: L_w = h, L_u = h/(0.177 + 0.000823 h)^1.2, σ_w = 0.1 W20,
    # σ_u = σ_w/(0.177 + 0.000823 h)^0.4 (formulas in ft, lengths returned in m).
    h_m = 50 * 0.3048
    base = 0.177 + 0.000823 * 50
    length_uv, length_w, sigma_uv, sigma_w = dryden_scales(h_m, 7.7)
    assert length_w == pytest.approx(h_m)
    assert length_uv == pytest.approx(h_m / base**1.2)
    assert sigma_w == pytest.approx(0.77)
    assert sigma_uv == pytest.approx(0.77 / base**0.4)


def test_dryden_variances_and_longitudinal_correlation():
    model = DrydenWind(mean_ned_mps=(2.0, 0.0, 0.0), w20_mps=7.7, altitude_m=10.0, airspeed_mps=10.0)
    dt = 0.05
    series = wind_series(model, 3000.0, dt, 11).ned_mps
    gusts = series - np.array([2.0, 0.0, 0.0])
    length_uv, _length_w, sigma_uv, sigma_w = dryden_scales(10.0, 7.7)
    # Sample std against σ: ≈ 3000 s / (2 L/V) independent stretches (≥ 220 for u, v; 1500 for
    # w), so 12 % (u, v) and 8 % (w) are ≥ 2.5 standard errors.
    assert np.std(gusts[:, 0]) == pytest.approx(sigma_uv, rel=0.12)
    assert np.std(gusts[:, 1]) == pytest.approx(sigma_uv, rel=0.12)
    assert np.std(gusts[:, 2]) == pytest.approx(sigma_w, rel=0.08)
    # u is first-order Markov: correlation e^{−V τ/L} at lag τ = L/V is e^{−1}.
    lag = round(length_uv / 10.0 / dt)
    u = gusts[:, 0]
    rho = np.corrcoef(u[:-lag], u[lag:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.1)


def test_dryden_stationary_variance_of_each_axis():
    """σ² of dryden_scales from a long series: the forming filters' output variance ∫|H|²."""
    model = DrydenWind(w20_mps=7.7, altitude_m=3.0, airspeed_mps=30.0)
    gusts = wind_series(model, 20000.0, 0.05, 4).ned_mps
    _length_uv, _length_w, sigma_uv, sigma_w = dryden_scales(3.0, 7.7)
    # The sample variance of a process of correlation time T over D seconds has a relative
    # standard error ≈ √(2T/D): T = L_u/V ≈ 0.75 s gives 0.9 % (u; v alike, w shorter), so 4 %
    # is over 4 standard errors.
    variance = np.var(gusts, axis=0)
    assert variance[0] == pytest.approx(sigma_uv**2, rel=0.04)
    assert variance[1] == pytest.approx(sigma_uv**2, rel=0.04)
    assert variance[2] == pytest.approx(sigma_w**2, rel=0.04)


@pytest.mark.parametrize("seed", [0, 9])
def test_dryden_is_the_forming_filter_recursion_step_by_step(seed):
    """The recursion written out in plain Python floats (the same draws, axis by axis: the
    stationary start, then the noise): y_k = H x_k, x_(k+1) = Φ x_k + C n_k, then turned to NED."""
    model, dt, n = DrydenWind(mean_ned_mps=(1.0, -0.5, 0.2), altitude_m=15.0, heading_rad=0.4), 0.02, 1500
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed).spawn(1)[0]))
    gusts = []
    for f, g, h in dryden_filters(model):
        phi, chol = _discretise(f, g, dt, math.pi)
        start = np.linalg.cholesky(_stationary_covariance(phi, chol)) @ rng.standard_normal(len(f))
        noise = rng.standard_normal((n, len(f))).tolist()
        p, c, row, x = phi.tolist(), chol.tolist(), h[0].tolist(), start.tolist()
        m = range(len(x))
        axis = []
        for k in range(n):
            axis.append(sum(row[i] * x[i] for i in m))
            x = [sum(p[i][j] * x[j] for j in m) + sum(c[i][j] * noise[k][j] for j in m) for i in m]
        gusts.append(axis)
    cos, sin = math.cos(0.4), math.sin(0.4)
    expected = [
        [1.0 + cos * u - sin * v, -0.5 + sin * u + cos * v, 0.2 + w] for u, v, w in zip(*gusts, strict=True)
    ]
    series = wind_series(model, (n - 1) * dt, dt, seed).ned_mps
    np.testing.assert_allclose(series, expected, rtol=0.0, atol=1e-12)


def test_dryden_is_rotated_to_the_heading():
    east = wind_series(DrydenWind(heading_rad=math.pi / 2, altitude_m=30.0), 20.0, 0.02, 5).ned_mps
    north = wind_series(DrydenWind(heading_rad=0.0, altitude_m=30.0), 20.0, 0.02, 5).ned_mps
    # Same stream, axes turned by 90°: u_g (north before) now blows east, v_g now blows south.
    np.testing.assert_allclose(east[:, 1], north[:, 0], atol=1e-12)
    np.testing.assert_allclose(east[:, 0], -north[:, 1], atol=1e-12)


@pytest.mark.parametrize(
    ("model", "item"),
    [
        (TurningWind(speed_mps=-1.0), "speed_mps"),
        (TurningWind(turn_rate_tau_s=0.0), "turn_rate_tau_s"),
        (DrydenWind(altitude_m=500.0), "altitude_m"),
        (DrydenWind(airspeed_mps=0.0), "airspeed_mps"),
        (SteadyWind((1.0, float("nan"), 0.0)), "ned_mps"),
    ],
)
def test_bad_wind_models_are_refused_with_the_item(model, item):
    with pytest.raises(PlantError, match=item):
        wind_series(model, 1.0, 0.02, 0)


def test_bad_series_arguments():
    with pytest.raises(PlantError, match="dt_s"):
        wind_series(SteadyWind(), 1.0, 0.0, 0)
    with pytest.raises(PlantError, match="seed"):
        wind_series(SteadyWind(), 1.0, 0.02, -3)
