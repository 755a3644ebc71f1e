"""The MISSION argument shared by plan, render and fly: QGroundControl items not flown are warned
about on stderr, and refused with --strict."""

from __future__ import annotations

from pathlib import Path

import pytest

from smoothflight.cli.main import main

SURVEY = Path(__file__).parents[1] / "formats" / "fixtures" / "survey_loop.plan"


@pytest.mark.parametrize("command", ["plan", "render"])
def test_unflown_items_are_warned_about_by_name_and_index(command, capsys):
    assert main([command, str(SURVEY)]) == 0
    err = capsys.readouterr().err.splitlines()
    prefix = f"smoothflight {command}: warning: {SURVEY}: "
    assert prefix + "item 7: DO_SET_CAM_TRIGG_DIST (206) is not flown" in err
    assert prefix + "item 8: ComplexItem 'survey' is not flown" in err


@pytest.mark.parametrize("command", ["plan", "render"])
def test_strict_refuses_the_first_unflown_item_in_one_line(command, capsys, tmp_path):
    plot = tmp_path / "out.png"
    assert main([command, "--strict", str(SURVEY), "--plot", str(plot)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "item 7: DO_SET_CAM_TRIGG_DIST (206) is not flown (strict" in err
    assert not plot.exists()
