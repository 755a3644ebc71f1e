"""Parameter file: loading, validation messages, derived quantities (docs/plant.md)."""

from __future__ import annotations

import math

import pytest

from smoothflight.plant import params as prm
from smoothflight.plant.errors import PlantError


def test_packaged_file_has_every_field_with_its_table_value(xcell):
    # Spot checks against S1 Table 15.1, typed independently here.
    assert xcell.mass_full_kg == 8.2
    assert xcell.mr_radius_m == 0.775
    assert xcell.mr_hub_stiffness_nm_per_rad == 54.0
    assert xcell.tr_gear_ratio == 4.66
    assert xcell.fus_area_z_m2 == 0.15
    assert xcell.fuel_burn == 0.0  # the fuel option is off by default


def test_derived_quantities_match_reference_section_1_3(params):
    # Derived from S1's table (R = 0.775, c = 0.058, two blades): σ = 0.0476, σ_tr = 0.142, f_t = 0.830.
    assert params[prm.SIGMA_MR] == pytest.approx(0.0476, abs=5e-5)
    assert params[prm.SIGMA_TR] == pytest.approx(0.142, abs=5e-4)
    assert params[prm.F_T] == pytest.approx(0.830, abs=5e-4)
    assert params[prm.DISC_MR] == pytest.approx(math.pi * 0.775**2)


def test_wake_slopes_use_the_rotor_to_tail_gap(params):
    # Decision (docs/plant.md, g_i, g_f geometry): g = (l_tr − R_mr ∓ R_tr)/(h_mr − h_tr) = 0.032 and 1.71.
    assert params[prm.G_I] == pytest.approx(0.032, abs=5e-4)
    assert params[prm.G_F] == pytest.approx(1.71, abs=5e-3)


def test_fuel_capacity_gives_the_empty_mass(xcell, params):
    assert params[prm.M_EMPTY] == pytest.approx(xcell.mass_full_kg - xcell.fuel_capacity_kg)


def _write(tmp_path, text):
    path = tmp_path / "vehicle.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _packaged_text():
    from importlib import resources

    return resources.files("smoothflight").joinpath("data/xcell.yaml").read_text(encoding="utf-8")


def test_missing_parameter_is_named(tmp_path):
    text = "\n".join(line for line in _packaged_text().splitlines() if not line.startswith("mr_chord_m"))
    with pytest.raises(PlantError, match=r"vehicle\.yaml: mr_chord_m: missing parameter"):
        prm.load_params(_write(tmp_path, text))


def test_unknown_parameter_is_named(tmp_path):
    text = _packaged_text() + "\nrotor_colour: {value: 1, source: x}\n"
    with pytest.raises(PlantError, match="rotor_colour: unknown parameter"):
        prm.load_params(_write(tmp_path, text))


@pytest.mark.parametrize(
    ("replacement", "rule"),
    [
        ("mass_full_kg: {value: -8.2, source: x}", "must be > 0"),
        ("mass_full_kg: {value: .nan, source: x}", "finite"),
        ("mass_full_kg: {value: heavy, source: x}", "must be a number"),
        ("mass_full_kg: 8.2", r"entry must be \{value"),
        ("mass_full_kg: {value: 0.3, source: x}", "fuel capacity must be less"),
    ],
)
def test_bad_values_are_refused_with_the_rule(tmp_path, replacement, rule):
    original = _packaged_text().splitlines()
    lines = [replacement if line.startswith("mass_full_kg") else line for line in original]
    with pytest.raises(PlantError, match=rule):
        prm.load_params(_write(tmp_path, "\n".join(lines)))


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(PlantError, match="no such file"):
        prm.load_params(tmp_path / "absent.yaml")
    undecodable = tmp_path / "latin1.yaml"
    undecodable.write_bytes(b"mass_full_kg:\n  value: 8.2\n  source: Gavrilets \xe9\n")
    with pytest.raises(PlantError, match="not UTF-8 text"):
        prm.load_params(undecodable)
    with pytest.raises(PlantError, match="line 2: not valid YAML: duplicate key 'a'"):
        prm.load_params(_write(tmp_path, "a: {value: 1, source: x}\na: {value: 2, source: y}\n"))
    with pytest.raises(PlantError, match="not valid YAML"):
        prm.load_params(_write(tmp_path, "a: [1, 2"))
    with pytest.raises(PlantError, match="must be a mapping"):
        prm.load_params(_write(tmp_path, "- 1\n- 2\n"))


def test_replace_validates_like_a_file(xcell):
    assert xcell.replace(air_density_kg_m3=0.0).air_density_kg_m3 == 0.0
    with pytest.raises(PlantError, match="fuel_burn: value must be 0"):
        xcell.replace(fuel_burn=0.5)
    with pytest.raises(PlantError, match="unknown parameter"):
        xcell.replace(rotor_colour=1.0)
