"""``smoothflight check`` and ``smoothflight faults``: the flight matrix and the fault table as
sub-commands (help, a small run, one-line refusals), and ``campaign --dask`` without the extra."""

from __future__ import annotations

import sys

import pytest

from smoothflight.cli.main import main
from smoothflight.example_missions import example
from smoothflight.sim.configurations import CONFIGURATIONS
from smoothflight.sim.fault_table import CASES

HOVER = str(example("hover"))


@pytest.mark.parametrize(("command", "words"), [("check", "--seeds N"), ("faults", "--cases I,J,...")])
def test_help_describes_the_command(capsys, command, words):
    with pytest.raises(SystemExit) as done:
        main([command, "--help"])
    out = capsys.readouterr().out
    assert done.value.code == 0 and out.startswith(f"usage: smoothflight {command} ") and words in out


def test_check_flies_each_configuration_and_variant_and_prints_the_totals(capsys):
    assert main(["check", HOVER, "--seeds", "1", "--workers", "1", "--variants", "smoothflight,paper"]) == 0
    lines = capsys.readouterr().out.splitlines()
    expected = [["hover", name, variant] for variant in ("smoothflight", "paper") for name in CONFIGURATIONS]
    assert [line.split()[:3] for line in lines[:-1]] == expected
    assert all(line.endswith(" ok") for line in lines[:-1])
    assert lines[-1].startswith(f"{2 * len(CONFIGURATIONS)} flights, 0 failed, ")


def test_faults_lists_the_cases_and_flies_one(tmp_path, capsys):
    assert main(["faults", "--list"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert len(listed) == len(CASES) and listed[0] == f" 0  {CASES[0].fault}: {CASES[0].intensity}"
    table = tmp_path / "table.md"
    main(["faults", HOVER, "--cases", "0", "--seeds", "1", "--workers", "1", "--markdown", str(table)])
    out = capsys.readouterr().out
    assert out.count(" | hover seed 0 | ") == 1
    text = table.read_text()
    assert f"| {CASES[0].fault} | {CASES[0].intensity} | " in text and "| **all** | | | 1 |" in text
    assert text.rstrip().endswith(f"Regenerate: `smoothflight faults {HOVER} --seeds 1 --cases 0`")
    assert text in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["faults", "--cases", "99"], f"--cases: no case 99; the cases are 0..{len(CASES) - 1}"),
        (["faults", "--cases", "one"], "--cases: 'one' is not a case number"),
        (["faults", "--seeds", "0"], "--seeds: must be an integer >= 1, got 0"),
        (["check", "--workers", "x"], "--workers: must be an integer >= 1, got 'x'"),
        (["check", "/no/such.yaml"], "/no/such.yaml: no such file"),
        (
            ["check", "--variants", "paper,sideways"],
            "--variants: unknown variant 'sideways' (choose all or some of smoothflight, heading, takeoff, "
            "render, paper)",
        ),
        (["faults", "/no/such.yaml"], "/no/such.yaml: no such file"),
    ],
)
def test_refusals_are_one_line_exit_2(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_campaign_dask_without_the_extra_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now raises ImportError
    out = tmp_path / "c"
    assert main(["campaign", "--suite", "quick", "--out", str(out), "--dask", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--dask: needs dask.distributed" in err
    assert "pip install 'smoothflight[dask]'" in err
    assert not out.exists()
