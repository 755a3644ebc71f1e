"""The draws of a Monte Carlo study, without flying: the grammar and its refusals, reproducible
streams that follow their distributions (Kolmogorov–Smirnov against scipy), the parameters they make."""

from __future__ import annotations

import math

import pytest
from scipy import stats

from smoothflight.experiments.draws import DrawError, apply_draws, check_items, draw, parse_vary
from smoothflight.plant.params import load_params
from smoothflight.sensors.params import load_sensor_params

SEEDS = range(400)


@pytest.mark.parametrize(
    ("text", "reference"),
    [
        ("mass=normal(0,0.05)", stats.norm(0.0, 0.05)),
        ("gps.noise=uniform(0.5, 2)", stats.uniform(0.5, 1.5)),
        ("imu.bias=lognormal(0.1,0.3)", stats.lognorm(s=0.3, scale=math.exp(0.1))),
    ],
)
def test_draws_over_the_seeds_follow_their_distribution(text, reference):
    item = parse_vary(text)
    sample = [draw(item, seed) for seed in SEEDS]
    assert sample == [draw(item, seed) for seed in SEEDS]  # the same seed, the same draw
    assert len(set(sample)) == len(sample)
    assert stats.kstest(sample, reference.cdf).pvalue > 0.01


def test_an_item_draws_the_same_whatever_else_varies_and_other_items_are_independent():
    mass, inertia = parse_vary("mass=normal(0,0.05)"), parse_vary("inertia_xx=normal(0,0.05)")
    first = [draw(mass, seed) for seed in SEEDS]
    second = [draw(inertia, seed) for seed in SEEDS]
    assert first != second
    # Two streams of one seed: uncorrelated (|r| well inside 4 standard errors of 0 for 400 pairs).
    assert abs(stats.pearsonr(first, second).statistic) < 4.0 / math.sqrt(len(SEEDS))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("mass", "must read NAME=DIST"),
        ("weight=normal(0,1)", "unknown parameter 'weight'"),
        ("mass=gauss(0,1)", "unknown distribution 'gauss'"),
        ("mass=normal(0)", "must read KIND(A,B)"),
        ("mass=normal(0,-1)", "needs sd > 0"),
        ("mass=uniform(2,1)", "needs lo < hi"),
        ("mass=lognormal(0,0)", "needs sigma > 0"),
        ("mass=normal(0,nan)", "must be finite"),
        ("mass=normal(x,1)", "'x' is not a number"),
        ("gps.rate_hz=uniform(0.5,2)", "only noise, bias and walk magnitudes"),
        ("lidar.noise=uniform(0.5,2)", "unknown sensor 'lidar'"),
        ("magnetometer.bias=uniform(0.5,2)", "magnetometer has no bias parameter"),
    ],
)
def test_bad_items_are_refused_in_one_line_naming_the_item(text, message):
    with pytest.raises(DrawError) as caught:
        parse_vary(text)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_a_parameter_varied_twice_is_refused():
    with pytest.raises(DrawError, match="mass_full_kg is already varied"):
        check_items([parse_vary("mass=normal(0,0.05)"), parse_vary("mass_full_kg=uniform(-0.1,0.1)")])


def test_a_vehicle_draw_is_a_relative_spread_and_a_sensor_draw_a_factor():
    base, sensors = load_params(), load_sensor_params()
    items = [parse_vary("inertia_xx=normal(0,0.1)"), parse_vary("gps.noise=uniform(0.5,2)")]
    drawn = apply_draws(items, [0.1, 2.0], base, sensors)
    assert drawn.params.inertia_xx_full_kg_m2 == base.inertia_xx_full_kg_m2 * 1.1
    assert drawn.params.inertia_xx_empty_kg_m2 == base.inertia_xx_empty_kg_m2 * 1.1
    assert drawn.params.mass_full_kg == base.mass_full_kg
    assert drawn.sensors.gps.position_noise_vertical_m == 2.0 * sensors.gps.position_noise_vertical_m
    assert drawn.sensors.gps.velocity_noise_horizontal_m_s == 2.0 * sensors.gps.velocity_noise_horizontal_m_s
    assert drawn.sensors.gps.rate_hz == sensors.gps.rate_hz and drawn.sensors.imu == sensors.imu


def test_a_draw_outside_the_parameter_rules_is_refused_naming_item_and_rule():
    with pytest.raises(DrawError) as caught:
        apply_draws([parse_vary("mass=normal(0,0.5)")], [-1.2], load_params(), None)
    assert str(caught.value).startswith("mass=normal(0.0,0.5): draws mass_full_kg = ")
    assert "must be > 0" in str(caught.value)
