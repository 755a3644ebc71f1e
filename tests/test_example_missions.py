"""The packaged example missions: found through the package, named, described, refused by name."""

from __future__ import annotations

from pathlib import Path

import pytest

import smoothflight
from smoothflight.errors import UnknownNameError
from smoothflight.example_missions import description, example, example_names, examples_dir
from smoothflight.experiments.scenarios import SCENARIO_NAMES
from smoothflight.formats import load_mission

CHECKOUT_EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_the_examples_live_inside_the_package_and_the_checkout_links_to_them():
    assert examples_dir() == Path(smoothflight.__file__).parent / "examples"
    assert CHECKOUT_EXAMPLES.is_symlink() and CHECKOUT_EXAMPLES.resolve() == examples_dir()


def test_every_scenario_of_section_7_and_the_table_1_circle_ship():
    assert set(SCENARIO_NAMES) | {"circle-360", "hover"} == set(example_names())


@pytest.mark.parametrize("name", ["hover", "square-30", "circle-360"])
def test_an_example_path_loads_as_the_mission_of_that_name(name):
    path = example(name)
    assert path.name == f"{name}.yaml" and path.is_file()
    assert load_mission(path).name == name


def test_an_unknown_name_is_a_domain_error_listing_the_names():
    with pytest.raises(UnknownNameError) as caught:
        example("square-20")
    message = str(caught.value)
    assert message.startswith("unknown example mission 'square-20' (choose one of circle-10, ")
    assert "--" not in message and all(name in message for name in example_names())


def test_the_description_is_the_opening_comment_up_to_its_first_sentence():
    assert description("hover") == "Take off, hover 30 s at 10 m, land: the vertical segments only."
    # square-30's sentence runs over two comment lines.
    assert description("square-30") == (
        "§7.2: a 30 m square, speeds 0, 1, 2, 1 m/s at the vertices, back to a hover at the start, "
        "then landing."
    )
